"""The phase plane's layers as products: direction field, nullclines, equilibria and saddle manifolds.

Each is a pure function of the state (oscillator, phase-plane options, run)
and the region the plane shows (``PlaneView``: its ranges and its size on
screen, since the field's segments have a length in pixels). All four are
bounded (a fixed grid, a fixed resolution, at most ``MAX_EQUILIBRIA_SHOWN``
equilibria, a sample budget for the manifolds) and run on the GUI thread, so
a pan or zoom redraws them in the same event-loop turn.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from springlab.app.compute.frame import field_time_of
from springlab.app.compute.manifolds import Manifolds, trace_manifolds
from springlab.app.compute.products import product
from springlab.app.compute.seed_runs import escape_box
from springlab.app.drawing.field_segments import field_segments, grid_centres
from springlab.app.state.limits import FIELD_DENSITY_RANGE
from springlab.app.state.value import Session
from springlab.model import Equilibrium, find_equilibria, nullcline_segments

__all__ = ["PlaneView", "FieldLines", "Equilibria", "field", "nullclines", "equilibria", "manifolds",
           "SEGMENT_FRACTION", "MAX_EQUILIBRIA_SHOWN", "NULLCLINE_RESOLUTION", "density_of"]

#: Segment length as a fraction of the smaller grid cell side on screen.
SEGMENT_FRACTION = 0.7
#: Most equilibria marked (those nearest the centre): a periodic law in a wide view has hundreds.
MAX_EQUILIBRIA_SHOWN = 40
#: Grid cells per side the nullclines are traced on.
NULLCLINE_RESOLUTION = 120


@dataclass(frozen=True)
class PlaneView:
    """The region the phase plane shows: x and v ranges and the view's size on screen [px]."""

    x: tuple[float, float]
    y: tuple[float, float]
    width: float
    height: float

    def pixel(self) -> tuple[float, float] | None:
        """Data size of one screen pixel along x and v, or None when the view has none to speak of."""
        if self.width < 1 or self.height < 1:
            return None
        pixel = ((float(self.x[1]) - float(self.x[0])) / self.width,
                 (float(self.y[1]) - float(self.y[0])) / self.height)  # floats: inf, no warning
        return pixel if 0 < pixel[0] < math.inf and 0 < pixel[1] < math.inf else None


@dataclass(frozen=True, eq=False)
class FieldLines:
    """Segment endpoints drawn with ``connect="pairs"`` (empty when the layer is off)."""

    x: np.ndarray
    y: np.ndarray


@dataclass(frozen=True, eq=False)
class Equilibria:
    """The equilibria in view (nearest the centre first) and whether the cap cut some off."""

    found: tuple[Equilibrium, ...]
    capped: bool


_EMPTY = FieldLines(np.empty(0), np.empty(0))
_grids: dict[tuple, tuple[np.ndarray, np.ndarray, np.ndarray]] = {}


def density_of(doc: Session) -> int:
    return int(min(max(doc.phase.density, FIELD_DENSITY_RANGE[0]), FIELD_DENSITY_RANGE[1]))


def _grid(view: PlaneView, n: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Cell centres along x and v and the stacked [X, Y] state: kept while the view stays (a parameter drag)."""
    key = (view.x, view.y, n)
    grid = _grids.get(key)
    if grid is None:
        xs, ys = grid_centres(*view.x, n), grid_centres(*view.y, n)
        grid = (xs, ys, np.stack(np.meshgrid(xs, ys)))
        _grids.clear()
        _grids[key] = grid
    return grid


@product(reads=("oscillator", "phase.field", "phase.density", "phase.scaled", "phase.field_time", "run.t_end"))
def field(doc: Session, view: PlaneView, progress) -> FieldLines:
    """The direction field at the field time: equal segments on screen, or scaled by speed."""
    pixel = view.pixel()
    if pixel is None or not doc.phase.field:
        return _EMPTY
    n = density_of(doc)
    xs, ys, grid = _grid(view, n)
    with np.errstate(all="ignore"):
        u, a = doc.oscillator.rhs(grid, field_time_of(doc))
    length = SEGMENT_FRACTION * min(view.width / n, view.height / n)
    return FieldLines(*field_segments(xs, ys, u, a, pixel, length, bool(doc.phase.scaled)))


@product(reads=("oscillator", "phase.nullclines", "phase.field_time", "run.t_end"))
def nullclines(doc: Session, view: PlaneView, progress) -> dict[str, FieldLines] | None:
    """The x- and v-nullclines as segment pairs, or None when they are not shown."""
    if not doc.phase.nullclines:
        return None
    segments = nullcline_segments(doc.oscillator, view.x, view.y, NULLCLINE_RESOLUTION, field_time_of(doc))
    return {axis: FieldLines(*segments[axis]) for axis in ("x", "v")}


def _equilibria(doc: Session, view: PlaneView) -> Equilibria:
    found = find_equilibria(doc.oscillator, view.x, field_time_of(doc), max_count=MAX_EQUILIBRIA_SHOWN)
    inside = tuple(eq for eq in found if view.y[0] <= eq.v <= view.y[1])
    return Equilibria(inside, len(found) == MAX_EQUILIBRIA_SHOWN)


@product(reads=("oscillator", "phase.field_time", "run.t_end"))
def equilibria(doc: Session, view: PlaneView, progress) -> Equilibria:
    """The equilibria in view, classified (for the markers, and the saddles the manifolds start from)."""
    return _equilibria(doc, view)


@product(reads=("oscillator", "phase.manifolds", "phase.field_time", "run.t_end", "run.dt"))
def manifolds(doc: Session, view: PlaneView, progress) -> Manifolds:
    """The saddles' stable and unstable manifolds, within their budget (empty when not shown)."""
    if not doc.phase.manifolds:
        return Manifolds()
    saddles = [eq for eq in _equilibria(doc, view).found if eq.kind == "saddle"]
    return trace_manifolds(doc.oscillator, saddles, xlim=view.x, ylim=view.y, t_end=doc.run.t_end,
                           dt=doc.run.dt, box=escape_box(view.x, view.y), t=field_time_of(doc))
