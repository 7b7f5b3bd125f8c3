"""The small dialog that asks which columns and units to read when a recording's header does not say.

Tracker writes ``t, x, y`` without units; a spreadsheet may name its
columns anything. The dialog offers every column of the header for the time
and for the motion, and the units SpringLab reads (a unit of acceleration
makes the column an accelerometer's), starting from what the reader guessed,
with the reader's own sentence on what was unclear above them.
"""

from __future__ import annotations

from dataclasses import dataclass

from PySide6.QtWidgets import QComboBox, QDialog, QDialogButtonBox, QFormLayout, QLabel, QVBoxLayout, QWidget

__all__ = ["ColumnChoice", "ColumnsDialog", "ask_columns", "TIME_CHOICES", "VALUE_CHOICES"]

#: The time units offered, as the reader takes them.
TIME_CHOICES = (("s", "s"), ("ms", "ms"), ("min", "min"))
#: The motion's units offered: positions, then accelerations.
VALUE_CHOICES = (("m", "m (position)"), ("cm", "cm (position)"), ("mm", "mm (position)"),
                 ("m/s^2", "m/s² (acceleration)"), ("cm/s^2", "cm/s² (acceleration)"))


@dataclass(frozen=True)
class ColumnChoice:
    """The columns (0-based) and units to read."""

    time: int
    value: int
    time_unit: str
    value_unit: str


class ColumnsDialog(QDialog):
    """Time column, motion column and their units, for a header that leaves them unclear."""

    def __init__(self, name: str, columns: tuple[str, ...], reason: str, guess: ColumnChoice,
                 parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.setObjectName("measurement_columns_dialog")
        self.setWindowTitle(f"Import {name}")
        intro = QLabel(f"{reason}\n\nSay which columns hold the time and the motion, and in which units.", self)
        intro.setObjectName("measurement_columns_reason")
        intro.setWordWrap(True)
        self.time_column = self._combo("measurement_time_column", [(i, label) for i, label in enumerate(columns)],
                                       guess.time)
        self.value_column = self._combo("measurement_value_column",
                                        [(i, label) for i, label in enumerate(columns)], guess.value)
        self.time_unit = self._combo("measurement_time_unit", TIME_CHOICES, guess.time_unit)
        self.value_unit = self._combo("measurement_value_unit", VALUE_CHOICES, guess.value_unit)
        form = QFormLayout()
        form.addRow("Time column", self.time_column)
        form.addRow("Time unit", self.time_unit)
        form.addRow("Motion column", self.value_column)
        form.addRow("Motion unit", self.value_unit)
        buttons = QDialogButtonBox(QDialogButtonBox.StandardButton.Ok | QDialogButtonBox.StandardButton.Cancel, self)
        buttons.button(QDialogButtonBox.StandardButton.Ok).setText("Import")
        buttons.accepted.connect(self.accept)
        buttons.rejected.connect(self.reject)
        layout = QVBoxLayout(self)
        layout.addWidget(intro)
        layout.addLayout(form)
        layout.addWidget(buttons)

    def _combo(self, name: str, items, current) -> QComboBox:
        combo = QComboBox(self)
        combo.setObjectName(name)
        for data, text in items:
            combo.addItem(str(text), data)
        index = combo.findData(current)
        combo.setCurrentIndex(max(index, 0))
        return combo

    def choice(self) -> ColumnChoice:
        """What the dialog shows chosen now."""
        return ColumnChoice(self.time_column.currentData(), self.value_column.currentData(),
                            self.time_unit.currentData(), self.value_unit.currentData())


def ask_columns(name: str, columns: tuple[str, ...], reason: str, guess: ColumnChoice,
                parent: QWidget | None = None) -> ColumnChoice | None:
    """Show the dialog modally; the choice, or ``None`` when cancelled."""
    dialog = ColumnsDialog(name, columns, reason, guess, parent)
    return dialog.choice() if dialog.exec() == QDialog.DialogCode.Accepted else None
