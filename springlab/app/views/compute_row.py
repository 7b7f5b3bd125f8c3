"""What the chaos and spectrum panels share: a Compute / progress / Cancel row and typed ranges.

Their work (orbit diagrams, basins, Lyapunov exponents) takes seconds, so it
starts only when asked, runs in the background, and shows its progress in a
row that keeps its place while idle (a row appearing would resize the plot
above it and repaint every dock beside it).
"""

from __future__ import annotations

import math

from PySide6.QtWidgets import QHBoxLayout, QLineEdit, QProgressBar, QPushButton, QWidget

__all__ = ["ComputeRow", "read_range", "error_text", "short_number"]


class ComputeRow(QWidget):
    """A Compute button, then a progress bar and a Cancel button shown only while computing."""

    def __init__(self, prefix: str, text: str, tip: str, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.compute = QPushButton(text, self)
        self.compute.setObjectName(f"{prefix}_compute")
        self.compute.setToolTip(tip)
        self.progress = QProgressBar(self)
        self.progress.setObjectName(f"{prefix}_progress")
        self.progress.setRange(0, 100)
        self.progress.setMinimumWidth(40)  # a narrow dock shortens the bar, never cuts the row
        self.cancel = QPushButton("Cancel", self)
        self.cancel.setObjectName(f"{prefix}_cancel")
        self.cancel.setToolTip("Stop the computation")
        for widget in (self.progress, self.cancel):
            policy = widget.sizePolicy()
            policy.setRetainSizeWhenHidden(True)
            widget.setSizePolicy(policy)
        row = QHBoxLayout(self)
        row.setContentsMargins(0, 0, 0, 0)
        row.addWidget(self.compute)
        row.addWidget(self.progress, 1)
        row.addWidget(self.cancel)
        self.busy = False
        self.set_busy(False)

    def set_busy(self, busy: bool) -> None:
        self.busy = busy
        self.progress.setVisible(busy)
        self.cancel.setVisible(busy)
        if busy:
            self.progress.setValue(0)

    def set_progress(self, fraction: float) -> None:
        self.progress.setValue(round(100 * min(max(fraction, 0.0), 1.0)))


def read_range(low: QLineEdit, high: QLineEdit, what: str) -> tuple[float, float]:
    """The numbers typed in ``low`` and ``high``; ``ValueError`` in the user's words when they are no range."""
    numbers = []
    for edit, end in ((low, "from"), (high, "to")):
        text = edit.text().strip().replace(",", ".")
        try:
            number = float(text)
        except ValueError:
            raise ValueError(f"{what} {end}: type a number (got {text!r})") from None
        if not math.isfinite(number):
            raise ValueError(f"{what} {end}: type a finite number (got {text!r})")
        numbers.append(number)
    if not numbers[0] < numbers[1]:
        raise ValueError(f"{what}: 'from' must be less than 'to' (got {numbers[0]:g} to {numbers[1]:g})")
    return numbers[0], numbers[1]


def error_text(message: str) -> str:
    """A background job's error without the exception's class name ("ValueError: ...")."""
    head, _, rest = message.partition(": ")
    return rest if rest and head.isidentifier() and head[:1].isupper() else message


def short_number(value: float) -> str:
    """A parameter value as the user would type it: up to 6 significant digits."""
    return f"{value:.6g}"
