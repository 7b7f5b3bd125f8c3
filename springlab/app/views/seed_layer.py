"""Draw seeded trajectories in a plot, each in the colour of its palette slot.

Colours come from the theme's colour-blind-safe palette, where a style slot is
the same colour family in every theme (so a seed keeps its family when the
theme changes); once every colour is taken, styles repeat the colours with
another dash pattern. The selected seed is drawn on top and bold, the others
faded. All seeds but the selected one are one item (``CurveBundle``): one paint
call for all of them, where a curve item per seed pays pyqtgraph's data update,
bounds, signals and the scene's paint of each item.
"""

from __future__ import annotations

import pyqtgraph as pg
from PySide6.QtCore import Qt
from PySide6.QtGui import QColor, QPen

from springlab.app.compute.seed_runs import SeedRun
from springlab.app.drawing.curve_bundle import CurveBundle, Polyline
from springlab.app.drawing.scatter import Scatter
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
    """The seeds' curves (and, in the phase plane, their start markers) in one plot.

    ``curves`` holds each shown seed's line (its samples, pen and tooltip, the
    reason it stopped); ``under`` draws all but the selected seed, ``over``
    the selected one, above the main curve.
    """

    def __init__(self, plot: pg.PlotWidget, axes: str, theme: Theme) -> None:
        self._plot = plot
        self._axes = axes  # "phase": (x, v); "time": (t, x)
        self.theme = theme
        self.curves: dict[int, Polyline] = {}
        self._seeds: dict[int, Seed] = {}
        self._pens: dict[tuple, QPen] = {}  # by (theme, style): a parameter change makes no pen
        self.selected_id: int | None = None
        view = plot.getPlotItem().getViewBox()
        self.under = CurveBundle(min_px=2.5, increasing=axes == "time")
        self.over = CurveBundle(min_px=2.5, increasing=axes == "time", bold=True)
        for bundle, z in ((self.under, 5), (self.over, 12)):
            bundle.setZValue(z)
            bundle.attach(view)
            plot.addItem(bundle)
        self.starts = Scatter(size=11, symbol="o") if axes == "phase" else None
        self._starts_key: tuple | None = None  # what the start markers show, and how
        if self.starts is not None:
            self.starts.setZValue(15)
            plot.addItem(self.starts)

    def show(self, seeds: tuple[Seed, ...], runs: dict[int, SeedRun]) -> None:
        """Draw ``runs`` (of the visible ``seeds``) instead of the curves before."""
        self._seeds = {seed.id: seed for seed in seeds}
        phase = self._axes == "phase"
        self.curves = {
            seed_id: Polyline(run.x, run.v, self._pen(self._seeds[seed_id].style), run.stop_reason) if phase
            else Polyline(run.t, run.x, self._pen(self._seeds[seed_id].style), run.stop_reason)
            for seed_id, run in runs.items()
        }
        share = max(MIN_POINTS_PER_SEED, DRAWN_POINTS_BUDGET // max(1, len(runs)))
        self.under.max_points = self.over.max_points = share
        self._place()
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
        """Draw in ``theme`` and with ``selected_id`` (None: no seed) on top; either may stay as it is."""
        if theme is not None:
            self.theme = theme
            for seed_id, curve in self.curves.items():
                curve.pen = self._pen(self._seeds[seed_id].style)
            self.under.restyled()
            self.over.restyled()
        if selected_id is not ...:
            self.selected_id = selected_id
        self._place()

    def is_bold(self, seed_id: int) -> bool:
        """Whether the seed's curve is drawn bold: the selected one, or all while few and none is selected."""
        bundle = self.over if seed_id in self.over.lines else self.under
        return seed_id in bundle.lines and bundle.bold

    def is_on_top(self, seed_id: int) -> bool:
        """Whether the seed's curve is drawn above the main curve (the selected seed is)."""
        return seed_id in self.over.lines

    def _place(self) -> None:
        """The selected seed in ``over``, the rest in ``under``: bold while few, faded while one is selected."""
        selected = self.selected_id if self.selected_id in self.curves else None
        self.under.bold = self.selected_id is None and len(self.curves) <= BOLD_LIMIT
        opacity = 1.0 if self.selected_id is None else 0.45
        if self.under.opacity() != opacity:
            self.under.setOpacity(opacity)  # through pyqtgraph's itemChange: not free
        self.under.set_lines({i: curve for i, curve in self.curves.items() if i != selected})
        self.over.set_lines({selected: self.curves[selected]} if selected is not None else {})

    def _pen(self, style: int) -> QPen:
        key = (self.theme.name, style)
        pen = self._pens.get(key)
        if pen is None:
            pen = self._pens[key] = pg.mkPen(seed_colour(self.theme, style), width=1,
                                             style=seed_dash(self.theme, style))
        return pen
