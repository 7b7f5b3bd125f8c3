"""The x(t) panel: position against time for the main and every seeded trajectory.

Its measure tool (``measure_tool``) reads period, amplitude and damping off
the peaks clicked, and splits a linear motion into transient and steady state.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
import pyqtgraph as pg
from PySide6.QtCore import QEvent

from springlab.app.compute.frame import Frame
from springlab.app.compute.seed_runs import SeedRun
from springlab.app.drawing.plot_style import (
    ANGLE_AXES,
    PHASE_AXES,
    RangeKeeper,
    apply_theme,
    configure_plot,
    label_axes,
)
from springlab.app.drawing.screen_curve import ScreenCurve
from springlab.app.drawing.theme import Theme
from springlab.app.drawing.view_scale import scale_watch
from springlab.app.views.measure_tool import MeasureTool
from springlab.app.views.pendulum_drawing import is_pendulum
from springlab.app.views.seed_layer import SeedLayer

if TYPE_CHECKING:
    from springlab.model.oscillator import Oscillator
    from springlab.model.simulate import Solution

__all__ = ["TimePlot"]


class TimePlot(pg.PlotWidget):
    """x(t) of the main trajectory in the main colour, and of each seed in its own."""

    def __init__(self, theme: Theme, parent=None) -> None:
        super().__init__(parent=parent, enableMenu=False)  # configure_plot turns the menus off: build none
        configure_plot(self, "time_plot", "Time t [s]", PHASE_AXES[0])
        self.setToolTip("Position x(t). Drag to pan, wheel to zoom; View ▸ Reset view restores.")
        view = self.getPlotItem().getViewBox()
        self._scale = scale_watch(view)  # held while a frame is drawn
        self.curve = ScreenCurve(name="x(t)", increasing=True)
        self.curve.setZValue(10)
        self.addItem(self.curve)
        self.curve.attach(view)
        self.seed_layer = SeedLayer(self, "time", theme)
        self.cursor = pg.InfiniteLine(angle=90, movable=False)
        self.cursor.setVisible(False)
        self.addItem(self.cursor)
        self.ranges = RangeKeeper(self)
        self._solution: Solution | None = None
        self.measure = MeasureTool(self, self.curve, theme)
        self.set_theme(theme)

    def set_theme(self, theme: Theme) -> None:
        apply_theme(self, theme)
        self.curve.setPen(pg.mkPen(theme.main_curve, width=1))
        self.cursor.setPen(pg.mkPen(theme.foreground, width=1, style=pg.QtCore.Qt.PenStyle.DashLine))
        self.seed_layer.restyle(theme)
        self.measure.set_theme(theme)

    def show_solution(self, solution: Solution, seeds=(), runs: dict[int, SeedRun] | None = None,
                      cap: float | None = None, *, oscillator: Oscillator | None = None) -> None:
        """Draw x(t) of the main trajectory and of the seeds' ``runs``, fitting the view once.

        ``cap`` limits how far the automatic range follows a growing run.
        ``oscillator`` (the solution's) lets the measure tool split a linear
        motion into transient and steady state; without it the last one set
        (``set_oscillator``) stays.
        """
        self._solution = solution
        runs = runs or {}
        self._fit(runs, cap)
        self.curve.set_samples(solution.t, solution.x)
        self.seed_layer.show(seeds, runs)
        self.measure.show_solution(solution, oscillator)

    def show_frame(self, frame: Frame) -> None:
        """Draw a computed frame: x(t) of the run and the seeds, and the field time of a driven system."""
        state = frame.state
        label_axes(self, "Time t [s]", ANGLE_AXES[0] if is_pendulum(state.oscillator) else PHASE_AXES[0])
        with self._scale:  # the range follows the new run before the curves get it: thin them once, after
            self.show_solution(frame.solution, state.seeds, frame.seed_runs, frame.cap, oscillator=state.oscillator)
        self.show_time_cursor(frame.field_time if state.oscillator.is_driven else None)

    def set_oscillator(self, oscillator: Oscillator | None) -> None:
        """The oscillator of the solution shown, for the transient/steady split of linear laws."""
        self.measure.set_oscillator(oscillator)

    def changeEvent(self, event) -> None:
        super().changeEvent(event)
        if event.type() == QEvent.Type.FontChange:
            self.measure.follow_font()  # the presentation zoom

    def keyPressEvent(self, event) -> None:
        if not self.measure.key_pressed(event.key()):
            super().keyPressEvent(event)

    def show_time_cursor(self, t: float | None) -> None:
        """A vertical line at ``t`` (the phase plane's field time), or none."""
        self.cursor.setVisible(t is not None)
        if t is not None:
            self.cursor.setValue(t)

    def _fit(self, runs: dict[int, SeedRun], cap: float | None) -> None:
        solution = self._solution
        if solution is None:
            return
        t_low, t_high = float(solution.t[0]), float(solution.t[-1])
        x_low, x_high = solution.extent[:2]
        for run in runs.values():
            t_low = min(t_low, float(run.t[0]))
            x_low = min(x_low, float(np.min(run.x)))
            x_high = max(x_high, float(np.max(run.x)))
        self.ranges.fit((t_low, t_high), (x_low, x_high), exact_x=True, cap=cap)
