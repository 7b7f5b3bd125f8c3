"""The Poincaré (stroboscopic) section: (x, v) once per driving period.

The main initial condition gives the first orbit of the map; a click on the
plot seeds another orbit, in its own colour, as on the phase plane. Orbits
are computed in the background after the parameters settle, one orbit at a
time (a long section of 24 orbits would otherwise hold 150 MB of samples at
once, and a newer change cancels between orbits); meanwhile the old points
are faded, and results for stale parameters are dropped. Changes the
section does not depend on (the duration T, the time step) leave it alone.
"""

from __future__ import annotations

import numpy as np
import pyqtgraph as pg
from PySide6.QtCore import Qt, QTimer
from PySide6.QtWidgets import QHBoxLayout, QLabel, QPushButton, QSpinBox, QVBoxLayout, QWidget

from springlab.app.compute.background import BackgroundRunner, JobContext
from springlab.app.compute.panel_jobs import PENDING_OPACITY
from springlab.app.drawing.plot_style import apply_theme, configure_plot
from springlab.app.drawing.scatter import Scatter
from springlab.app.drawing.theme import Theme
from springlab.app.state.simulation import SimulationState
from springlab.model import Oscillator, poincare_section

__all__ = ["PoincarePanel", "MAX_ORBITS"]

#: Most orbits of the map at once.
MAX_ORBITS = 24
SECTION_DELAY_MS = 200
TRANSIENT_PERIODS = 50


def sections_of(osc: Oscillator, starts: list[tuple[float, float]], periods: int,
                context: JobContext | None = None) -> list[tuple[np.ndarray, np.ndarray]]:
    """The section of each start, one orbit at a time (bounded memory, cancellable between orbits)."""
    sections = []
    for x0, v0 in starts:
        if context is not None:
            context.check()
        sections.extend(poincare_section(osc, [x0], [v0], periods=periods, transient=TRANSIENT_PERIODS))
    return sections


class SectionPoints(Scatter):
    """The points of one orbit's section. A click on them seeds an orbit (the panel's scene handler);
    pyqtgraph's own point picking would first build a SpotItem object for every point, tens of
    thousands, on each click: seconds, and megabytes kept until the next section."""

    def mouseClickEvent(self, ev) -> None:
        ev.ignore()


class PoincarePanel(QWidget):
    """Stroboscopic samples of the main and the clicked orbits."""

    def __init__(self, state: SimulationState, theme: Theme, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.setObjectName("poincare_panel")
        self._state = state
        self.theme = theme
        self.starts: list[tuple[float, float]] = []  # clicked orbits; the main one comes from the state
        self.sections: list[tuple[np.ndarray, np.ndarray]] = []
        self.shown_key: tuple | None = None  # (oscillator, starts, periods) of the drawn sections
        self.pending_key: tuple | None = None  # of the job in the worker
        self.plot = pg.PlotWidget(self)
        configure_plot(self.plot, "poincare_plot", "Position x [m]", "Velocity v [m/s]")
        self.plot.setToolTip("Poincaré section: (x, v) sampled once per driving period after the transient. "
                             "Click to start another orbit.")
        self.plot.getPlotItem().getViewBox().enableAutoRange()
        self.scatters: list[SectionPoints] = []
        self.plot.scene().sigMouseClicked.connect(self._clicked)

        self.periods = QSpinBox(self)
        self.periods.setObjectName("poincare_periods")
        self.periods.setRange(20, 3000)
        self.periods.setValue(400)
        self.periods.setSuffix(" periods")
        self.periods.setToolTip("Driving periods sampled per orbit (after 50 periods of transient)")
        self.periods.valueChanged.connect(self.schedule)
        clear = QPushButton("Clear orbits", self)
        clear.setObjectName("poincare_clear")
        clear.setToolTip("Keep only the main orbit")
        clear.clicked.connect(self.clear)
        self.status = QLabel(self)
        self.status.setObjectName("poincare_status")
        self.status.setWordWrap(True)
        row = QHBoxLayout()
        row.addWidget(self.periods)
        row.addWidget(clear)
        row.addWidget(self.status, 1)
        layout = QVBoxLayout(self)
        layout.setContentsMargins(0, 0, 0, 0)
        layout.addWidget(self.plot, 1)
        layout.addLayout(row)

        self.runner = BackgroundRunner("poincare", self)
        self.runner.finished.connect(self._done)
        self.runner.failed.connect(self._failed)
        self._timer = QTimer(self)
        self._timer.setSingleShot(True)
        self._timer.setInterval(SECTION_DELAY_MS)
        self._timer.timeout.connect(self._start)
        state.changed.connect(self.schedule)
        self.set_theme(theme)
        self.schedule()

    def set_theme(self, theme: Theme) -> None:
        self.theme = theme
        apply_theme(self.plot, theme)
        self._draw()

    def colour(self, index: int) -> str:
        palette = self.theme.seed_colours
        return self.theme.main_curve if index == 0 else palette[(index - 1) % len(palette)]

    # -- orbits -------------------------------------------------------------
    def add_orbit(self, x: float, v: float) -> bool:
        if len(self.starts) + 1 >= MAX_ORBITS:
            self.status.setText(f"At most {MAX_ORBITS} orbits: clear some first.")
            return False
        self.starts.append((float(x), float(v)))
        self.schedule()
        return True

    def clear(self) -> None:
        self.starts.clear()
        self.schedule()

    def schedule(self) -> None:
        if not self.isVisible():
            return  # computed when shown
        self._timer.start()

    def showEvent(self, event) -> None:
        super().showEvent(event)
        self.schedule()

    def key(self) -> tuple:
        """What the section depends on: the oscillator, the orbits' starts and the number of periods."""
        run = self._state.run
        return self._state.oscillator, ((run.x0, run.v0), *self.starts), self.periods.value()

    @property
    def pending(self) -> bool:
        """True while a section is scheduled or computing: the points on screen are not the current ones."""
        return self._timer.isActive() or self.pending_key is not None

    def _start(self) -> None:
        osc: Oscillator = self._state.oscillator
        if not (osc.omega > 0 and osc.is_driven):
            self.runner.cancel()
            self.pending_key = self.shown_key = None
            self.sections = []
            self._draw()
            self.status.setText("The Poincaré section needs a periodic driving force with ω > 0.")
            return
        key = self.key()
        if key == (self.pending_key if self.pending_key is not None else self.shown_key):
            return  # already computing it, or already on screen
        _osc, starts, periods = key
        self.pending_key = key
        for item in self.scatters:
            item.setOpacity(PENDING_OPACITY)
        self.status.setText(f"Computing {len(starts)} orbit(s) of {periods} periods…"
                            + (" (faded: the previous section)" if self.sections else ""))
        self.runner.submit(lambda context: (key, sections_of(osc, list(starts), periods, context)))

    def _done(self, generation: int, result) -> None:
        key, sections = result
        if not self.runner.is_current(generation):
            return  # a newer job is running
        self.pending_key = None
        if key != self.key():
            self.schedule()  # the inputs changed while it ran (the newer job waits for the timer)
            return
        self.shown_key = key
        self.sections = sections
        for item in self.scatters:
            item.setOpacity(1.0)
        self._draw()
        points = sum(len(x) for x, _ in sections)
        self.status.setText(f"{len(sections)} orbit(s), {points} points, sampled at t = j·2π/ω "
                            f"after {TRANSIENT_PERIODS} periods.")

    def _failed(self, generation: int, message: str) -> None:
        if self.runner.is_current(generation):
            self.pending_key = None
            self.status.setText(f"Section failed: {message}")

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

    def _clicked(self, event) -> None:
        if event.button() != Qt.MouseButton.LeftButton:
            return
        view = self.plot.getPlotItem().getViewBox()
        if not view.sceneBoundingRect().contains(event.scenePos()):
            return
        point = view.mapSceneToView(event.scenePos())
        event.accept()
        self.add_orbit(point.x(), point.y())

    def shutdown(self) -> None:
        self._timer.stop()
        self.runner.shutdown()
