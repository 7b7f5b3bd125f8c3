"""Saddle manifolds in the phase plane, traced within a fixed budget.

A periodic law such as the pendulum's has a saddle every 2π, so a wide view
can hold dozens, each with four branches of T/dt steps; tracing them all on
every pan and zoom froze the window for seconds (and, at the step cap, used
gigabytes). So the layer traces the saddles nearest the view's centre, at
most ``MAX_MANIFOLD_SADDLES``, and shortens every branch so that all of them
together take at most ``MANIFOLD_SAMPLE_BUDGET`` samples; ``note`` says when
it did either. Branches are drawn thinned to screen resolution with one-pixel
pens, since dashed wide pens over long paths are what made painting slow.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
import pyqtgraph as pg
from PySide6.QtCore import Qt

from springlab.app.drawing.screen_curve import ScreenCurve
from springlab.app.drawing.theme import Theme
from springlab.model import Equilibrium, Oscillator, Solution, saddle_manifolds

__all__ = ["ManifoldLayer", "MANIFOLD_SAMPLE_BUDGET", "MAX_MANIFOLD_SADDLES", "manifold_plan"]

#: Most samples all branches of all traced saddles may take per redraw.
MANIFOLD_SAMPLE_BUDGET = 200_000
#: Most saddles whose manifolds are traced at once (the ones nearest the view's centre).
MAX_MANIFOLD_SADDLES = 8
#: Branches per saddle: the stable and the unstable manifold, each on both sides.
BRANCHES = 4


def manifold_plan(
    saddles: Sequence[Equilibrium], xlim: tuple[float, float], ylim: tuple[float, float], t_end: float, dt: float,
) -> tuple[list[Equilibrium], int]:
    """The saddles to trace (nearest the view's centre first) and the steps each branch may take."""
    cx, cy = 0.5 * (xlim[0] + xlim[1]), 0.5 * (ylim[0] + ylim[1])
    wx, wy = max(xlim[1] - xlim[0], 1e-300), max(ylim[1] - ylim[0], 1e-300)
    nearest = sorted(saddles, key=lambda eq: math.hypot((eq.x - cx) / wx, (eq.v - cy) / wy))
    chosen = nearest[:MAX_MANIFOLD_SADDLES]
    wanted = max(1, math.ceil(t_end / dt - 1e-9))
    steps = min(wanted, MANIFOLD_SAMPLE_BUDGET // (BRANCHES * max(1, len(chosen))) - 1)
    return chosen, max(1, steps)


def _joined(branches: list[Solution]) -> tuple[np.ndarray, np.ndarray]:
    """Branches end to end, NaN between them (drawn with ``connect="finite"``)."""
    if not branches:
        return np.empty(0), np.empty(0)
    gap = np.array([np.nan])
    xs = np.concatenate([piece for s in branches for piece in (s.x, gap)][:-1])
    vs = np.concatenate([piece for s in branches for piece in (s.v, gap)][:-1])
    return xs, vs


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
        self.branches = {"stable": [], "unstable": []}
        self.saddles = []
        self.note = ""
        for curve in (self.stable, self.unstable):
            if len(curve.samples[0]):
                curve.set_samples(np.empty(0), np.empty(0))
            curve.setVisible(False)  # even empty, a visible curve costs its bounds and a paint each frame

    def draw(
        self, osc: Oscillator, saddles: Sequence[Equilibrium], *, xlim: tuple[float, float],
        ylim: tuple[float, float], t_end: float, dt: float, box: Sequence[float], t: float = 0.0,
    ) -> None:
        """Trace and draw the manifolds of (at most ``MAX_MANIFOLD_SADDLES`` of) ``saddles``."""
        if not saddles:
            self.clear()
            return
        chosen, steps = manifold_plan(saddles, xlim, ylim, t_end, dt)
        branches: dict[str, list[Solution]] = {"stable": [], "unstable": []}
        for eq in chosen:
            traced = saddle_manifolds(osc, eq, t_end=steps * dt, dt=dt, scheme="rk4", box=box, t=t)
            for name in branches:
                branches[name].extend(traced[name])
        self.branches, self.saddles = branches, chosen
        parts = []
        if len(chosen) < len(saddles):
            parts.append(f"Manifolds of the {len(chosen)} of {len(saddles)} saddles nearest the centre")
        if steps * dt < t_end * (1 - 1e-9):
            parts.append(f"Manifolds traced for {steps * dt:.3g} s of T = {t_end:.3g} s")
        self.note = "\n".join(parts)
        for curve, name in ((self.stable, "stable"), (self.unstable, "unstable")):
            curve.set_samples(*_joined(branches[name]))
            curve.setVisible(bool(len(curve.samples[0])))

    def data(self) -> tuple[np.ndarray, np.ndarray]:
        """All samples drawn, stable then unstable, NaN between branches."""
        return _joined(self.branches["stable"] + self.branches["unstable"])
