"""A live, large readout of what the parameters mean, above the plots.

It shows the ``Figures`` each frame carries (``compute.figures``): the
linear theory's numbers, or for nonlinear laws those of the linearisation
the note names. It sizes its labels so that new numbers repaint only them.
"""

from __future__ import annotations

from PySide6.QtCore import QEvent, Qt
from PySide6.QtWidgets import QGridLayout, QLabel, QSizePolicy, QWidget

from springlab.app.compute.figures import NOTE_TIP, Figures

__all__ = ["Readout"]


class Readout(QWidget):
    """A row of labels: ω₀, T₀, ζ and regime, Q, steady-state amplitude, ω_r, and a resonance badge."""

    def __init__(self, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.setObjectName("readout")
        grid = QGridLayout(self)
        grid.setContentsMargins(8, 4, 8, 4)
        grid.setHorizontalSpacing(18)
        grid.setVerticalSpacing(2)
        tips = {
            "omega0": "Natural frequency ω₀ = √(k/m) of the undamped spring.",
            "period": "Natural period T₀ = 2π/ω₀.",
            "zeta": "Damping ratio ζ = b / (2√(k·m)): below 1 it oscillates, above 1 it creeps back.",
            "quality": "Quality factor Q = 1/(2ζ): how sharp the resonance is.",
            "amplitude": "Steady-state amplitude X = A / √((k − mω²)² + (bω)²) at the current ω.",
            "resonance": "Resonance frequency ω_r = ω₀√(1 − 2ζ²), where X is largest.",
            "note": NOTE_TIP,
        }
        self.labels: dict[str, QLabel] = {}
        self._pads: dict[str, int] = {}  # per label: its size hint's width beyond the text's advance
        self._advances: dict[tuple[str, str], int] = {}  # by font and shape of text: its advance
        self._widest_digit: dict[str, dict[int, str]] = {}  # by font: the table that makes every digit the widest
        self._font_keys: dict[str, str] = {}  # per label: its font's key, until the next font change
        places = {"omega0": (0, 0), "period": (0, 1), "zeta": (0, 2), "quality": (0, 3),
                  "amplitude": (1, 0), "resonance": (1, 1), "note": (1, 2)}
        for key, tip in tips.items():
            label = QLabel(self)
            label.setObjectName(f"readout_{key}")
            label.setToolTip(tip)
            grid.addWidget(label, *places[key])
            self.labels[key] = label
        self.badge = QLabel("RESONANCE", self)
        self.badge.setObjectName("readout_badge")
        self.badge.setToolTip("ω is within 5 % of the resonance frequency and damping is light.")
        self.badge.setStyleSheet(
            "QLabel { background: #D55E00; color: white; font-weight: bold; padding: 2px 10px; border-radius: 4px; }"
        )
        policy = self.badge.sizePolicy()
        policy.setRetainSizeWhenHidden(True)  # its room is kept, so showing it moves nothing
        self.badge.setSizePolicy(policy)
        self.badge.setVisible(False)
        grid.addWidget(self.badge, 1, 3)
        grid.setColumnStretch(4, 1)
        self.setSizePolicy(QSizePolicy.Policy.Preferred, QSizePolicy.Policy.Fixed)

    def show_frame(self, frame) -> None:
        """The figures of a computed frame."""
        self.show_figures(frame.figures)

    def show_figures(self, figures: Figures) -> None:
        """Show what the oscillator's parameters mean, and the badge when it is driven at resonance."""
        for key, text in figures.texts.items():
            label = self.labels[key]
            if label.text() != text:
                label.setText(text)
                self._hold_size(label)
        self.labels["note"].setVisible(bool(self.labels["note"].text()))
        self.badge.setVisible(figures.at_resonance)

    def _hold_size(self, label: QLabel, shrink: bool = False) -> None:
        """Fix ``label``'s size, growing it (never shrinking, unless asked) to fit its text.

        A label of fixed size that gets a new text only repaints itself; one that may
        resize makes the window lay out again and paint a second time. The numbers
        change on every parameter edit, so the readout neither jitters nor costs that
        second paint. Whether a text fits is judged from the advance of its shape (``_advance``)
        plus the padding the label's size hint added last time (the hint itself lays the text out: slow).
        """
        advance = self._advance(label)
        pad = self._pads.get(label.objectName())
        if not shrink and pad is not None and advance + pad <= label.maximumWidth():
            return
        hint = label.sizeHint()
        actual = label.fontMetrics().horizontalAdvance(label.text())
        self._pads[label.objectName()] = hint.width() - actual
        width = hint.width() + advance - actual  # room for every text of this shape, not only this one
        label.setFixedSize(width if shrink else max(width, label.minimumWidth()), hint.height())

    def _advance(self, label: QLabel) -> int:
        """At least the advance of the label's text: measured once per shape of text and font.

        Laying a text out costs a redraw tens of microseconds, and the numbers change on every edit
        while their shape rarely does. The shape is the text with every digit made the font's widest,
        and its advance, measured once, bounds that of every text of the shape (text fonts do not kern
        digits against each other, so the bound holds for the numbers the readout shows).
        """
        font = self._font_keys.get(label.objectName())
        if font is None:
            font = self._font_keys[label.objectName()] = label.font().key()
        widest = self._widest_digit.get(font)
        if widest is None:
            digits = "0123456789"
            widest = self._widest_digit[font] = str.maketrans(
                digits, max(digits, key=label.fontMetrics().horizontalAdvance) * len(digits))
        shape = label.text().translate(widest)
        advance = self._advances.get((font, shape))
        if advance is None:
            if len(self._advances) >= 512:
                self._advances.clear()
            advance = self._advances[(font, shape)] = label.fontMetrics().horizontalAdvance(shape)
        return advance

    def enterEvent(self, event) -> None:
        self._set_selectable(True)
        super().enterEvent(event)

    def leaveEvent(self, event) -> None:
        self._set_selectable(False)
        super().leaveEvent(event)

    def _set_selectable(self, selectable: bool) -> None:
        """Let the mouse select the figures (to copy them) while it is over the readout.

        A selectable label lays its text out as a text document on every
        change (a QWidgetTextControl), 0.7 ms of a 10 ms redraw; a label keeps being
        selectable while it holds a selection or the focus, so a copy still works.
        """
        flags = Qt.TextInteractionFlag.TextSelectableByMouse if selectable else Qt.TextInteractionFlag.NoTextInteraction
        for label in self.labels.values():
            if not selectable and (label.hasSelectedText() or label.hasFocus()):
                continue
            if label.textInteractionFlags() != flags:
                label.setTextInteractionFlags(flags)

    def changeEvent(self, event) -> None:
        super().changeEvent(event)
        if event.type() == QEvent.Type.FontChange:  # the presentation zoom: sizes start again from the text
            self._font_keys.clear()
            for label in self.labels.values():
                self._hold_size(label, shrink=True)
