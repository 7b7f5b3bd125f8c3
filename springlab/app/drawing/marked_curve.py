"""A data curve with optional symbols, drawn as the app's other items: antialiased, symbols on ``Scatter``."""

from __future__ import annotations

import pyqtgraph as pg

from springlab.app.drawing.scatter import Scatter

__all__ = ["MarkedCurve"]


class MarkedCurve(pg.PlotDataItem):
    """``PlotDataItem`` (same arguments) antialiased unless told otherwise, its symbols a ``Scatter``.

    The item chooses its antialiasing itself, so a window looks the same in
    a notebook as under the ``springlab`` command, whatever pyqtgraph's
    process-wide options are.
    """

    def __init__(self, *args, **kwargs) -> None:
        kwargs.setdefault("antialias", True)
        super().__init__()
        stock = self.scatter
        stock.sigClicked.disconnect(self.scatterClicked)
        stock.sigHovered.disconnect(self.sigPointsHovered)
        stock.setParentItem(None)
        stock.deleteLater()  # in the GUI thread, not by whichever thread collects it
        self.scatter = Scatter()
        self.scatter.setParentItem(self)
        self.scatter.sigClicked.connect(self.scatterClicked)
        self.scatter.sigHovered.connect(self.sigPointsHovered)
        self.setData(*args, **kwargs)
        self.curve.opts["antialias"] = self.opts["antialias"]  # also before any data reaches the curve
