"""Figures and data out of the window: PNG at a chosen size, SVG, the clipboard, and CSV.

A PNG of W × H pixels is drawn, not upscaled: the plot (or a window that is
not on a real screen) is laid out at W/s × H/s and painted with scale s, so
axes, ticks and the direction field are placed for that shape and text stays
readable on a slide (s grows with the size: 1920 × 1080 is laid out as
1280 × 720). A window on screen is not resized; it is drawn at its own
layout, scaled to fit, centred. Files are written atomically.

The CSV (``trajectories_csv``) holds t, x, v of the main trajectory and of
every seed (hidden ones too) over the full duration, under comment lines
(``#``) that record every ``Oscillator`` field and the run settings.
"""

from __future__ import annotations

import os
from pathlib import Path

import pyqtgraph as pg
from PySide6.QtCore import QBuffer, QByteArray, QIODevice, QPoint, QRect, QSize, Qt
from PySide6.QtGui import QColor, QGuiApplication, QImage, QPainter, QRegion
from PySide6.QtWidgets import QApplication, QWidget

import springlab
from springlab.app.files.session_io import atomic_write
from springlab.app.files.trajectories_csv import csv_text, save_csv, window_csv
from springlab.interrupt import stop_if_interrupted

__all__ = [
    "SLIDE_SIZE",
    "render_scale",
    "render_image",
    "png_bytes",
    "svg_bytes",
    "save_image",
    "copy_image",
    "csv_text",
    "window_csv",
    "save_csv",
]

#: Full-HD slides.
SLIDE_SIZE = (1920, 1080)
#: Logical width beyond which exports are painted at a larger scale rather than laid out wider.
LAYOUT_WIDTH = 1280
#: Largest image side accepted (a 16k image is already 1 GB of pixels).
MAX_SIDE = 16384


def render_scale(width: int, height: int) -> float:
    """The paint scale for a W × H export: 1 up to 1280 px wide, then growing so text keeps its share."""
    return max(1.0, width / LAYOUT_WIDTH, height / (LAYOUT_WIDTH * 9 / 16))


def _on_real_screen(widget: QWidget) -> bool:
    return (widget.isVisible() and not widget.testAttribute(Qt.WidgetAttribute.WA_DontShowOnScreen)
            and QGuiApplication.platformName() not in ("offscreen", "minimal"))


def _check_size(width: int, height: int) -> None:
    if not (1 <= width <= MAX_SIDE and 1 <= height <= MAX_SIDE):
        raise ValueError(f"image size must be 1 to {MAX_SIDE} pixels per side; got {width}×{height}")


def _background(widget: QWidget) -> QColor:
    if isinstance(widget, pg.PlotWidget):
        return widget.backgroundBrush().color()
    return widget.palette().window().color()


def render_image(widget: QWidget, width: int, height: int, scale: float | None = None) -> QImage:
    """``widget`` (a plot or the whole window) painted into a ``width`` × ``height`` image."""
    _check_size(width, height)
    scale = render_scale(width, height) if scale is None else scale
    old_size = widget.size()
    resize = widget.parentWidget() is not None or not _on_real_screen(widget)
    if resize:  # no smaller than the layout allows, else the image would be letterboxed
        least = widget.minimumSizeHint().expandedTo(widget.minimumSize())
        if least.width() > 0 and least.height() > 0:
            scale = min(scale, width / least.width(), height / least.height())
    if resize:
        widget.resize(QSize(max(1, round(width / scale)), max(1, round(height / scale))))
        if not widget.isVisible():
            QApplication.sendPostedEvents(widget)
        QApplication.sendPostedEvents(None, 0)  # let layouts settle before painting
    try:
        image = QImage(width, height, QImage.Format.Format_ARGB32_Premultiplied)
        if width * height <= TILE_SIDE * TILE_SIDE:
            _paint(widget, image, 0, 0, width, height)
        else:
            _paint_in_tiles(widget, image)
    finally:
        if resize and widget.size() != old_size:
            widget.resize(old_size)
    return image


#: A large export is painted in tiles of at most this many pixels a side: Qt holds Python's lock for
#: the whole of one paint, so Ctrl-C waits for the tile being painted (0.1 to 0.5 s for a 2048² tile).
TILE_SIDE = 2048


def _paint_in_tiles(widget: QWidget, image: QImage) -> None:
    width, height = image.width(), image.height()
    tile = QImage(min(width, TILE_SIDE), min(height, TILE_SIDE), QImage.Format.Format_ARGB32_Premultiplied)
    target = QPainter(image)
    try:
        target.setCompositionMode(QPainter.CompositionMode.CompositionMode_Source)
        for top in range(0, height, TILE_SIDE):
            for left in range(0, width, TILE_SIDE):
                stop_if_interrupted()
                _paint(widget, tile, left, top, width, height)
                target.drawImage(left, top, tile, 0, 0, min(TILE_SIDE, width - left), min(TILE_SIDE, height - top))
    finally:
        target.end()


def _paint(widget: QWidget, image: QImage, left: int, top: int, width: int, height: int) -> None:
    """Paint the part of the ``width`` × ``height`` picture of ``widget`` that starts at (left, top) into ``image``."""
    image.fill(_background(widget))
    painter = QPainter(image)
    try:
        painter.setRenderHint(QPainter.RenderHint.Antialiasing, True)
        painter.setRenderHint(QPainter.RenderHint.TextAntialiasing, True)
        painter.setRenderHint(QPainter.RenderHint.SmoothPixmapTransform, True)
        w, h = max(widget.width(), 1), max(widget.height(), 1)
        fit = min(width / w, height / h)
        painter.translate((width - w * fit) / 2 - left, (height - h * fit) / 2 - top)
        painter.scale(fit, fit)
        # QWidget.render, not QGraphicsView.render (which draws the scene alone); the view's
        # paintEvent prepares the pyqtgraph scene as for the screen.
        QWidget.render(widget, painter, QPoint(), QRegion(QRect(0, 0, w, h)),
                       QWidget.RenderFlag.DrawWindowBackground | QWidget.RenderFlag.DrawChildren)
    finally:
        painter.end()


def png_bytes(image: QImage) -> bytes:
    data = QByteArray()
    buffer = QBuffer(data)
    buffer.open(QIODevice.OpenModeFlag.WriteOnly)
    if not image.save(buffer, "PNG"):
        raise OSError("could not encode the PNG image")
    buffer.close()
    return bytes(data.data())


def svg_bytes(widget: QWidget) -> bytes:
    """Vector SVG of a plot or the window, painted through ``QSvgGenerator`` as on screen.

    (pyqtgraph's own SVGExporter fails on some of our items, so it is not used.)
    """
    from PySide6.QtSvg import QSvgGenerator

    data = QByteArray()
    buffer = QBuffer(data)
    buffer.open(QIODevice.OpenModeFlag.WriteOnly)
    generator = QSvgGenerator()
    generator.setOutputDevice(buffer)
    generator.setSize(widget.size())
    generator.setViewBox(QRect(0, 0, widget.width(), widget.height()))
    generator.setTitle("SpringLab")
    generator.setDescription(f"SpringLab {springlab.__version__} window")
    painter = QPainter(generator)
    try:
        QWidget.render(widget, painter, QPoint())
    finally:
        painter.end()
    buffer.close()
    return bytes(data.data())


def save_image(widget: QWidget, path: str | os.PathLike, size: tuple[int, int] | None = None) -> None:
    """Save ``widget`` as PNG (at ``size``, default its own) or SVG, chosen by the file's suffix."""
    suffix = Path(path).suffix.lower()
    if suffix == ".svg":
        atomic_write(path, svg_bytes(widget))
    elif suffix == ".png":
        width, height = size if size is not None else (widget.width(), widget.height())
        atomic_write(path, png_bytes(render_image(widget, width, height)))
    else:
        raise ValueError(f"image file must end in .png or .svg; got {Path(path).name!r}")


def copy_image(widget: QWidget, factor: float = 2.0) -> QImage:
    """Put ``widget`` on the clipboard as an image at ``factor`` times its size (crisp when pasted)."""
    image = render_image(widget, round(widget.width() * factor), round(widget.height() * factor), factor)
    QGuiApplication.clipboard().setImage(image)
    return image
