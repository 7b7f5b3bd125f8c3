"""A fit's outcome as the Fit panel's table shows it: each value with its ± standard error and unit.

The table reads as Tracker's or Logger Pro's parameter table: the
quantity, its value ± error to the error's two significant digits, its unit.
"""

from __future__ import annotations

import math
import re
from typing import TYPE_CHECKING

from PySide6.QtCore import Qt
from PySide6.QtWidgets import QAbstractItemView, QHeaderView, QTableWidget, QTableWidgetItem, QWidget

from springlab.app.compute.fitting import described

if TYPE_CHECKING:
    from springlab.model.fit import Fit

__all__ = ["FitTable", "plus_minus", "symbol_of", "unit_of"]

#: How the panel writes each quantity a fit may free; a law's constant is written by its own name.
SYMBOLS = {"m": "m", "k": "k", "b": "b", "A": "A", "omega": "ω", "x0": "x₀", "v0": "v₀", "x_eq": "x_eq",
           "a_offset": "a₀", "t0": "t₀"}


def symbol_of(name: str) -> str:
    return SYMBOLS.get(name, name)


def unit_of(name: str) -> str:
    """The unit in the quantity's description (``described``); a law's constant has none known."""
    match = re.search(r"\[([^\]]+)\]", described(name))
    return match.group(1) if match else ""


def plus_minus(value: float, error: float) -> str:
    """``value ± error`` with the error to two significant digits and the value to the same decimal place."""
    if not math.isfinite(error) or error <= 0.0:
        return f"{value:.6g} ± {error:g}"
    digits = max(0, 1 - math.floor(math.log10(error)))
    if digits > 12 or abs(value) >= 1e6 or (value != 0.0 and abs(value) < 1e-4):
        return f"{value:.4e} ± {error:.2g}"
    return f"{value:.{digits}f} ± {error:.{digits}f}"


#: Rows the table is tall enough for without scrolling.
MAX_ROWS_SHOWN = 5


class FitTable(QTableWidget):
    """One row per free quantity: its symbol, then its value ± standard error and unit."""

    def __init__(self, parent: QWidget | None = None) -> None:
        super().__init__(0, 2, parent)
        self.setObjectName("fit_results")
        self.setHorizontalHeaderLabels(["", "value ± error"])
        self.horizontalHeader().setVisible(False)  # the rows say what they are: room for one more
        self.verticalHeader().setVisible(False)
        self.verticalHeader().setDefaultSectionSize(self.fontMetrics().height() + 6)
        self.setWordWrap(False)
        self.setTextElideMode(Qt.TextElideMode.ElideNone)
        self.setHorizontalScrollBarPolicy(Qt.ScrollBarPolicy.ScrollBarAsNeeded)
        self.setEditTriggers(QAbstractItemView.EditTrigger.NoEditTriggers)
        self.setSelectionMode(QAbstractItemView.SelectionMode.NoSelection)
        header = self.horizontalHeader()
        header.setSectionResizeMode(0, QHeaderView.ResizeMode.ResizeToContents)
        header.setStretchLastSection(True)
        self.setToolTip("The fitted quantities with their standard errors (from the Jacobian at the solution)")

    def show_fit(self, result: Fit | None) -> None:
        rows = 0 if result is None else len(result.free)
        self.setRowCount(rows)
        shown = min(max(rows, 1), MAX_ROWS_SHOWN)  # more rows scroll
        self.setMinimumHeight(shown * self.verticalHeader().defaultSectionSize() + 2 * self.frameWidth())
        if result is None:
            return
        for row, name in enumerate(result.free):
            value = f"{plus_minus(result.values[name], result.stderr[name])} {unit_of(name)}".rstrip()
            for column, text in enumerate((symbol_of(name), value)):
                item = QTableWidgetItem(text)
                item.setToolTip(described(name))
                self.setItem(row, column, item)

    def row_texts(self) -> list[tuple[str, str]]:
        """What the table shows, row by row (for tests and exports)."""
        return [(self.item(row, 0).text(), self.item(row, 1).text()) for row in range(self.rowCount())]
