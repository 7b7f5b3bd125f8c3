"""The started app's hidden panels, built ahead of need: one per turn of a timer, once the first curves are drawn.

A panel behind a tab or in a hidden dock is built when it is first shown
(``LazyPanel``). A workspace that shows several at once (Chaos shows four)
would build them all in one event, holding the GUI thread for a quarter of a
second on a two-core machine, and would swap placeholders for panels while
it is first shown. The started app (``MainWindow(paint_first=True)``) builds
them ahead instead, after its first curves: one panel every ``INTERVAL_MS``
(each build takes a few tens of milliseconds), so input and paints are
handled between two builds and a workspace's first show only re-docks
finished panels. A turn that comes late followed other work (a preset, a
workspace): the build waits another interval rather than add to it. The
workspaces' panels come first, in the workspaces' order. A panel asked for
or shown before its turn is built then, as always.
"""

from __future__ import annotations

import time
from collections.abc import Iterable, Mapping

from PySide6.QtCore import QObject, QTimer

from springlab.app.shell.lazy_panel import LazyPanel
from springlab.app.shell.workspaces import WORKSPACES

__all__ = ["PanelsAhead", "INTERVAL_MS", "build_order"]

#: Milliseconds between two builds: the event loop handles what came meanwhile (a click, a paint) in between.
INTERVAL_MS = 40
#: A turn this many milliseconds late came after other work: its build waits, up to ``MOST_WAITS`` times in a row
#: (a machine that is busy for good still gets its panels built).
LATE_MS = 25
MOST_WAITS = 5


def build_order(names: list[str]) -> list[str]:
    """``names`` with the workspaces' docks first (in the order the workspaces show them), then the others."""
    shown = [key for workspace in WORKSPACES
             for key in (*workspace.right, *workspace.right_tabs, *workspace.bottom, *workspace.left)]
    first = [key for key in dict.fromkeys(shown) if key in names]
    return first + [name for name in names if name not in first]


class PanelsAhead(QObject):
    """A window's queue of panels to build ahead: each one not built yet, one per timer turn, in ``build_order``.

    The timer is started again only after a build has returned, so two builds never run in one event-loop pass.
    """

    def __init__(self, parent: QObject, panels: Mapping[str, LazyPanel], interval_ms: int = INTERVAL_MS) -> None:
        super().__init__(parent)
        self._panels = panels
        self._queue: list[LazyPanel] = []
        self._timer = QTimer(self)
        self._timer.setSingleShot(True)
        self._timer.setInterval(interval_ms)
        self._timer.timeout.connect(self._build_next)
        self._due = 0.0  # when the timer's turn is due [time.monotonic() s]
        self._waits = 0

    @property
    def done(self) -> bool:
        """True once every panel queued is built."""
        return not any(not lazy.is_built for lazy in self._queue)

    def build(self, names: Iterable[str] | None = None) -> None:
        """Queue the panels ``names`` (all the window's when None), to be built one per turn from the next turn."""
        names = list(self._panels) if names is None else [name for name in names if name in self._panels]
        for name in build_order(names):
            if self._panels[name] not in self._queue:
                self._queue.append(self._panels[name])
        if self._queue and not self._timer.isActive():
            self._start_timer()

    def _start_timer(self) -> None:
        self._due = time.monotonic() + self._timer.interval() / 1000
        self._timer.start()

    def _build_next(self) -> None:
        if time.monotonic() - self._due > LATE_MS / 1000 and self._waits < MOST_WAITS:
            self._waits += 1
            self._start_timer()
            return
        self._waits = 0
        while self._queue:
            lazy = self._queue.pop(0)
            if not lazy.is_built:
                lazy.get()
                break
        if self._queue:
            self._start_timer()  # counted from the end of this build
