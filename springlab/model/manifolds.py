"""The invariant manifolds of a saddle: its separatrices, followed by the integrator."""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import numpy as np

from .linearisation import Equilibrium
from .oscillator import check_finite
from .schemes import Scheme
from .simulate import Solution, _check_box, simulate_many

__all__ = ["saddle_manifolds"]


def saddle_manifolds(
    osc: Any,
    eq: Equilibrium,
    *,
    t_end: float,
    dt: float,
    scheme: str | Scheme = "rk4",
    box: Sequence[float] | None = None,
    offset: float = 1e-6,
    t: float = 0.0,
) -> dict[str, list[Solution]]:
    """The separatrices through a saddle: {"unstable": [+, −], "stable": [+, −]}.

    Each branch starts a small step from the saddle along an eigenvector (the
    "+" branch on the side of positive x) and follows the flow: forward in
    time along the eigenvector of the positive eigenvalue for the unstable
    manifold, backward along that of the negative one for the stable manifold,
    so errors shrink instead of growing. The step is ``offset`` times the
    larger side of ``box`` (without a finite box, times max(1, |x|, |v|)): too
    small to see, yet off the point itself. Branches stop when they leave
    ``box`` = (x_min, x_max, v_min, v_max). Integration runs through
    :func:`simulate_many` from time ``t``, so ``osc`` must be an Oscillator.
    """
    if not isinstance(eq, Equilibrium):
        raise ValueError(f"eq must be an Equilibrium; got {type(eq).__name__}")
    if eq.kind != "saddle":
        raise ValueError(f"eq must be a saddle to have stable and unstable manifolds; got a {eq.kind}")
    offset = check_finite("offset", offset, positive=True)
    box_values = _check_box(box)
    sides = (box_values[1] - box_values[0], box_values[3] - box_values[2])
    if box is not None and all(math.isfinite(side) for side in sides):
        size = max(sides)
    else:
        size = max(1.0, abs(eq.x), abs(eq.v))
    distance = offset * size

    real_values = [value.real for value in eq.eigenvalues]
    vectors = np.real(eq.eigenvectors)
    branches: dict[str, list[Solution]] = {}
    for name, column, backward in (
        ("unstable", int(np.argmax(real_values)), False),
        ("stable", int(np.argmin(real_values)), True),
    ):
        direction = vectors[:, column] / np.hypot(*vectors[:, column])
        step = distance * direction
        x0 = [eq.x + step[0], eq.x - step[0]]
        v0 = [eq.v + step[1], eq.v - step[1]]
        branches[name] = simulate_many(osc, x0, v0, t_end, dt, scheme, t0=t, backward=backward, box=box)
    return branches
