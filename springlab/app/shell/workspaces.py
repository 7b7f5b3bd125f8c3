"""Workspaces: designed layouts of the window's views, declared as data and fitted to the screen.

A workspace says which views are shown, where, and how large each is
relative to the window: the plots of the central splitter (``"phase"``,
``"time"``) and the docks of the left, right and bottom areas (by the keys of
``dock_widgets``). Applying one shows, hides and re-docks the docks and sets
their sizes from the window's size, which is first brought inside the
available geometry of the window's screen. Nothing here resizes the window
beyond that screen, and a view that a workspace does not name keeps the dock
area it had: reopened from View, it comes back there (a side panel in front of
the docks shown on the right, tabbed with them).
"""

from __future__ import annotations

from dataclasses import dataclass

from PySide6.QtCore import QMargins, QPoint, QRect, QSize, Qt, QTimer
from PySide6.QtGui import QGuiApplication
from PySide6.QtWidgets import QDockWidget, QGraphicsView, QMainWindow, QScrollArea, QTabBar, QTabWidget, QWidget

__all__ = [
    "Workspace",
    "WORKSPACES",
    "DEFAULT_WORKSPACE",
    "apply_workspace",
    "by_key",
    "dock_widgets",
    "initial_geometry",
    "LEFT_MAX_SHARE",
    "natural_width",
    "scrolls_sideways",
    "main_view_is_largest",
    "available_geometry",
    "fit_to_screen",
    "phase_plane_side",
    "size_docks",
    "oscillator_rows_height",
]

H = Qt.Orientation.Horizontal
V = Qt.Orientation.Vertical


@dataclass(frozen=True)
class Workspace:
    """One layout. Shares are relative sizes; widths and heights are fractions of the window's."""

    key: str
    title: str
    shortcuts: tuple[str, ...]
    tip: str
    #: objectName of the view that matters most: it stays the largest, also at the largest zoom.
    main: str
    #: Plots in the central splitter, in order; a plot not listed is hidden.
    central: tuple[str, ...]
    central_orientation: Qt.Orientation
    central_shares: tuple[float, ...]
    #: Docks stacked top to bottom in the left column, with their relative heights.
    left: tuple[str, ...] = ("parameters",)
    left_shares: tuple[float, ...] = (1.0,)
    left_width: float = 0.25
    #: Docks stacked in the right column (full height), with the column's width.
    right: tuple[str, ...] = ()
    right_width: float = 0.0
    #: Docks tabbed behind the first dock of the right column, which stays in front.
    right_tabs: tuple[str, ...] = ()
    #: Docks side by side at the bottom, their relative widths and the area's height.
    bottom: tuple[str, ...] = ()
    bottom_shares: tuple[float, ...] = ()
    bottom_height: float = 0.0
    #: The bottom area takes the bottom-left corner (spans under the left column too).
    bottom_full_width: bool = False
    #: The left column shows the oscillator's rows (m, k, b, A, ω and the laws' constants) without scrolling.
    reach_oscillator: bool = False


WORKSPACES: tuple[Workspace, ...] = (
    Workspace("phase_plane", "Phase plane", ("F5", "Alt+1"),
              "The phase plane large, x(t) beside it, the parameters and seeds on the left", "phase_plot",
              central=("phase", "time"), central_orientation=H, central_shares=(3.0, 2.0),
              left=("parameters", "seeds"), left_shares=(3.0, 2.0), left_width=0.25),
    Workspace("resonance", "Resonance", ("F6", "Alt+2"),
              "The resonance explorer large, with x(t) and the parameters (the ω slider)", "resonance_plot",
              central=("time",), central_orientation=H, central_shares=(1.0,),
              left=("parameters",), left_width=0.25, right=("resonance",), right_width=0.45),
    Workspace("chaos", "Chaos", ("F7", "Alt+3"),
              "The Poincaré section large with A, ω, b and the laws' constants under it, the phase plane beside it",
              "poincare_plot",
              central=("phase",), central_orientation=H, central_shares=(1.0,),
              left=(), left_shares=(), left_width=0.0, right=("poincare",), right_width=0.55,
              right_tabs=("orbit_diagram", "basins", "spectrum")),
    Workspace("classroom", "Classroom", ("F8", "Alt+4"),
              "The animated spring large with the energy, x(t) above them", "animation_view",
              central=("time",), central_orientation=H, central_shares=(1.0,),
              left=("parameters",), left_width=0.22,
              bottom=("animation", "energy"), bottom_shares=(9.0, 5.0), bottom_height=0.62,
              bottom_full_width=True, reach_oscillator=True),
)
DEFAULT_WORKSPACE = "phase_plane"
#: Left column width limits [px at zoom 1]: readable sliders, and no wider than they need.
LEFT_WIDTH_RANGE = (250, 440)
#: The left column's widest share of the window, so the plots keep most of it; past this it scrolls sideways,
#: and ``MainWindow.zoom_fits`` refuses a zoom that makes it.
LEFT_MAX_SHARE = 0.4
#: The right column's widest share of the window, when its tabs' titles ask for more than its own share.
RIGHT_MAX_SHARE = 0.55
#: Frame margins assumed before the window manager has decorated the window (left, top, right, bottom).
FRAME_GUESS = QMargins(4, 30, 4, 4)


def by_key(key: str) -> Workspace:
    """The workspace called ``key``; ``KeyError`` names the known ones."""
    for workspace in WORKSPACES:
        if workspace.key == key:
            return workspace
    raise KeyError(f"no workspace {key!r}; known: {', '.join(w.key for w in WORKSPACES)}")


def dock_widgets(window) -> dict[str, QDockWidget]:
    """The window's docks that workspaces arrange, by key (docks of features that are absent are left out)."""
    return {"parameters": window.parameter_dock, "seeds": window.seed_dock, **window.docks}


def main_view_is_largest(window, workspace: Workspace) -> bool:
    """True if the workspace's main view is on screen and larger than every other plot in the window.

    Larger is by area or by the shorter side: a wide strip of x(t) shows less than a squarer view of its area.
    """
    views = {view.objectName(): (view.width() * view.height(), min(view.width(), view.height()))
             for view in window.findChildren(QGraphicsView)
             if view.isVisible() and not view.viewport().visibleRegion().isEmpty()}  # not behind a dock tab
    main = views.pop(workspace.main, None)
    return main is not None and all(main[0] >= area or main[1] >= side for area, side in views.values())


def phase_plane_side(available: QSize) -> int:
    """The smallest side the phase plot may have in *Phase plane*: min(35 % of the width, 45 % of the height)."""
    return int(min(0.35 * available.width(), 0.45 * available.height()))


def available_geometry(window) -> QRect:
    """The available geometry of the window's screen (the primary screen before the window has one)."""
    screen = window.screen() if window.screen() is not None else QGuiApplication.primaryScreen()
    return screen.availableGeometry()


def frame_margins(window) -> QMargins:
    """The window manager's frame around the window, or a guess before it has one."""
    if not window.isVisible():
        return FRAME_GUESS
    frame, inner = window.frameGeometry(), window.geometry()
    return QMargins(inner.left() - frame.left(), inner.top() - frame.top(),
                    frame.right() - inner.right(), frame.bottom() - inner.bottom())


def initial_geometry(available: QRect, frame: QMargins = FRAME_GUESS) -> QRect:
    """The window's first geometry (without its frame): most of the screen, centred, never beyond it.

    A projector or laptop screen (up to 1600 × 1000) is filled; a larger one
    gets nine tenths of each side, which still leaves the phase plane large.
    """
    width = available.width() - frame.left() - frame.right()
    height = available.height() - frame.top() - frame.bottom()
    if available.width() > 1600:
        width = min(width, round(0.9 * available.width()))
    if available.height() > 1000:
        height = min(height, round(0.9 * available.height()))
    left = available.left() + frame.left() + (available.width() - frame.left() - frame.right() - width) // 2
    top = available.top() + frame.top() + (available.height() - frame.top() - frame.bottom() - height) // 2
    return QRect(left, top, max(width, 1), max(height, 1))


def fit_to_screen(window: QMainWindow, available: QRect | None = None) -> bool:
    """Move and shrink ``window`` (frame included) into the available geometry; True if it changed.

    A maximised or full-screen window is the window manager's to place.
    """
    full = Qt.WindowState.WindowMaximized | Qt.WindowState.WindowFullScreen
    if window.windowState() & full:
        return False
    area = available if available is not None else available_geometry(window)
    margins = frame_margins(window)
    inner = window.geometry()
    width = min(inner.width(), area.width() - margins.left() - margins.right())
    height = min(inner.height(), area.height() - margins.top() - margins.bottom())
    left = min(max(inner.left(), area.left() + margins.left()), area.right() - margins.right() - width + 1)
    top = min(max(inner.top(), area.top() + margins.top()), area.bottom() - margins.bottom() - height + 1)
    target = QRect(left, top, width, height)
    if target == inner:
        return False
    window.setGeometry(target)
    return True


def _place(window: QMainWindow, docks: list[QDockWidget], area: Qt.DockWidgetArea,
           orientation: Qt.Orientation) -> None:
    """Dock ``docks`` into ``area`` in order, next to each other (not tabbed), and show them."""
    for dock in docks:
        window.removeDockWidget(dock)
        window.addDockWidget(area, dock, orientation)
        dock.setFloating(False)  # after adding: a floating dock added to an area stays floating
        dock.show()


def _tab_behind(window: QMainWindow, front: QDockWidget, docks: list[QDockWidget]) -> None:
    """Tab ``docks`` with ``front`` and show them; ``front`` is raised after (see ``apply_workspace``)."""
    for dock in docks:
        window.removeDockWidget(dock)  # out of any tab group it was in: tabifying it there would split the groups
        window.addDockWidget(window.dockWidgetArea(front), dock)
        dock.setFloating(False)
        dock.show()  # before tabifying: a hidden dock shown later would come back beside the group, not in it
        window.tabifyDockWidget(front, dock)


def _tab_group_in_place(window: QMainWindow, group: list[QDockWidget]) -> bool:
    """Show the docks of ``group`` where they are; True if they already are one tab group on the right.

    Such a group, its tabs in the workspace's order, is kept as it is:
    forming it again (a new tab bar, every dock of it laid out anew) took a
    fifth of a switch between workspaces (77 ms of CPU against 62).
    """
    if len(group) < 2 or any(dock.isFloating() for dock in group):
        return False
    if window.dockWidgetArea(group[0]) != Qt.DockWidgetArea.RightDockWidgetArea:
        return False
    for dock in group:
        dock.show()  # a hidden dock is not listed among its group's tabs
    wanted = [dock.windowTitle() for dock in group]
    for bar in window.findChildren(QTabBar):
        titles = [bar.tabText(index) for index in range(bar.count())]
        if wanted[0] in titles:
            return [title for title in titles if title in wanted] == wanted
    return False


def _sizes(total: int, shares: tuple[float, ...]) -> list[int]:
    scale = total / sum(shares)
    return [max(1, round(share * scale)) for share in shares]


def apply_workspace(window, workspace: Workspace) -> None:
    """Arrange ``window`` as ``workspace``: docks placed and shown or hidden, sizes fitted to the window.

    The window is first brought inside its screen's available geometry; its
    size otherwise stays as it is.
    """
    docks = dock_widgets(window)
    named = {key: docks[key] for key in (*workspace.left, *workspace.right, *workspace.right_tabs, *workspace.bottom)
             if key in docks}
    fit_to_screen(window)
    window.setUpdatesEnabled(False)
    try:
        corner = (Qt.DockWidgetArea.BottomDockWidgetArea if workspace.bottom_full_width
                  else Qt.DockWidgetArea.LeftDockWidgetArea)
        window.setCorner(Qt.Corner.BottomLeftCorner, corner)
        # Tabs down the right side: a column of docks is taller than wide, so their titles fit whole there.
        window.setTabPosition(Qt.DockWidgetArea.RightDockWidgetArea, QTabWidget.TabPosition.East)
        for key, dock in docks.items():
            if key not in named:
                dock.hide()
        group = [named[k] for k in (*workspace.right[:1], *workspace.right_tabs) if k in named]
        kept = group if _tab_group_in_place(window, group) else []
        for dock in named.values():
            # Out of every old tab group first: a group dissolved one dock at a time while others join
            # the new one can leave its tab bar on screen beside the new group's.
            if dock not in kept:
                window.removeDockWidget(dock)
        left = [named[k] for k in workspace.left if k in named]
        right = [named[k] for k in workspace.right if k in named]
        bottom = [named[k] for k in workspace.bottom if k in named]
        _place(window, left, Qt.DockWidgetArea.LeftDockWidgetArea, V)
        _place(window, [dock for dock in right if dock not in kept], Qt.DockWidgetArea.RightDockWidgetArea, V)
        if right and not kept:
            _tab_behind(window, right[0], group[1:])
        _place(window, bottom, Qt.DockWidgetArea.BottomDockWidgetArea, H)
        _arrange_central(window, workspace)

        size_docks(window, workspace)
        for dock in (*left, *right, *bottom):
            dock.raise_()
    finally:
        window.setUpdatesEnabled(True)
    # Docks just added are laid out on the next event-loop turn: size them again then.
    QTimer.singleShot(0, window, lambda: size_docks(window, workspace) if window.workspace == workspace.key else None)


def size_docks(window, workspace: Workspace) -> None:
    """The docks' widths and heights as fractions of the window's size (the left column at least its minimum)."""
    docks = dock_widgets(window)
    left = [docks[k] for k in workspace.left if k in docks and not docks[k].isHidden()]
    right = [docks[k] for k in workspace.right if k in docks and not docks[k].isHidden()]
    bottom = [docks[k] for k in workspace.bottom if k in docks and not docks[k].isHidden()]
    size = window.size()
    zoom = getattr(window, "zoom", 1.0)
    low, high = LEFT_WIDTH_RANGE
    reach_oscillator(window, workspace.reach_oscillator and bool(left))
    whole_seed_panel(window)
    if left:
        width = min(max(workspace.left_width * size.width(), low * min(zoom, 1.5)), high * zoom)
        width = min(max(width, natural_width(left[0])), LEFT_MAX_SHARE * size.width())
        window.resizeDocks([left[0]], [round(width)], H)
        window.resizeDocks(left, _sizes(size.height(), workspace.left_shares[:len(left)]), V)
    if right:
        width = max(workspace.right_width * size.width(), tabs_width(window, right[0]))
        window.resizeDocks([right[0]], [round(min(width, RIGHT_MAX_SHARE * size.width()))], H)
    if bottom:
        window.resizeDocks([bottom[0]], [round(workspace.bottom_height * size.height())], V)
        shares = workspace.bottom_shares[:len(bottom)] or (1.0,) * len(bottom)
        window.resizeDocks(bottom, _sizes(size.width(), shares), H)


def tabs_width(window, dock: QDockWidget) -> int:
    """The width the tab bar of ``dock``'s tab group needs to show every title whole (0 if it has none or
    its tabs run down its side)."""
    for bar in window.findChildren(QTabBar):
        titles = [bar.tabText(index) for index in range(bar.count())]
        if dock.windowTitle() in titles and bar.isVisible() and bar.shape() in _ACROSS:
            return sum(bar.tabSizeHint(index).width() for index in range(bar.count())) + 8
    return 0


_ACROSS = (QTabBar.Shape.RoundedNorth, QTabBar.Shape.RoundedSouth, QTabBar.Shape.TriangularNorth,
           QTabBar.Shape.TriangularSouth)


def oscillator_rows_height(window) -> int:
    """The parameter panel's height down to the end of its oscillator group (m, k, b, A, ω, the constants)."""
    panel = window.parameter_panel
    last = panel.findChild(QWidget, "param_omega")
    group = last.parentWidget() if last is not None else None
    if group is None:
        return 0
    panel.layout().activate()
    return group.mapTo(panel, QPoint(0, group.height())).y() + 4


def reach_oscillator(window, reach: bool) -> None:
    """The parameter dock at least as tall as the oscillator's rows (``reach``), or as small as its content allows."""
    scroll = window.parameter_dock.widget()
    least = oscillator_rows_height(window) if reach else 0
    if least and scroll.horizontalScrollBar().maximum() > 0:
        least += scroll.horizontalScrollBar().sizeHint().height()
    if scroll.minimumHeight() != least:
        scroll.setMinimumHeight(least)


def whole_seed_panel(window) -> None:
    """The seed dock as tall as its panel's minimum, so its buttons are never cut (the table scrolls instead)."""
    scroll = window.seed_dock.widget()
    content = scroll.widget() if isinstance(scroll, QScrollArea) else None
    if content is None:
        return
    least = content.minimumSizeHint().height() + 2 * scroll.frameWidth()
    if scroll.horizontalScrollBar().maximum() > 0:
        least += scroll.horizontalScrollBar().sizeHint().height()
    if scroll.minimumHeight() != least:
        scroll.setMinimumHeight(least)


def natural_width(dock: QDockWidget) -> int:
    """The width at which a dock's content needs no sideways scrolling (its minimum when it does not scroll)."""
    content = dock.widget()
    if isinstance(content, QScrollArea) and content.widget() is not None:
        bar = content.verticalScrollBar().sizeHint().width()
        return content.widget().minimumSizeHint().width() + bar + 2 * content.frameWidth()
    return dock.minimumSizeHint().width()


def scrolls_sideways(window) -> list[str]:
    """The docks on screen whose content is wider than they are (so it scrolls sideways), by object name."""
    return [dock.objectName() for dock in window.findChildren(QDockWidget)
            if dock.isVisible() and not dock.visibleRegion().isEmpty() and isinstance(dock.widget(), QScrollArea)
            and (natural_width(dock) > dock.widget().width() or dock.widget().horizontalScrollBar().maximum() > 0)]


def _arrange_central(window, workspace: Workspace) -> None:
    """The central splitter: the workspace's plots in its order and orientation, the others hidden."""
    splitter = window.splitter
    views = {"time": window.time_plot, "phase": window.phase_area}
    splitter.setOrientation(workspace.central_orientation)
    for index, key in enumerate(workspace.central):
        splitter.insertWidget(index, views[key])
    for key, view in views.items():
        view.setVisible(key in workspace.central)
    total = 10_000
    sizes = dict(zip(workspace.central, _sizes(total, workspace.central_shares), strict=True))
    order = sorted(views, key=lambda key: splitter.indexOf(views[key]))
    splitter.setSizes([sizes.get(key, 0) for key in order])

