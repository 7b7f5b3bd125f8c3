"""The saddle manifolds in the phase plane: two curves drawing the engine's ``manifolds`` product.

Branches are drawn thinned to screen resolution with one-pixel pens, since
dashed wide pens over long paths are what made painting slow.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
import pyqtgraph as pg
from PySide6.QtCore import Qt

from springlab.app.compute.manifolds import Manifolds, joined
from springlab.app.drawing.screen_curve import ScreenCurve
from springlab.app.drawing.theme import Theme

if TYPE_CHECKING:
    from springlab.model.equilibria import Equilibrium
    from springlab.model.simulate import Solution

__all__ = ["ManifoldLayer"]


class ManifoldLayer:
    """The stable (dash-dot) and unstable (solid) manifolds of the saddles in view."""

    def __init__(self, plot: pg.PlotWidget) -> None:
        view = plot.getPlotItem().getViewBox()
        # One pass, not bold: separatrices spiral into every sink nearby and must not hide the trajectories.
        self.stable = ScreenCurve(connect="finite", finite=False, bold=False, name="stable manifolds")
        self.unstable = ScreenCurve(connect="finite", finite=False, bold=False, name="unstable manifolds")
        for curve in (self.stable, self.unstable):
            curve.setZValue(-4)
            plot.addItem(curve)
            curve.attach(view)
        #: The traced branches, {"stable": [...], "unstable": [...]}, as the model returned them.
        self.branches: dict[str, list[Solution]] = {"stable": [], "unstable": []}
        #: The saddles traced, nearest the view's centre first.
        self.saddles: list[Equilibrium] = []
        #: Why the drawing is partial ("" when it is not).
        self.note = ""

    def set_theme(self, theme: Theme) -> None:
        # One-pixel (cosmetic) pens: Qt dashes those fast, where a wider dashed pen took seconds.
        self.stable.setPen(pg.mkPen(theme.foreground, width=1, style=Qt.PenStyle.DashDotLine))
        self.unstable.setPen(pg.mkPen(theme.foreground, width=1))

    def clear(self) -> None:
        self.show(Manifolds())

    def show(self, traced: Manifolds) -> None:
        """Draw traced manifolds (none: the layer is emptied and hidden)."""
        self.branches, self.saddles, self.note = traced.branches, list(traced.saddles), traced.note
        for curve, name in ((self.stable, "stable"), (self.unstable, "unstable")):
            xs, vs = joined(traced.branches[name])
            if len(xs) or len(curve.samples[0]):
                curve.set_samples(xs, vs)
            curve.setVisible(bool(len(xs)))  # even empty, a visible curve costs its bounds and a paint each frame

    def data(self) -> tuple[np.ndarray, np.ndarray]:
        """All samples drawn, stable then unstable, NaN between branches."""
        return joined(self.branches["stable"] + self.branches["unstable"])
