"""Plain keys that a focused spin box cannot type reach the window's shortcuts.

A spin box claims every printable key before shortcuts see it (it accepts
the ``ShortcutOverride`` event), though a space or a bracket can never be
part of a number: with the focus in a parameter's box, Space (play/pause),
``[`` and ``]`` (slower, faster) would do nothing. ``ShortcutKeys`` follows
the application's focus and, while one of the window's spin boxes has it,
refuses that claim for such keys, so the window's shortcut runs. Text fields
(the force laws, a dialog's name field) are left alone: there a space types
a space. One object per window, filtering only the focused spin box, so
panels built later need nothing and no other event passes through Python.
"""

from __future__ import annotations

from PySide6.QtCore import QEvent, QObject, Qt
from PySide6.QtGui import QKeyEvent
from PySide6.QtWidgets import QAbstractSpinBox, QApplication, QWidget

__all__ = ["ShortcutKeys", "types_into_number"]

#: Characters a number in a spin box may hold (its digits, sign, decimal point and exponent).
NUMBER_CHARACTERS = frozenset("0123456789+-.,eE")
_HELD = Qt.KeyboardModifier.ControlModifier | Qt.KeyboardModifier.AltModifier | Qt.KeyboardModifier.MetaModifier


def types_into_number(event: QKeyEvent) -> bool:
    """Whether a key press could type into a number: modified keys and keys without text count as editing."""
    if event.modifiers() & _HELD:
        return True
    text = event.text()
    return not (len(text) == 1 and text.isprintable() and text not in NUMBER_CHARACTERS and not text.isalpha())


def _inside(window: QWidget, widget: QWidget) -> bool:
    """Whether ``widget`` is one of ``window``'s, also in a floating dock (which is a window of its own)."""
    parent = widget.parentWidget()
    while parent is not None:
        if parent is window:
            return True
        parent = parent.parentWidget()
    return False


class ShortcutKeys(QObject):
    """Lets keys no number holds reach ``window``'s shortcuts from whichever of its spin boxes has the focus."""

    def __init__(self, window: QWidget) -> None:
        super().__init__(window)
        self._window = window
        self._watched: QAbstractSpinBox | None = None
        app = QApplication.instance()
        app.focusChanged.connect(self._focus_changed)
        self._focus_changed(None, app.focusWidget())

    def _focus_changed(self, _old: QWidget | None, new: QWidget | None) -> None:
        if self._watched is not None:
            self._watched.removeEventFilter(self)
            self._watched.destroyed.disconnect(self._forget)
            self._watched = None
        box = new if isinstance(new, QAbstractSpinBox) else None
        if box is not None and _inside(self._window, box):
            box.installEventFilter(self)
            box.destroyed.connect(self._forget)
            self._watched = box

    def _forget(self, *_args) -> None:
        self._watched = None

    def eventFilter(self, obj: QObject, event: QEvent) -> bool:
        if event.type() == QEvent.Type.ShortcutOverride and not types_into_number(event):
            event.ignore()  # not the box's: the key goes to the shortcuts (or, with none, to the box)
            return True
        return False
