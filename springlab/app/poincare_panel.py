"""The Poincaré (stroboscopic) section: (x, v) once per driving period.

The main initial condition gives the first orbit of the map; a click on the
plot seeds another orbit, in its own colour, as on the phase plane. Orbits
are computed in the background after the parameters settle; results for
stale parameters are dropped.
"""

from __future__ import annotations

import numpy as np
import pyqtgraph as pg
from PySide6.QtCore import Qt, QTimer
from PySide6.QtWidgets import QHBoxLayout, QLabel, QPushButton, QSpinBox, QVBoxLayout, QWidget

from springlab.model import Oscillator, poincare_section

from .background import BackgroundRunner
from .plot_style import apply_theme, configure_plot
from .state import SimulationState
from .theme import Theme

__all__ = ["PoincarePanel", "MAX_ORBITS"]

#: Most orbits of the map at once.
MAX_ORBITS = 24
SECTION_DELAY_MS = 200
TRANSIENT_PERIODS = 50


class PoincarePanel(QWidget):
    """Stroboscopic samples of the main and the clicked orbits."""

    def __init__(self, state: SimulationState, theme: Theme, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.setObjectName("poincare_panel")
        self._state = state
        self.theme = theme
        self.starts: list[tuple[float, float]] = []  # clicked orbits; the main one comes from the state
        self.sections: list[tuple[np.ndarray, np.ndarray]] = []
        self.plot = pg.PlotWidget(self)
        configure_plot(self.plot, "poincare_plot", "Position x [m]", "Velocity v [m/s]")
        self.plot.setToolTip("Poincaré section: (x, v) sampled once per driving period after the transient. "
                             "Click to start another orbit.")
        self.plot.getPlotItem().getViewBox().enableAutoRange()
        self.scatters: list[pg.ScatterPlotItem] = []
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
        self.runner.failed.connect(lambda _g, message: self.status.setText(f"Section failed: {message}"))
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

    def _start(self) -> None:
        osc: Oscillator = self._state.oscillator
        if not (osc.omega > 0 and osc.is_driven):
            self.runner.cancel()
            self.sections = []
            self._draw()
            self.status.setText("The Poincaré section needs a periodic driving force with ω > 0.")
            return
        run = self._state.run
        starts = [(run.x0, run.v0), *self.starts]
        periods = self.periods.value()
        self.status.setText(f"Computing {len(starts)} orbit(s) of {periods} periods…")

        def job(context):
            xs, vs = zip(*starts, strict=True)
            return osc, starts, poincare_section(osc, list(xs), list(vs), periods=periods,
                                                 transient=TRANSIENT_PERIODS)

        self.runner.submit(job)

    def _done(self, generation: int, result) -> None:
        osc, starts, sections = result
        run = self._state.run
        if not self.runner.is_current(generation) or osc != self._state.oscillator \
                or starts != [(run.x0, run.v0), *self.starts]:
            return  # stale
        self.sections = sections
        self._draw()
        points = sum(len(x) for x, _ in sections)
        self.status.setText(f"{len(sections)} orbit(s), {points} points, sampled at t = j·2π/ω "
                            f"after {TRANSIENT_PERIODS} periods.")

    def _draw(self) -> None:
        while len(self.scatters) < len(self.sections):
            item = pg.ScatterPlotItem(size=4, pen=None)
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
