"""Equilibria of the phase plane: where they are, what kind, and a saddle's manifolds.

Everything here reads the system only through ``osc.rhs([x, v], t)`` (evaluated
on arrays), so a nonlinear spring or damper law needs no change here. The state
is (position, velocity): x' = v, so every equilibrium lies on v = 0.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import numpy as np

from .field import _check_limits
from .linearisation import (
    JACOBIAN_ABS_STEP,
    JACOBIAN_REL_STEP,
    KINDS,
    Equilibrium,
    check_rhs,
    classify,
    jacobian,
    jacobians,
    oriented_equilibrium,
)
from .manifolds import saddle_manifolds
from .oscillator import check_finite

__all__ = ["Equilibrium", "jacobian", "classify", "find_equilibria", "saddle_manifolds", "KINDS",
           "JACOBIAN_REL_STEP", "JACOBIAN_ABS_STEP"]

#: Most samples ``find_equilibria`` may take along x.
MAX_EQUILIBRIUM_SAMPLES = 1_000_000

#: Root refinement stops when a bracket or step is below this times the size of xlim.
_ROOT_TOLERANCE = 1e-12
_MAX_REFINEMENTS = 200


# -- locating equilibria --------------------------------------------------
def _acceleration(osc: Any, xs: np.ndarray, t: float) -> np.ndarray:
    with np.errstate(over="ignore", invalid="ignore"):
        return np.asarray(osc.rhs(np.stack([xs, np.zeros_like(xs)]), t)[1], dtype=float)


def _refine(
    osc: Any, a: np.ndarray, b: np.ndarray, fa: np.ndarray, fb: np.ndarray, t: float, tolerance: float
) -> np.ndarray:
    """Shrink every bracket [a, b] (g changes sign inside) at once to its root.

    Illinois false position: superlinear for a smooth g (one step for a
    linear one), every fourth step a bisection so that any sign change, even
    a jump, is still bracketed and halved. Stops at a bracket or step below
    ``tolerance``. Returns the roots; NaN where g could not be evaluated.
    """
    a, b, fa, fb = a.copy(), b.copy(), fa.copy(), fb.copy()
    root = np.full(len(a), np.inf)  # no estimate yet: the first step never counts as small
    active = np.ones(len(a), dtype=bool)
    lost = np.zeros(len(a), dtype=bool)
    side = np.zeros(len(a), dtype=np.int8)  # which end moved last: -1 a, +1 b
    for iteration in range(_MAX_REFINEMENTS):
        if iteration % 4 == 3:
            c = 0.5 * (a + b)
        else:
            scale = np.maximum(np.abs(fa), np.abs(fb))  # > 0: fa and fb differ in sign
            wa, wb = fa / scale, fb / scale
            c = b - wb / (wb - wa) * (b - a)
        c = np.where(active, c, root)
        fc = _acceleration(osc, c, t)
        step = np.abs(c - root)
        root = c
        lost |= active & ~np.isfinite(fc)
        active &= np.isfinite(fc)
        same_as_b = active & (np.signbit(fc) == np.signbit(fb)) & (fc != 0)
        same_as_a = active & ~same_as_b & (fc != 0)
        # Illinois: an end kept twice in a row has its value halved, so it cannot stall the iteration.
        fa = np.where(same_as_b & (side == 1), 0.5 * fa, fa)
        fb = np.where(same_as_a & (side == -1), 0.5 * fb, fb)
        b, fb = np.where(same_as_b, c, b), np.where(same_as_b, fc, fb)
        a, fa = np.where(same_as_a, c, a), np.where(same_as_a, fc, fa)
        side = np.where(same_as_b, 1, np.where(same_as_a, -1, side)).astype(np.int8)
        active &= (fc != 0) & (np.abs(b - a) > tolerance) & (step > tolerance)
        if not active.any():
            break
    root[lost] = np.nan
    return root


def _check_samples(samples: object) -> int:
    if (
        isinstance(samples, bool)
        or not isinstance(samples, (int, np.integer))
        or not 2 <= samples <= MAX_EQUILIBRIUM_SAMPLES
    ):
        raise ValueError(f"samples must be an integer from 2 to {MAX_EQUILIBRIUM_SAMPLES:,}; got {samples!r}")
    return int(samples)


def find_equilibria(
    osc: Any, xlim: Sequence[float], t: float = 0.0, samples: int = 2001, max_count: int | None = None,
) -> list[Equilibrium]:
    """Every equilibrium with x in ``xlim``, sorted by x, each classified by its Jacobian.

    Since x' = v, an equilibrium is a zero of the acceleration g(x) = a(x, 0, t)
    on v = 0: g is sampled at ``samples`` points, every sign change is refined
    to about 1e-12 of the size of ``xlim``, and samples where g is exactly 0
    count too. A root where g touches zero without changing sign is found only
    if it falls on a sample. For a driven system these are the equilibria of
    the field frozen at time ``t`` (where the phase-plane arrows vanish at that
    instant), not fixed points of the motion.

    Where g vanishes on a run of samples (k = 0 without driving: a line of
    equilibria), that run gives a single "degenerate" equilibrium at its point
    nearest x = 0. ``osc`` may be any object with an ``rhs(state, t)`` method
    that works elementwise on arrays. A point whose Jacobian overflows cannot
    be classified and is left out. ``max_count`` keeps only that many, the
    nearest the middle of ``xlim`` (a periodic law in a wide view has
    hundreds), and classifies only those.
    """
    check_rhs(osc)
    low, high = _check_limits("xlim", xlim)
    t = check_finite("t", t)
    samples = _check_samples(samples)
    if max_count is not None and (isinstance(max_count, bool) or not isinstance(max_count, (int, np.integer))
                                  or max_count < 1):
        raise ValueError(f"max_count must be a positive integer or None; got {max_count!r}")
    linear = _linear_root(osc, t)
    if linear is not None:  # the lesson's laws: g(x) = (F(t) - k·x)/m has one root, found exactly
        found = _linear_equilibrium(osc, linear) if low <= linear <= high else None
        return [found] if found is not None else []
    xs = np.linspace(low, high, samples)
    g = _acceleration(osc, xs, t)
    finite = np.isfinite(g)
    zero = g == 0
    width = max(abs(low), abs(high), high - low)

    found: list[tuple[float, str | None]] = []
    # Runs of exact zeros: one isolated zero is an ordinary root, a longer run a line of equilibria.
    if zero.any():
        edges = np.diff(np.concatenate([[0], zero.astype(np.int8), [0]]))
        starts, ends = np.flatnonzero(edges == 1), np.flatnonzero(edges == -1) - 1
        for start, end in zip(starts, ends, strict=True):
            if start == end:
                found.append((float(xs[start]), None))
            else:
                found.append((float(np.clip(0.0, xs[start], xs[end])), "degenerate"))
    # Strict sign changes between finite samples.
    negative, positive = finite & (g < 0), finite & (g > 0)
    change = np.flatnonzero((negative[:-1] & positive[1:]) | (positive[:-1] & negative[1:]))
    if len(change):
        roots = _refine(osc, xs[change], xs[change + 1], g[change], g[change + 1], t, _ROOT_TOLERANCE * width)
        found.extend((float(root), None) for root in roots if math.isfinite(root))
    return _classified(osc, found, low, high, t, max_count)


def _linear_root(osc: Any, t: float) -> float | None:
    """The one equilibrium x = F(t)/k of the built-in linear laws (k ≠ 0), or None for any other law."""
    if not getattr(osc, "has_default_laws", False) or osc.k == 0.0:
        return None
    phase = osc.omega * t
    if not math.isfinite(phase):
        return None
    root = osc.A * math.sin(phase) / osc.k
    return root if math.isfinite(root) else None


def _linear_equilibrium(osc: Any, x: float) -> Equilibrium | None:
    """The equilibrium at ``x`` of the lesson's laws, linearised in closed form (None if that overflows).

    The Jacobian is [[0, 1], [-k/m, -b/m]]: λ² + (b/m)·λ + k/m = 0, with an eigenvector (1, λ)
    for each root, exact where finite differences and a general eigensolver cost a redraw a
    fifth of a millisecond. Ordered and oriented as ``oriented_equilibrium`` orders them: larger real
    part (then positive imaginary part) first, real eigenvectors pointing toward +x.
    """
    beta, kappa = osc.b / osc.m, osc.k / osc.m
    if not (math.isfinite(beta) and math.isfinite(kappa)):
        return None  # a Jacobian that overflows cannot be classified
    # Solved for λ/s with s the size of the coefficients, so squaring them never overflows.
    s = max(abs(beta), math.sqrt(abs(kappa)))
    if s == 0:
        roots: tuple[complex, complex] | tuple[float, float] = (0.0, 0.0)
    else:
        scaled_beta, scaled_kappa = beta / s, kappa / s / s
        discriminant = scaled_beta * scaled_beta - 4.0 * scaled_kappa
        if discriminant < 0:
            half_width = 0.5 * math.sqrt(-discriminant)
            roots = (s * complex(-0.5 * scaled_beta, half_width), s * complex(-0.5 * scaled_beta, -half_width))
        else:
            q = -0.5 * (scaled_beta + math.copysign(math.sqrt(discriminant), scaled_beta))
            # The other root as product / first (the product is k/m), without cancellation or underflow.
            first, second = (s * q, kappa / (s * q)) if q != 0 else (0.0, 0.0)
            roots = (first, second) if first >= second else (second, first)
    if not all(math.isfinite(part) for root in roots for part in (complex(root).real, complex(root).imag)):
        return None
    norms = [math.hypot(1.0, abs(root)) for root in roots]  # scalars: numpy's overhead is most of a 2×2
    vectors = np.array([[1.0 / norms[0] + 0.0 * roots[0], 1.0 / norms[1] + 0.0 * roots[1]],
                        [roots[0] / norms[0], roots[1] / norms[1]]])
    pair = (complex(roots[0]), complex(roots[1]))
    return Equilibrium(float(x), 0.0, pair, vectors, classify(pair))


def _classified(osc: Any, found: list[tuple[float, str | None]], low: float, high: float, t: float,
                max_count: int | None) -> list[Equilibrium]:
    """The roots ``found`` (x, kind or None) sorted, merged, capped to ``max_count`` and classified."""
    if not found:
        return []
    width = max(abs(low), abs(high), high - low)
    found.sort(key=lambda item: item[0])
    merged: list[tuple[float, str | None]] = []
    for x, kind in found:
        if merged and x - merged[-1][0] <= 1e-10 * width:
            if kind is not None:
                merged[-1] = (merged[-1][0], kind)
            continue
        merged.append((x, kind))
    if max_count is not None and len(merged) > max_count:
        middle = 0.5 * (low + high)
        nearest = sorted(range(len(merged)), key=lambda i: abs(merged[i][0] - middle))[:max_count]
        merged = [merged[i] for i in sorted(nearest)]

    points = np.array([x for x, _ in merged])
    matrices = jacobians(osc, points, np.zeros_like(points), t)
    usable = np.isfinite(matrices).all(axis=(1, 2))
    if not usable.all():  # a Jacobian that overflowed cannot be classified: leave that point out
        merged = [item for item, keep in zip(merged, usable, strict=True) if keep]
        matrices = matrices[usable]
        if not merged:
            return []
    values, vectors = np.linalg.eig(matrices)
    return [oriented_equilibrium(x, 0.0, values[i], vectors[i], kind) for i, (x, kind) in enumerate(merged)]

