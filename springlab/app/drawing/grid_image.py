"""An image item that reads its array ``[x, y]``, whatever pyqtgraph's process-wide default is."""

from __future__ import annotations

import pyqtgraph as pg

__all__ = ["GridImage"]


class GridImage(pg.ImageItem):
    """``ImageItem`` whose array is indexed ``[column, row]``: ``image[j, i]`` is drawn at (x[j], y[i]).

    pyqtgraph reads an image by its ``imageAxisOrder`` option, which any
    program in the process may set; this item says its order for itself.
    """

    def __init__(self, *args, **kwargs) -> None:
        kwargs.setdefault("axisOrder", "col-major")
        super().__init__(*args, **kwargs)
