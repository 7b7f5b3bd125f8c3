"""A compact row of spin boxes for the parameters one panel's lesson turns: the driving, the damping, the constants.

The Chaos workspace shows the Poincaré section without the side column of
sliders; its panel carries this strip so that A, ω, b and every constant the
laws name can still be changed there. A box applies its value on Enter, an
arrow step or leaving it (not on every typed digit, which would start a new
section each time); each change is one undo step of the state. The boxes
are named ``<prefix>_<name>``: the side column's ``param_<name>`` stay unique.
"""

from __future__ import annotations

from PySide6.QtCore import QSignalBlocker
from PySide6.QtWidgets import QDoubleSpinBox, QGridLayout, QLabel, QWidget

from springlab.app.state.simulation import SimulationState
from springlab.app.state.specs import SPECS, ParameterSpec, constant_spec

__all__ = ["ParameterStrip"]


class ParameterStrip(QWidget):
    """Label and spin box for each of ``names`` and of the laws' constants, ``columns`` pairs to a row."""

    def __init__(self, state: SimulationState, names: tuple[str, ...], prefix: str, columns: int = 2,
                 parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.setObjectName(f"{prefix}_parameters")
        self._state = state
        self._names = names
        self._prefix = prefix
        self._columns = columns
        self.boxes: dict[str, QDoubleSpinBox] = {}
        self._labels: dict[str, QLabel] = {}
        self._grid = QGridLayout(self)
        self._grid.setContentsMargins(0, 0, 0, 0)
        for column in range(columns):
            self._grid.setColumnStretch(2 * column + 1, 1)
        self._constants: tuple[str, ...] = ()
        for name in names:
            self._add(SPECS[name])
        state.changed.connect(self.sync_from_state)
        self.sync_from_state()

    def _add(self, spec: ParameterSpec) -> None:
        index = len(self.boxes)
        row, column = divmod(index, self._columns)
        label = QLabel(spec.label, self)
        label.setToolTip(spec.tooltip)
        box = QDoubleSpinBox(self)
        box.setObjectName(f"{self._prefix}_{spec.name}")
        box.setRange(*spec.limits)
        box.setDecimals(spec.decimals)
        box.setSingleStep(spec.step * (10 if spec.decimals >= 3 else 1))
        box.setToolTip(spec.tooltip)
        box.setAccessibleName(spec.tooltip.split(":")[0])
        box.setKeyboardTracking(False)
        box.setAccelerated(True)
        label.setBuddy(box)
        box.valueChanged.connect(lambda value, name=spec.name: self._changed(name, value))
        self._grid.addWidget(label, row, 2 * column)
        self._grid.addWidget(box, row, 2 * column + 1)
        self.boxes[spec.name], self._labels[spec.name] = box, label

    def _changed(self, name: str, value: float) -> None:
        if name in self.boxes and not self._state.set_value(name, value):
            self._show(name)  # refused (the state says why): the box shows the value in use

    def _show(self, name: str) -> None:
        box = self.boxes[name]
        value = float(self._state.value(name))
        if box.value() != round(value, box.decimals()):
            with QSignalBlocker(box):
                box.setValue(value)

    def _sync_constants(self) -> None:
        """One box per constant the laws name, after the fixed ones: boxes come and go with the formulas."""
        constants = self._state.oscillator.constants
        if tuple(constants) == self._constants:
            return
        for name in self._constants:
            for widget in (self.boxes.pop(name), self._labels.pop(name)):
                widget.blockSignals(True)
                self._grid.removeWidget(widget)
                widget.hide()
                widget.deleteLater()
        self._constants = tuple(constants)
        widest = self.boxes[self._names[0]].sizeHint().width() if self._names else None
        for name, value in constants.items():
            self._add(constant_spec(name, value, self._state.session.constant_range(name)))
            if widest is not None:  # a constant may be typed up to ±10⁶: no box sized for that widens the panel
                self.boxes[name].setMaximumWidth(widest)

    def sync_from_state(self) -> None:
        self._sync_constants()
        for name in self.boxes:
            self._show(name)
