"""Nullclines of the phase plane: the curves where x' = 0 or v' = 0, by marching squares.

Read only through ``osc.rhs([X, Y], t)`` on a grid, so they follow any force
law. ``nullcline_segments`` gives flat endpoint pairs, the shape a plot draws
in one item (pyqtgraph ``connect="pairs"``); ``nullclines`` joins the same
segments into polylines.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

from .field import _check_counts, _check_limits
from .oscillator import check_finite

__all__ = ["nullclines", "nullcline_segments"]

#: The components of ``osc.rhs`` by name: "x" is x' (row 0), "v" is v' (row 1).
COMPONENTS = ("x", "v")


def _grid(osc: Any, xlim: Sequence[float], ylim: Sequence[float], n: int | Sequence[int], t: float):
    if not callable(getattr(osc, "rhs", None)):
        raise ValueError(f"osc must have an rhs(state, t) method; got {type(osc).__name__}")
    x_low, x_high = _check_limits("xlim", xlim)
    y_low, y_high = _check_limits("ylim", ylim)
    nx, ny = _check_counts(n)
    t = check_finite("t", t)
    xs = np.linspace(x_low, x_high, nx)
    ys = np.linspace(y_low, y_high, ny)
    X, Y = np.meshgrid(xs, ys)
    with np.errstate(over="ignore", invalid="ignore"):
        values = np.asarray(osc.rhs([X, Y], t), dtype=float)
    return xs, ys, values


def _march(xs: np.ndarray, ys: np.ndarray, F: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Marching squares on F (shape (ny, nx), rows along y) for the level F = 0.

    Returns (px, py, pairs): the crossing point on every grid edge (horizontal
    edges first, then vertical; meaningful only where crossed) and an (m, 2)
    array of edge indices, one row per segment. Sign rule: a value >= 0 counts
    as positive, so a zero on a node is taken once, by the cells where it
    meets a negative value, and never divides by zero. A cell with a
    non-finite corner draws nothing; a saddle cell (opposite corners of one
    sign) is resolved by the sign of its centre value. Only the few cells the
    curve passes through are worked on beyond the first whole-grid tests.
    """
    ny, nx = F.shape
    values = F.ravel()
    finite = np.isfinite(F)
    positive = F >= 0
    h_crossed = positive[:, :-1] != positive[:, 1:]  # edge (j, i) → (j, i+1)
    v_crossed = positive[:-1] != positive[1:]  # edge (j, i) → (j+1, i)
    all_finite = bool(finite.all())
    if not all_finite:
        h_crossed &= finite[:, :-1] & finite[:, 1:]
        v_crossed &= finite[:-1] & finite[1:]
    n_h = ny * (nx - 1)
    px = np.empty(n_h + (ny - 1) * nx)
    py = np.empty_like(px)

    # Crossing points by linear interpolation, on the crossed edges only.
    h_edges = np.flatnonzero(h_crossed)
    v_edges = np.flatnonzero(v_crossed)
    h_rows = h_edges // (nx - 1)
    h_start = h_edges + h_rows  # node index of the edge's left end
    v_start = v_edges
    for start, stop, along, edges in ((h_start, h_start + 1, "x", h_edges), (v_start, v_start + nx, "y", v_edges)):
        f0, f1 = values[start], values[stop]
        # Scaled by the larger of the pair, so huge values cannot overflow; one of
        # a, b is then ±1 and they differ in sign, so a − b is at least 1.
        scale = np.maximum(np.abs(f0), np.abs(f1))
        a, b = f0 / scale, f1 / scale
        fraction = a / (a - b)
        rows, cols = np.divmod(start, nx)
        if along == "x":
            px[edges] = xs[cols] + fraction * (xs[cols + 1] - xs[cols])
            py[edges] = ys[rows]
        else:
            px[n_h + edges] = xs[cols]
            py[n_h + edges] = ys[rows] + fraction * (ys[rows + 1] - ys[rows])

    # Cells (j, i), flattened as c = j·(nx − 1) + i, with their edges bottom, right, top, left.
    bottom, top = h_crossed[:-1], h_crossed[1:]
    left, right = v_crossed[:, :-1], v_crossed[:, 1:]
    touched = bottom | top | left | right
    if not all_finite:
        touched &= finite[:-1, :-1] & finite[:-1, 1:] & finite[1:, :-1] & finite[1:, 1:]
    cells = np.flatnonzero(touched)
    rows = cells // (nx - 1)
    edge_ids = np.stack([cells, n_h + cells + rows + 1, cells + nx - 1, n_h + cells + rows], axis=1)
    crossed = np.stack([bottom.ravel()[cells], right.ravel()[cells], top.ravel()[cells], left.ravel()[cells]], axis=1)
    count = crossed.sum(axis=1)

    two = count == 2
    # np.nonzero walks rows in order, so each cell's two crossed edges come out side by side.
    pairs_two = edge_ids[two][crossed[two]].reshape(-1, 2)

    four = np.flatnonzero(count == 4)
    edges4 = edge_ids[four]
    corner = cells[four] + rows[four]  # node index of the bottom-left corner
    quarters = 0.25 * values[np.stack([corner, corner + 1, corner + nx, corner + nx + 1])]
    centre_positive = quarters.sum(axis=0) >= 0  # quarters first: the sum cannot overflow
    joined = centre_positive == positive.ravel()[corner]  # bottom-left corner is on the centre's side
    first = np.where(joined[:, None], edges4[:, [0, 1]], edges4[:, [0, 3]])
    second = np.where(joined[:, None], edges4[:, [2, 3]], edges4[:, [1, 2]])
    pairs = np.concatenate([pairs_two, first, second])
    # A zero on a node can make both ends of a segment that node: drop such points.
    keep = (px[pairs[:, 0]] != px[pairs[:, 1]]) | (py[pairs[:, 0]] != py[pairs[:, 1]])
    return px, py, pairs[keep]


def nullcline_segments(
    osc: Any,
    xlim: Sequence[float],
    ylim: Sequence[float],
    n: int | Sequence[int] = 200,
    t: float = 0.0,
) -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """Nullclines over ``xlim`` × ``ylim`` at time ``t`` as flat segment endpoint arrays.

    Returns {"x": (xs, ys), "v": (xs, ys)}: "x" where x' = 0, "v" where v' = 0.
    Segment k runs from (xs[2k], ys[2k]) to (xs[2k+1], ys[2k+1]); both arrays
    have even length, hold only finite numbers, and plot in one item with
    pyqtgraph's ``connect="pairs"``. The field is sampled on an ``n`` × ``n``
    grid (or n = (nx, ny)) and each cell's crossings are interpolated
    linearly, so a straight nullcline comes out exact. Where a component is
    zero on a whole region only that region's edge is drawn.
    """
    xs, ys, values = _grid(osc, xlim, ylim, n, t)
    result = {}
    for name, F in zip(COMPONENTS, values, strict=True):
        px, py, pairs = _march(xs, ys, F)
        result[name] = (px[pairs].ravel(), py[pairs].ravel())
    return result


def _join(pairs: np.ndarray) -> list[list[int]]:
    """Chain segments (pairs of point indices) that share a point into ordered point sequences.

    A chain ends where a point has one segment (an open end) or more than two
    (curves crossing); what is left after the open chains is closed loops,
    which end at their first point.
    """
    neighbours: dict[int, list[int]] = {}
    for a, b in pairs.tolist():
        neighbours.setdefault(a, []).append(b)
        neighbours.setdefault(b, []).append(a)
    chains: list[list[int]] = []
    visited: set[tuple[int, int]] = set()

    def walk(start: int, first: int) -> list[int]:
        visited.add((min(start, first), max(start, first)))
        chain = [start, first]
        current = first
        while current != start and len(neighbours[current]) == 2:
            step = next((nb for nb in neighbours[current] if (min(current, nb), max(current, nb)) not in visited), None)
            if step is None:
                break
            visited.add((min(current, step), max(current, step)))
            chain.append(step)
            current = step
        return chain

    # Chains start at open ends and crossings first; whatever is left is closed loops.
    branch_points = [point for point, nbs in neighbours.items() if len(nbs) != 2]
    for start in branch_points + list(neighbours):
        for first in neighbours[start]:
            if (min(start, first), max(start, first)) not in visited:
                chains.append(walk(start, first))
    return chains


def nullclines(
    osc: Any,
    xlim: Sequence[float],
    ylim: Sequence[float],
    n: int | Sequence[int] = 200,
    t: float = 0.0,
) -> dict[str, list[tuple[np.ndarray, np.ndarray]]]:
    """Nullclines over ``xlim`` × ``ylim`` at time ``t`` as polylines.

    Returns {"x": [...], "v": [...]} ("x": x' = 0, "v": v' = 0), each a list of
    (xs, ys) arrays tracing one connected curve; a closed curve ends at its
    first point. Same grid and rules as :func:`nullcline_segments`; use that
    one for drawing many short pieces fast.
    """
    xs, ys, values = _grid(osc, xlim, ylim, n, t)
    result = {}
    for name, F in zip(COMPONENTS, values, strict=True):
        px, py, pairs = _march(xs, ys, F)
        # Crossings on grid nodes give one point several edge indices: join by coordinates.
        points, ids = np.unique(np.stack([px[pairs].ravel(), py[pairs].ravel()], axis=1), axis=0, return_inverse=True)
        result[name] = [(points[chain, 0], points[chain, 1]) for chain in _join(ids.reshape(-1, 2))]
    return result
