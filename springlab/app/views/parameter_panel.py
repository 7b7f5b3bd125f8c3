"""The side panel: a slider and spin box per oscillator parameter, and run settings.

Widgets are named after the state field they edit (``param_<name>``,
``slider_<name>``), also for the constants a formula names (``eps`` in
``k*x + eps*x**3``): their rows come and go with the laws. User edits go to the state; the state's ``changed`` comes
back and is written into the widgets with their signals blocked, so a slider
and its spin box never feed back into each other. A row's unit is in its
label, not repeated in its spin box, so the slider between them has room:
the ω slider, on a scale finest at ω₀ (``omega_slider``), gives a lightly
damped resonance peak some twenty pixels at 1024 × 768.
"""

from __future__ import annotations

from PySide6.QtCore import QEvent, QSignalBlocker, Qt, Signal
from PySide6.QtWidgets import (
    QComboBox,
    QDoubleSpinBox,
    QFormLayout,
    QGridLayout,
    QGroupBox,
    QInputDialog,
    QLabel,
    QMessageBox,
    QSlider,
    QVBoxLayout,
    QWidget,
)

from springlab.app.state.omega_slider import omega_slider_spec
from springlab.app.state.simulation import SimulationState
from springlab.app.state.specs import (
    CONSTANT_LIMITS,
    OSCILLATOR_SPECS,
    RUN_SPECS,
    ParameterSpec,
    constant_spec,
)
from springlab.app.views.phase_controls import parameter_tab_order, set_tab_order
from springlab.document import ConstantRange
from springlab.model.schemes import SCHEMES

__all__ = ["ParameterPanel", "SLIDER_CHARS"]

#: Least length of a parameter's slider, in average characters of the panel's font.
SLIDER_CHARS = 12
#: Room between the oscillator's rows and around them [px].
ROW_GAP = 4


def _spin_box(spec: ParameterSpec, parent: QWidget, *, suffix: bool = True) -> QDoubleSpinBox:
    box = QDoubleSpinBox(parent)
    box.setObjectName(f"param_{spec.name}")
    box.setRange(*spec.limits)
    box.setDecimals(spec.decimals)
    box.setSingleStep(spec.step * (10 if spec.decimals >= 3 else 1))
    box.setSuffix(f" {spec.unit}" if spec.unit and suffix else "")
    box.setToolTip(spec.tooltip)
    box.setAccelerated(True)
    box.setKeyboardTracking(True)
    box.setStepType(QDoubleSpinBox.StepType.AdaptiveDecimalStepType if spec.name == "dt"
                    else QDoubleSpinBox.StepType.DefaultStepType)
    box.setAccessibleName(spec.tooltip.split(":")[0])
    return box


class ParameterPanel(QWidget):
    """Editors for m, k, b, A, ω (slider + spin box) and x₀, v₀, T, dt, scheme; ``rows_changed`` when a law's
    constant gets or loses its row."""

    rows_changed = Signal()

    def __init__(self, state: SimulationState, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.setObjectName("parameter_panel")
        self._state = state
        self.spin_boxes: dict[str, QDoubleSpinBox] = {}
        self.sliders: dict[str, QSlider] = {}
        self.specs: dict[str, ParameterSpec] = {}
        self._constant_rows: dict[str, tuple[QLabel, QSlider, QDoubleSpinBox]] = {}
        #: The value each editor was last synced to, so a sync touches only what moved.
        self._synced: dict[str, float] = {}
        self._synced_run = None  # the run settings the scheme box and step count show

        layout = QVBoxLayout(self)
        layout.setContentsMargins(4, 4, 4, 4)  # the group boxes have margins of their own
        layout.addWidget(self._build_oscillator_group())
        layout.addWidget(self._build_run_group())
        layout.addStretch(1)

        state.changed.connect(self.sync_from_state)
        state.edited.connect(self._state_edited)
        self.sync_from_state()
        set_tab_order(parameter_tab_order(self))
        self._size_sliders()

    def changeEvent(self, event) -> None:
        super().changeEvent(event)
        if event.type() == QEvent.Type.FontChange:  # the presentation zoom
            self._size_sliders()

    def _size_sliders(self) -> None:
        """Each slider at least ``SLIDER_CHARS`` characters of the panel's font long: a grip with room to move."""
        least = self.fontMetrics().averageCharWidth() * SLIDER_CHARS
        for slider in self.sliders.values():
            slider.setMinimumWidth(least)

    # -- construction -----------------------------------------------------
    def _build_oscillator_group(self) -> QGroupBox:
        # Untitled (the dock's title names it) and tight: m, k, b, A and ω fit in a short band, as in Classroom.
        group = QGroupBox("", self)
        group.setObjectName("oscillator_group")
        group.setAccessibleName("Oscillator")
        grid = QGridLayout(group)
        grid.setColumnStretch(1, 1)
        margins = grid.contentsMargins()
        grid.setContentsMargins(margins.left(), ROW_GAP, margins.right(), ROW_GAP)
        grid.setVerticalSpacing(ROW_GAP)
        for row, spec in enumerate(OSCILLATOR_SPECS):
            if spec.name == "omega":
                spec = omega_slider_spec(self._state.oscillator.natural_frequency)
            self._add_row(grid, row, spec)
        self._grid = grid
        self._first_constant_row = len(OSCILLATOR_SPECS)
        return group

    def _add_row(self, grid: QGridLayout, row: int, spec: ParameterSpec) -> tuple[QLabel, QSlider, QDoubleSpinBox]:
        parent = grid.parentWidget()
        label = QLabel(spec.label, parent)
        label.setToolTip(spec.tooltip)
        slider = QSlider(Qt.Orientation.Horizontal, parent)
        slider.setObjectName(f"slider_{spec.name}")
        slider.setRange(0, spec.slider_steps)
        slider.setSingleStep(1)
        slider.setPageStep(max(1, spec.slider_steps // 20))
        slider.setToolTip(spec.tooltip)
        slider.setAccessibleName(f"{spec.symbol} slider")
        slider.valueChanged.connect(lambda pos, name=spec.name: self._slider_moved(name, pos))
        box = _spin_box(spec, parent, suffix=False)
        box.valueChanged.connect(lambda value, name=spec.name: self._box_changed(name, value))
        box.editingFinished.connect(lambda name=spec.name: self._show_in_use(name))
        slider.sliderReleased.connect(lambda name=spec.name: self._show_in_use(name))
        label.setBuddy(box)
        grid.addWidget(label, row, 0)
        grid.addWidget(slider, row, 1)
        grid.addWidget(box, row, 2)
        self.sliders[spec.name] = slider
        self.spin_boxes[spec.name] = box
        self.specs[spec.name] = spec
        return label, slider, box

    # -- the laws' own constants ---------------------------------------------
    def _sync_constants(self) -> None:
        """One row per constant the laws name, in name order: rows come and go with the formulas."""
        constants = self._state.oscillator.constants
        if tuple(constants) == tuple(self._constant_rows):
            return
        self._synced.clear()  # new rows show nothing yet: the sync writes every editor
        self._synced_run = None
        for name in list(self._constant_rows):
            for widget in self._constant_rows.pop(name):
                widget.blockSignals(True)  # a row on its way out edits nothing (a drag may still be under way)
                self._grid.removeWidget(widget)
                widget.hide()
                widget.deleteLater()
            del self.sliders[name], self.spin_boxes[name], self.specs[name]
        for row, (name, value) in enumerate(constants.items(), start=self._first_constant_row):
            spec = constant_spec(name, value, self._state.session.constant_range(name))
            label, slider, box = self._add_row(self._grid, row, spec)
            # As wide as m's box: a constant may be typed up to ±10⁶, and a box sized for that would widen
            # the column past the window's share for it (its value then scrolls inside the box).
            box.setMaximumWidth(self.spin_boxes["m"].sizeHint().width())
            slider.setContextMenuPolicy(Qt.ContextMenuPolicy.CustomContextMenu)
            slider.customContextMenuRequested.connect(lambda _pos, name=name: self._ask_range(name))
            self._constant_rows[name] = (label, slider, box)
        self._size_sliders()
        set_tab_order(parameter_tab_order(self))
        self.rows_changed.emit()

    def set_constant_range(self, name: str, low: float, high: float) -> bool:
        """Let constant ``name``'s slider cover low … high (the state keeps it); False, said in words, if refused."""
        return self._state.set_constant_range(name, low, high)

    def _state_edited(self, fields: frozenset[str]) -> None:
        if "constant_ranges" in fields:
            for name in self._constant_rows:
                self._show_constant_range(name, self._state.session.constant_range(name))

    def _show_constant_range(self, name: str, chosen: tuple[float, float] | None) -> None:
        """The slider of ``name`` over the chosen range, widened to reach a typed value past its ends."""
        value = float(self._state.value(name))
        spec = constant_spec(name, value, chosen)
        low, high = spec.slider_range
        if not low <= value <= high:
            reach = min(2.0 * abs(value), CONSTANT_LIMITS[1])
            spec = constant_spec(name, value, (min(low, -reach), max(high, reach)))
        self.specs[name] = spec
        slider = self.sliders[name]
        with QSignalBlocker(slider):
            slider.setRange(0, spec.slider_steps)
            slider.setPageStep(max(1, spec.slider_steps // 20))
            slider.setValue(spec.to_slider(float(self._state.value(name))))

    def _ask_range(self, name: str) -> None:
        old_low, old_high = self.specs[name].slider_range
        text, ok = QInputDialog.getText(self, f"Slider range of {name}", f"The slider of {name} covers (low, high):",
                                        text=f"{old_low:g}, {old_high:g}")
        if not ok:
            return
        try:
            low, high = (float(part) for part in text.replace(" to ", ",").split(","))
            ConstantRange(name, low, high)  # refused in words before the state is asked
        except ValueError as error:
            reason = str(error).rstrip(".") if "range" in str(error) else \
                f"type two numbers, low then high, e.g. -2, 2 (got {text[:40]!r})"
            QMessageBox.warning(self, "SpringLab", f"Not applied: {reason}. The slider of {name} keeps its range "
                                                   f"{old_low:g} to {old_high:g}.")
            return
        self.set_constant_range(name, low, high)

    def _build_run_group(self) -> QGroupBox:
        group = QGroupBox("Run", self)
        form = QFormLayout(group)
        for spec in RUN_SPECS:
            box = _spin_box(spec, group)
            box.valueChanged.connect(lambda value, name=spec.name: self._box_changed(name, value))
            box.editingFinished.connect(lambda name=spec.name: self._show_in_use(name))
            label = QLabel(spec.label, group)
            label.setToolTip(spec.tooltip)
            label.setBuddy(box)
            form.addRow(label, box)
            self.spin_boxes[spec.name] = box
        self.steps_label = QLabel(group)
        self.steps_label.setObjectName("steps_label")
        form.addRow("", self.steps_label)
        self.scheme_box = QComboBox(group)
        self.scheme_box.setObjectName("param_scheme")
        self.scheme_box.setToolTip("Time-stepping scheme used to integrate the motion.")
        for scheme in SCHEMES.values():
            self.scheme_box.addItem(scheme.label, scheme.name)
            self.scheme_box.setItemData(self.scheme_box.count() - 1,
                                        f"{scheme.description} Order {scheme.order}.", Qt.ItemDataRole.ToolTipRole)
        self.scheme_box.currentIndexChanged.connect(
            lambda index: self._state.set_value("scheme", self.scheme_box.itemData(index))
        )
        scheme_label = QLabel("Scheme", group)
        scheme_label.setBuddy(self.scheme_box)
        form.addRow(scheme_label, self.scheme_box)
        return group

    # -- two-way binding --------------------------------------------------
    def _box_changed(self, name: str, value: float) -> None:
        if name not in self.spin_boxes:  # a constant whose row the laws just dropped
            return
        if not self._state.set_value(name, value):
            self._refused(name, editing=self.spin_boxes[name].hasFocus())

    def _slider_moved(self, name: str, position: int) -> None:
        spec = self.specs.get(name)
        if spec is None:  # a constant whose row the laws just dropped
            return
        value = spec.from_slider(position)
        # A slider can only reach its grid: leave a finer typed value alone
        # when the slider merely re-reports the position it already shows.
        if spec.to_slider(float(self._state.value(spec.name))) == position:
            return
        if not self._state.set_value(spec.name, value):
            self._refused(name, editing=self.sliders[name].isSliderDown())

    def _refused(self, name: str, *, editing: bool) -> None:
        """A refused value is not left in its editor as if in use: the editor shows the value in use.

        While the user is still typing (or dragging), the typed text stays, since the next keystroke
        may make it valid; the editor shows the value in use when the edit ends.
        """
        self._synced.pop(name, None)
        if not editing:
            self._show_in_use(name)

    def _show_in_use(self, name: str) -> None:
        """Write the state's value of ``name`` into its box and slider (after an edit ends)."""
        if name not in self.spin_boxes:
            return
        self._synced.pop(name, None)
        self._synced_run = None
        self.sync_from_state()

    def _follow_natural_frequency(self) -> bool:
        """Centre the ω slider's scale on the oscillator's ω₀; True if it moved (the slider is to be placed again)."""
        spec = omega_slider_spec(self._state.oscillator.natural_frequency)
        if spec == self.specs["omega"]:
            return False
        self.specs["omega"] = spec
        self.sliders["omega"].setToolTip(spec.tooltip)
        return True

    def sync_from_state(self) -> None:
        """Write the state's values into every editor without re-emitting.

        Only the editors whose value moved since the last sync are touched: a drag
        changes one field, and reading back every box and slider would be most of the cost.
        After a refused edit, ``_refused`` forgets what that editor was synced to, so
        the sync writes the value in use back into it.
        """
        state = self._state
        self._sync_constants()
        values = {name: float(state.value(name)) for name in self.spin_boxes}
        synced = self._synced
        moved = [name for name, value in values.items() if synced.get(name) != value]
        if self._follow_natural_frequency() and "omega" not in moved:
            moved.append("omega")
        self._synced = values
        for name in moved:
            box, value = self.spin_boxes[name], values[name]
            if box.value() != round(value, box.decimals()):
                with QSignalBlocker(box):
                    box.setValue(value)
        for name in moved:
            slider = self.sliders.get(name)
            if slider is None:
                continue
            value = values[name]
            spec = self.specs[name]
            if name in self._constant_rows and not spec.slider_range[0] <= value <= spec.slider_range[1]:
                self._show_constant_range(name, self._state.session.constant_range(name))
                spec = self.specs[name]
            position = spec.to_slider(value)
            if slider.value() != position:
                with QSignalBlocker(slider):
                    slider.setValue(position)
        if state.run is self._synced_run:
            return  # a change of the oscillator alone: the scheme and the step count stay
        self._synced_run = state.run
        index = self.scheme_box.findData(state.run.scheme)
        if index != self.scheme_box.currentIndex():
            with QSignalBlocker(self.scheme_box):
                self.scheme_box.setCurrentIndex(index)
        self.steps_label.setText(f"n = {state.steps:,} steps")
