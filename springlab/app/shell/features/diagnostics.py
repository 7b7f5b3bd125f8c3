"""Help ▸ Diagnostics…: opens (or raises) the window's diagnostics dialog."""

from __future__ import annotations

from typing import TYPE_CHECKING

from PySide6.QtGui import QGuiApplication

from springlab.app.shell.declared import Action

if TYPE_CHECKING:
    from springlab.app.shell.diagnostics import DiagnosticsDialog

__all__ = ["ACTIONS", "Diagnostics", "install", "show_diagnostics"]

#: Platform plugins without a window stack: raise_() there only prints a Qt warning.
_NO_WINDOW_STACK = ("offscreen", "minimal")


class Diagnostics:
    """The window's one diagnostics dialog, made when first asked for."""

    def __init__(self, window) -> None:
        self.window = window
        self.dialog: DiagnosticsDialog | None = None

    def show(self) -> DiagnosticsDialog:
        """Show the dialog, refreshed, without blocking the window."""
        if self.dialog is None:
            from springlab.app.shell.diagnostics import DiagnosticsDialog  # imported when first asked for

            self.dialog = DiagnosticsDialog(self.window)
        else:
            self.dialog.refresh()
        self.dialog.show()
        if QGuiApplication.platformName() not in _NO_WINDOW_STACK:
            self.dialog.raise_()
        self.dialog.activateWindow()
        return self.dialog


def show_diagnostics(diagnostics: Diagnostics) -> DiagnosticsDialog:
    """Show the window's one diagnostics dialog (Help ▸ Diagnostics…)."""
    return diagnostics.show()


ACTIONS = (Action("diagnostics", "&Diagnostics…", show_diagnostics, "help",
                  tip="Versions of Python, Qt and the libraries, to copy into a bug report"),)


def install(parent) -> Diagnostics:
    return Diagnostics(parent)
