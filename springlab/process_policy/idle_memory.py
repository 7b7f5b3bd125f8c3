"""Give memory the window freed back to the system once it is idle: the ``springlab`` command's policy.

A redraw of a long run allocates and frees arrays of megabytes. glibc's
malloc keeps much of what is freed for reuse, so the resident size of a
session left running all lesson creeps up although nothing leaks.
``IdleTrimmer`` calls ``malloc_trim`` a few seconds after the last redraw,
never during a burst, in a thread of its own: on a heap of a few hundred MB
the call takes up to a couple of hundred ms, and ctypes lets the GUI thread
run meanwhile.

Before trimming it lets the plots' items drop the drawing buffers they keep
at the largest size they ever drew (``drawing.item_buffers``), and empties
Qt's pixmap cache (the style's pre-drawn controls at every size the
presentation zoom asked for, up to 10 MiB): those pixmaps are redrawn when
next needed, in microseconds. While the animation plays, the plots' items
live in that cache (its limit raised): then it is left alone.

Trimming the heap and emptying Qt's cache act on the whole process, so only
the ``springlab`` command installs this (``release_when_idle``); a window
built in a notebook or another program leaves that program's memory to it.
``malloc_trim`` returns the free pages of every heap but a worker thread's
free top; the command keeps every thread in the main heap
(``malloc_arenas``). Elsewhere than glibc the heap is not trimmed.
"""

from __future__ import annotations

import ctypes
import ctypes.util
import functools
import sys
import threading
from collections.abc import Callable, Iterable

from PySide6.QtCore import QObject, QTimer
from PySide6.QtGui import QPixmapCache
from PySide6.QtWidgets import QGraphicsView, QWidget

from springlab.app.drawing.item_buffers import release_item_buffers

__all__ = ["IdleTrimmer", "release_free_memory", "release_when_idle", "IDLE_MS"]

#: Quiet time after the last redraw before freed memory is returned.
IDLE_MS = 3000
#: Qt's own limit of its pixmap cache [KiB]; a larger one means the animation's playback holds items there.
PIXMAP_CACHE_DEFAULT_KB = 10240


@functools.cache
def _glibc():
    if not sys.platform.startswith("linux"):
        return None
    try:
        libc = ctypes.CDLL(ctypes.util.find_library("c") or "libc.so.6")
        libc.malloc_trim.argtypes = [ctypes.c_size_t]
        libc.malloc_trim.restype = ctypes.c_int
    except (OSError, AttributeError):  # not glibc (e.g. musl)
        return None
    return libc


def _malloc_trim():
    libc = _glibc()
    return None if libc is None else libc.malloc_trim


def release_free_memory() -> bool:
    """Return the heap's free pages to the system; True if that was possible here."""
    trim = _malloc_trim()
    if trim is None:
        return False
    trim(0)
    return True


class IdleTrimmer(QObject):
    """``poke()`` on every redraw; memory is released once none came for ``IDLE_MS``."""

    def __init__(self, parent: QObject | None = None, idle_ms: int = IDLE_MS,
                 views: Callable[[], Iterable[QGraphicsView]] | None = None) -> None:
        super().__init__(parent)
        self.releases = 0
        #: The graphics views whose items' drawing buffers are shrunk at each release.
        self._views = views
        self._worker: threading.Thread | None = None
        self._timer = QTimer(self)
        self._timer.setSingleShot(True)
        self._timer.setInterval(idle_ms)
        self._timer.timeout.connect(self._release)

    @property
    def remaining_ms(self) -> int:
        """How long until the release, if one is due (-1 when none is)."""
        return self._timer.remainingTime() if self._timer.isActive() else -1

    def set_idle_ms(self, idle_ms: int) -> None:
        self._timer.setInterval(idle_ms)

    def stop(self) -> None:
        """Cancel a release that is due (one running finishes)."""
        self._timer.stop()

    def poke(self, *_args) -> None:
        self._timer.start()  # restarts: a burst of redraws postpones it

    def _release(self) -> None:
        if self._worker is not None and self._worker.is_alive():
            return  # the last release is still running
        if QPixmapCache.cacheLimit() <= PIXMAP_CACHE_DEFAULT_KB:  # not while playback caches the plots there
            QPixmapCache.clear()
        if self._views is not None:
            release_item_buffers(self._views())
        self._worker = threading.Thread(target=self._run, name="springlab-memory", daemon=True)
        self._worker.start()

    def _run(self) -> None:
        if release_free_memory():
            self.releases += 1  # read by the GUI thread (tests, the soak) only


def release_when_idle(window: QWidget) -> IdleTrimmer:
    """The command line's policy: ``window``'s freed memory goes back to the system a while after each redraw.

    ``window`` is the main window: its ``redrawn`` signal starts the wait, and so
    does its engine's ``quiet`` (a job cancelled after the last redraw frees its
    arrays when it reaches its checkpoint, later); its graphics views are those
    whose items' buffers are shrunk.
    """
    trimmer = IdleTrimmer(window, views=lambda: window.findChildren(QGraphicsView))
    window.redrawn.connect(trimmer.poke)
    window.engine.quiet.connect(trimmer.poke)
    return trimmer
