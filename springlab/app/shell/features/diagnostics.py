"""Help ▸ Diagnostics…: opens (or raises) the window's diagnostics dialog."""

from __future__ import annotations

from typing import TYPE_CHECKING

from PySide6.QtGui import QGuiApplication

from springlab.app.shell.declared import Action
from springlab.app.views.dialog_lifetime import DialogSlot

if TYPE_CHECKING:
    from springlab.app.shell.diagnostics import DiagnosticsDialog

__all__ = ["ACTIONS", "Diagnostics", "install", "show_diagnostics"]

#: Platform plugins without a window stack: raise_() there only prints a Qt warning.
_NO_WINDOW_STACK = ("offscreen", "minimal")


class Diagnostics:
    """The window's one diagnostics dialog, made when asked for and deleted when closed (``DialogSlot``)."""

    def __init__(self, window) -> None:
        self.window = window
        self._slot = DialogSlot(self._make)

    @property
    def dialog(self) -> DiagnosticsDialog | None:
        """The dialog while it is open."""
        return self._slot.dialog

    def _make(self) -> DiagnosticsDialog:
        from springlab.app.shell.diagnostics import DiagnosticsDialog  # imported when first asked for

        return DiagnosticsDialog(self.window)

    def show(self) -> DiagnosticsDialog:
        """Show the dialog, refreshed, without blocking the window."""
        dialog, made = self._slot.show()
        if not made:
            dialog.refresh()
        if QGuiApplication.platformName() not in _NO_WINDOW_STACK:
            dialog.raise_()
        dialog.activateWindow()
        return dialog


def show_diagnostics(diagnostics: Diagnostics) -> DiagnosticsDialog:
    """Show the window's one diagnostics dialog (Help ▸ Diagnostics…)."""
    return diagnostics.show()


ACTIONS = (Action("diagnostics", "&Diagnostics…", show_diagnostics, "help",
                  tip="Versions of Python, Qt and the libraries, to copy into a bug report"),)


def install(parent) -> Diagnostics:
    return Diagnostics(parent)
