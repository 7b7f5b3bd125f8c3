"""Give memory the window freed back to the system once it is idle.

A redraw of a long run allocates and frees arrays of megabytes. glibc's
malloc keeps much of what is freed for reuse (it raises its mmap threshold
after the first large free, so later large arrays come from the heap, and
worker threads get heaps of their own), so the resident size of a session
left running all lesson creeps up although nothing leaks: the GUI soak saw
about 40 MB of its growth go away with one ``malloc_trim``. ``IdleTrimmer``
calls it a few seconds after the last redraw, never during a burst, in a
thread of its own: on a heap of a few hundred MB the call takes up to a
couple of hundred ms, and ctypes lets the GUI thread run meanwhile.

Before trimming it lets the plots' items drop the drawing buffers they keep
at the largest size they ever drew (``drawing.item_buffers``), and empties
Qt's pixmap cache (the style's pre-drawn controls at every size the
presentation zoom asked for, up to 10 MiB):
those pixmaps are redrawn when next needed, in microseconds. While the
animation plays, the plots' items live in that cache (its limit raised):
then it is left alone.

Trimming cannot return a page that still holds one small live object, so
``tune_allocator`` also stops the fragmentation at its source, once at
start: a fixed mmap threshold gives every array of ``MMAP_THRESHOLD`` or more
pages of its own, unmapped the moment it is freed, and ``ARENA_MAX`` heaps
serve all threads. In the 5,000-action soak with no new law typed, that
halved the growth after warm-up (+60 MB to +29 MB) and cut the peak (571 MB
to 408 MB); with 40 new laws, 128 KiB and 1 MiB gave the same growth. With force
laws compiled to small native functions (no per-law numba modules), a 3,000-action
soak still grew +34.2 MB untuned against +3.5 MB tuned (peaks 425 and 363 MB), so the
tuning stays. Variables
``MALLOC_MMAP_THRESHOLD_`` or ``MALLOC_ARENA_MAX`` set by the user win.
Elsewhere than glibc all of this does nothing.
"""

from __future__ import annotations

import ctypes
import ctypes.util
import functools
import os
import sys
import threading
from collections.abc import Callable, Iterable

from PySide6.QtCore import QObject, QTimer
from PySide6.QtGui import QPixmapCache
from PySide6.QtWidgets import QGraphicsView

from springlab.app.drawing.item_buffers import release_item_buffers

__all__ = ["IdleTrimmer", "release_free_memory", "tune_allocator", "IDLE_MS", "MMAP_THRESHOLD", "ARENA_MAX"]

#: Quiet time after the last redraw before freed memory is returned.
IDLE_MS = 3000
#: Qt's own limit of its pixmap cache [KiB]; a larger one means the animation's playback holds items there.
PIXMAP_CACHE_DEFAULT_KB = 10240


#: Allocations of at least this many bytes get pages of their own. glibc starts at 128 KiB; that
#: gave the same soak figures but cost 20 seeds ~2 ms a redraw in fresh pages (bench_gui.py).
MMAP_THRESHOLD = 1024 * 1024
#: Most malloc heaps (arenas) for all threads together.
ARENA_MAX = 2
_M_MMAP_THRESHOLD = -3  # mallopt parameters, from glibc's malloc.h
_M_ARENA_MAX = -8


@functools.cache
def _glibc():
    if not sys.platform.startswith("linux"):
        return None
    try:
        libc = ctypes.CDLL(ctypes.util.find_library("c") or "libc.so.6")
        libc.malloc_trim.argtypes = [ctypes.c_size_t]
        libc.malloc_trim.restype = ctypes.c_int
        libc.mallopt.argtypes = [ctypes.c_int, ctypes.c_int]
        libc.mallopt.restype = ctypes.c_int
    except (OSError, AttributeError):  # not glibc (e.g. musl)
        return None
    return libc


def _malloc_trim():
    libc = _glibc()
    return None if libc is None else libc.malloc_trim


def tune_allocator() -> dict[str, int]:
    """Fix glibc's mmap threshold and cap its arenas (see the module docstring); returns what was set."""
    libc = _glibc()
    if libc is None:
        return {}
    chosen = {}
    for variable, parameter, value in (("MALLOC_MMAP_THRESHOLD_", _M_MMAP_THRESHOLD, MMAP_THRESHOLD),
                                       ("MALLOC_ARENA_MAX", _M_ARENA_MAX, ARENA_MAX)):
        if variable not in os.environ and libc.mallopt(parameter, value) == 1:
            chosen[variable] = value
    return chosen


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
