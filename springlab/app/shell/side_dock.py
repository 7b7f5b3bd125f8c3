"""A right-hand dock for an analysis panel, hidden until asked for from View.

Opening one never resizes the window: the dock takes its width from the
plots beside it, joins the tab group of the docks already shown on the right
(so a crowded column is never split into strips too small to read), and comes
to its front.
"""

from __future__ import annotations

from collections.abc import Callable

from PySide6.QtCore import Qt
from PySide6.QtWidgets import QDockWidget, QLabel, QWidget

from springlab.app.drawing.plot_style import apply_font_size
from springlab.app.shell.declared import Panel, inject
from springlab.app.shell.dock_toggles import dock_toggle

__all__ = ["add_side_dock", "DOCK_WIDTH"]

#: Width a right-hand dock gets when it opens, so its plot is readable [px at zoom 1] ...
DOCK_WIDTH = 460
#: ... or this fraction of the window, when that is more.
DOCK_SHARE = 0.4
#: Smallest side of a side panel's plot [px at zoom 1]; it grows with the presentation zoom.
MIN_PLOT_SIDE = 160
#: A status line is at least this many average characters wide, so it never wraps word by word.
STATUS_CHARS = 16


def add_side_dock(window, panel: Panel, build_on_show: Callable[[QDockWidget, Callable[[], QWidget]], object]
                  ) -> QDockWidget:
    """Dock the declared ``panel`` on the right (tabbed with other side docks), hidden, with a View toggle.

    The dock starts hidden, so the panel is built only when the dock is first
    shown or first asked for (``build_on_show`` makes that link). From then on
    it follows the window's theme and zoom and stops its background work when
    the window closes.
    """
    dock = QDockWidget(panel.title, window)
    dock.setObjectName(f"{panel.name}_dock")
    lazy = build_on_show(dock, lambda: inject(panel.build, window.providers()))
    lazy.built.connect(lambda built: _follow_window(window, built))
    window.addDockWidget(Qt.DockWidgetArea.RightDockWidgetArea, dock)
    others = [d for d in window.findChildren(QDockWidget) if d is not dock and d.property("side_dock")]
    if others:
        window.tabifyDockWidget(others[-1], dock)
    dock.setProperty("side_dock", True)
    dock.hide()  # the default window stays uncluttered
    action = dock_toggle(window.state, dock, panel.name)
    action.setText(panel.action_text)
    action.setShortcut(panel.shortcut)
    action.setObjectName(f"action_{panel.name}")
    action.setToolTip(panel.tip)
    window.menus["view"].addAction(action)
    action.triggered.connect(lambda shown: _opened(window, dock) if shown else None)
    return dock


def _join_shown_group(window, dock: QDockWidget) -> None:
    """Tab ``dock`` with the docks shown in its area, unless it is tabbed with one of them already.

    Reopened where it last was, it would split the area's column with the
    docks shown there: with a workspace's full column (Chaos' four tabs) each
    part is then too short for its plot, and the column's tabs are cut.
    """
    area = window.dockWidgetArea(dock)
    shown = [other for other in window.findChildren(QDockWidget)
             if other is not dock and not other.isHidden() and not other.isFloating()
             and window.dockWidgetArea(other) == area]
    if not shown or set(window.tabifiedDockWidgets(dock)) & set(shown):
        return
    in_front = [other for other in shown if not other.visibleRegion().isEmpty()]
    window.tabifyDockWidget((in_front or shown)[0], dock)


def _follow_window(window, panel) -> None:
    """From its build on (with the theme and zoom of that moment), the panel follows the window."""
    window.theme_changed.connect(panel.set_theme)
    window.closing.connect(panel.shutdown)
    zoomed = getattr(window, "zoomed", None)
    if zoomed is not None:
        zoomed.connect(lambda zoom: follow_zoom(panel, window.font().pointSizeF(), zoom))
    follow_zoom(panel, window.font().pointSizeF(), getattr(window, "zoom", 1.0))


def follow_zoom(panel: QWidget, point_size: float, zoom: float) -> None:
    """The panel's plot axes in the window's font size, its plot and status line no smaller than they read."""
    plot = getattr(panel, "plot", None)
    if plot is not None:
        apply_font_size(plot, point_size)
        side = MIN_PLOT_SIDE * zoom
        # A plot stacked over another in the same widget (resonance's lag) gets its own least height.
        plot.setMinimumSize(round(side), round(side / getattr(panel, "main_plot_share", 1.0)))
    status = getattr(panel, "status", None)
    if isinstance(status, QLabel):
        status.setMinimumWidth(status.fontMetrics().averageCharWidth() * STATUS_CHARS)
    zoomed = getattr(panel, "after_zoom", None)  # plots of its own that follow the main plot's fonts
    if callable(zoomed):
        zoomed()


def _opened(window, dock: QDockWidget) -> None:
    """A dock opened from View: tabbed with the docks shown beside it, in front of them, and wide enough to read.

    Its width comes from the plots beside it (``resizeDocks``); the window keeps its size.
    """
    if not dock.isFloating():
        _join_shown_group(window, dock)
    dock.raise_()
    if dock.isFloating():
        return
    width = max(round(DOCK_WIDTH * getattr(window, "zoom", 1.0)), round(DOCK_SHARE * window.width()))
    width = min(width, round(0.5 * window.width()))
    if dock.width() < width:
        window.resizeDocks([dock], [width], Qt.Orientation.Horizontal)
