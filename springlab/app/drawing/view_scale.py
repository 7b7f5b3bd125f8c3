"""Tell a view's curves when its scale changes, once per redraw however often the redraw moves it.

A curve thinned to the screen (``ScreenCurve``, ``CurveBundle``) must be
thinned again when its view zooms or resizes. A redraw fits the plot's range
to the new run first and gives the curves their new samples after: each range
change would thin every curve's old samples at the new scale, a moment before
they are replaced. While a view's watch is held (``with watch:``), its
changes are noted, and its curves are told once when the hold ends; those
that got new samples at the new scale by then have nothing to do.
"""

from __future__ import annotations

import weakref
from collections.abc import Callable

import pyqtgraph as pg

__all__ = ["ScaleWatch", "scale_watch", "same_scale"]

_WATCHES: weakref.WeakKeyDictionary = weakref.WeakKeyDictionary()


class ScaleWatch:
    """Calls its listeners when the view's range or size changes; held (``with watch:``), once after the hold."""

    def __init__(self, view: pg.ViewBox) -> None:
        self._listeners: list[weakref.WeakMethod] = []  # a curve removed from the plot is not kept alive
        self._holds = 0
        self._pending = False
        view.sigRangeChanged.connect(self._changed)
        view.sigResized.connect(self._changed)

    def connect(self, listener: Callable[[], None]) -> None:
        """Call the bound method ``listener`` (of a curve) on every change."""
        self._listeners.append(weakref.WeakMethod(listener))

    def _changed(self, *_args) -> None:
        if self._holds:
            self._pending = True
            return
        for ref in tuple(self._listeners):
            listener = ref()
            if listener is not None:
                listener()
        self._listeners = [ref for ref in self._listeners if ref() is not None]  # one connected meanwhile stays

    def __enter__(self) -> ScaleWatch:
        """Hold: within the block, changes are noted; after it the listeners hear of them once."""
        self._holds += 1
        return self

    def __exit__(self, *_exc) -> None:
        self._holds -= 1
        if not self._holds and self._pending:
            self._pending = False
            self._changed()


def scale_watch(view: pg.ViewBox) -> ScaleWatch:
    """The one ``ScaleWatch`` of ``view``."""
    watch = _WATCHES.get(view)
    if watch is None:
        watch = _WATCHES[view] = ScaleWatch(view)
    return watch


def same_scale(a: tuple[float, float], b: tuple[float, float] | None) -> bool:
    """Whether two pixel sizes are one scale: a pan recomputes the pixel size with a rounding error."""
    return b is not None and all(abs(p - q) <= 1e-9 * abs(q) for p, q in zip(a, b, strict=True))
