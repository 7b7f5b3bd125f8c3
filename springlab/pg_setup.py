"""pyqtgraph's process-wide options for a process that is SpringLab: the ``springlab`` command (and its tests).

The window needs none of them: its items choose their antialiasing and
their image axis order themselves (``app.drawing``), so a ``MainWindow``
built in a notebook or another program looks the same and leaves that
program's pyqtgraph options as they were. The command line sets
antialiasing on for the few pyqtgraph items the app draws without a choice
of their own (infinite lines, text and arrow items).
"""

from __future__ import annotations

import pyqtgraph as pg

__all__ = ["configure_pyqtgraph"]


def configure_pyqtgraph() -> None:
    """Antialiased drawing for every pyqtgraph item that does not choose for itself (crisp on a projector)."""
    pg.setConfigOptions(antialias=True)
