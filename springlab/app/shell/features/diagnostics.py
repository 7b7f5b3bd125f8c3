"""Help ▸ Diagnostics…: opens (or raises) the window's diagnostics dialog."""

from __future__ import annotations

from typing import TYPE_CHECKING

from PySide6.QtGui import QGuiApplication

if TYPE_CHECKING:
    from springlab.app.shell.diagnostics import DiagnosticsDialog

__all__ = ["install", "show_diagnostics"]

#: Platform plugins without a window stack: raise_() there only prints a Qt warning.
_NO_WINDOW_STACK = ("offscreen", "minimal")


def show_diagnostics(window) -> DiagnosticsDialog:
    """Show the window's one diagnostics dialog, refreshed, without blocking the window."""
    dialog = getattr(window, "diagnostics_dialog", None)
    if dialog is None:
        from springlab.app.shell.diagnostics import DiagnosticsDialog  # imported when first asked for, not at start-up

        dialog = DiagnosticsDialog(window)
        window.diagnostics_dialog = dialog
    else:
        dialog.refresh()
    dialog.show()
    if QGuiApplication.platformName() not in _NO_WINDOW_STACK:
        dialog.raise_()
    dialog.activateWindow()
    return dialog


def install(window) -> None:
    """Add Help ▸ Diagnostics… to ``window``."""
    window.diagnostics_dialog = None
    action = window.make_action("&Diagnostics…", lambda: show_diagnostics(window), None,
                                "Versions of Python, Qt and the libraries, to copy into a bug report",
                                "action_diagnostics")
    window.menus["help"].addAction(action)
