"""The main plots' frames: wanted from the window's engine for the state, drawn in the window's views.

The engine computes the ``frame`` product (the main run and the seeds' runs)
whenever the state or the seeds change; each result is drawn by the x(t) and
phase plots, the seed table and the readout, and the window then emits
``redrawn``. What the views show of the state besides the motion (the
phase-plane options, an opened session's view ranges, a refused edit) and
what the user does in them (a click seeds, a pan or zoom records the view)
also pass through here, so the views never write the state while drawing.
"""

from __future__ import annotations

import time

from PySide6.QtCore import QObject

from springlab.app.compute.figures import figures_of
from springlab.app.compute.frame import Frame
from springlab.app.compute.products import Result
from springlab.app.compute.seed_runs import escape_box, rerun_when_view_grows
from springlab.app.shell.lazy_panel import after_next_paint
from springlab.model import SCHEMES
from springlab.session import ViewRecord

__all__ = ["WindowFrames"]


class WindowFrames(QObject):
    """Connects ``window``'s engine, state and seeds to its views, both ways."""

    def __init__(self, window) -> None:
        super().__init__(window)
        self._window = w = window
        self.last_redraw_ms = 0.0
        w.engine.ready.connect(self._result_ready)
        w.phase_plot.use_engine(w.engine)
        w.engine.failed.connect(self._compute_failed)
        w.closing.connect(w.engine.shutdown)
        rerun_when_view_grows(w.phase_plot, lambda: w.seed_runs, self._seeds_outgrown)
        w.state.edited.connect(self.state_edited)
        w.state.restored.connect(self._show_restored)
        w.state.rejected.connect(self._show_rejection)
        w.seeds.rejected.connect(self._show_rejection)
        w.seeds.selected.connect(self._seed_selected)
        w.phase_plot.clicked.connect(self._phase_clicked)
        # Only the user moves a view: a fit to the data while drawing writes nothing into the state.
        for which, plot in (("time", w.time_plot), ("phase", w.phase_plot)):
            plot.getPlotItem().getViewBox().sigRangeChangedManually.connect(
                lambda *_, k=which, p=plot: w.state.set_view(k, _view_of(p)))

    # -- the engine's frames ----------------------------------------------------
    @property
    def plots(self) -> tuple:
        """The x(t) and phase plots the frames are drawn in."""
        return self._window.time_plot, self._window.phase_plot

    @property
    def frame(self) -> Frame | None:
        """The newest frame the main plots draw (None before the first)."""
        result = self._window.engine.result("frame")
        return result.value if result is not None else None

    def redraw(self) -> None:
        """Have the frame computed afresh for the current state (at once unless the engine waits)."""
        engine = self._window.engine
        engine.want("frame", self._seed_box())
        engine.refresh("frame")

    def draw_after_first_paint(self) -> None:
        """Hold the first draw (and any request before it) until the window has painted once.

        The first simulation needs the compiled kernels, which ``first_start`` loads off the GUI
        thread; painting first shows the window without waiting for them. The readout needs no
        simulation, so it is filled in now.
        """
        w = self._window
        w.readout.show_figures(figures_of(w.state.oscillator, (w.state.run.x0, w.state.run.v0)))
        self.redraw()  # held until then
        # The kernels load (with an empty cache: compile in a child process) while the window paints.
        first_start = w.features["first_start"]
        first_start.start()
        after_next_paint(w, lambda: first_start.when_ready(self._first_draw))

    def _first_draw(self) -> None:
        w = self._window
        w.flush_redraw()
        if w.isVisible():
            w.repaint()  # the curves reach the screen before anything queued meanwhile runs
        w.first_drawn.emit()

    def _seed_box(self) -> tuple[float, float, float, float] | None:
        """Where the seeds stop: ten times the phase plane's view the user chose (None: from the run's extent)."""
        view = self._window.state.session.phase_view
        return escape_box(view.x, view.y) if view is not None and not view.automatic else None

    def _seeds_outgrown(self) -> None:
        """The view grew past where a seed was cut: run the seeds again in the new box."""
        self._window.engine.want("frame", self._window.phase_plot.escape_box())

    def _result_ready(self, name: str, result: Result) -> None:
        if name == "frame":
            self.show_frame(result.value)

    def _compute_failed(self, name: str, message: str) -> None:
        if name == "frame":  # the state validates, so this is a last guard
            self.set_banner(message)

    def show_frame(self, frame: Frame) -> None:
        """Draw a computed frame in the plots, the seed table and the readout."""
        w = self._window
        started = time.perf_counter()
        osc, run = frame.state.oscillator, frame.state.run
        with w.state.drawing():  # a view that writes the state while drawing raises ``DrawWriteError``
            w.phase_controls.set_driving(osc.omega if osc.is_driven else 0.0, run.t_end)
            for view in (w.phase_plot, w.time_plot, w.seed_panel, w.readout):
                view.show_frame(frame)
        self.set_banner("\n".join(frame.messages))
        self.last_redraw_ms = w.engine.last_seconds("frame") * 1e3 + (time.perf_counter() - started) * 1e3
        w.redrawn.emit()
        preset = frame.state.preset
        steps = f"{len(frame.solution) - 1:,} steps of {SCHEMES[frame.solution.scheme].label}"
        w.statusBar().showMessage(f"Preset: {preset} · {steps}" if preset else steps)

    # -- the state in the views, the user's gestures into the state ----------------
    def _phase_clicked(self, x: float, v: float, shift: bool) -> None:
        w = self._window
        w.seeds.add(x, v, "both" if shift else w.seed_panel.default_direction)

    def _seed_selected(self, seed_id) -> None:
        w = self._window
        for layer in (w.phase_plot.seed_layer, w.time_plot.seed_layer):
            layer.restyle(selected_id=seed_id)
        w.scale_plot_items()

    def state_edited(self, fields: frozenset[str]) -> None:
        """What the window shows of the state besides the motion: the plots' ranges, the phase-plane options."""
        w = self._window
        refit = False
        for which, plot in (("time", w.time_plot), ("phase", w.phase_plot)):
            if f"{which}_view" in fields:
                refit |= _follow_view(plot, getattr(w.state.session, f"{which}_view"))
        if refit:
            w.engine.refresh("frame")
        if "phase" in fields:
            w.phase_controls.sync()
            field_time = w.phase_controls.field_time
            w.phase_plot.set_options(w.state.phase, field_time)
            w.time_plot.show_time_cursor(field_time if w.state.oscillator.is_driven else None)

    def _show_restored(self, session) -> None:
        """An opened session: its plots' ranges, workspace and phase-plane options (theme and zoom follow the state)."""
        w = self._window
        if w.workspaces.arranged and session.display.workspace != w.workspace:
            w.apply_workspace(session.display.workspace)
        _apply_view(w.time_plot, session.time_view)
        _apply_view(w.phase_plot, session.phase_view)
        w.seeds.select(None)
        self.state_edited(frozenset({"phase"}))

    def reset_views(self) -> None:
        """Both plots back to ranges that follow the data, in the state and on screen, fitted afresh."""
        w = self._window
        w.time_plot.ranges.reset()
        w.phase_plot.ranges.reset()
        for which in ("time", "phase"):
            w.state.set_view(which, None)
        w.engine.refresh("frame")

    def view_range(self, which: str) -> tuple[tuple[float, float], tuple[float, float]]:
        """The visible (x, y) ranges of the ``"time"`` or ``"phase"`` plot."""
        plot = {"time": self._window.time_plot, "phase": self._window.phase_plot}[which]
        (x0, x1), (y0, y1) = plot.getPlotItem().getViewBox().viewRange()
        return (float(x0), float(x1)), (float(y0), float(y1))

    def set_banner(self, text: str) -> None:
        self._window.banner.setText(text)
        self._window.banner.setVisible(bool(text))

    def _show_rejection(self, message: str) -> None:
        self._window.statusBar().showMessage(f"Not applied: {message}", 8000)
        self.set_banner(f"Not applied: {message}")


def _view_of(plot) -> ViewRecord:
    """A plot's visible ranges, and whether they follow the data."""
    (x0, x1), (y0, y1) = plot.getPlotItem().getViewBox().viewRange()
    return ViewRecord((float(x0), float(x1)), (float(y0), float(y1)), bool(plot.ranges.automatic))


def _follow_view(plot, view: ViewRecord | None) -> bool:
    """Show the state's ``view`` unless the plot shows it already; True if the plot must be fitted to its data."""
    if view is None or view.automatic:
        if plot.ranges.automatic:
            return False
        plot.ranges.reset()
        return True
    shown = _view_of(plot)
    if shown.automatic or shown.x != view.x or shown.y != view.y:
        _apply_view(plot, view)
    return False


def _apply_view(plot, view: ViewRecord | None) -> None:
    if view is None or view.automatic:
        plot.ranges.reset()
        return
    plot.ranges.automatic = False
    plot.getPlotItem().getViewBox().setRange(xRange=view.x, yRange=view.y, padding=0)
