"""Where the energy goes: K, U and E against time, the works of damping and driving, live bars.

The numbers come from the model's energy budget (``compute/energy.py``);
this panel only draws them. The bars show the split at the playback cursor, as PhET's
energy charts do: kinetic + potential = total, and what the damping has
turned into heat and the driving has put in since t = 0.

The budget is the engine's ``energy`` product, wanted while the panel is
on screen. A long run's budget is computed off the GUI thread; meanwhile
the previous curves stay faded under a "computing…" note.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np
import pyqtgraph as pg
from PySide6.QtCore import Qt
from PySide6.QtGui import QFontMetrics
from PySide6.QtWidgets import QBoxLayout, QWidget

from springlab.app.compute.energy import EnergyView
from springlab.app.compute.engine import Engine
from springlab.app.compute.products import Result
from springlab.app.drawing.overlay_note import OverlayNote
from springlab.app.drawing.plot_style import (
    QWIDGETSIZE_MAX,
    apply_font_size,
    apply_theme,
    configure_plot,
    label_axes,
    top_above_legend,
)
from springlab.app.drawing.screen_curve import ScreenCurve
from springlab.app.drawing.theme import Theme
from springlab.app.views.side_panel import PENDING_OPACITY, SidePanel

if TYPE_CHECKING:
    from springlab.model.energy import EnergyBudget

__all__ = ["EnergyPanel", "TERMS", "style_legend", "PENDING_OPACITY"]

#: The bar chart beside the curves, this wide [px], in a panel at least ``BESIDE_MIN_WIDTH`` wide;
#: under them in a narrower one, with a share of its height (at least ``BARS_MIN_HEIGHT``).
BARS_WIDTH = 260
BESIDE_MIN_WIDTH = 620
BARS_HEIGHT_SHARE = 0.35
BARS_MIN_HEIGHT = 120
#: The bar chart's y label, in full and short (for a plot too short to hold the full one).
BARS_LABELS = ("Energy E [J]", "E [J]")
#: Where the legend sits in the curves' plot, from its top left [px].
LEGEND_OFFSET = (60, 4)

#: Least and most of the curves' plot height kept above the data for the legend.
LEGEND_SHARE = (0.15, 0.6)
#: Room between the legend's bottom and the highest curve [px].
LEGEND_GAP_PX = 6
#: (key, legend name, bar label) of each term, in drawing order.
TERMS = (
    ("kinetic", "Kinetic K = ½mv²", "K"),
    ("potential", "Potential U", "U"),
    ("total", "Total E = K + U", "E"),
    ("dissipated", "Lost to damping −W_b", "heat"),
    ("driving_work", "Work by driving W_F", "W_F"),
)


def _colours(theme: Theme) -> dict[str, str]:
    palette = theme.seed_colours
    return {"kinetic": palette[0], "potential": palette[1], "total": theme.main_curve,
            "dissipated": palette[2], "driving_work": palette[3]}


def style_legend(legend: pg.LegendItem, theme: Theme) -> None:
    """Legend text in the theme's foreground on a translucent backdrop (existing entries too)."""
    legend.setLabelTextColor(theme.foreground)
    for _sample, label in legend.items:
        label.setText(label.text, color=theme.foreground)
    backdrop = pg.mkColor(theme.background)
    backdrop.setAlpha(210)
    legend.setBrush(pg.mkBrush(backdrop))
    legend.setPen(pg.mkPen(theme.foreground, width=0.5))


def _padded(low: float, high: float, below: float, above: float) -> tuple[float, float]:
    """``low`` and ``high`` widened by these fractions of their span, where that stays a finite range.

    A run that blew up spans energies near the largest float, where the padding itself would overflow.
    """
    span = (high - low) or 1.0
    bottom, top = low - below * span, high + above * span
    if math.isfinite(bottom) and math.isfinite(top) and math.isfinite(top - bottom):
        return bottom, top
    return low, high


class EnergyPanel(SidePanel):
    """Energy [J] against time for the main trajectory, and a bar chart of the split at the cursor."""

    def __init__(self, theme: Theme, engine: Engine, parent: QWidget | None = None) -> None:
        super().__init__(engine, theme, "energy", ("Time t [s]", "Energy E [J]"),
                         "Kinetic, potential and total energy of the main trajectory, and the work done by "
                         "damping and driving. Drag to pan, wheel to zoom.", parent, status=False,
                         by_visibility=False)
        self.budget: EnergyBudget | None = None
        self.terms: dict[str, np.ndarray] = {}
        self.index = 0
        self._fitted: tuple[float, float] | None = None  # the energy axis' bottom and the highest term fitted
        self.legend = self.plot.getPlotItem().addLegend(offset=LEGEND_OFFSET, labelTextSize="9pt", colCount=3)
        self.legend.layout.setVerticalSpacing(0)  # one column of five rows in a narrow dock: as short as it reads
        self.legend.layout.setContentsMargins(4, 2, 4, 2)
        view = self.plot.getPlotItem().getViewBox()
        self.curves: dict[str, ScreenCurve] = {}
        for key, name, _ in TERMS:
            curve = ScreenCurve(name=name, bold=key == "total", increasing=True)
            curve.attach(view)
            self.plot.addItem(curve)
            self.curves[key] = curve
        self.cursor = pg.InfiniteLine(angle=90, movable=False)
        self.cursor.setZValue(30)
        self.plot.addItem(self.cursor)

        self.bars_plot = pg.PlotWidget(self)
        configure_plot(self.bars_plot, "energy_bars", "", BARS_LABELS[0])
        self.bars_plot.setToolTip("The energy at the playback time: K + U = E; heat is what the damping took out "
                                  "since t = 0, W_F what the driving put in")
        self.bars_plot.setMouseEnabled(x=False, y=False)
        self.bars_plot.getPlotItem().showGrid(x=False, y=True, alpha=0.25)
        self.bars = pg.BarGraphItem(x=np.arange(len(TERMS)), height=np.zeros(len(TERMS)), width=0.7)
        self.bars_plot.addItem(self.bars)
        self.zero_line = pg.InfiniteLine(pos=0, angle=0, movable=False)
        self.bars_plot.addItem(self.zero_line)
        axis = self.bars_plot.getPlotItem().getAxis("bottom")
        axis.setTicks([[(i, label) for i, (_, _, label) in enumerate(TERMS)]])
        self.bars_plot.setXRange(-0.6, len(TERMS) - 0.4, padding=0)
        self.bars_plot.setFixedWidth(BARS_WIDTH)
        self.bars_plot.getPlotItem().getViewBox().sigResized.connect(self._fit_bars_label)
        curves_view = self.plot.getPlotItem().getViewBox()
        curves_view.sigResized.connect(self._show_fitted)
        curves_view.sigRangeChangedManually.connect(self._forget_fit)

        self.body.removeWidget(self.plot)
        self.split_layout = QBoxLayout(QBoxLayout.Direction.LeftToRight)
        self.split_layout.addWidget(self.plot, 1)
        self.split_layout.addWidget(self.bars_plot)
        self.body.addLayout(self.split_layout, 1)
        self.note = OverlayNote(self.plot, "energy_note")
        self.product = self.subscribe("energy", self._draw, self._failed, follow=True)
        self.product.pending_changed.connect(self._show_pending)
        self.set_theme(theme)

    def restyle(self) -> None:
        theme = self.theme
        colours = _colours(theme)
        apply_theme(self.bars_plot, theme)
        for key, curve in self.curves.items():
            style = Qt.PenStyle.DashLine if key in ("dissipated", "driving_work") else Qt.PenStyle.SolidLine
            curve.setPen(pg.mkPen(colours[key], width=1, style=style))
        style_legend(self.legend, theme)
        self.cursor.setPen(pg.mkPen(theme.foreground, width=2))
        self.zero_line.setPen(pg.mkPen(theme.foreground, width=1))
        self.bars.setOpts(brushes=[pg.mkBrush(colours[key]) for key, _, _ in TERMS],
                          pens=[pg.mkPen(theme.foreground, width=1) for _ in TERMS])
        self.note.set_theme(theme)

    def set_font_size(self, point_size: float) -> None:
        for plot in (self.plot, self.bars_plot):
            apply_font_size(plot, point_size)
        self._fit_legend()
        self._fit_bars_label()
        self._show_fitted()

    def resizeEvent(self, event) -> None:
        """The bars beside the curves in a wide panel, under them in a narrow one; the legend wraps to fit."""
        super().resizeEvent(event)
        layout = self.split_layout
        beside = self.width() >= BESIDE_MIN_WIDTH
        direction = QBoxLayout.Direction.LeftToRight if beside else QBoxLayout.Direction.TopToBottom
        if layout.direction() != direction:
            layout.setDirection(direction)
            if beside:
                self.bars_plot.setMinimumHeight(0)
                self.bars_plot.setMaximumHeight(QWIDGETSIZE_MAX)
                self.bars_plot.setFixedWidth(BARS_WIDTH)
            else:
                self.bars_plot.setMinimumWidth(0)
                self.bars_plot.setMaximumWidth(QWIDGETSIZE_MAX)
        if not beside:
            self.bars_plot.setFixedHeight(int(max(BARS_HEIGHT_SHARE * self.height(), BARS_MIN_HEIGHT)))
        self._fit_legend()
        self._fit_bars_label()
        self._show_fitted()

    def _fit_bars_label(self, *_args) -> None:
        """The bars' y label in full where their plot area is tall enough for it, else its short form.

        The label is drawn in its own (HTML) font size: the full text's length is scaled from the drawn one's.
        """
        item = self.bars_plot.getPlotItem()
        axis = item.getAxis("left")
        metrics = QFontMetrics(axis.label.font())
        drawn = axis.label.boundingRect().width()
        wide = drawn * metrics.horizontalAdvance(BARS_LABELS[0]) / max(metrics.horizontalAdvance(axis.labelText), 1)
        label_axes(self.bars_plot, "", BARS_LABELS[0] if wide <= item.getViewBox().height() else BARS_LABELS[1])

    def _fit_legend(self) -> None:
        """As many legend columns (at most three) as fit beside the legend's offset in the curves' plot."""
        room = self.plot.width() - self.plot.getPlotItem().getAxis("left").width() - LEGEND_OFFSET[0] - 8
        for columns in (3, 2, 1):
            if self.legend.columnCount != columns:
                self.legend.setColumnCount(columns)
            self.legend.layout.activate()
            if self.legend.layout.preferredWidth() <= room:
                break

    def _show_pending(self, waiting: bool) -> None:
        if not waiting:
            return  # the result (or a failure) says what comes next
        for item in (*self.curves.values(), self.bars, self.cursor):
            item.setOpacity(PENDING_OPACITY)
        samples = self.engine.session.run.steps + 1
        shown = " (faded: the previous run)" if self.budget is not None else ""
        self.note.show_text(f"Computing the energy of {samples:,} samples…{shown}")

    def _failed(self, message: str) -> None:
        self.note.show_text(f"Energy failed: {message}")

    def _draw(self, result: Result) -> None:
        view: EnergyView = result.value
        budget = view.budget
        self.budget, self.terms = budget, view.terms
        for key, curve in self.curves.items():
            curve.set_samples(budget.t, view.terms[key])
            curve.setOpacity(1.0)
        self.bars.setOpacity(1.0)
        self.cursor.setOpacity(1.0)
        self.note.show_text("")
        low, high = view.low, view.high
        self.plot.setXRange(float(budget.t[0]), float(budget.t[-1]), padding=0)
        self._fitted = (_padded(low, high, 0.05, 0.0)[0], high)
        self._show_fitted()
        self.bars_plot.setYRange(*_padded(low, high, 0.05, 0.05), padding=0)
        self.show_index(min(self.index, len(budget.t) - 1))

    def _forget_fit(self, *_args) -> None:
        self._fitted = None

    def _show_fitted(self, *_args) -> None:
        """The energy axis from the lowest term to the highest, with room above them for the legend.

        The legend takes the plot's top rows (more of them in a narrow dock, where it has one column):
        the curves stay below it, until the user pans or zooms.
        """
        if self._fitted is None:
            return
        bottom, high = self._fitted
        self.plot.setYRange(bottom, top_above_legend(self.plot, bottom, high, LEGEND_GAP_PX, LEGEND_SHARE), padding=0)

    def show_index(self, index: int) -> None:
        """Bars and cursor at sample ``index`` of the budget."""
        self.index = index
        budget = self.budget
        if budget is None:
            return
        index = min(max(index, 0), len(budget.t) - 1)
        self.cursor.setValue(float(budget.t[index]))
        self.bars.setOpts(height=self.split(index))

    def release(self) -> None:
        """Drop the drawn budget (a hidden panel's old run); the next one is drawn when the panel is shown."""
        self.note.show_text("")
        self.budget, self.terms, self._fitted = None, {}, None
        empty = np.empty(0)
        for curve in self.curves.values():
            curve.set_samples(empty, empty)
        self.bars.setOpts(height=np.zeros(len(TERMS)))

    def split(self, index: int) -> np.ndarray:
        """The bar heights at sample ``index``: K, U, E, heat and W_F [J]."""
        return np.array([float(self.terms[key][index]) for key, _, _ in TERMS])

    def shutdown(self) -> None:
        self.product.drop()
