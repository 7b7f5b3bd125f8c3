"""Each font file the window draws with is mapped once, however long the session (``drawing.font_faces``).

Qt's FreeType backend, when a face falls out of use, takes every face still in
use out of its lookup table, so the next new size maps the font file again.
A dialog with a fixed-width text shown once, and Qt's font cache evicting its
engines, is such a fall: the scenario below provokes it on purpose and counts
the mappings of the font files in ``/proc/self/maps``. It runs in a fresh
process, where no earlier test's fonts are in Qt's cache.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from collections import Counter
from pathlib import Path

import pytest

REPOSITORY = Path(__file__).resolve().parents[1]
FONT_SUFFIXES = (".ttf", ".otf", ".ttc", ".pfb", ".pcf", ".pcf.gz")
#: Every printable character of Basic Latin and Latin Extended-A: many glyphs, so each size costs Qt's cache.
TEXT = "".join(chr(c) for c in range(0x21, 0x17F) if chr(c).isprintable())


def font_mappings() -> Counter:
    """How many times each font file is mapped into this process."""
    with open("/proc/self/maps") as maps:
        paths = [line.split(maxsplit=5)[-1].strip() for line in maps if line.count(" ") >= 5]
    return Counter(path for path in paths if path.lower().endswith(FONT_SUFFIXES))


def scenario() -> dict[str, dict[str, int]]:
    """A window; its diagnostics shown and closed; Qt's font cache filled until it evicts; new sizes drawn."""
    from PySide6.QtGui import QAction, QFont, QImage, QPainter
    from PySide6.QtTest import QTest
    from PySide6.QtWidgets import QApplication

    from springlab.app import MainWindow
    from springlab.app.shell.diagnostics import DiagnosticsDialog

    app = QApplication.instance() or QApplication([])

    def draw(pixels: int, bold: bool = False) -> None:
        font = QFont(family)
        font.setPixelSize(pixels)
        font.setBold(bold)
        image = QImage(64, 64, QImage.Format.Format_ARGB32_Premultiplied)
        painter = QPainter(image)
        painter.setFont(font)
        painter.drawText(0, 40, TEXT)
        painter.end()

    window = MainWindow()
    window.show()
    QTest.qWait(200)
    family = window.font().family()
    before = font_mappings()
    window.findChild(QAction, "action_diagnostics").trigger()
    dialogs = [w for w in app.topLevelWidgets() if isinstance(w, DiagnosticsDialog) and w.isVisible()]
    assert dialogs, "the diagnostics dialog did not open"
    QTest.qWait(50)
    for dialog in dialogs:
        dialog.close()
        dialog.deleteLater()
    QTest.qWait(50)
    draw(23, bold=True)  # a bold banner at a size nothing else uses, then gone
    for pixels in range(65, 400, 2):  # engines of many sizes, until the cache evicts those not in use
        draw(pixels)
        QTest.qWait(1)
    QTest.qWait(3000)  # the cache shrinks on its own timer
    for pixels in range(10, 30):  # sizes not drawn before: a zoom step, a larger readout
        draw(pixels)
        draw(pixels, bold=True)
    after = font_mappings()
    window.close()
    return {"before": dict(before), "after": dict(after)}


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="counts mappings in /proc/self/maps")
def test_a_dialog_shown_once_does_not_make_the_window_map_its_fonts_again():
    env = {**os.environ, "QT_QPA_PLATFORM": "offscreen", "PYTHONPATH": str(REPOSITORY)}
    result = subprocess.run([sys.executable, __file__], cwd=REPOSITORY, env=env, capture_output=True, text=True,
                            timeout=120, check=False)
    assert result.returncode == 0, result.stderr[-3000:]
    counts = json.loads(result.stdout.strip().splitlines()[-1])
    before, after = counts["before"], counts["after"]
    assert after, "no font file mapped: nothing was measured"
    mapped_again = {path: count for path, count in after.items() if count > max(before.get(path, 0), 1)}
    assert not mapped_again, f"font files mapped again: {mapped_again} (before: {before})"


def test_the_faces_are_kept_once_for_the_application(qtbot):
    """A second window adds no holder; the window's font, its bold and the fixed-width font are held."""
    from PySide6.QtGui import QFontDatabase

    from springlab.app import MainWindow
    from springlab.app.drawing.font_faces import FontFaces, keep_font_faces

    first = MainWindow()
    qtbot.addWidget(first)
    keeper = keep_font_faces(first.font())
    assert isinstance(keeper, FontFaces)
    second = MainWindow()
    qtbot.addWidget(second)
    assert keep_font_faces(second.font()) is keeper
    assert (first.font().family(), False, first.font().fixedPitch()) in keeper.kept
    assert any(bold for _family, bold, _fixed in keeper.kept)
    fixed = QFontDatabase.systemFont(QFontDatabase.SystemFont.FixedFont)
    assert (fixed.family(), fixed.bold(), fixed.fixedPitch()) in keeper.kept


if __name__ == "__main__":
    print(json.dumps(scenario()))
