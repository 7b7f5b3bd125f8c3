"""The SpringLab main window: parameter panel, readout and the two live plots.

The model computes, the views only draw: the window's ``Engine`` recomputes
the products the shown views want when the ``SimulationState`` changes, and
hands the main plots' ``Frame`` to the x(t) and phase-plane panels, the
seed table and the readout.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Mapping

from PySide6.QtCore import QSize, Qt, QTimer, Signal
from PySide6.QtGui import QAction, QActionGroup, QKeySequence
from PySide6.QtWidgets import (
    QApplication,
    QDockWidget,
    QFrame,
    QLabel,
    QMainWindow,
    QMenu,
    QScrollArea,
    QSizePolicy,
    QSplitter,
    QToolBar,
    QVBoxLayout,
    QWidget,
)

from springlab.app.compute.catalog import PRODUCTS
from springlab.app.compute.engine import Engine
from springlab.app.compute.frame import Frame
from springlab.app.compute.products import Result
from springlab.app.compute.seed_runs import SeedRun, escape_box, rerun_when_view_grows
from springlab.app.drawing.theme import LIGHT, THEMES, Theme
from springlab.app.shell.bottom_dock import add_bottom_dock
from springlab.app.shell.declared import Action, Menu, Panel, inject
from springlab.app.shell.features import install_features
from springlab.app.shell.history_actions import bind_checkable, history_actions
from springlab.app.shell.lazy_panel import LazyPanel, after_next_paint
from springlab.app.shell.shortcut_keys import ShortcutKeys
from springlab.app.shell.side_dock import add_side_dock
from springlab.app.shell.window_theme import WindowTheme
from springlab.app.shell.window_zoom import MIN_PLOT_SIDE, WindowZoom
from springlab.app.shell.workspaces import (
    DEFAULT_WORKSPACE,
    WORKSPACES,
    Workspace,
    apply_workspace,
    available_geometry,
    by_key,
    fit_to_screen,
    initial_geometry,
)
from springlab.app.state.presets import PRESETS, Preset
from springlab.app.state.seeds import SeedList
from springlab.app.state.simulation import SimulationState
from springlab.app.views.law_panel import LawPanel
from springlab.app.views.parameter_panel import ParameterPanel
from springlab.app.views.phase_controls import PhaseControls
from springlab.app.views.phase_panel import PhasePlot
from springlab.app.views.readout import Readout
from springlab.app.views.seed_panel import SeedPanel
from springlab.app.views.time_panel import TimePlot
from springlab.model import SCHEMES, Solution
from springlab.session import ViewRecord

__all__ = ["MainWindow"]

#: Smallest window the user may make; the layout never raises it, so the window never resizes itself.
MIN_WINDOW = QSize(480, 360)
#: The settings key of the workspace the window shows, so that the app reopens in it.
WORKSPACE_KEY = "window/workspace"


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
        self.setWindowTitle("SpringLab")
        self.setObjectName("main_window")
        self.state = state if state is not None else SimulationState()
        #: Whether the window is arranged as the state's workspace (a bare window keeps the features' docks).
        self._arranged = False
        self._placed_on_screen = False
        self.last_redraw_ms = 0.0
        self.seeds = SeedList(self.state)

        #: Computes what the views show; views want products from it and draw its results.
        self.engine = Engine(self.state, PRODUCTS, self)
        self.engine.hold()  # the views want their products as they are built: compute once, at the end
        self.readout = Readout(self)
        self.banner = QLabel(self)
        self.banner.setObjectName("message_banner")
        self.banner.setWordWrap(True)
        self.banner.setVisible(False)
        self.time_plot = TimePlot(LIGHT, parent=self)
        self.phase_plot = PhasePlot(LIGHT, parent=self)

        self.phase_controls = PhaseControls(self.state, self)
        phase_area = QWidget(self)
        phase_area.setObjectName("phase_area")
        self.phase_area = phase_area
        phase_layout = QVBoxLayout(phase_area)
        phase_layout.setContentsMargins(0, 0, 0, 0)
        phase_layout.addWidget(self.phase_controls)
        phase_layout.addWidget(self.phase_plot, 1)
        splitter = QSplitter(Qt.Orientation.Horizontal, self)
        splitter.addWidget(self.time_plot)
        splitter.addWidget(phase_area)
        splitter.setStretchFactor(0, 1)
        splitter.setStretchFactor(1, 1)
        splitter.setChildrenCollapsible(False)
        for view in (self.time_plot, self.phase_plot):
            view.setMinimumSize(MIN_PLOT_SIDE, MIN_PLOT_SIDE)
        self.splitter = splitter
        central = QWidget(self)
        layout = QVBoxLayout(central)
        layout.setContentsMargins(4, 4, 4, 4)
        self._build_readout_dock()
        layout.addWidget(self.banner)
        layout.addWidget(splitter, 1)
        self.setCentralWidget(central)

        self.parameter_panel = ParameterPanel(self.state, self)
        self.law_panel = LawPanel(self.state, self.apply_laws, self.parameter_panel)
        self.parameter_panel.layout().insertWidget(2, self.law_panel)  # after the run settings
        scroll = QScrollArea(self)
        scroll.setWidget(self.parameter_panel)
        scroll.setWidgetResizable(True)
        scroll.setHorizontalScrollBarPolicy(Qt.ScrollBarPolicy.ScrollBarAsNeeded)
        scroll.setFrameShape(QFrame.Shape.NoFrame)
        self.parameter_dock = QDockWidget("Parameters", self)
        self.parameter_dock.setObjectName("parameter_dock")
        self.parameter_dock.setWidget(scroll)
        self.parameter_dock.setFeatures(QDockWidget.DockWidgetFeature.DockWidgetMovable
                                        | QDockWidget.DockWidgetFeature.DockWidgetFloatable)
        self.addDockWidget(Qt.DockWidgetArea.LeftDockWidgetArea, self.parameter_dock)
        self.seed_panel = SeedPanel(self.seeds, LIGHT, self)
        self.seed_dock = QDockWidget("Seeds", self)
        self.seed_dock.setObjectName("seed_dock")
        self.seed_dock.setWidget(_scrolling(self.seed_panel, self))
        self.seed_dock.setFeatures(self.parameter_dock.features())
        self.addDockWidget(Qt.DockWidgetArea.LeftDockWidgetArea, self.seed_dock)
        self.splitDockWidget(self.parameter_dock, self.seed_dock, Qt.Orientation.Vertical)
        self.resizeDocks([self.parameter_dock, self.seed_dock], [600, 220], Qt.Orientation.Vertical)

        self._build_menus()
        self.engine.ready.connect(self._result_ready)
        self.phase_plot.use_engine(self.engine)
        self.engine.failed.connect(self._compute_failed)
        self.closing.connect(self.engine.shutdown)
        rerun_when_view_grows(self.phase_plot, lambda: self.seed_runs, self._seeds_outgrown)
        self.state.edited.connect(self._state_edited)
        self.state.restored.connect(self._show_restored)
        self.state.rejected.connect(self._show_rejection)
        self.seeds.rejected.connect(self._show_rejection)
        self.seeds.selected.connect(self._seed_selected)
        self.phase_plot.clicked.connect(self._phase_clicked)
        # Only the user moves a view: a fit to the data while drawing writes nothing into the state.
        for which, plot in (("time", self.time_plot), ("phase", self.phase_plot)):
            plot.getPlotItem().getViewBox().sigRangeChangedManually.connect(
                lambda *_, w=which, p=plot: self.state.set_view(w, _view_of(p)))
        self.setGeometry(initial_geometry(available_geometry(self)))
        self.zoom_control = WindowZoom(self)
        self.theme_control = WindowTheme(self)
        self.theme_control.actions = self._theme_actions
        self.zoom_control.show(self.state.display.zoom)
        self.theme_control.show(self.theme_control.theme)
        splitter.setSizes([1000, 1000])
        install_features(self)
        self.shortcut_keys = ShortcutKeys(self)  # Space, [ and ] reach the shortcuts from a focused spin box
        self._build_workspace_actions()
        self.setMinimumSize(MIN_WINDOW)
        self._raise_docks_when_opened()
        for signal in (self.redrawn, self.theme_changed, self.panel_built):
            signal.connect(lambda *_: self.scale_plot_items())
        if workspace is None and paint_first:
            workspace = DEFAULT_WORKSPACE
        if workspace is not None:
            self.apply_workspace(workspace)
        if paint_first:
            self._draw_after_first_paint()
        else:
            self.redraw()
            self.engine.release()

    def _build_readout_dock(self) -> None:
        """The readout in a title-less dock across the top of the window, scrolling sideways if it must.

        Across the whole width it fits a 1024-px screen; in its scroll area a
        readout wider than the window never makes the window wider.
        """
        scroll = _scrolling(self.readout, self, vertical=False)
        scroll.setSizePolicy(QSizePolicy.Policy.Preferred, QSizePolicy.Policy.Fixed)
        self.readout_scroll = scroll
        dock = QDockWidget("Readout", self)
        dock.setObjectName("readout_dock")
        dock.setTitleBarWidget(QWidget(dock))
        dock.setFeatures(QDockWidget.DockWidgetFeature.NoDockWidgetFeatures)
        dock.setAllowedAreas(Qt.DockWidgetArea.TopDockWidgetArea)
        dock.setWidget(scroll)
        self.readout_dock = dock
        self.addDockWidget(Qt.DockWidgetArea.TopDockWidgetArea, dock)

    # -- workspaces -----------------------------------------------------------
    def _build_workspace_actions(self) -> None:
        """A toolbar and View ▸ Workspace entries (F5-F8, Alt+1-4), one checkable action per workspace."""
        toolbar = QToolBar("Workspaces", self)
        toolbar.setObjectName("workspace_toolbar")
        toolbar.setMovable(False)
        toolbar.setToolButtonStyle(Qt.ToolButtonStyle.ToolButtonTextOnly)
        self.addToolBar(Qt.ToolBarArea.TopToolBarArea, toolbar)
        self.workspace_toolbar = toolbar
        menu = self.menus["view"].addMenu("&Workspace")
        self.menus["view"].insertMenu(self.menus["view"].actions()[0], menu)
        group = QActionGroup(self)
        self.workspace_actions: dict[str, QAction] = {}
        for workspace in WORKSPACES:
            action = self.make_action(workspace.title, lambda _=False, k=workspace.key: self.apply_workspace(k),
                                      list(workspace.shortcuts), workspace.tip, f"workspace_{workspace.key}")
            action.setCheckable(True)
            group.addAction(action)
            menu.addAction(action)
            toolbar.addAction(action)
            self.workspace_actions[workspace.key] = action

    def apply_workspace(self, key: str | Workspace) -> None:
        """Arrange the window as a workspace (see ``springlab.app.shell.workspaces``), fitted to its screen."""
        workspace = key if isinstance(key, Workspace) else by_key(key)
        self._arranged = True
        self.state.set_display(workspace=workspace.key)
        apply_workspace(self, workspace)
        action = getattr(self, "workspace_actions", {}).get(workspace.key)
        if action is not None:
            action.setChecked(True)
        settings = self._started_settings()
        if settings is not None:
            settings.setValue(WORKSPACE_KEY, workspace.key)
        self.workspace_changed.emit(workspace.key)

    def _started_settings(self):
        """The user's settings once the running app has started the sessions (never in a bare window)."""
        sessions = self.features.get("sessions")
        return sessions.settings if sessions is not None and getattr(sessions, "started", False) else None

    def _raise_docks_when_opened(self) -> None:
        """A dock opened from a menu comes to the front, also when it is tabbed behind another."""
        for dock in self.findChildren(QDockWidget):
            dock.toggleViewAction().triggered.connect(lambda shown, d=dock: d.raise_() if shown else None)

    def showEvent(self, event) -> None:
        super().showEvent(event)
        if not self._placed_on_screen:
            self._placed_on_screen = True
            # The window manager adds its frame after the first show: then the frame can be fitted too.
            QTimer.singleShot(0, self._fit_after_first_show)

    def _fit_after_first_show(self) -> None:
        """On screen, frame included; in the workspace the settings name, if the app saved one."""
        settings = self._started_settings()
        saved = settings.value(WORKSPACE_KEY) if settings is not None else None
        known = {workspace.key for workspace in WORKSPACES}
        if self.workspace is not None and isinstance(saved, str) and saved in known:
            fit_to_screen(self)
            self.apply_workspace(saved)  # the splitter is no part of the saved dock state: arrange it all
        elif fit_to_screen(self) and self.workspace is not None:
            self.apply_workspace(self.workspace)

    # -- declared panels and actions -------------------------------------------
    def add_panel(self, panel: Panel) -> QDockWidget:
        """Dock a declared panel, built when first shown: on the right, hidden (``side_dock``), or at the bottom
        (``bottom_dock``)."""
        add = add_bottom_dock if panel.area == "bottom" else add_side_dock
        dock = add(self, panel, self.build_on_show)
        self.docks[panel.name] = dock
        return dock

    def add_declared_menu(self, declared: Menu) -> QMenu:
        """A declared top-level menu, before Help."""
        menu = self.add_menu(declared.title)
        menu.setObjectName(f"menu_{declared.key}")
        self.menus[declared.key] = menu
        return menu

    def add_declared_action(self, declared: Action) -> QAction:
        """Put a declared action in its menu, before the first entry it names that exists, with its shortcut(s)."""
        shortcuts = list(declared.shortcut) if isinstance(declared.shortcut, tuple) else [declared.shortcut]
        shortcuts = [s for s in shortcuts if s] or None
        name = f"action_{declared.name}"
        if declared.checkable:
            action = self.make_action(declared.text, lambda _=False: None, shortcuts, declared.tip, name)
            bind_checkable(action, self.state, declared.state_field)
        else:
            action = self.make_action(declared.text, lambda _=False, d=declared: inject(d.trigger, self.providers()),
                                      shortcuts, declared.tip, name)
        menu = self.menus[declared.menu]
        names = {a.objectName(): a for a in menu.actions()}
        anchor = next((names[f"action_{name}"] for name in declared.before if f"action_{name}" in names), None)
        menu.insertAction(anchor, action)
        if declared.separator_after:
            menu.insertSeparator(anchor)
        return action

    def providers(self) -> dict[str, object]:
        """What a declared action may ask for by name (``declared.inject``)."""
        return {"state": self.state, "seeds": self.seeds, "parent": self, **self.features}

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
    def frame(self) -> Frame | None:
        """The newest frame the main plots draw (None before the first)."""
        result = self.engine.result("frame")
        return result.value if result is not None else None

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

    # -- menus ------------------------------------------------------------
    def make_action(self, text: str, slot, shortcut=None, tip: str = "", name: str = "") -> QAction:
        """A window-wide action with shortcut(s), tooltip, status tip and objectName."""
        action = QAction(text, self)
        if shortcut is not None:
            shortcuts = shortcut if isinstance(shortcut, list) else [shortcut]
            action.setShortcuts([QKeySequence(s) for s in shortcuts])
        action.setStatusTip(tip)
        action.setToolTip(tip or text)
        if name:
            action.setObjectName(name)
        action.triggered.connect(slot)
        self.addAction(action)
        return action

    def _build_menus(self) -> None:
        bar = self.menuBar()
        file_menu = bar.addMenu("&File")
        self.quit_action = self.make_action("&Quit", self.close, "Ctrl+Q", "Close SpringLab",
                                            "action_quit")
        file_menu.addAction(self.quit_action)

        edit = bar.addMenu("&Edit")
        undo, redo = history_actions(self.state.history, self)
        for action in (undo, redo):
            self.addAction(action)
            edit.addAction(action)
        edit.addSeparator()
        edit.addAction(self.make_action("&Clear seeds", self.seeds.clear, "Ctrl+Shift+Delete",
                                    "Remove every seeded trajectory (undoable)", "action_clear_seeds"))
        edit.addAction(self.make_action("&Delete seed", self.seed_panel.delete_selected, None,
                                    "Delete the selected seed", "action_delete_seed"))

        presets = bar.addMenu("&Presets")
        for number, preset in enumerate(PRESETS, start=1):
            presets.addAction(self.make_action(
                preset.name, lambda _=False, p=preset: self.apply_preset(p), f"Ctrl+{number}",
                preset.description, f"preset_{number}"))

        view = bar.addMenu("&View")
        view.addAction(self.make_action("&Reset view", self.reset_view, "Ctrl+R",
                                    "Return both plots to automatic ranges", "action_reset_view"))
        view.addSeparator()
        view.addAction(self.make_action("Zoom &in", lambda: self.step_zoom(+1),
                                    [QKeySequence.StandardKey.ZoomIn, "Ctrl+="], "Larger text for the projector",
                                    "action_zoom_in"))
        view.addAction(self.make_action("Zoom &out", lambda: self.step_zoom(-1),
                                    QKeySequence.StandardKey.ZoomOut, "Smaller text", "action_zoom_out"))
        view.addAction(self.make_action("&Actual size", lambda: self.apply_zoom(1.0), "Ctrl+0",
                                    "Text at its normal size", "action_zoom_reset"))
        view.addSeparator()
        view.addAction(self.make_action("&Full screen", self.toggle_full_screen, "F11",
                                    "Toggle full screen", "action_full_screen"))
        themes = view.addMenu("&Theme")
        group = QActionGroup(self)
        self._theme_actions: dict[str, QAction] = {}
        for name in THEMES:
            action = self.make_action(name.capitalize(), lambda _=False, n=name: self.set_theme(n),
                                  tip=f"{name.capitalize()} plot background", name=f"theme_{name}")
            action.setCheckable(True)
            action.setChecked(name == self.state.display.theme)
            group.addAction(action)
            themes.addAction(action)
            self._theme_actions[name] = action
        view.addAction(self.parameter_dock.toggleViewAction())
        view.addAction(self.seed_dock.toggleViewAction())
        #: The side panels' toggles follow this separator; features put their own docks' toggles before it.
        self.panels_separator = view.addSeparator()

        help_menu = bar.addMenu("&Help")
        self.menus = {"file": file_menu, "edit": edit, "presets": presets, "view": view, "help": help_menu}
        help_menu.addAction(self.make_action("&About SpringLab", self.show_about, tip="Version and credits",
                                             name="action_about"))

    # -- drawing ----------------------------------------------------------
    def _draw_after_first_paint(self) -> None:
        """Hold the first draw (and any request before it) until the window has painted once.

        The first simulation needs the compiled kernels, which ``first_start`` loads off the GUI
        thread; painting first shows the window without waiting for them. The readout needs no
        simulation, so it is filled in now.
        """
        self.readout.show_oscillator(self.state.oscillator, (self.state.run.x0, self.state.run.v0))
        self.redraw()  # held until then
        # The kernels load (with an empty cache: compile in a child process) while the window paints.
        first_start = self.features["first_start"]
        first_start.start()
        after_next_paint(self, lambda: first_start.when_ready(self._first_draw))

    def _first_draw(self) -> None:
        self.flush_redraw()
        if self.isVisible():
            self.repaint()  # the curves reach the screen before anything queued meanwhile runs
        self.first_drawn.emit()

    def flush_redraw(self) -> None:
        """Compute and draw now what is owed (also what was held for the first paint): for code that needs it."""
        self.engine.release()

    def redraw(self) -> None:
        """Have the main plots' frame computed afresh for the current state (at once unless the engine waits)."""
        self.engine.want("frame", self._seed_box())
        self.engine.refresh("frame")

    def _seed_box(self) -> tuple[float, float, float, float] | None:
        """Where the seeds stop: ten times the phase plane's view the user chose (None: from the run's extent)."""
        view = self.state.session.phase_view
        return escape_box(view.x, view.y) if view is not None and not view.automatic else None

    def _seeds_outgrown(self) -> None:
        """The view grew past where a seed was cut: run the seeds again in the new box."""
        self.engine.want("frame", self.phase_plot.escape_box())

    def _result_ready(self, name: str, result: Result) -> None:
        if name == "frame":
            self._show_frame(result.value)

    def _compute_failed(self, name: str, message: str) -> None:
        if name == "frame":  # the state validates, so this is a last guard
            self._set_banner(message)

    def _show_frame(self, frame: Frame) -> None:
        """Draw a computed frame in the plots, the seed table and the readout."""
        started = time.perf_counter()
        osc, run = frame.state.oscillator, frame.state.run
        self.phase_controls.set_driving(osc.omega if osc.is_driven else 0.0, run.t_end)
        for view in (self.phase_plot, self.time_plot, self.seed_panel, self.readout):
            view.show_frame(frame)
        self._set_banner("\n".join(frame.messages))
        self.last_redraw_ms = self.engine.last_seconds("frame") * 1e3 + (time.perf_counter() - started) * 1e3
        self.redrawn.emit()
        preset = frame.state.preset
        steps = f"{len(frame.solution) - 1:,} steps of {SCHEMES[frame.solution.scheme].label}"
        self.statusBar().showMessage(f"Preset: {preset} · {steps}" if preset else steps)

    def _phase_clicked(self, x: float, v: float, shift: bool) -> None:
        self.seeds.add(x, v, "both" if shift else self.seed_panel.default_direction)

    def _seed_selected(self, seed_id) -> None:
        for layer in (self.phase_plot.seed_layer, self.time_plot.seed_layer):
            layer.restyle(selected_id=seed_id)
        self.scale_plot_items()

    def _state_edited(self, fields: frozenset[str]) -> None:
        """What the window shows of the state besides the motion: the phase-plane options."""
        if "phase" in fields:
            self.phase_controls.sync()
            field_time = self.phase_controls.field_time
            self.phase_plot.set_options(self.state.phase, field_time)
            self.time_plot.show_time_cursor(field_time if self.state.oscillator.is_driven else None)

    def _show_restored(self, session) -> None:
        """An opened session: its plots' ranges, workspace and phase-plane options (theme and zoom follow the state)."""
        if self._arranged and session.display.workspace != self.workspace:
            self.apply_workspace(session.display.workspace)
        _apply_view(self.time_plot, session.time_view)
        _apply_view(self.phase_plot, session.phase_view)
        self.seeds.select(None)
        self._state_edited(frozenset({"phase"}))

    def _set_banner(self, text: str) -> None:
        self.banner.setText(text)
        self.banner.setVisible(bool(text))

    def _show_rejection(self, message: str) -> None:
        self.statusBar().showMessage(f"Not applied: {message}", 8000)
        self._set_banner(f"Not applied: {message}")

    # -- commands ---------------------------------------------------------
    def apply_preset(self, preset: Preset) -> None:
        """Switch to a preset: its parameters, laws and run settings, and a view fitted to it."""
        self.state.apply_preset(preset)
        self.reset_view()

    def apply_laws(self, **laws: str) -> bool:
        """Use new force laws at once, declaring the constants they name; False if refused."""
        return self.state.set_laws(**laws)

    def closeEvent(self, event) -> None:
        super().closeEvent(event)
        if event.isAccepted():
            self.closing.emit()

    def add_menu(self, title: str):
        """A new top-level menu, placed before Help."""
        menu = self.menuBar().addMenu(title)
        self.menuBar().insertMenu(self.menus["help"].menuAction(), menu)
        return menu

    def reset_view(self) -> None:
        self.time_plot.ranges.reset()
        self.phase_plot.ranges.reset()
        for which in ("time", "phase"):
            self.state.set_view(which, None)
        self.engine.refresh("frame")

    # -- the look: the state's, shown by the zoom and theme parts ----------------
    @property
    def theme(self) -> Theme:
        """The theme the state names (``display.theme``)."""
        return self.theme_control.theme

    @property
    def zoom(self) -> float:
        """The presentation zoom the state holds (``display.zoom``)."""
        return self.zoom_control.factor

    @property
    def workspace(self) -> str | None:
        """The key of the workspace the window is arranged as (the state's), or ``None`` in a bare window."""
        return self.state.display.workspace if self._arranged else None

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

    def toggle_full_screen(self) -> None:
        self.setWindowState(self.windowState() ^ Qt.WindowState.WindowFullScreen)

    def show_about(self) -> None:
        """The About box: the version, the libraries' versions (for bug reports) and the icon."""
        from springlab.app.views.help_dialogs import show_about  # built when first asked for

        show_about(self)


def _view_of(plot) -> ViewRecord:
    """A plot's visible ranges, and whether they follow the data."""
    (x0, x1), (y0, y1) = plot.getPlotItem().getViewBox().viewRange()
    return ViewRecord((float(x0), float(x1)), (float(y0), float(y1)), bool(plot.ranges.automatic))


def _apply_view(plot, view: ViewRecord | None) -> None:
    if view is None or view.automatic:
        plot.ranges.reset()
        return
    plot.ranges.automatic = False
    plot.getPlotItem().getViewBox().setRange(xRange=view.x, yRange=view.y, padding=0)


def _scrolling(widget: QWidget, parent: QWidget, *, vertical: bool = True) -> QScrollArea:
    """``widget`` in a frameless scroll area: narrower than its minimum, it scrolls instead of widening the window."""
    scroll = QScrollArea(parent)
    scroll.setWidget(widget)
    scroll.setWidgetResizable(True)
    scroll.setFrameShape(QFrame.Shape.NoFrame)
    scroll.setHorizontalScrollBarPolicy(Qt.ScrollBarPolicy.ScrollBarAsNeeded)
    scroll.setVerticalScrollBarPolicy(Qt.ScrollBarPolicy.ScrollBarAsNeeded if vertical
                                      else Qt.ScrollBarPolicy.ScrollBarAlwaysOff)
    return scroll


def ensure_application() -> QApplication:
    """The running ``QApplication``, created if there is none."""
    app = QApplication.instance()
    return app if app is not None else QApplication([])
