"""The app icon, apart from the help dialogs so that setting it at start-up imports nothing else."""

from __future__ import annotations

from PySide6.QtGui import QIcon, QPixmap

from springlab.resources import ICON_SIZES, icon_png

__all__ = ["app_icon"]


def app_icon() -> QIcon:
    """SpringLab's icon at every packaged size (loaded from the package with importlib.resources)."""
    icon = QIcon()
    for size in ICON_SIZES:
        pixmap = QPixmap()
        if pixmap.loadFromData(icon_png(size), "PNG"):
            icon.addPixmap(pixmap)
    return icon
