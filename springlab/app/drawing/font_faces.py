"""Keep each font face the app draws with in use for as long as the application runs.

Qt loads a face (the font file, mapped into memory) once and shares it among
the font engines of every size. When any face falls out of use, Qt's FreeType
backend (the one on Linux) takes every face still in use out of its lookup
table as well; the next new size of such a face (a zoom step, a larger
readout) maps the file again, and the old mapping lives on with the engines
of the old sizes in Qt's font cache: over a long session each face would be
mapped several times, about 0.5 MB of resident memory each. Holding one engine
of each face the app uses (the window's font, its bold, the fixed-width font
of the diagnostics) means none of them ever falls out of use, so the table
stays whole and each file is mapped once.
"""

from __future__ import annotations

from PySide6.QtCore import QCoreApplication, QObject
from PySide6.QtGui import QFont, QFontDatabase, QFontMetricsF

__all__ = ["keep_font_faces", "FontFaces"]


class FontFaces(QObject):
    """The font metrics (each holding its engine) of the faces kept in use, owned by the application."""

    def __init__(self, parent: QObject) -> None:
        super().__init__(parent)
        self.setObjectName("springlab_font_faces")
        self.kept: dict[tuple[str, bool, bool], QFontMetricsF] = {}

    def keep(self, font: QFont) -> None:
        key = (font.family(), font.bold(), font.fixedPitch())
        if key not in self.kept:
            metrics = QFontMetricsF(font)
            metrics.horizontalAdvance("0")  # loads the engine, and with it the face
            self.kept[key] = metrics


def keep_font_faces(font: QFont) -> FontFaces | None:
    """Keep the faces of ``font``, its bold and the fixed-width system font in use while the application runs.

    Idempotent: a second window with the same font adds nothing. Returns the
    keeper (``None`` without an application).
    """
    app = QCoreApplication.instance()
    if app is None:
        return None
    keeper = app.findChild(FontFaces, "springlab_font_faces")
    if keeper is None:
        keeper = FontFaces(app)
    bold = QFont(font)
    bold.setBold(True)
    for each in (font, bold, QFontDatabase.systemFont(QFontDatabase.SystemFont.FixedFont)):
        keeper.keep(each)
    return keeper
