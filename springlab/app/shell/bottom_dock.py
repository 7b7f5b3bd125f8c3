"""A bottom dock for a declared panel: tabbed with the other bottom docks, the first in front.

The bottom area takes the bottom-left corner's width from the left column, so
the classroom's animation and energy sit under the plots; each dock's toggle
is listed in View (before the side panels' toggles) and in the panel's own
menu, if it names one.
"""

from __future__ import annotations

from collections.abc import Callable

from PySide6.QtCore import Qt
from PySide6.QtWidgets import QDockWidget, QWidget

from springlab.app.shell.declared import Panel, inject
from springlab.app.shell.dock_toggles import dock_toggle

__all__ = ["add_bottom_dock"]

_FEATURES = (QDockWidget.DockWidgetFeature.DockWidgetMovable | QDockWidget.DockWidgetFeature.DockWidgetFloatable
             | QDockWidget.DockWidgetFeature.DockWidgetClosable)


def add_bottom_dock(window, panel: Panel, build_on_show: Callable[[QDockWidget, Callable[[], QWidget]], object]
                    ) -> QDockWidget:
    """Dock the declared ``panel`` at the bottom, tabbed behind the bottom docks before it.

    Its panel is built by ``panel.build`` with what its parameters name
    (``window.providers()``), when the dock is first shown or first asked for.
    """
    dock = QDockWidget(panel.title, window)
    dock.setObjectName(f"{panel.name}_dock")
    dock.setFeatures(_FEATURES)
    build_on_show(dock, lambda: inject(panel.build, window.providers()))
    window.setCorner(Qt.Corner.BottomLeftCorner, Qt.DockWidgetArea.LeftDockWidgetArea)
    window.addDockWidget(Qt.DockWidgetArea.BottomDockWidgetArea, dock)
    others = sorted((d for d in window.findChildren(QDockWidget) if d is not dock and d.property("bottom_dock")),
                    key=lambda d: d.property("bottom_dock"))
    if others:
        window.tabifyDockWidget(others[-1], dock)
        others[0].raise_()  # the first bottom panel stays in front
    dock.setProperty("bottom_dock", len(others) + 1)  # its place among the bottom docks
    toggle = dock_toggle(window.state, dock, panel.name)
    toggle.setObjectName(f"action_{panel.toggle}")
    if panel.action_text:
        toggle.setText(panel.action_text)
    if panel.shortcut:
        toggle.setShortcut(panel.shortcut)
    if panel.tip:
        toggle.setToolTip(panel.tip)
    view = window.menus["view"]
    if not others:
        view.insertSeparator(window.panels_separator)
    view.insertAction(window.panels_separator, toggle)
    if panel.menu is not None:
        window.menus[panel.menu].addAction(toggle)
    return dock
