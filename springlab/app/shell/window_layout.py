"""The window's fixed layout, and its fit to the screen once it is first shown.

The readout across the top in a title-less dock, the message banner and the
central splitter with x(t) beside the phase plane (its controls above it),
the parameters and the seeds stacked on the left. Declared panels dock
around this (``side_dock``, ``bottom_dock``); workspaces rearrange it all.
Every part that could be wider than a small screen scrolls instead of
widening the window.
"""

from __future__ import annotations

from PySide6.QtCore import QEvent, QObject, QSize, Qt, QTimer
from PySide6.QtWidgets import (
    QDockWidget,
    QFrame,
    QLabel,
    QMainWindow,
    QScrollArea,
    QSizePolicy,
    QSplitter,
    QStatusBar,
    QVBoxLayout,
    QWidget,
)

from springlab.app.drawing.theme import LIGHT
from springlab.app.shell.declared import Panel
from springlab.app.shell.window_zoom import MIN_PLOT_SIDE
from springlab.app.shell.workspaces import available_geometry, fit_to_screen, initial_geometry
from springlab.app.views.law_panel import LawPanel
from springlab.app.views.parameter_panel import ParameterPanel
from springlab.app.views.phase_controls import PhaseControls
from springlab.app.views.phase_panel import PhasePlot
from springlab.app.views.readout import Readout
from springlab.app.views.seed_panel import SeedPanel
from springlab.app.views.time_panel import TimePlot

__all__ = ["build_layout", "CORE_PANELS", "add_core_dock", "FirstShowFit", "scrolling",
           "MIN_WINDOW"]

#: Smallest window the user may make; the layout never raises it, so the window never resizes itself.
MIN_WINDOW = QSize(480, 360)
_MOVABLE = QDockWidget.DockWidgetFeature.DockWidgetMovable | QDockWidget.DockWidgetFeature.DockWidgetFloatable


def build_layout(window: QMainWindow) -> None:
    """Make ``window``'s core views and place them; each is kept on the window under its name.

    ``readout``, ``banner``, ``time_plot``, ``phase_plot``, ``phase_controls``
    (in ``phase_area``), ``splitter``; ``readout_dock`` (``readout_scroll``),
    ``parameter_panel`` with its ``law_panel`` in ``parameter_dock``, and
    ``seed_panel`` in ``seed_dock``. The window is given its first geometry:
    most of its screen.
    """
    state = window.state
    window.readout = Readout(window)
    window.banner = banner = QLabel(window)
    banner.setObjectName("message_banner")
    banner.setWordWrap(True)
    banner.setVisible(False)
    window.time_plot = TimePlot(LIGHT, parent=window)
    window.phase_plot = PhasePlot(LIGHT, parent=window)
    window.phase_controls = PhaseControls(state, window)
    window.phase_area = phase_area = QWidget(window)
    phase_area.setObjectName("phase_area")
    phase_layout = QVBoxLayout(phase_area)
    phase_layout.setContentsMargins(0, 0, 0, 0)
    phase_layout.addWidget(window.phase_controls)
    phase_layout.addWidget(window.phase_plot, 1)
    window.splitter = splitter = QSplitter(Qt.Orientation.Horizontal, window)
    splitter.addWidget(window.time_plot)
    splitter.addWidget(phase_area)
    splitter.setStretchFactor(0, 1)
    splitter.setStretchFactor(1, 1)
    splitter.setChildrenCollapsible(False)
    for view in (window.time_plot, window.phase_plot):
        view.setMinimumSize(MIN_PLOT_SIDE, MIN_PLOT_SIDE)
    central = QWidget(window)
    layout = QVBoxLayout(central)
    layout.setContentsMargins(4, 4, 4, 4)
    layout.addWidget(banner)
    layout.addWidget(splitter, 1)
    window.setCentralWidget(central)
    # There from the start: ``statusBar()`` would make it at the first message, pushing the plots up a line.
    window.setStatusBar(QStatusBar(window))
    window.readout_dock, window.parameter_dock, window.seed_dock = (add_core_dock(window, p) for p in CORE_PANELS)
    window.splitDockWidget(window.parameter_dock, window.seed_dock, Qt.Orientation.Vertical)
    window.resizeDocks([window.parameter_dock, window.seed_dock], [600, 220], Qt.Orientation.Vertical)
    window.setGeometry(initial_geometry(available_geometry(window)))


def _readout_area(window: QMainWindow) -> QWidget:
    """The readout, scrolling sideways: across the whole width it fits a 1024-px screen, and wider it never
    makes the window wider."""
    scroll = scrolling(window.readout, window, vertical=False)
    scroll.setSizePolicy(QSizePolicy.Policy.Preferred, QSizePolicy.Policy.Fixed)
    window.readout_scroll = scroll
    return scroll


def _parameter_area(window: QMainWindow) -> QWidget:
    """The parameters, laws and run settings (``parameter_panel`` with its ``law_panel``), scrolling."""
    state = window.state
    window.parameter_panel = ParameterPanel(state, window)
    window.law_panel = LawPanel(state, window.apply_laws, window.parameter_panel)
    window.parameter_panel.layout().insertWidget(2, window.law_panel)  # after the run settings
    return scrolling(window.parameter_panel, window)


def _seed_area(window: QMainWindow) -> QWidget:
    """The seed table (``seed_panel``), scrolling."""
    window.seed_panel = SeedPanel(window.seeds, LIGHT, window)
    return scrolling(window.seed_panel, window)


#: The window's own docks, declared as the features' panels are: the readout across the top, then the
#: parameters above the seeds on the left. Their builds make the window's core parts, so they take the window.
CORE_PANELS = (
    Panel("readout", "Readout", _readout_area, area="top", lazy=False),
    Panel("parameter", "Parameters", _parameter_area, area="left", lazy=False),
    Panel("seed", "Seeds", _seed_area, area="left", lazy=False),
)


def add_core_dock(window: QMainWindow, panel: Panel) -> QDockWidget:
    """Dock a core panel, built now: on the left, movable and floatable but not closable (View lists it to
    hide and show it); at the top, title-less and fixed."""
    dock = QDockWidget(panel.title, window)
    dock.setObjectName(f"{panel.name}_dock")
    dock.setWidget(panel.build(window))
    if panel.area == "top":
        dock.setTitleBarWidget(QWidget(dock))
        dock.setFeatures(QDockWidget.DockWidgetFeature.NoDockWidgetFeatures)
        dock.setAllowedAreas(Qt.DockWidgetArea.TopDockWidgetArea)
        window.addDockWidget(Qt.DockWidgetArea.TopDockWidgetArea, dock)
    else:
        dock.setFeatures(_MOVABLE)
        window.addDockWidget(Qt.DockWidgetArea.LeftDockWidgetArea, dock)
    return dock


def scrolling(widget: QWidget, parent: QWidget, *, vertical: bool = True) -> QScrollArea:
    """``widget`` in a frameless scroll area: narrower than its minimum, it scrolls instead of widening the window."""
    scroll = QScrollArea(parent)
    scroll.setWidget(widget)
    scroll.setWidgetResizable(True)
    scroll.setFrameShape(QFrame.Shape.NoFrame)
    scroll.setHorizontalScrollBarPolicy(Qt.ScrollBarPolicy.ScrollBarAsNeeded)
    scroll.setVerticalScrollBarPolicy(Qt.ScrollBarPolicy.ScrollBarAsNeeded if vertical
                                      else Qt.ScrollBarPolicy.ScrollBarAlwaysOff)
    return scroll


class FirstShowFit(QObject):
    """Once the window is first shown, framed by the window manager: fit it, frame included, to its screen.

    A window arranged as a workspace is arranged again then, in the workspace
    the settings name if the running app saved one (``saved_workspace``).
    """

    def __init__(self, window: QMainWindow, saved_workspace) -> None:
        super().__init__(window)
        self._window = window
        self._saved_workspace = saved_workspace
        window.installEventFilter(self)

    def eventFilter(self, obj: QObject, event: QEvent) -> bool:
        if obj is self._window and event.type() == QEvent.Type.Show:
            self._window.removeEventFilter(self)
            # The window manager adds its frame after the first show: then the frame can be fitted too.
            QTimer.singleShot(0, self, self._fit)
        return False

    def _fit(self) -> None:
        window = self._window
        saved = self._saved_workspace()
        if window.workspace is not None and saved is not None:
            fit_to_screen(window)
            window.apply_workspace(saved)  # the splitter is no part of the saved dock state: arrange it all
        elif fit_to_screen(window) and window.workspace is not None:
            window.apply_workspace(window.workspace)
