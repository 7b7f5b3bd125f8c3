"""Saddle manifolds in the phase plane, traced within a fixed budget.

A periodic law such as the pendulum's has a saddle every 2π, so a wide view
can hold dozens, each with four branches of T/dt steps; tracing them all on
every pan and zoom froze the window for seconds (and, at the step cap, used
gigabytes). So only the saddles nearest the view's centre are traced, at
most ``MAX_MANIFOLD_SADDLES``, and every branch is shortened so that all of
them together take at most ``MANIFOLD_SAMPLE_BUDGET`` samples; ``note`` says
when either happened.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from springlab.model import Equilibrium, Oscillator, Solution, saddle_manifolds

__all__ = ["Manifolds", "trace_manifolds", "manifold_plan", "joined", "MANIFOLD_SAMPLE_BUDGET",
           "MAX_MANIFOLD_SADDLES"]

#: Most samples all branches of all traced saddles may take per redraw.
MANIFOLD_SAMPLE_BUDGET = 200_000
#: Most saddles whose manifolds are traced at once (the ones nearest the view's centre).
MAX_MANIFOLD_SADDLES = 8
#: Branches per saddle: the stable and the unstable manifold, each on both sides.
BRANCHES = 4


@dataclass(frozen=True, eq=False)
class Manifolds:
    """The traced branches ({"stable": [...], "unstable": [...]}), the saddles traced and why it is partial."""

    branches: dict[str, list[Solution]] = field(default_factory=lambda: {"stable": [], "unstable": []})
    saddles: tuple[Equilibrium, ...] = ()
    note: str = ""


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


def joined(branches: list[Solution]) -> tuple[np.ndarray, np.ndarray]:
    """Branches end to end, NaN between them (drawn with ``connect="finite"``)."""
    if not branches:
        return np.empty(0), np.empty(0)
    gap = np.array([np.nan])
    xs = np.concatenate([piece for s in branches for piece in (s.x, gap)][:-1])
    vs = np.concatenate([piece for s in branches for piece in (s.v, gap)][:-1])
    return xs, vs


def trace_manifolds(
    osc: Oscillator, saddles: Sequence[Equilibrium], *, xlim: tuple[float, float], ylim: tuple[float, float],
    t_end: float, dt: float, box: Sequence[float], t: float = 0.0,
) -> Manifolds:
    """The manifolds of (at most ``MAX_MANIFOLD_SADDLES`` of) ``saddles``, stopped at ``box``."""
    if not saddles:
        return Manifolds()
    chosen, steps = manifold_plan(saddles, xlim, ylim, t_end, dt)
    branches: dict[str, list[Solution]] = {"stable": [], "unstable": []}
    for eq in chosen:
        traced = saddle_manifolds(osc, eq, t_end=steps * dt, dt=dt, scheme="rk4", box=box, t=t)
        for name in branches:
            branches[name].extend(traced[name])
    parts = []
    if len(chosen) < len(saddles):
        parts.append(f"Manifolds of the {len(chosen)} of {len(saddles)} saddles nearest the centre")
    if steps * dt < t_end * (1 - 1e-9):
        parts.append(f"Manifolds traced for {steps * dt:.3g} s of T = {t_end:.3g} s")
    return Manifolds(branches, tuple(chosen), "\n".join(parts))
