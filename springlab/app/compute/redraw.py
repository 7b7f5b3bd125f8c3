"""Coalesce bursts of change requests so the window never queues behind itself.

The first request draws at once. Requests that arrive while a frame is being
drawn, or before the event loop has caught up, only mark the view dirty; one
zero-delay timer then draws the newest state. Stale states are never drawn.

A scheduler can also be held (``hold``): requests then only mark the view
dirty until ``release``, which draws the newest state once. The window holds
its first draw until it has painted, so it appears before the first simulation.
"""

from __future__ import annotations

from collections.abc import Callable

from PySide6.QtCore import QObject, QTimer

__all__ = ["RedrawScheduler"]


class RedrawScheduler(QObject):
    """Calls ``draw`` for the latest state: immediately when idle, else once per event-loop turn."""

    def __init__(self, draw: Callable[[], None], parent: QObject | None = None) -> None:
        super().__init__(parent)
        self._draw = draw
        self._dirty = False
        self._drawing = False
        self._held = False
        self.frames = 0
        self._timer = QTimer(self)
        self._timer.setSingleShot(True)
        self._timer.setInterval(0)
        self._timer.timeout.connect(self._flush)

    @property
    def pending(self) -> bool:
        return self._dirty or self._timer.isActive()

    @property
    def held(self) -> bool:
        return self._held

    def request(self) -> None:
        if self._held:
            self._dirty = True
            return
        if self._drawing or self._timer.isActive():
            self._dirty = True
            if not self._timer.isActive():
                self._timer.start()
            return
        self._run()

    def hold(self) -> None:
        """Draw nothing until ``release``: requests meanwhile are remembered as one."""
        self._held = True

    def release(self) -> None:
        """End a hold (if any) and draw the newest state now if a draw is owed."""
        self._held = False
        if self._dirty and not self._drawing:
            self._run()

    def _flush(self) -> None:
        if self._dirty and not self._held:
            self._run()

    def _run(self) -> None:
        self._dirty = False
        self._drawing = True
        try:
            self._draw()
            self.frames += 1
        finally:
            self._drawing = False
            # Hold the next frame until the event loop has delivered what
            # queued up during this one; then draw only the newest state.
            self._timer.start()
