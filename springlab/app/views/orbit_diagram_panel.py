"""The orbit (bifurcation) diagram: the Poincaré points x at each value of one parameter.

The student picks the parameter (A, ω, b, k, m or a constant of the laws),
its range and the resolution, and presses Compute: the diagram runs in the
background with progress and Cancel, and a newer Compute replaces a running
one. The settings are ``panels.orbit`` in the state (a session keeps
them) and the diagram is the engine's ``orbit_diagram`` product. A click on
the diagram sets the parameter to the value clicked, so the phase plane and
the Poincaré section show that orbit; a vertical line marks the parameter's
current value. When another parameter changes, the diagram on screen is
faded: it belongs to the previous ones until computed again.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pyqtgraph as pg
from PySide6.QtWidgets import QCheckBox, QComboBox, QGridLayout, QHBoxLayout, QLabel, QLineEdit, QSpinBox, QWidget

from springlab.app.compute.engine import Engine
from springlab.app.compute.maps import (
    BUILT_IN_PARAMETERS,
    POSITIVE,
    default_range,
    orbit_range,
    parameter_value,
    with_parameter,
)
from springlab.app.compute.products import Result
from springlab.app.drawing.scatter import Scatter
from springlab.app.drawing.theme import Theme
from springlab.app.state.specs import SPECS
from springlab.app.views.binding import autoconnect
from springlab.app.views.compute_row import error_text, read_range, short_number
from springlab.app.views.plot_clicks import ClickThrough, plot_clicks
from springlab.app.views.side_panel import PENDING_OPACITY, SidePanel

__all__ = ["OrbitDiagramPanel", "BUILT_IN_PARAMETERS", "default_range", "with_parameter"]

#: The panel's controls and the state fields they edit (the range is written when Compute is pressed).
BINDINGS = {"orbit_parameter": "panels.orbit.parameter", "orbit_values": "panels.orbit.values",
            "orbit_periods": "panels.orbit.periods", "orbit_transient": "panels.orbit.transient",
            "orbit_restart": "panels.orbit.restart"}


def label_of(name: str) -> str:
    """The axis and menu name of a parameter: its symbol and unit."""
    spec = SPECS.get(name)
    return f"{spec.symbol} [{spec.unit}]" if spec is not None else f"{name} (a constant of the laws)"


class DiagramPoints(ClickThrough, Scatter):
    """The diagram's points; a click on them goes to the panel (it sets the parameter)."""


class OrbitDiagramPanel(SidePanel):
    """Poincaré points against one parameter, computed on request; a click sets that parameter."""

    def __init__(self, engine: Engine, theme: Theme, parent: QWidget | None = None) -> None:
        super().__init__(engine, theme, "orbit", (label_of("A"), "Position x at t = n·2π/ω [m]"),
                         "Orbit diagram: the Poincaré points x after the transient at each value of the "
                         "parameter. One point: period 1; two: period 2; a smear: chaos. "
                         "Click to set the parameter to that value.", parent)
        self.diagram = None  # the OrbitDiagram on screen
        self._shown_range: tuple[float, float] | None = None  # the range last written into the edits
        self.points = DiagramPoints(size=2, pen=None)
        self.points.setObjectName("orbit_points")
        self.plot.addItem(self.points)
        self.marker = pg.InfiniteLine(angle=90, movable=False, label="", labelOpts={"position": 0.95})
        self.marker.setObjectName("orbit_marker")
        self.marker.setZValue(20)
        self.marker.setVisible(False)
        self.plot.addItem(self.marker)
        plot_clicks(self.plot, lambda x, _y: self.select(x))

        self.parameter = QComboBox(self)
        self.parameter.setObjectName("orbit_parameter")
        self.parameter.setToolTip("The parameter that changes along the diagram")
        self.low = QLineEdit(self)
        self.low.setObjectName("orbit_from")
        self.low.setToolTip("From: the first value of the parameter")
        self.high = QLineEdit(self)
        self.high.setObjectName("orbit_to")
        self.high.setToolTip("To: the last value of the parameter")
        self.values = QSpinBox(self)
        self.values.setObjectName("orbit_values")
        self.values.setRange(2, 2000)
        self.values.setToolTip("How many values of the parameter, evenly spaced from 'from' to 'to'")
        self.periods = QSpinBox(self)
        self.periods.setObjectName("orbit_periods")
        self.periods.setRange(1, 2000)
        self.periods.setToolTip("Poincaré points drawn at each value (one per driving period)")
        self.transient = QSpinBox(self)
        self.transient.setObjectName("orbit_transient")
        self.transient.setRange(0, 10_000)
        self.transient.setSuffix(" T")
        self.transient.setToolTip("Driving periods T = 2π/ω left out at each value before points are drawn "
                                  "(the transient)")
        self.restart = QCheckBox("Restart each", self)
        self.restart.setObjectName("orbit_restart")
        self.restart.setToolTip("Unticked, each value starts where the previous one ended, following one attractor "
                                "(hysteresis shows). Ticked, every value starts from (x₀, v₀).")
        self.product = self.subscribe("orbit_diagram", self._done, self._failed)
        self.compute_row(self.product, "Compute", "Compute the orbit diagram (it runs in the background)",
                         self.compute, self._cancelled)
        self.status.setText("Choose a parameter and its range, then press Compute.")

        self.parameter.setSizeAdjustPolicy(QComboBox.SizeAdjustPolicy.AdjustToMinimumContentsLengthWithIcon)
        self.parameter.setMinimumContentsLength(5)
        grid = QGridLayout()
        for row, column, text in ((1, 0, "From"), (1, 2, "to"), (2, 0, "Values"), (2, 2, "Points"), (3, 0, "Skip")):
            grid.addWidget(QLabel(text, self), row, column)
        # The parameter on a row of its own: its long label does not widen the grid's first column.
        choice = QHBoxLayout()
        choice.addWidget(QLabel("Parameter", self))
        choice.addWidget(self.parameter, 1)
        grid.addWidget(self.low, 1, 1)
        grid.addWidget(self.high, 1, 3)
        grid.addWidget(self.values, 2, 1)
        grid.addWidget(self.periods, 2, 3)
        grid.addWidget(self.transient, 3, 1, 1, 3)
        grid.addWidget(self.restart, 4, 0, 1, 4)  # a row of its own: the dock stays narrow enough to tab
        grid.setColumnStretch(1, 1)
        grid.setColumnStretch(3, 1)
        self.body.addLayout(choice)
        self.body.addLayout(grid)
        self.body.addWidget(self.row)
        self.body.addWidget(self.status)

        self._fill_parameters()
        self.bindings = autoconnect(self, self._state, BINDINGS)
        self.parameter.currentIndexChanged.connect(self._parameter_chosen)
        self._state.edited.connect(self._edited)
        self._show_settings()
        self.set_theme(theme)

    # -- look ---------------------------------------------------------------
    def restyle(self) -> None:
        theme = self.theme
        self.points.setBrush(pg.mkBrush(theme.main_curve))
        self.marker.setPen(pg.mkPen(theme.banner, width=2))
        self.marker.label.setColor(theme.foreground)

    # -- the parameter ----------------------------------------------------------
    @property
    def name(self) -> str:
        """The parameter chosen."""
        return self._state.session.panels.orbit.parameter

    def _fill_parameters(self) -> None:
        names = [*BUILT_IN_PARAMETERS, *sorted(self._state.oscillator.constants)]
        if [self.parameter.itemData(i) for i in range(self.parameter.count())] != names:
            self.parameter.blockSignals(True)
            self.parameter.clear()
            for name in names:
                self.parameter.addItem(label_of(name) if name in SPECS else f"{name} (constant)", name)
            self.parameter.setCurrentIndex(max(self.parameter.findData(self.name), 0))
            self.parameter.blockSignals(False)
        if self.name not in names:  # a constant of laws since replaced
            self._state.set_panel("orbit", parameter="A", value_range=None)

    def _parameter_chosen(self, *_args) -> None:
        """The user chose a parameter: a range around its current value."""
        self._state.set_panel("orbit", value_range=None)

    def _edited(self, fields: frozenset[str]) -> None:
        if "oscillator" in fields:
            self._fill_parameters()
        if fields & {"oscillator", "run", "panels"}:
            self._show_settings()

    def _show_settings(self) -> None:
        """The range the state holds (or the default around the value), the axis name and the marker."""
        doc = self._state.session
        if self.name in BUILT_IN_PARAMETERS or self.name in doc.oscillator.constants:
            shown = orbit_range(doc)
            if shown != self._shown_range:  # else the user's typing stays until Compute writes it
                self._shown_range = shown
                self.low.setText(short_number(shown[0]))
                self.high.setText(short_number(shown[1]))
        if self.diagram is None:
            self.plot.getPlotItem().setLabel("bottom", label_of(self.name), color=self.theme.foreground)
        self._show_marker()
        if self.diagram is not None:
            current = self.engine.is_current("orbit_diagram")
            self.points.setOpacity(1.0 if current else PENDING_OPACITY)
            if not current and not self.row.busy:
                self.status.setText("Faded: other parameters or the start changed since this diagram was "
                                    "computed. Press Compute to redo it.")

    def _show_marker(self) -> None:
        shown = self.diagram is not None and self.diagram.parameter == self.name
        self.marker.setVisible(shown)
        if shown:
            value = parameter_value(self._state.oscillator, self.name)
            self.marker.setValue(value)
            self.marker.label.setFormat(f"{SPECS[self.name].symbol if self.name in SPECS else self.name} = "
                                        f"{short_number(value)}")

    # -- computing ------------------------------------------------------------
    def compute(self) -> bool:
        """Start the diagram for the inputs shown; False (with the reason in the status) if they are not valid."""
        name = self.name
        try:
            low, high = read_range(self.low, self.high, f"Range of {name}")
        except ValueError as error:
            self.status.setText(f"{error}.")
            return False
        if name in POSITIVE and low <= 0:
            self.status.setText(f"Range of {name}: {name} must be greater than 0 over the whole range "
                                f"(got from {low:g}).")
            return False
        osc = self._state.oscillator
        try:  # both ends must be oscillators the model takes (each parameter has its bounds)
            driven = with_parameter(osc, name, high).is_driven or with_parameter(osc, name, low).is_driven
        except ValueError as error:
            self.status.setText(f"Not computed: {error}.")
            return False
        if not driven:
            self.status.setText("The orbit diagram samples once per driving period: it needs a driving force "
                                "(A ≠ 0 and ω > 0) somewhere in the range.")
            return False
        if name != "omega" and not osc.omega > 0:
            self.status.setText("The orbit diagram samples once per driving period 2π/ω: set ω > 0 first.")
            return False
        try:  # the state's own check, so the reason shows here and not only in the window's banner
            dataclasses.replace(self._state.session.panels.orbit, value_range=(low, high))
        except ValueError as error:
            self.status.setText(f"Not computed: {error}.")
            return False
        if not self._state.set_panel("orbit", value_range=(low, high)):
            return False
        settings = self._state.session.panels.orbit
        self.engine.compute_once("orbit_diagram")
        if self.diagram is not None:
            self.points.setOpacity(PENDING_OPACITY)
        self.status.setText(f"Computing {settings.values} values × ({settings.transient} + {settings.periods}) "
                            "periods…" + (" (faded: the previous diagram)" if self.diagram is not None else ""))
        return True

    def close_down(self) -> None:
        """Closed: the diagram and its points go (up to 20,000,000 of them)."""
        self.engine.drop("orbit_diagram", forget=True)
        self.diagram = None
        self.points.setData([])
        self.status.setText("Choose a parameter and its range, then press Compute.")

    def _cancelled(self) -> None:
        if self.diagram is not None:
            self.points.setOpacity(1.0 if self.engine.is_current("orbit_diagram") else PENDING_OPACITY)
        self.status.setText("Cancelled: the diagram on screen (if any) is the previous one.")

    def _done(self, result: Result) -> None:
        diagram = self.diagram = result.value
        self._draw()
        positions = diagram.points[:, :, 0]
        scale = float(np.abs(positions[np.isfinite(positions)]).max(initial=0.0))
        periods = diagram.period(tol=1e-4 * max(1.0, scale), max_period=min(32, max(1, diagram.periods - 1)))
        chaotic = int(np.count_nonzero(periods == 0))
        diverged = int(np.count_nonzero(~np.isfinite(diagram.points[:, -1, 0])))
        text = (f"{len(diagram.values)} values of {diagram.parameter}, {diagram.periods} points each after "
                f"{diagram.transient} periods. Period 1 at {int(np.count_nonzero(periods == 1))}, "
                f"no short period (chaos or period > 32) at {chaotic}")
        text += f", ran away at {diverged}." if diverged else "."
        self.status.setText(text + " Click the diagram to see that orbit.")
        self._show_settings()  # faded, with a note, if the parameters changed while it ran

    def _failed(self, message: str) -> None:
        self.status.setText(f"Could not compute the orbit diagram: {error_text(message)}")

    def _draw(self) -> None:
        diagram = self.diagram
        xs = np.repeat(diagram.values, diagram.periods)
        ys = diagram.points[:, :, 0].ravel()
        finite = np.isfinite(ys)
        self.points.setData(xs[finite], ys[finite])
        self.points.setOpacity(1.0)
        wrapped = diagram.wrap is not None
        self.plot.getPlotItem().setLabel("left", "Angle x at t = n·2π/ω, folded to ±π [rad]" if wrapped
                                         else "Position x at t = n·2π/ω [m]", color=self.theme.foreground)
        self.plot.getPlotItem().setLabel("bottom", label_of(diagram.parameter), color=self.theme.foreground)
        low, high = float(diagram.values[0]), float(diagram.values[-1])
        if finite.any():
            bottom, top = float(ys[finite].min()), float(ys[finite].max())
            pad = 0.05 * max(top - bottom, 1e-6)
            self.plot.setRange(xRange=(low, high), yRange=(bottom - pad, top + pad), padding=0.02)
        else:
            self.plot.setRange(xRange=(low, high), padding=0.02)

    # -- a click sets the parameter -------------------------------------------
    def value_at(self, x: float) -> float | None:
        """The computed value nearest to ``x`` on the diagram's axis, or None outside its range."""
        diagram = self.diagram
        if diagram is None:
            return None
        values = diagram.values
        step = (values[-1] - values[0]) / max(len(values) - 1, 1)
        if not values[0] - step <= x <= values[-1] + step:
            return None
        return float(values[int(np.argmin(np.abs(values - x)))])

    def select(self, x: float) -> bool:
        """Set the diagram's parameter to the computed value nearest ``x``; False if outside the diagram."""
        value = self.value_at(x)
        if value is None:
            return False
        name = self.diagram.parameter
        if name not in BUILT_IN_PARAMETERS and name not in self._state.oscillator.constants:
            self.status.setText(f"The diagram sweeps {name}, which the force laws no longer use: "
                                f"choose a parameter and compute it again.")
            return False
        value = float(short_number(value))
        if not self._state.set_value(name, value):
            self.status.setText(f"{name} = {value:g} was refused: see the message above the plots.")
            return False
        self._show_marker()
        self.status.setText(f"{name} = {value:g}: the phase plane and the Poincaré section show this orbit.")
        return True
