"""The classroom demo: the animated system, one shared time cursor, energy, and scheme comparison.

``install(window)`` adds three tabbed docks at the bottom ("Animation" with
the playback controls, "Energy", "Schemes"), a Demo menu with Space for
play/pause, and the playback cursors in the x(t) and phase plots. Everything
follows ``window.redrawn``: a redraw only re-reads the new solution (the
clock keeps its time, so a parameter changed while playing goes on
smoothly), and a hidden dock does no work until it is shown. The Energy
and Schemes panels start tabbed behind the animation, so the first frame
does not wait for them: they are built on the event-loop turn after the
window first paints its plots, or sooner when their tab is raised or
``demo.energy`` / ``demo.comparison`` is read. Frames move items; they never
simulate.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from PySide6.QtCore import QObject, Qt
from PySide6.QtWidgets import QHBoxLayout, QWidget

from springlab.app.drawing.theme import Theme
from springlab.app.shell.declared import Action, Menu, Panel
from springlab.app.shell.lazy_panel import after_next_paint
from springlab.app.views.animation_view import AnimationView
from springlab.app.views.binding import bind
from springlab.app.views.playback import PlaybackClock, sample_index
from springlab.app.views.playback_controls import PlaybackControls
from springlab.app.views.playback_cursors import PlaybackCursors
from springlab.app.views.plot_caching import cache_plot_items
from springlab.model.energy import driving_force

if TYPE_CHECKING:
    from springlab.app.compute.engine import Engine
    from springlab.app.state.seeds import SeedList
    from springlab.app.state.simulation import SimulationState
    from springlab.app.views.comparison_panel import ComparisonPanel
    from springlab.app.views.energy_panel import EnergyPanel

__all__ = ["install", "ClassroomDemo", "SPEED_STEPS"]

#: What "Faster" and "Slower" step through.
SPEED_STEPS = (0.1, 0.25, 0.5, 1.0, 1.5, 2.0, 3.0, 4.0)
#: Height of the bottom dock area when the window opens [px].
DOCK_HEIGHT = 280


class ClassroomDemo(QObject):
    """Owns the clock, the cursors and the three docks, and keeps them on the window's solution."""

    def __init__(self, parent, state: SimulationState, engine: Engine, seeds: SeedList, frames, theme: Theme) -> None:
        super().__init__(parent)
        #: The window as a host: its docks, menus, font and signals.
        self.window = parent
        self.state, self.engine, self.seeds, self.frames = state, engine, seeds, frames
        self.theme: Theme = theme
        self.clock = PlaybackClock(self)
        self.cursors = PlaybackCursors(*frames.plots, self.theme)

        self.animation = AnimationView(self.theme, state)
        self.animation.grabbed.connect(self._mass_grabbed)
        self.controls = PlaybackControls(self.clock)
        self.animation_area = animation_area = QWidget()
        animation_area.setObjectName("animation_area")
        layout = QHBoxLayout(animation_area)
        layout.setContentsMargins(2, 2, 2, 2)
        layout.setSpacing(2)
        layout.addWidget(self.animation, 1)
        layout.addWidget(self.controls)

        window = parent
        self.animation_dock = window.docks["animation"]
        self.energy_dock = window.docks["energy"]
        self.comparison_dock = window.docks["comparison"]
        self._built: dict[str, QWidget] = {}  # the tabbed panels built so far, by name
        window.resizeDocks([self.animation_dock], [DOCK_HEIGHT], Qt.Orientation.Vertical)

        self._stale = {"animation": True}
        # Which docks are on screen, from visibilityChanged: isVisible() stays True for a dock
        # tabbed behind another.
        self.showing = {"animation": False, "energy": False, "comparison": False}
        self._bind_actions()
        self._follow_window()

        window.redrawn.connect(self.refresh)
        window.redrawn.connect(self._build_tabs_when_idle)
        self.clock.timeChanged.connect(self.show_time)
        self._plots_cached = False  # whether the plots' items are cached as pixmaps (while playing)
        self.clock.playingChanged.connect(self._cache_plots)
        for plot in frames.plots:
            # A zoom or resize while playing changes each cached item's size in pixels: decide again, before
            # Qt paints, which items still fit a pixmap (one zoomed far in would get a null one).
            plot.getPlotItem().getViewBox().sigTransformChanged.connect(self._view_changed)
        for key, dock in (("animation", self.animation_dock), ("energy", self.energy_dock),
                          ("comparison", self.comparison_dock)):
            dock.visibilityChanged.connect(lambda shown, key=key: self._shown(key, shown))
        self.apply_zoom()

    # -- the panels built on demand ---------------------------------------------
    @property
    def energy(self) -> EnergyPanel:
        return self.window.panel("energy")

    @property
    def comparison(self) -> ComparisonPanel:
        return self.window.panel("comparison")

    def build_energy(self) -> EnergyPanel:
        """The Energy dock's panel (``PANELS``), in the window's theme and font."""
        from springlab.app.views.energy_panel import EnergyPanel

        panel = EnergyPanel(self.theme, self.engine)
        panel.set_font_size(self.window.font().pointSizeF())
        panel.set_active(self.showing["energy"])
        self._built["energy"] = panel
        return panel

    def build_comparison(self) -> ComparisonPanel:
        """The Schemes dock's panel (``PANELS``), on the window's case, working only while shown."""
        from springlab.app.views.comparison_panel import ComparisonPanel

        panel = ComparisonPanel(self.engine, self.theme)
        panel.set_font_size(self.window.font().pointSizeF())
        panel.set_active(self.showing["comparison"])
        self._built["comparison"] = panel
        return panel

    def _build_tabs_when_idle(self) -> None:
        """Once, after the first redraw: build the tabbed panels when that redraw has been painted.

        Behind their tab they cost the first frame nothing, and raising the tab later is instant. Each is built
        on a turn of its own (the window's ``panels_ahead``), so that events are handled between two builds.
        """
        self.window.redrawn.disconnect(self._build_tabs_when_idle)
        after_next_paint(self.window, lambda: self.window.panels_ahead.build(("energy", "comparison")))

    def _built_panels(self) -> list:
        return list(self._built.values())

    # -- window hooks ---------------------------------------------------------
    def _bind_actions(self) -> None:
        """The declared Demo actions, and the Loop box bound to the same state flag as Demo ▸ Loop."""
        w = self.window
        self.menu = w.menus["demo"]
        self.play_action = w.action("play_pause")
        self.loop_action = w.action("loop")
        self.cursor_action = w.action("time_cursor")
        bind(self.controls.loop, self.state, "panels.playback.loop")
        self.state.edited.connect(lambda fields: self._follow_playback() if "panels" in fields else None)
        self._follow_playback()

    def _follow_playback(self) -> None:
        """The state's playback settings: the clock loops, the cursors show, as it says."""
        settings = self.state.session.panels.playback
        self.clock.loop = settings.loop
        if self.cursors.visible != settings.time_cursor:
            self.show_cursors(settings.time_cursor)

    def show_cursors(self, on: bool) -> None:
        """The playback time as a line on x(t) and dots on the phase plane, or not."""
        self.cursors.set_visible(on)
        self.show_time(self.clock.t)

    def _follow_window(self) -> None:
        """The window's theme, presentation zoom and closing, from its signals."""
        w = self.window
        w.theme_changed.connect(self.apply_theme)
        w.zoomed.connect(lambda _zoom: self.apply_zoom())
        w.closing.connect(self.clock.pause)
        w.closing.connect(self._shut_down_panels)

    def _shut_down_panels(self) -> None:
        """Stop the workers of the panels that were built (reading a property would build one)."""
        for panel in self._built_panels():
            panel.shutdown()

    def apply_theme(self, theme: Theme) -> None:
        self.theme = theme
        self.cursors.set_theme(theme)
        self.animation.set_theme(theme)
        for panel in self._built_panels():
            panel.set_theme(theme)
        self.show_time(self.clock.t)

    def apply_zoom(self) -> None:
        font = self.window.font()
        self.animation.setFont(font)
        for panel in self._built_panels():
            panel.set_font_size(font.pointSizeF())

    def _mass_grabbed(self) -> None:
        """A drag of the mass sets the initial state: stop at t = 0, where the drawing shows it."""
        self.clock.pause()
        self.clock.seek(0.0)

    def step_speed(self, direction: int) -> None:
        speed = self.clock.speed
        if direction > 0:
            candidates = [s for s in SPEED_STEPS if s > speed + 1e-9]
            self.clock.set_speed(candidates[0] if candidates else SPEED_STEPS[-1])
        else:
            candidates = [s for s in SPEED_STEPS if s < speed - 1e-9]
            self.clock.set_speed(candidates[-1] if candidates else SPEED_STEPS[0])

    # -- following the window -------------------------------------------------
    def refresh(self) -> None:
        """After a redraw: re-read the solution; the clock keeps its time."""
        solution = self._solution()
        if solution is None:
            return
        self.clock.set_end(float(solution.t[-1]))
        self.controls.show_time(self.clock.t)  # the label and slider read the new duration
        self._stale = {"animation": True}
        self._update_panels()
        self._cache_plots(self.clock.playing)  # items made by this redraw too
        self.show_time(self.clock.t)

    def _view_changed(self, *_args) -> None:
        if self.clock.playing:
            self._cache_plots(True)

    def _cache_plots(self, playing: bool) -> None:
        if not playing and not self._plots_cached:
            return  # nothing cached since the last pause: new items are made uncached
        cache_plot_items(self.frames.plots, playing, self.cursors.items)
        self._plots_cached = playing

    def _update_panels(self) -> None:
        if self._stale["animation"] and self.showing["animation"]:
            self.animation.set_system(self.state.oscillator, self._solution())
            self._stale["animation"] = False

    def _shown(self, which: str, shown: bool) -> None:
        """A dock came to the front (it catches up) or went behind another (its panel lets go of its runs)."""
        self.showing[which] = shown
        if which == "comparison":
            if shown or "comparison" in self._built:
                self.comparison.set_active(shown)
            return
        if which == "energy" and (shown or "energy" in self._built):
            self.energy.set_active(shown)
        if shown and self._solution() is not None:
            self._update_panels()
            self.show_time(self.clock.t)

    def _solution(self):
        frame = self.frames.frame
        return frame.solution if frame is not None else None

    def show_time(self, t: float) -> None:
        """One frame: move the cursors, the block and the bars to sample round(t/dt)."""
        frame = self.frames.frame
        if frame is None:
            return
        solution, state = frame.solution, self.state
        dt = state.run.dt
        with state.drawing():  # a frame only reads the state
            self.cursors.show(t, solution, frame.seed_runs, self.seeds.seeds, dt)
            i = sample_index(t, dt, len(solution.t))
            if not self._stale["animation"] and self.showing["animation"]:
                t_i = float(solution.t[i])
                self.animation.show_sample(t_i, float(solution.x[i]), float(driving_force(state.oscillator, t_i)))
            if self.showing["energy"] and "energy" in self._built:
                self.energy.show_index(i)


MENUS = (Menu("demo", "&Demo"),)

PANELS = (
    Panel("animation", "Animation", lambda demo: demo.animation_area, area="bottom", menu="demo", lazy=False),
    Panel("energy", "Energy", lambda demo: demo.build_energy(), area="bottom", menu="demo"),
    Panel("comparison", "Schemes", lambda demo: demo.build_comparison(), area="bottom", menu="demo"),
)

ACTIONS = (
    Action("play_pause", "&Play / pause", lambda demo: demo.clock.toggle(), "demo", "Space",
           "Play or pause the animation and the time cursors"),
    Action("restart", "&Restart", lambda demo: demo.clock.restart(), "demo", "Home", "Back to t = 0"),
    Action("faster", "&Faster", lambda demo: demo.step_speed(+1), "demo", "]", "Play faster (up to 4×)"),
    Action("slower", "&Slower", lambda demo: demo.step_speed(-1), "demo", "[", "Play slower (down to 0.1×)",
           separator_after=True),
    Action("loop", "&Loop", None, "demo", (), "Start again at the end instead of stopping",
           state_field="panels.playback.loop"),
    Action("time_cursor", "Time &cursor in the plots", None, "demo", (),
           "Show the playback time as a line on x(t) and dots on the phase plane",
           state_field="panels.playback.time_cursor", separator_after=True),
)


def install(parent, state: SimulationState, engine: Engine, seeds: SeedList, frames, theme: Theme) -> ClassroomDemo:
    """The classroom demo; the window keeps it as ``window.demo``."""
    return ClassroomDemo(parent, state, engine, seeds, frames, theme)
