"""Render resources/springlab.svg into the package: a copy of the SVG and PNGs of every icon size.

Run from the repository root after editing the SVG, and commit the results:

    QT_QPA_PLATFORM=offscreen python packaging/make_icons.py

The SVG in resources/ is the source; springlab/resources/ holds what the
installed package loads with importlib.resources.
"""

from __future__ import annotations

import os
import shutil
import sys
from pathlib import Path

os.environ.setdefault("QT_QPA_PLATFORM", "offscreen")

from PySide6.QtCore import QRectF, Qt
from PySide6.QtGui import QGuiApplication, QImage, QPainter
from PySide6.QtSvg import QSvgRenderer

ROOT = Path(__file__).resolve().parent.parent
SOURCE = ROOT / "resources" / "springlab.svg"
TARGET = ROOT / "springlab" / "resources"
SIZES = (16, 32, 48, 64, 128, 256)


def render(renderer: QSvgRenderer, size: int) -> QImage:
    image = QImage(size, size, QImage.Format.Format_ARGB32_Premultiplied)
    image.fill(Qt.GlobalColor.transparent)
    painter = QPainter(image)
    painter.setRenderHint(QPainter.RenderHint.Antialiasing, True)
    renderer.render(painter, QRectF(0, 0, size, size))
    painter.end()
    return image


def main() -> int:
    _app = QGuiApplication.instance() or QGuiApplication(sys.argv[:1])
    renderer = QSvgRenderer(str(SOURCE))
    if not renderer.isValid():
        print(f"make_icons: {SOURCE} is not a valid SVG", file=sys.stderr)
        return 1
    TARGET.mkdir(parents=True, exist_ok=True)
    shutil.copyfile(SOURCE, TARGET / "springlab.svg")
    for size in SIZES:
        path = TARGET / f"springlab-{size}.png"
        if not render(renderer, size).save(str(path), "PNG"):
            print(f"make_icons: could not write {path}", file=sys.stderr)
            return 1
        print(f"make_icons: wrote {path.relative_to(ROOT)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
