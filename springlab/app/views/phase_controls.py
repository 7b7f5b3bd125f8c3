"""Rows of phase-plane options: field density and style, overlays, and field time.

Also the keyboard order of editors: ``set_tab_order`` chains widgets in the
order given, ``parameter_tab_order`` lists the parameter panel's editors as
they read, left to right and top to bottom.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Iterable

from PySide6.QtCore import QSignalBlocker, QSize, Qt
from PySide6.QtWidgets import QCheckBox, QComboBox, QHBoxLayout, QLabel, QSlider, QSpinBox, QVBoxLayout, QWidget

from springlab.app.compute.frame import field_time_of
from springlab.app.state.limits import FIELD_DENSITY_RANGE, TIME_STEPS
from springlab.app.state.simulation import SimulationState
from springlab.app.views.binding import autoconnect

__all__ = ["PhaseControls", "set_tab_order", "parameter_tab_order", "BINDINGS"]

#: The phase-plane editors by objectName, and the state field each one edits.
BINDINGS = {
    "field_visible": "phase.field",
    "field_density": "phase.density",
    "field_style": "phase.scaled",
    "show_nullclines": "phase.nullclines",
    "show_equilibria": "phase.equilibria",
    "show_manifolds": "phase.manifolds",
}



def set_tab_order(widgets: Iterable[QWidget | None]) -> None:
    """Make Tab visit ``widgets`` in the order given (``None`` and widgets Tab cannot focus are skipped).

    Qt's default order is the order of construction, so a row added later
    (a law's constant) is reached last, after every other panel.
    """
    chain = [widget for widget in widgets if widget is not None and widget.focusPolicy() & Qt.FocusPolicy.TabFocus]
    for first, second in itertools.pairwise(chain):
        QWidget.setTabOrder(first, second)


def parameter_tab_order(panel) -> list[QWidget]:
    """The parameter panel's editors as they read: each row's slider then spin box, the run settings, the scheme.

    ``panel`` is a ``ParameterPanel``: its ``sliders`` and ``spin_boxes`` hold the oscillator rows (m, k, b,
    A, ω, then the laws' constants) in row order, and the run settings after them.
    """
    order: list[QWidget] = []
    for name, slider in panel.sliders.items():
        order += [slider, panel.spin_boxes[name]]
    order += [box for name, box in panel.spin_boxes.items() if name not in panel.sliders]
    order.append(panel.scheme_box)
    return order


class _NoteLabel(QLabel):
    """A word-wrapping label that asks for its text on one line and wraps only when it gets less room.

    A plain wrapping QLabel asks for a few short lines even where one long one fits.
    """

    def sizeHint(self) -> QSize:
        margins = self.contentsMargins()
        width = self.fontMetrics().horizontalAdvance(self.text()) + margins.left() + margins.right() + 2
        return QSize(width, self.heightForWidth(width))


class PhaseControls(QWidget):
    """Edits the state's phase-plane options; shows them again whenever the state changes them."""

    def __init__(self, state: SimulationState, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.setObjectName("phase_controls")
        self._state = state
        self._t_end = 1.0
        self._omega = 0.0
        self._driving_for: tuple | None = None  # the (ω, T, phase options) last shown by set_driving

        self.field_box = QCheckBox("Field", self)
        self.field_box.setObjectName("field_visible")
        self.field_box.setToolTip("Show the direction field")
        self.density_box = QSpinBox(self)
        self.density_box.setObjectName("field_density")
        self.density_box.setRange(*FIELD_DENSITY_RANGE)
        self.density_box.setPrefix("grid ")
        self.density_box.setToolTip("Grid points of the direction field along each axis")
        self.style_box = QComboBox(self)
        self.style_box.setObjectName("field_style")
        self.style_box.addItem("Equal length", False)
        self.style_box.addItem("By speed", True)
        self.style_box.setToolTip("Equal-length segments (the lesson's) or lengths proportional to the speed")
        self.nullcline_box = self._toggle("Nullclines", "show_nullclines", "Curves where x′ = 0 and where v′ = 0")
        self.equilibria_box = self._toggle("Equilibria", "show_equilibria",
                                           "Mark and classify the equilibria (hover a marker for its eigenvalues)")
        self.manifold_box = self._toggle("Manifolds", "show_manifolds",
                                         "Stable and unstable manifolds of saddle points")
        self.bindings = autoconnect(self, state, BINDINGS)
        self.time_slider = QSlider(Qt.Orientation.Horizontal, self)
        self.time_slider.setObjectName("field_time")
        self.time_slider.setRange(0, TIME_STEPS)
        self.time_slider.setToolTip("Time t at which the driven field is drawn; dots mark every trajectory at t")
        self.time_slider.valueChanged.connect(self._time_moved)
        self.time_label = _NoteLabel(self)
        self.time_label.setObjectName("field_time_label")
        # Wrapping: beside the slider on one line when there is room, on two when the phase area is
        # narrow (or zoomed in), so its text never widens the phase area past the window's edge.
        self.time_label.setWordWrap(True)
        self.time_label.setToolTip("The time t the field is drawn at, and the driving's phase ωt there")

        layout = QVBoxLayout(self)
        layout.setContentsMargins(0, 0, 0, 0)
        layout.setSpacing(2)
        options = QHBoxLayout()
        for widget in (self.field_box, self.density_box, self.style_box):
            options.addWidget(widget)
        options.addStretch(1)
        overlays = QHBoxLayout()
        for widget in (self.nullcline_box, self.equilibria_box, self.manifold_box):
            overlays.addWidget(widget)
        overlays.addStretch(1)
        timing = QHBoxLayout()
        timing.addWidget(QLabel("Field time", self))
        timing.addWidget(self.time_slider, 1)
        timing.addWidget(self.time_label)
        layout.addLayout(options)
        layout.addLayout(overlays)
        layout.addLayout(timing)
        set_tab_order([self.field_box, self.density_box, self.style_box, self.nullcline_box, self.equilibria_box,
                       self.manifold_box, self.time_slider])
        self.set_driving(0.0, 1.0)

    def _toggle(self, text: str, name: str, tip: str) -> QCheckBox:
        box = QCheckBox(text, self)
        box.setObjectName(name)
        box.setToolTip(tip)
        return box

    def set_driving(self, omega: float, t_end: float) -> None:
        """Enable the time control for a driven system over [0, t_end]."""
        key = (omega, t_end, self._state.phase)
        if key == self._driving_for:  # most redraws (a change of m, k or b) change none of it
            return
        self._driving_for = key
        self._omega, self._t_end = omega, t_end
        self.time_slider.setEnabled(omega != 0.0)
        self.sync()

    def sync(self) -> None:
        """Show the state's field time on the slider (the other editors are bound by name)."""
        position = round(self.field_time / self._t_end * TIME_STEPS) if self._t_end > 0 else 0
        if self.time_slider.value() != position:
            with QSignalBlocker(self.time_slider):
                self.time_slider.setValue(min(max(position, 0), TIME_STEPS))
        self._label()

    def _time_moved(self, position: int) -> None:
        self._state.set_phase(field_time=self._t_end * position / TIME_STEPS)
        self._label()

    @property
    def field_time(self) -> float:
        """The time the field is drawn at (the rule of every frame: ``field_time_of``)."""
        return field_time_of(self._state.session)

    def _label(self) -> None:
        t = self.field_time
        phase = math.fmod(self._omega * t, 2 * math.pi)
        self.time_label.setText(f"t = {t:.2f} s · ωt mod 2π = {phase:.2f} rad" if self.time_slider.isEnabled()
                                else "t = 0 (undriven: the field does not change)")
