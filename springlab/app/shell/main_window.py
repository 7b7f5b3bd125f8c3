"""The SpringLab main window: parameter panel, readout and the two live plots.

The model computes, the views only draw: the window's ``Engine`` recomputes
the products the shown views want when the ``SimulationState`` changes, and
hands the main plots' ``Frame`` to the x(t) and phase-plane panels, the
seed table and the readout. The window itself only assembles its parts,
each a module of its own: the layout (``window_layout``), the menus
(``window_menus``), the frames drawn (``window_frames``), the zoom
(``window_zoom``), the theme (``window_theme``) and the workspaces
(``window_workspaces``); the features declare the rest.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping

from PySide6.QtCore import Qt, Signal
from PySide6.QtGui import QAction
from PySide6.QtWidgets import QApplication, QDockWidget, QMainWindow, QMenu, QWidget

from springlab.app.compute.catalog import PRODUCTS
from springlab.app.compute.engine import Engine
from springlab.app.compute.frame import Frame
from springlab.app.compute.seed_runs import SeedRun
from springlab.app.drawing.font_faces import keep_font_faces
from springlab.app.drawing.theme import Theme
from springlab.app.shell import window_layout, window_menus
from springlab.app.shell.bottom_dock import add_bottom_dock
from springlab.app.shell.declared import Action, Menu, Panel
from springlab.app.shell.dock_toggles import keep_open_docks
from springlab.app.shell.features import install_features
from springlab.app.shell.lazy_panel import LazyPanel
from springlab.app.shell.panels_ahead import PanelsAhead
from springlab.app.shell.shortcut_keys import ShortcutKeys
from springlab.app.shell.side_dock import add_side_dock
from springlab.app.shell.window_frames import WindowFrames
from springlab.app.shell.window_layout import MIN_WINDOW
from springlab.app.shell.window_theme import WindowTheme
from springlab.app.shell.window_workspaces import WORKSPACE_KEY, WindowWorkspaces
from springlab.app.shell.window_zoom import WindowZoom
from springlab.app.shell.workspaces import DEFAULT_WORKSPACE, Workspace, dock_widgets
from springlab.app.state.presets import Preset
from springlab.app.state.seeds import SeedList
from springlab.app.state.simulation import SimulationState
from springlab.model import Solution

__all__ = ["MainWindow", "MIN_WINDOW", "WORKSPACE_KEY", "ensure_application"]


class MainWindow(QMainWindow):
    """Sliders for m, k, b, A, ω beside live x(t) and phase-plane plots.

    Optional features (in ``springlab.app.shell.features``) declare their
    panels and actions (``springlab.app.shell.declared``); the window
    assembles them, and their controllers follow its signals.
    """

    #: Emitted after every redraw; ``solution`` and ``seed_runs`` are then current.
    redrawn = Signal()
    #: Emitted with the new ``Theme`` when the plot theme changes.
    theme_changed = Signal(object)
    #: Emitted when the window closes, so features can stop background work.
    closing = Signal()
    #: Emitted with each panel built on demand (``build_on_show``), so features can reach its widgets.
    panel_built = Signal(object)
    #: Emitted once by a ``paint_first`` window when its first draw is painted: the curves are on screen.
    first_drawn = Signal()
    #: Emitted with the new factor after the presentation zoom changed (fonts, pens and markers).
    zoomed = Signal(float)
    #: Emitted with the key of the workspace just applied.
    workspace_changed = Signal(str)

    def __init__(self, state: SimulationState | None = None, parent: QWidget | None = None, *,
                 paint_first: bool = False, workspace: str | None = None) -> None:
        """``paint_first``: the window paints once before the first simulation, which the event loop runs
        on its next turn (the app's start: the window appears sooner), and opens in the default workspace.
        Otherwise the plots are drawn before the constructor returns, as code that reads them at once
        expects. ``workspace``: the key of the workspace to open in; without one (and without
        ``paint_first``) the docks stay where the features put them."""
        super().__init__(parent)
        #: Controllers of the installed features, by module name (``sessions``, ``demo``, ``exports``, …).
        self.features: dict[str, object] = {}
        #: Docks of the declared panels, by name.
        self.docks: dict[str, QDockWidget] = {}
        self._lazy_panels: dict[str, LazyPanel] = {}
        #: Builds panels of docks not shown yet ahead of need, one per event-loop turn.
        self.panels_ahead = PanelsAhead(self, self._lazy_panels)
        self.closing.connect(self.panels_ahead.stop)
        self.setWindowTitle("SpringLab")
        self.setObjectName("main_window")
        self.state = state if state is not None else SimulationState()
        self.seeds = SeedList(self.state)
        #: Computes what the views show; views want products from it and draw its results.
        self.engine = Engine(self.state, PRODUCTS, self)
        self.engine.hold()  # the views want their products as they are built: compute once, at the end

        window_layout.build_layout(self)
        theme_actions = window_menus.build_menus(self)
        self.workspaces = WindowWorkspaces(self)
        self.frames = WindowFrames(self)
        self.zoom_control = WindowZoom(self)
        self.theme_control = WindowTheme(self)
        self.theme_control.actions = theme_actions
        keep_font_faces(self.font())
        self.zoom_control.show(self.state.display.zoom)
        self.theme_control.show(self.theme_control.theme)
        self.splitter.setSizes([1000, 1000])
        install_features(self)
        self.shortcut_keys = ShortcutKeys(self)  # Space, [ and ] reach the shortcuts from a focused spin box
        self.setMinimumSize(MIN_WINDOW)
        keep_open_docks(self.state, dock_widgets(self), self.workspace_changed)
        window_layout.FirstShowFit(self, self.workspaces.saved)
        for signal in (self.redrawn, self.theme_changed, self.panel_built):
            signal.connect(lambda *_: self.scale_plot_items())
        if workspace is None and paint_first:
            workspace = DEFAULT_WORKSPACE
        if workspace is not None:
            self.apply_workspace(workspace)
        if paint_first:
            self.frames.draw_after_first_paint()
            # Once the first curves are on screen, the hidden panels are built ahead of need, one per turn.
            self.first_drawn.connect(lambda: self.panels_ahead.build())
        else:
            self.redraw()
            self.engine.release()

    # -- workspaces --------------------------------------------------------------
    @property
    def workspace(self) -> str | None:
        """The key of the workspace the window is arranged as (the state's), or ``None`` in a bare window."""
        return self.workspaces.current

    @property
    def workspace_actions(self) -> dict[str, QAction]:
        """The checkable View ▸ Workspace entries, by workspace key."""
        return self.workspaces.actions

    def apply_workspace(self, key: str | Workspace) -> None:
        """Arrange the window as a workspace (see ``springlab.app.shell.workspaces``), fitted to its screen."""
        self.workspaces.apply(key)

    # -- declared panels and actions -------------------------------------------
    def add_panel(self, panel: Panel) -> QDockWidget:
        """Dock a declared panel: built when first shown on the right, hidden (``side_dock``), or at the bottom
        (``bottom_dock``); built now on the left or at the top (``window_layout.add_core_dock``)."""
        if panel.area in ("left", "top"):
            dock = window_layout.add_core_dock(self, panel)
        else:
            add = add_bottom_dock if panel.area == "bottom" else add_side_dock
            dock = add(self, panel, self.build_on_show)
        self.docks[panel.name] = dock
        return dock

    def add_declared_menu(self, declared: Menu) -> QMenu:
        """A declared top-level menu, before Help."""
        return window_menus.add_declared_menu(self, declared)

    def add_declared_action(self, declared: Action) -> QAction:
        """Put a declared action in its menu (see ``window_menus.add_declared_action``)."""
        return window_menus.add_declared_action(self, declared)

    def add_menu(self, title: str) -> QMenu:
        """A new top-level menu, placed before Help."""
        return window_menus.add_menu(self, title)

    def make_action(self, text: str, slot, shortcut=None, tip: str = "", name: str = "") -> QAction:
        """A window-wide action with shortcut(s), tooltip, status tip and objectName."""
        return window_menus.make_action(self, text, slot, shortcut, tip, name)

    def providers(self) -> dict[str, object]:
        """What a declared action, panel or feature may ask for by name (``declared.inject``).

        ``theme`` is the current ``Theme``; ``frames``, ``zoom`` and ``workspaces`` are the window's parts
        (``WindowFrames``, ``WindowZoom``, ``WindowWorkspaces``); ``parent`` is the window, as a dialog's parent.
        """
        return {"state": self.state, "seeds": self.seeds, "engine": self.engine, "theme": self.theme,
                "frames": self.frames, "zoom": self.zoom_control, "workspaces": self.workspaces, "parent": self,
                **self.features}

    def action(self, name: str) -> QAction:
        """The window's action ``action_<name>`` (``KeyError`` if there is none)."""
        action = self.findChild(QAction, f"action_{name}")  # a dock's View toggle is the dock's child
        if action is None:
            raise KeyError(f"no action {name!r}")
        return action

    def panel(self, name: str) -> QWidget:
        """The panel of the declared dock ``name``, built now if it has not been shown yet."""
        return self._lazy_panels[name].get()

    def build_on_show(self, dock: QDockWidget, build: Callable[[], QWidget]) -> LazyPanel:
        """Put the panel ``build()`` makes into ``dock`` when the dock is first shown or the panel first needed."""
        lazy = LazyPanel(dock, build)
        lazy.built.connect(self.panel_built)
        name = dock.objectName().removesuffix("_dock")
        self._lazy_panels[name] = lazy
        return lazy

    @property
    def sessions(self):
        """The sessions controller (File ▸ Open, Save, recovery), from ``features.sessions``."""
        return self.features["sessions"]

    @property
    def demo(self):
        """The classroom animation and playback, from ``features.demo``."""
        return self.features["demo"]

    @property
    def exports(self):
        """Image and data exports, from ``features.exports``."""
        return self.features["exports"]

    # -- the frames the main plots draw ------------------------------------------
    @property
    def frame(self) -> Frame | None:
        """The newest frame the main plots draw (None before the first)."""
        return self.frames.frame

    @property
    def solution(self) -> Solution | None:
        """The main run of the newest frame (None before the first)."""
        frame = self.frame
        return frame.solution if frame is not None else None

    @property
    def seed_runs(self) -> Mapping[int, SeedRun]:
        """The seeds' runs of the newest frame, by seed id."""
        frame = self.frame
        return frame.seed_runs if frame is not None else {}

    @property
    def last_redraw_ms(self) -> float:
        """How long the newest frame took, computed and drawn [ms]."""
        return self.frames.last_redraw_ms

    def redraw(self) -> None:
        """Have the main plots' frame computed afresh for the current state (at once unless the engine waits)."""
        self.frames.redraw()

    def flush_redraw(self) -> None:
        """Compute and draw now what is owed (also what was held for the first paint): for code that needs it."""
        self.engine.release()

    # -- commands ---------------------------------------------------------
    def apply_preset(self, preset: Preset) -> None:
        """Switch to a preset: its parameters, laws and run settings, and a view fitted to it."""
        window_menus.apply_preset(self.state, self.frames, preset)

    def apply_laws(self, **laws: str) -> bool:
        """Use new force laws at once, declaring the constants they name; False if refused."""
        return self.state.set_laws(**laws)

    def reset_view(self) -> None:
        """Both plots back to ranges that follow the data."""
        self.frames.reset_views()

    def closeEvent(self, event) -> None:
        super().closeEvent(event)
        if event.isAccepted():
            self.closing.emit()

    def toggle_full_screen(self) -> None:
        self.setWindowState(self.windowState() ^ Qt.WindowState.WindowFullScreen)

    def show_about(self) -> None:
        """The About box: the version, the libraries' versions (for bug reports) and the icon."""
        from springlab.app.views.help_dialogs import show_about  # built when first asked for

        show_about(self)

    # -- the look: the state's, shown by the zoom and theme parts ----------------
    @property
    def theme(self) -> Theme:
        """The theme the state names (``display.theme``)."""
        return self.theme_control.theme

    @property
    def zoom(self) -> float:
        """The presentation zoom the state holds (``display.zoom``)."""
        return self.zoom_control.factor

    def set_theme(self, name: str) -> None:
        self.theme_control.request(name)

    def apply_zoom(self, factor: float) -> None:
        """Scale fonts, pens, markers and legends together (through the state's ``display.zoom``)."""
        self.zoom_control.request(factor)

    def step_zoom(self, steps: int) -> None:
        """Zoom ``steps`` presentation steps in (> 0) or out; a step in that the window cannot hold is refused."""
        self.zoom_control.step(steps)

    def zoom_fits(self) -> bool:
        """True if the window's layout, at the current zoom, fits the window's size."""
        return self.zoom_control.fits()

    def scale_plot_items(self) -> None:
        """Pens, symbols and legends of every plot at the presentation zoom."""
        self.zoom_control.scale_plot_items()


def ensure_application() -> QApplication:
    """The running ``QApplication``, created if there is none."""
    app = QApplication.instance()
    return app if app is not None else QApplication([])
