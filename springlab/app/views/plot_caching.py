"""Pixmap caching of the plots' items while playing, so a frame blits them instead of stroking them again."""

from __future__ import annotations

import math

from PySide6.QtGui import QPixmapCache
from PySide6.QtWidgets import QGraphicsItem, QWidget

__all__ = ["cache_plot_items", "CACHE_CEILING_KB"]

#: Most memory the plots' pixmap caches may take while playing [KiB].
CACHE_CEILING_KB = 256 * 1024
_default_cache_limit: int | None = None


def cache_plot_items(plots, on: bool, keep: set) -> None:
    """Cache (or stop caching) the drawn items of ``plots`` as pixmaps, all but ``keep``.

    While playing only the cursors move; with the curves and the field cached
    a frame blits a few pixels of each instead of stroking every segment again
    (about half the frame time with 20 seeds). The cached pixmaps live in
    ``QPixmapCache``, whose default 10 MiB holds far fewer than a plot's items,
    so its limit is raised to what they need while playing and given back
    (and the memory freed) on pause, when a parameter change repaints exactly
    as without the demo.
    """
    global _default_cache_limit
    cached, direct = QGraphicsItem.CacheMode.DeviceCoordinateCache, QGraphicsItem.CacheMode.NoCache
    needed_kb = 0
    for plot in plots:
        viewport = plot.viewport()
        ratio = viewport.devicePixelRatioF()
        area_kb = viewport.width() * viewport.height() * 4 * ratio * ratio / 1024
        transform = plot.viewportTransform()
        for item in plot.getPlotItem().getViewBox().addedItems:
            if item in keep:
                continue
            mode = cached if on and _worth_caching(item, transform, viewport) else direct
            if item.cacheMode() != mode:
                item.setCacheMode(mode)
            if mode == cached:
                needed_kb += area_kb
    if on:
        if _default_cache_limit is None:
            _default_cache_limit = QPixmapCache.cacheLimit()
        QPixmapCache.setCacheLimit(int(min(max(_default_cache_limit, 1.25 * needed_kb), CACHE_CEILING_KB)))
    elif _default_cache_limit is not None:
        QPixmapCache.setCacheLimit(_default_cache_limit)
        _default_cache_limit = None


#: Largest side of an item's pixmap cache, in viewports: past it the item is painted directly.
MAX_CACHE_VIEWPORTS = 4


def _worth_caching(item: QGraphicsItem, transform, viewport: QWidget) -> bool:
    """Whether ``item`` can be cached as a pixmap: it has an area on screen, finite and of sane size.

    Qt makes a pixmap of the item's bounds in device pixels. For an item with no
    area (an empty curve, a lone point) or non-finite bounds that pixmap is
    null, and painting into it prints "QPainter::begin: Paint device returned
    engine == 0, type: 2"; for bounds far beyond the viewport (a curve in a view
    zoomed far in, painted without a viewport, as an export does) the pixmap
    cannot be allocated and is null too.
    """
    if not item.isVisible():
        return False
    bounds = item.boundingRect()
    if not (bounds.width() > 0 and bounds.height() > 0):
        return False
    device = item.deviceTransform(transform).mapRect(bounds)
    values = (device.left(), device.top(), device.width(), device.height())
    if not all(math.isfinite(v) for v in values) or device.width() < 1 or device.height() < 1:
        return False
    limit = MAX_CACHE_VIEWPORTS * max(viewport.width(), viewport.height(), 1)
    return device.width() <= limit and device.height() <= limit

