"""pyqtgraph options SpringLab draws with, set once before any plot is made."""

from __future__ import annotations

import pyqtgraph as pg

__all__ = ["configure_pyqtgraph"]


def configure_pyqtgraph() -> None:
    """Antialiased curves (crisp on a projector); no background row-major surprises."""
    pg.setConfigOptions(antialias=True, imageAxisOrder="row-major")
