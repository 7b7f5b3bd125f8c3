"""Finding the known orbits near a new one in constant time: a hash of lattice cells for the basins.

The basins compare each start's orbit with the attractors found so far; a
system with a line of equilibria (k = 0 with damping) gives every start an
attractor of its own, so a scan of all known orbits would cost n⁴ for an
n × n grid. Here each known orbit's points are filed under their lattice
cell, and a new orbit's candidates are those filed in the 3 × 3 cells
around its first point: every orbit whose points all lie within one cell
side of the new one's is among them.
"""

from __future__ import annotations

import math

import numpy as np

__all__ = ["OrbitIndex"]

#: Cell numbers are clipped to ±2⁶²: points that far out share their edge cells.
_FAR = 2.0**62


class OrbitIndex:
    """Orbits (arrays of points (x, v)) filed by the cells of a lattice of sides ``side``.

    With ``wrap`` (x an angle of that period) the x side is shrunk to divide
    the period, so that cells across x = ±wrap/2 are neighbours.
    """

    def __init__(self, side: tuple[float, float], wrap: float | None) -> None:
        self.columns = None if wrap is None else max(1, math.floor(wrap / side[0]))
        self.side = (side[0] if wrap is None else wrap / self.columns, side[1])
        self.cells: dict[tuple[int, int], list[int]] = {}

    def _cell(self, x: float, v: float) -> tuple[int, int]:
        column = math.floor(max(-_FAR, min(_FAR, x / self.side[0])))  # clipped: a tiny side never overflows
        if self.columns is not None:
            column %= self.columns
        return column, math.floor(max(-_FAR, min(_FAR, v / self.side[1])))

    def add(self, number: int, orbit: np.ndarray) -> None:
        """File orbit ``number`` under the cell of each of its points."""
        for x, v in orbit.tolist():
            numbers = self.cells.setdefault(self._cell(x, v), [])
            if not numbers or numbers[-1] != number:
                numbers.append(number)

    def near(self, point: np.ndarray) -> list[int]:
        """Numbers of the orbits with a point in the cell of ``point`` or one of its eight neighbours."""
        column, row = self._cell(float(point[0]), float(point[1]))
        found: set[int] = set()
        for dx in (-1, 0, 1):
            near_column = column + dx if self.columns is None else (column + dx) % self.columns
            for dv in (-1, 0, 1):
                found.update(self.cells.get((near_column, row + dv), ()))
        return sorted(found)
