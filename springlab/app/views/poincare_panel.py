"""The Poincaré (stroboscopic) section: (x, v) once per driving period.

The main initial condition gives the first orbit of the map; a click on the
plot seeds another orbit, in its own colour, as on the phase plane. The
section is the engine's ``poincare`` product (the oscillator, the start and
``panels.poincare.periods``; the clicked starts are the panel's input),
computed in the pool one orbit at a time, a newer change cancelling between
orbits; meanwhile the old points are faded. Spin boxes under the plot set
A, ω, b and the laws' constants. Changes the section does not
depend on (the duration T, the time step) leave it alone. Without driving
the plot says what it needs and offers a chaotic example in one click; a
section that settles on a point (period 1) is shown over a span of at
least ``MIN_SPAN`` of its size, with tick labels, rather than magnified
until rounding noise looks like a cloud.
"""

from __future__ import annotations

import numpy as np
import pyqtgraph as pg
from PySide6.QtCore import Qt, Signal
from PySide6.QtWidgets import QHBoxLayout, QPushButton, QSpinBox, QWidget

from springlab.app.compute.engine import Engine
from springlab.app.compute.maps import TRANSIENT_PERIODS, sections_of
from springlab.app.compute.products import Result
from springlab.app.drawing.scatter import Scatter
from springlab.app.drawing.theme import Theme
from springlab.app.views.binding import autoconnect
from springlab.app.views.parameter_strip import ParameterStrip
from springlab.app.views.plot_hint import PlotHint
from springlab.app.views.side_panel import PENDING_OPACITY, SidePanel

__all__ = ["PoincarePanel", "MAX_ORBITS", "TRANSIENT_PERIODS", "sections_of", "NO_DRIVING", "least_span"]

#: Most orbits of the map at once.
MAX_ORBITS = 24
#: The panel's controls and the state fields they edit.
BINDINGS = {"poincare_periods": "panels.poincare.periods"}
#: The parameters under the plot (and the laws' constants after them).
STRIP = ("A", "omega", "b")
#: What the plot says without driving.
NO_DRIVING = ("No driving: the section samples (x,\u00a0v) once per driving period. "
              "Set A\u00a0>\u00a00 and ω\u00a0>\u00a00, or start from a chaotic example.")
#: Least span of each axis, as a share of the largest |x| or |v| of the points, and at least ``SPAN_FLOOR``.
MIN_SPAN = 0.2
SPAN_FLOOR = 0.01


def least_span(sections: list[tuple[np.ndarray, np.ndarray]]) -> float:
    """The smallest span either axis may show for ``sections``: a share of their size, so a fixed point
    is drawn among readable ticks and the noise of its last digits stays a dot."""
    size = 0.0
    for xs, vs in sections:
        for values in (xs, vs):
            finite = np.abs(values[np.isfinite(values)])
            if finite.size:
                size = max(size, float(finite.max()))
    return max(MIN_SPAN * size, SPAN_FLOOR)


class SectionPoints(Scatter):
    """The points of one orbit's section. A click on them seeds an orbit (the panel's scene handler);
    pyqtgraph's own point picking would first build a SpotItem object for every point, tens of
    thousands, on each click: seconds, and megabytes kept until the next section."""

    def mouseClickEvent(self, ev) -> None:
        ev.ignore()


class PoincarePanel(SidePanel):
    """Stroboscopic samples of the main and the clicked orbits; ``example_requested`` by the hint's button."""

    example_requested = Signal()

    def __init__(self, engine: Engine, theme: Theme, parent: QWidget | None = None) -> None:
        super().__init__(engine, theme, "poincare", ("Position x [m]", "Velocity v [m/s]"),
                         "Poincaré section: (x, v) sampled once per driving period after the transient. "
                         "Click to start another orbit.", parent)
        self.starts: list[tuple[float, float]] = []  # clicked orbits; the main one comes from the state
        self.sections: list[tuple[np.ndarray, np.ndarray]] = []
        self.plot.getPlotItem().getViewBox().enableAutoRange()
        self.scatters: list[SectionPoints] = []
        self.plot.scene().sigMouseClicked.connect(self._clicked)

        self.periods = QSpinBox(self)
        self.periods.setObjectName("poincare_periods")
        self.periods.setRange(20, 3000)
        self.periods.setSuffix(" periods")
        self.periods.setToolTip(f"Driving periods sampled per orbit (after {TRANSIENT_PERIODS} periods of transient)")
        clear = QPushButton("Clear orbits", self)
        clear.setObjectName("poincare_clear")
        clear.setToolTip("Keep only the main orbit")
        clear.clicked.connect(self.clear)
        # What a chaos lesson turns, under the plot: the side column of sliders is not in the Chaos workspace.
        self.parameters = ParameterStrip(self._state, STRIP, "poincare", columns=3, parent=self)
        self.body.addWidget(self.parameters)
        row = QHBoxLayout()
        row.addWidget(self.periods)
        row.addWidget(clear)
        row.addWidget(self.status, 1)
        self.body.addLayout(row)
        self.bindings = autoconnect(self, self._state, BINDINGS)
        self.product = self.subscribe("poincare", self._done, self._failed, follow=True)
        self.product.pending_changed.connect(self._pending)
        self.hint = PlotHint(self.plot, "poincare_hint", NO_DRIVING, "Show a chaotic example (Ueda)",
                             "The Ueda oscillator x″ + 0.05x′ + x³ = 7.5 cos t: a strange attractor")
        self.hint.clicked.connect(self.example_requested)
        self.set_theme(theme)

    def restyle(self) -> None:
        self.hint.set_theme(self.theme)
        self._draw()

    def colour(self, index: int) -> str:
        palette = self.theme.seed_colours
        return self.theme.main_curve if index == 0 else palette[(index - 1) % len(palette)]

    # -- orbits -------------------------------------------------------------
    def view_of(self, name: str) -> tuple[tuple[float, float], ...]:
        return tuple(self.starts)

    def add_orbit(self, x: float, v: float) -> bool:
        if len(self.starts) + 1 >= MAX_ORBITS:
            self.status.setText(f"At most {MAX_ORBITS} orbits: clear some first.")
            return False
        self.starts.append((float(x), float(v)))
        self.want("poincare")
        return True

    def clear(self) -> None:
        self.starts.clear()
        self.want("poincare")

    def _pending(self, waiting: bool) -> None:
        if not waiting:
            return
        for item in self.scatters:
            item.setOpacity(PENDING_OPACITY)
        periods = self._state.session.panels.poincare.periods
        self.status.setText(f"Computing {len(self.starts) + 1} orbit(s) of {periods} periods…"
                            + (" (faded: the previous section)" if self.sections else ""))

    def _done(self, result: Result) -> None:
        self.hint.show_hint(result.value is None)
        if result.value is None:
            self.sections = []
            self._draw()
            self.status.setText("The Poincaré section needs a periodic driving force with ω > 0.")
            return
        self.sections = result.value
        for item in self.scatters:
            item.setOpacity(1.0)
        self._draw()
        points = sum(len(x) for x, _ in self.sections)
        self.status.setText(f"{len(self.sections)} orbit(s), {points} points, sampled at t = j·2π/ω "
                            f"after {TRANSIENT_PERIODS} periods.")

    def _failed(self, message: str) -> None:
        self.status.setText(f"Section failed: {message}")

    def release(self) -> None:
        self.sections = []
        self._draw()

    def _draw(self) -> None:
        while len(self.scatters) < len(self.sections):
            item = SectionPoints(size=4, pen=None)
            self.plot.addItem(item)
            self.scatters.append(item)
        for index, item in enumerate(self.scatters):
            if index < len(self.sections):
                xs, vs = self.sections[index]
                item.setData(xs, vs, brush=pg.mkBrush(self.colour(index)), size=5 if index == 0 else 4)
            else:
                item.setData([], [])
        span = least_span(self.sections)
        self.plot.getPlotItem().getViewBox().setLimits(minXRange=span, minYRange=span)

    def _clicked(self, event) -> None:
        if event.button() != Qt.MouseButton.LeftButton:
            return
        view = self.plot.getPlotItem().getViewBox()
        if not view.sceneBoundingRect().contains(event.scenePos()):
            return
        point = view.mapSceneToView(event.scenePos())
        event.accept()
        self.add_orbit(point.x(), point.y())
