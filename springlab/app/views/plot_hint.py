"""A hint over an empty plot: what it needs, in words, and a button that brings an example.

The hint floats over the plot, outside the panel's layout, so showing or
hiding it moves nothing; it stays centred as the plot is resized and wraps
its text to the plot's width.
"""

from __future__ import annotations

from PySide6.QtCore import QEvent, QObject, Qt, Signal
from PySide6.QtGui import QColor
from PySide6.QtWidgets import QFrame, QLabel, QPushButton, QVBoxLayout, QWidget

from springlab.app.drawing.theme import Theme

__all__ = ["PlotHint"]

#: The hint's widest share of the plot's width.
WIDTH_SHARE = 0.8


class PlotHint(QFrame):
    """``text`` and a ``button`` labelled ``action`` centred over ``plot``; ``clicked`` when it is pressed."""

    clicked = Signal()

    def __init__(self, plot: QWidget, name: str, text: str, action: str, tip: str) -> None:
        super().__init__(plot)
        self.setObjectName(name)
        self.setFrameShape(QFrame.Shape.StyledPanel)
        self.setAutoFillBackground(True)
        self.label = QLabel(text, self)
        self.label.setObjectName(f"{name}_text")
        self.label.setWordWrap(True)
        self.label.setAlignment(Qt.AlignmentFlag.AlignCenter)
        self.button = QPushButton(action, self)
        self.button.setObjectName(f"{name}_button")
        self.button.setToolTip(tip)
        self.button.clicked.connect(self.clicked)
        layout = QVBoxLayout(self)
        layout.addWidget(self.label)
        layout.addWidget(self.button, 0, Qt.AlignmentFlag.AlignHCenter)
        self.setVisible(False)
        plot.installEventFilter(self)

    def set_theme(self, theme: Theme) -> None:
        palette = self.palette()
        palette.setColor(self.backgroundRole(), QColor(theme.background))
        palette.setColor(self.label.foregroundRole(), QColor(theme.foreground))
        self.setPalette(palette)

    def show_hint(self, shown: bool) -> None:
        self.setVisible(shown)
        if shown:
            self._place()
            self.raise_()

    def eventFilter(self, watched: QObject, event: QEvent) -> bool:
        if watched is self.parentWidget() and event.type() == QEvent.Type.Resize and self.isVisible():
            self._place()
        return False

    def _place(self) -> None:
        plot = self.parentWidget()
        width = max(min(round(WIDTH_SHARE * plot.width()), self.sizeHint().width()), 1)
        height = max(self.heightForWidth(width), self.minimumSizeHint().height())
        self.setGeometry((plot.width() - width) // 2, (plot.height() - height) // 2, width, height)
