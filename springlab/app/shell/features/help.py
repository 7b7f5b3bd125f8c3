"""Help ▸ Guide (F1), before About, with the workspaces' layouts read from their definitions; the window's icon."""

from __future__ import annotations

import html

from PySide6.QtGui import QKeySequence

from springlab.app.drawing.icon import app_icon
from springlab.app.shell.declared import Action

__all__ = ["ACTIONS", "install"]


def _show_guide(parent) -> None:
    from springlab.app.shell.workspace_guide import workspace_rows
    from springlab.app.views.help_dialogs import show_guide  # imported when the guide is first opened

    show_guide(parent, workspace_rows(parent, mark=lambda name: f"<b>{html.escape(name)}</b>"))


ACTIONS = (Action("guide", "SpringLab &guide", _show_guide, "help",
                  QKeySequence.StandardKey.HelpContents,
                  "What each control does, how to seed trajectories, and the shortcuts", before=("about",)),)


def install(parent) -> None:
    parent.setWindowIcon(app_icon())
