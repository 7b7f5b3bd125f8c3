"""Each font file the window draws with is mapped once, however long the session (``drawing.font_faces``).

Qt's FreeType backend, when a face falls out of use, takes every face still in
use out of its lookup table, so the next new size maps the font file again.
A dialog with a fixed-width text shown once, and Qt's font cache evicting its
engines, is such a fall: these tests provoke it on purpose and count the mappings of the font
files in ``/proc/self/maps``.
"""

from __future__ import annotations

import sys
from collections import Counter

import pytest
from PySide6.QtGui import QAction, QFont, QFontDatabase, QImage, QPainter
from PySide6.QtTest import QTest
from PySide6.QtWidgets import QApplication

from springlab.app import MainWindow
from springlab.app.drawing.font_faces import FontFaces, keep_font_faces
from springlab.app.shell.diagnostics import DiagnosticsDialog

pytestmark = pytest.mark.skipif(not sys.platform.startswith("linux"), reason="counts mappings in /proc/self/maps")

FONT_SUFFIXES = (".ttf", ".otf", ".ttc", ".pfb", ".pcf", ".pcf.gz")
#: Every printable character of Basic Latin and Latin Extended-A: many glyphs, so each size costs Qt's cache.
TEXT = "".join(chr(c) for c in range(0x21, 0x17F) if chr(c).isprintable())


def font_mappings() -> Counter:
    """How many times each font file is mapped into this process."""
    with open("/proc/self/maps") as maps:
        paths = [line.split(maxsplit=5)[-1].strip() for line in maps if line.count(" ") >= 5]
    return Counter(path for path in paths if path.lower().endswith(FONT_SUFFIXES))


def draw(font: QFont) -> None:
    image = QImage(64, 64, QImage.Format.Format_ARGB32_Premultiplied)
    painter = QPainter(image)
    painter.setFont(font)
    painter.drawText(0, 40, TEXT)
    painter.end()


def sized(family: str, pixels: int, bold: bool = False) -> QFont:
    font = QFont(family)
    font.setPixelSize(pixels)
    font.setBold(bold)
    return font


def evict_unused_engines(family: str) -> None:
    """Fill Qt's font cache with engines of many sizes until it evicts the ones no longer used."""
    for pixels in range(65, 400, 2):
        draw(sized(family, pixels))
        QTest.qWait(1)
    QTest.qWait(3000)  # the cache shrinks on its own timer


def test_a_dialog_shown_once_does_not_make_the_window_map_its_fonts_again(qtbot):
    """The diagnostics' fixed-width text, shown and closed, then new sizes of the window's fonts."""
    window = MainWindow()
    qtbot.addWidget(window)
    window.show()
    qtbot.waitExposed(window)
    family = window.font().family()
    before = font_mappings()
    window.findChild(QAction, "action_diagnostics").trigger()
    dialogs = [w for w in QApplication.topLevelWidgets() if isinstance(w, DiagnosticsDialog) and w.isVisible()]
    assert dialogs
    for dialog in dialogs:
        QTest.qWait(50)
        dialog.close()
        dialog.deleteLater()
    QTest.qWait(50)
    draw(sized(family, 23, bold=True))  # a bold banner at a size nothing else uses, then gone
    evict_unused_engines(family)
    for pixels in range(10, 30):  # sizes not drawn before: a zoom step, a larger readout
        draw(sized(family, pixels))
        draw(sized(family, pixels, bold=True))
    after = font_mappings()
    mapped_again = {path: count for path, count in after.items() if count > max(before.get(path, 0), 1)}
    assert not mapped_again, f"font files mapped again: {mapped_again} (before: {dict(before)})"


def test_the_faces_are_kept_once_for_the_application(qtbot):
    """A second window adds no holder; the window's font, its bold and the fixed-width font are held."""
    first = MainWindow()
    qtbot.addWidget(first)
    keeper = keep_font_faces(first.font())
    assert isinstance(keeper, FontFaces)
    second = MainWindow()
    qtbot.addWidget(second)
    assert keep_font_faces(second.font()) is keeper
    families = {family for family, _bold, _fixed in keeper.kept}
    assert first.font().family() in families
    assert any(bold for _family, bold, _fixed in keeper.kept)
    fixed = QFontDatabase.systemFont(QFontDatabase.SystemFont.FixedFont)
    assert (fixed.family(), fixed.bold(), fixed.fixedPitch()) in keeper.kept
