"""A one-line note over a plot ("computing…"), outside the layout so showing it resizes nothing.

A note in the panel's layout would shrink the plots when it appears and grow
them when it goes: every curve re-thinned and repainted twice more per
change, for a message that lasts a fraction of a second.
"""

from __future__ import annotations

from PySide6.QtWidgets import QLabel, QWidget

from springlab.app.drawing.theme import Theme

__all__ = ["OverlayNote"]

#: Distance from the plot's left and bottom edges [px]: inside the axes.
MARGIN = (64, 36)


class OverlayNote(QLabel):
    """A label floating at the bottom left of ``plot``; ``show_text("")`` hides it."""

    def __init__(self, plot: QWidget, name: str) -> None:
        super().__init__(plot)
        self.setObjectName(name)
        self.setVisible(False)

    def set_theme(self, theme: Theme) -> None:
        self.setStyleSheet(f"QLabel {{ color: {theme.banner}; background: {theme.background}; padding: 2px; }}")

    def show_text(self, text: str) -> None:
        self.setText(text)
        self.adjustSize()
        plot = self.parentWidget()
        self.move(MARGIN[0], max(plot.height() - self.height() - MARGIN[1], 0))
        self.setVisible(bool(text))
        self.raise_()
