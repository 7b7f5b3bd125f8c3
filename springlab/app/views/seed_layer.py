"""Draw seeded trajectories in a plot: one curve per seed, styled by its palette slot.

Colours come from the theme's colour-blind-safe palette, where a style slot is
the same colour family in every theme (so a seed keeps its family when the
theme changes); once every colour is taken, styles repeat the colours with
another dash pattern. The selected seed is drawn on top and wider.
"""

from __future__ import annotations

import pyqtgraph as pg
from PySide6.QtCore import Qt
from PySide6.QtGui import QColor

from springlab.app.compute.seed_runs import SeedRun
from springlab.app.drawing.screen_curve import ScreenCurve
from springlab.app.drawing.theme import Theme
from springlab.app.state.seeds import Seed

__all__ = ["SeedLayer", "seed_colour", "seed_dash"]

#: With more seeds than this, unselected ones are drawn in one pass, not bold.
BOLD_LIMIT = 8
#: Most samples all seeds' curves in one plot draw together (each gets at least ``MIN_POINTS_PER_SEED``).
DRAWN_POINTS_BUDGET = 300_000
MIN_POINTS_PER_SEED = 5_000
DASHES = (Qt.PenStyle.SolidLine, Qt.PenStyle.DashLine, Qt.PenStyle.DotLine, Qt.PenStyle.DashDotLine)


def seed_colour(theme: Theme, style: int) -> QColor:
    """The colour of palette slot ``style`` in ``theme``: its family's variant for that theme."""
    return QColor(theme.seed_colours[style % len(theme.seed_colours)])


def seed_dash(theme: Theme, style: int) -> Qt.PenStyle:
    """Solid for the first round of colours, then another dash pattern for each round after."""
    return DASHES[(style // len(theme.seed_colours)) % len(DASHES)]


class SeedLayer:
    """The seeds' curves (and, in the phase plane, their start markers) in one plot."""

    def __init__(self, plot: pg.PlotWidget, axes: str, theme: Theme) -> None:
        self._plot = plot
        self._view = plot.getPlotItem().getViewBox()
        self._axes = axes  # "phase": (x, v); "time": (t, x)
        self.theme = theme
        self.curves: dict[int, ScreenCurve] = {}
        self._seeds: dict[int, Seed] = {}
        self._styled: dict[int, tuple] = {}  # what each curve was last styled with
        self.selected_id: int | None = None
        self.starts = pg.ScatterPlotItem(size=11, symbol="o") if axes == "phase" else None
        self._starts_key: tuple | None = None  # what the start markers show, and how
        if self.starts is not None:
            self.starts.setZValue(15)
            plot.addItem(self.starts)

    def show(self, seeds: tuple[Seed, ...], runs: dict[int, SeedRun]) -> None:
        """Draw ``runs`` (of the visible ``seeds``); remove curves of seeds that are gone."""
        self._seeds = {seed.id: seed for seed in seeds}
        for seed_id in list(self.curves):
            if seed_id not in runs:
                self._plot.removeItem(self.curves.pop(seed_id))
                self._styled.pop(seed_id, None)
        share = max(MIN_POINTS_PER_SEED, DRAWN_POINTS_BUDGET // max(1, len(runs)))
        for seed_id, run in runs.items():
            curve = self.curves.get(seed_id)
            if curve is None:
                curve = ScreenCurve(min_px=2.5, bold=False, increasing=self._axes == "time")
                curve.attach(self._view)
                self._plot.addItem(curve)
                self.curves[seed_id] = curve
            curve.max_points = share
            if self._axes == "phase":
                curve.set_samples(run.x, run.v)
            else:
                curve.set_samples(run.t, run.x)
            if curve.toolTip() != run.stop_reason:
                curve.setToolTip(run.stop_reason)
        self.restyle()
        if self.starts is not None:
            shown = [self._seeds[i] for i in runs]
            key = (self.theme, tuple((s.id, s.x0, s.v0, s.style) for s in shown))
            if key == self._starts_key:
                return  # a parameter change moves no start: rebuilding the markers would be wasted
            self._starts_key = key
            self.starts.setVisible(bool(shown))  # even empty, a scatter item costs a paint (~0.15 ms)
            self.starts.setData(
                [s.x0 for s in shown], [s.v0 for s in shown],
                brush=[pg.mkBrush(seed_colour(self.theme, s.style)) for s in shown],
                pen=pg.mkPen(self.theme.foreground, width=1),
                data=[s.id for s in shown],
            )

    def restyle(self, theme: Theme | None = None, selected_id: int | None = ...) -> None:
        if theme is not None:
            self.theme = theme
        if selected_id is not ...:
            self.selected_id = selected_id
        few = len(self.curves) <= BOLD_LIMIT
        for seed_id, curve in self.curves.items():
            seed = self._seeds[seed_id]
            selected = seed_id == self.selected_id
            key = (self.theme.name, seed.style, selected, self.selected_id is None, few)
            if self._styled.get(seed_id) == key:
                continue  # restyling every frame would cost more than drawing
            self._styled[seed_id] = key
            curve.bold = selected or (self.selected_id is None and few)
            colour, dash = seed_colour(self.theme, seed.style), seed_dash(self.theme, seed.style)
            curve.setPen(pg.mkPen(colour, width=1, style=dash))
            curve.setZValue(12 if selected else 5)
            curve.setOpacity(1.0 if selected or self.selected_id is None else 0.45)
