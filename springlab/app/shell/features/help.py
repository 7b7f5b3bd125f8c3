"""Help ▸ Guide (F1) and a richer About box; the window's icon."""

from __future__ import annotations

import warnings

from PySide6.QtGui import QKeySequence

from springlab.app.drawing.icon import app_icon

__all__ = ["install"]


def _dialogs():
    """``springlab.app.views.help_dialogs``, imported when the guide or About is first opened."""
    from springlab.app.views import help_dialogs

    return help_dialogs


def install(window) -> None:
    """Set the window icon, put the guide first in Help, and make About show the versions."""
    window.setWindowIcon(app_icon())
    help_menu = window.menus["help"]
    guide = window.make_action("SpringLab &guide", lambda: _dialogs().show_guide(window),
                               QKeySequence.StandardKey.HelpContents,
                               "What each control does, how to seed trajectories, and the shortcuts",
                               "action_guide")
    existing = help_menu.actions()
    help_menu.insertAction(existing[0] if existing else None, guide)
    for action in existing:
        if "About" in action.text():
            # The core's About shows the version only; this one adds the libraries' versions and the icon.
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", RuntimeWarning)
                try:
                    action.triggered.disconnect(window.show_about)
                except (RuntimeError, TypeError):
                    continue
            action.triggered.connect(lambda _=False: _dialogs().show_about(window))
            action.setObjectName(action.objectName() or "action_about")
