"""A dock whose panel is built the first time it is needed.

Panels of docks that start hidden or tabbed behind another (energy, scheme
comparison, resonance, Poincaré) are plots with legends and controls that
cost start-up time for something a user may never open. ``LazyPanel`` gives
such a dock an empty placeholder and builds the real panel when the dock is
first shown, or earlier when code asks for it (``get``), so callers always
receive the finished panel. ``after_next_paint`` runs such work once a
window has painted, so that it never delays a frame.
"""

from __future__ import annotations

from collections.abc import Callable

from PySide6.QtCore import QEvent, QObject, QTimer, Signal
from PySide6.QtWidgets import QDockWidget, QWidget

__all__ = ["LazyPanel", "after_next_paint"]


class _AfterNextPaint(QObject):
    def __init__(self, widget: QWidget, then: Callable[[], None]) -> None:
        super().__init__(widget)
        self._then = then
        widget.installEventFilter(self)

    def eventFilter(self, obj: QObject, event: QEvent) -> bool:
        if event.type() == QEvent.Type.Paint:
            obj.removeEventFilter(self)
            QTimer.singleShot(0, self, self._then)  # once the whole window is painted and on screen
        return False


def after_next_paint(widget: QWidget, then: Callable[[], None]) -> None:
    """Call ``then`` on an event-loop turn after ``widget`` next paints (it never runs if it never paints)."""
    _AfterNextPaint(widget, then)


class LazyPanel(QObject):
    """Builds ``dock``'s panel with ``build()`` on the dock's first show or the first ``get()``."""

    #: Emitted once with the panel, right after it was built and put in the dock.
    built = Signal(object)

    def __init__(self, dock: QDockWidget, build: Callable[[], QWidget]) -> None:
        super().__init__(dock)
        self._dock = dock
        self._build = build
        self._building = False
        self._panel: QWidget | None = None
        placeholder = QWidget()
        placeholder.setObjectName(f"{dock.objectName()}_placeholder")
        dock.setWidget(placeholder)
        dock.visibilityChanged.connect(self._visibility_changed)

    @property
    def is_built(self) -> bool:
        return self._panel is not None

    def get(self) -> QWidget:
        """The panel, built now if this is the first time it is needed."""
        if self._panel is None:
            if self._building:  # the panel's own construction asked for it: a bug, not a recursion
                raise RuntimeError(f"{self._dock.objectName()}: the panel was asked for while being built")
            self._building = True
            try:
                panel = self._build()
            finally:
                self._building = False
            placeholder = self._dock.widget()
            self._dock.setWidget(panel)
            if placeholder is not None and placeholder is not panel:
                placeholder.deleteLater()
            self._panel = panel
            self.built.emit(panel)
        return self._panel

    def _visibility_changed(self, shown: bool) -> None:
        if shown and self._panel is None and not self._building:
            self.get()
