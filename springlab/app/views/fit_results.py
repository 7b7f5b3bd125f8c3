"""A fit's outcome as the Fit panel shows it: each value with its ± standard error, and the residuals.

The table reads as Tracker's or Logger Pro's parameter table: the
quantity, its value ± error to the error's two significant digits, its unit.
The residuals (measurement − model) are points against the run's time, on a
plot whose time axis follows x(t)'s, so a pattern in them (a law the model
lacks) lines up with the motion that made it.
"""

from __future__ import annotations

import math
import re

import numpy as np
import pyqtgraph as pg
from PySide6.QtWidgets import QAbstractItemView, QHeaderView, QTableWidget, QTableWidgetItem, QWidget

from springlab.app.drawing.plot_style import apply_theme, configure_plot
from springlab.app.drawing.scatter import Scatter
from springlab.app.drawing.theme import Theme
from springlab.model import Fit
from springlab.model.fit_model import QUANTITIES

__all__ = ["FitTable", "ResidualPlot", "plus_minus", "symbol_of", "unit_of"]

#: How the panel writes each quantity a fit may free; a law's constant is written by its own name.
SYMBOLS = {"m": "m", "k": "k", "b": "b", "A": "A", "omega": "ω", "x0": "x₀", "v0": "v₀", "x_eq": "x_eq",
           "a_offset": "a₀", "t0": "t₀"}


def symbol_of(name: str) -> str:
    return SYMBOLS.get(name, name)


def unit_of(name: str) -> str:
    """The unit in the quantity's description (``QUANTITIES``); a law's constant has none known."""
    match = re.search(r"\[([^\]]+)\]", QUANTITIES.get(name, ""))
    return match.group(1) if match else ""


def plus_minus(value: float, error: float) -> str:
    """``value ± error`` with the error to two significant digits and the value to the same decimal place."""
    if not math.isfinite(error) or error <= 0.0:
        return f"{value:.6g} ± {error:g}"
    digits = max(0, 1 - math.floor(math.log10(error)))
    if digits > 12 or abs(value) >= 1e6 or (value != 0.0 and abs(value) < 1e-4):
        return f"{value:.4e} ± {error:.2g}"
    return f"{value:.{digits}f} ± {error:.{digits}f}"


class FitTable(QTableWidget):
    """One row per free quantity: its symbol, value ± standard error and unit."""

    def __init__(self, parent: QWidget | None = None) -> None:
        super().__init__(0, 3, parent)
        self.setObjectName("fit_results")
        self.setHorizontalHeaderLabels(["", "value ± error", "unit"])
        self.verticalHeader().setVisible(False)
        self.setEditTriggers(QAbstractItemView.EditTrigger.NoEditTriggers)
        self.setSelectionMode(QAbstractItemView.SelectionMode.NoSelection)
        header = self.horizontalHeader()
        header.setSectionResizeMode(0, QHeaderView.ResizeMode.ResizeToContents)
        header.setSectionResizeMode(1, QHeaderView.ResizeMode.Stretch)
        header.setSectionResizeMode(2, QHeaderView.ResizeMode.ResizeToContents)
        self.setToolTip("The fitted quantities with their standard errors (from the Jacobian at the solution)")

    def show_fit(self, result: Fit | None) -> None:
        self.setRowCount(0 if result is None else len(result.free))
        if result is None:
            return
        for row, name in enumerate(result.free):
            for column, text in enumerate((symbol_of(name), plus_minus(result.values[name], result.stderr[name]),
                                           unit_of(name))):
                item = QTableWidgetItem(text)
                item.setToolTip(QUANTITIES.get(name, f"{name}, a constant of the laws"))
                self.setItem(row, column, item)

    def row_texts(self) -> list[tuple[str, str, str]]:
        """What the table shows, row by row (for tests and exports)."""
        return [tuple(self.item(row, column).text() for column in range(3)) for row in range(self.rowCount())]


class ResidualPlot(pg.PlotWidget):
    """Measurement − model against the run's time, with a zero line."""

    def __init__(self, theme: Theme, parent: QWidget | None = None) -> None:
        super().__init__(parent=parent, enableMenu=False)
        configure_plot(self, "fit_residual_plot", "Time t [s]", "Residual [m]")
        self.setToolTip("Residuals: the measurement minus the fitted model. Noise scatters evenly about zero; "
                        "a pattern means the model lacks something (another law, or more freedom).")
        self.points = Scatter(size=3, pen=None)
        self.points.setObjectName("fit_residual_points")
        self.addItem(self.points)
        self.zero = pg.InfiniteLine(pos=0.0, angle=0, movable=False)
        self.addItem(self.zero)
        self.set_theme(theme)

    def set_theme(self, theme: Theme) -> None:
        apply_theme(self, theme)
        self.points.setBrush(pg.mkBrush(theme.measurement))
        self.zero.setPen(pg.mkPen(theme.foreground, width=1))

    def show_residuals(self, t: np.ndarray | None, residuals: np.ndarray | None, unit: str = "m") -> None:
        self.getPlotItem().setLabel("left", f"Residual [{unit}]")
        if t is None or residuals is None:
            self.points.setData([], [])
            return
        self.points.setData(t, residuals)
        spread = float(np.max(np.abs(residuals))) if len(residuals) else 1.0
        self.getPlotItem().getViewBox().setYRange(-spread * 1.1 or -1.0, spread * 1.1 or 1.0, padding=0)
