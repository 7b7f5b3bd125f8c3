"""Telling a basin grid's attractors apart from the starts' last stroboscopic samples.

Samples that repeat with a small period are a periodic orbit, matched point
for point; samples that do not repeat are joined when they visit a common
cell of a lattice (a union-find kernel, ``components``). Each chunk of the
grid is labelled on its own (``label_chunk``) and ``Merge`` joins the
chunks' attractors into one deterministic numbering.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numba import njit

from springlab.jit_cache import NUMBA_CAN_CACHE

from .orbit_index import OrbitIndex
from .strobe import periods_of, wrapped, x_difference

__all__ = ["Chunk", "Merge", "label_chunk", "same_orbit", "cell_keys", "components", "MAX_CELLS"]

#: Most lattice cells one non-repeating set of a chunk may visit (16 times a 64 × 64 view); beyond, undecided.
MAX_CELLS = 65_536


@njit(cache=NUMBA_CAN_CACHE, nogil=True)
def components(keys):
    """Rows of ``keys`` (cells visited by each trajectory) joined when they share a cell: a component per row.

    Components are numbered 0, 1, ... by their first row.
    """
    rows, width = keys.shape
    parent = np.arange(rows)
    flat = keys.ravel()
    order = np.argsort(flat, kind="mergesort")
    for position in range(1, flat.size):
        a = order[position - 1]
        b = order[position]
        if flat[a] != flat[b]:
            continue
        ra = a // width
        while parent[ra] != ra:
            parent[ra] = parent[parent[ra]]
            ra = parent[ra]
        rb = b // width
        while parent[rb] != rb:
            parent[rb] = parent[parent[rb]]
            rb = parent[rb]
        if ra != rb:
            parent[max(ra, rb)] = min(ra, rb)
    label = np.empty(rows, dtype=np.int64)
    number = np.full(rows, -1, dtype=np.int64)
    count = 0
    for row in range(rows):
        root = row
        while parent[root] != root:
            root = parent[root]
        if number[root] < 0:
            number[root] = count
            count += 1
        label[row] = number[root]
    return label


@dataclass
class Chunk:
    """One chunk's results: local labels, its periodic orbits, its non-repeating components with their cells."""

    labels: np.ndarray
    orbits: list[np.ndarray]
    cells: list[np.ndarray]
    samples: list[np.ndarray]
    diverged: np.ndarray


def cell_keys(x: np.ndarray, v: np.ndarray, cell: tuple[float, float], wrap: float | None) -> np.ndarray:
    ix = np.clip(np.floor(wrapped(x, wrap) / cell[0]), -2**30, 2**30).astype(np.int64)
    iv = np.clip(np.floor(v / cell[1]), -2**30, 2**30).astype(np.int64)
    return ix * 2**32 + iv


def same_orbit(a: np.ndarray, b: np.ndarray, tol: float, wrap: float | None) -> bool:
    """Two period-p orbits are the same when every point of each is within ``tol`` of a point of the other."""
    gap = np.maximum(x_difference(a[:, None, 0], b[None, :, 0], wrap), np.abs(a[:, None, 1] - b[None, :, 1]))
    return bool(gap.min(axis=1).max() <= tol and gap.min(axis=0).max() <= tol)


def label_chunk(x: np.ndarray, v: np.ndarray, tol: float, max_period: int, cell: tuple[float, float],
              wrap: float | None) -> Chunk:
    """Label one chunk's final samples: periodic orbits matched within ``tol``, the rest joined by shared cells."""
    count = x.shape[0]
    diverged = ~(np.isfinite(x).all(axis=1) & np.isfinite(v).all(axis=1))
    period = periods_of(x, v, tol, max_period, wrap)
    labels = np.full(count, -1, dtype=np.int64)
    orbits: list[np.ndarray] = []
    for p in np.unique(period[period > 0]):
        members = np.flatnonzero(period == p)
        index = OrbitIndex((tol, tol), wrap)
        tails_x, tails_v = wrapped(x[members, -p:], wrap), v[members, -p:]
        for j, orbit in zip(members.tolist(), np.stack([tails_x, tails_v], axis=-1), strict=True):
            for number in index.near(orbit[0]):
                if same_orbit(orbit, orbits[number], tol, wrap):
                    labels[j] = number
                    break
            else:
                index.add(len(orbits), orbit)
                labels[j] = len(orbits)
                orbits.append(orbit)
    rest = np.flatnonzero((period == 0) & ~diverged)
    cells: list[np.ndarray] = []
    samples: list[np.ndarray] = []
    if rest.size:
        keys = cell_keys(x[rest], v[rest], cell, wrap)
        component = components(keys)
        order = np.argsort(component, kind="stable")
        groups = np.split(order, np.flatnonzero(np.diff(component[order])) + 1)
        for rows in groups:  # in component order, each group's rows in grid order
            visited = np.unique(keys[rows])
            if visited.size > MAX_CELLS:  # spread far beyond the view: no attractor to show, and bounded memory
                continue
            labels[rest[rows]] = len(orbits) + len(cells)
            cells.append(visited)
            samples.append(np.column_stack([wrapped(x[rest[rows[0]]], wrap), v[rest[rows[0]]]]))
    return Chunk(labels, orbits, cells, samples, diverged)


class Merge:
    """Chunks' attractors merged into one numbering, in grid order (so the numbering is deterministic)."""

    def __init__(self, tol: float, wrap: float | None) -> None:
        self.tol = tol
        self.wrap = wrap
        self.orbits: list[np.ndarray] = []  # per global number: a periodic orbit, or a sample of a set
        self.periodic: list[bool] = []
        self.parent: list[int] = []
        self.owner: dict[int, int] = {}  # cell key -> a global number of a non-repeating attractor
        self.index = OrbitIndex((tol, tol), wrap)  # the periodic orbits, to find a match in constant time

    def _new(self, orbit: np.ndarray, periodic: bool) -> int:
        self.orbits.append(orbit)
        self.periodic.append(periodic)
        self.parent.append(len(self.parent))
        return len(self.parent) - 1

    def find(self, number: int) -> int:
        while self.parent[number] != number:
            self.parent[number] = self.parent[self.parent[number]]
            number = self.parent[number]
        return number

    def add(self, chunk: Chunk) -> np.ndarray:
        mapping = []
        for orbit in chunk.orbits:
            for number in self.index.near(orbit[0]):
                known = self.orbits[number]
                if len(known) == len(orbit) and same_orbit(orbit, known, self.tol, self.wrap):
                    mapping.append(number)
                    break
            else:
                mapping.append(self._new(orbit, True))
                self.index.add(mapping[-1], orbit)
        for cells, sample in zip(chunk.cells, chunk.samples, strict=True):
            roots = sorted({self.find(self.owner[key]) for key in cells.tolist() if key in self.owner})
            if roots:
                root = roots[0]
                for other in roots[1:]:
                    self.parent[other] = root
            else:
                root = self._new(sample, False)
            for key in cells.tolist():
                self.owner[key] = root
            mapping.append(root)
        table = np.array([*mapping, -1], dtype=np.int64)
        return table[chunk.labels]  # -1 indexes the trailing -1

    def _near(self, orbit: np.ndarray, lower: np.ndarray, cell: tuple[float, float]) -> bool:
        gap = np.maximum(x_difference(orbit[:, None, 0], lower[None, :, 0], self.wrap) / cell[0],
                         np.abs(orbit[:, None, 1] - lower[None, :, 1]) / cell[1])
        return bool(gap.min(axis=1).max() <= 1.0)

    def finish(self, labels: np.ndarray, cell: tuple[float, float],
               min_starts: int) -> tuple[np.ndarray, list[np.ndarray], list]:
        """Final labels numbered by first appearance; a non-repeating set that touches a periodic orbit's
        cells is a slow approach to that orbit, and one that fewer than ``min_starts`` starts reach a
        transient, so their starts are undecided."""
        # A period-p orbit within a cell of a period-q orbit, q dividing p, is the approach to it along a
        # multiplier near -1 (its points alternate about the orbit's): the same attractor.
        periodic = [number for number, flag in enumerate(self.periodic) if flag]
        lattice = OrbitIndex(cell, self.wrap)
        for number in periodic:
            lattice.add(number, self.orbits[number])
        for number in periodic:
            orbit = self.orbits[number]
            if len(orbit) == 1:
                continue
            for other in lattice.near(orbit[0]):
                lower = self.orbits[other]
                if len(lower) < len(orbit) and len(orbit) % len(lower) == 0 and self._near(orbit, lower, cell):
                    self.parent[self.find(number)] = self.find(other)
        roots = np.array([*(self.find(number) for number in range(len(self.parent))), -1], dtype=np.int64)
        labels = roots[labels]
        if self.owner and periodic:
            points = np.concatenate([self.orbits[number] for number in periodic])
            for key in cell_keys(points[:, 0], points[:, 1], cell, self.wrap).tolist():
                if key in self.owner:
                    labels[labels == self.find(self.owner[key])] = -1
        # A non-repeating set that few starts reach is a long chaotic transient near a basin boundary.
        counts = np.bincount(labels[labels >= 0], minlength=len(self.parent))
        few = [number for number, periodic in enumerate(self.periodic)
               if not periodic and 0 < counts[number] < min_starts]
        labels[np.isin(labels, few)] = -1
        order: list[int] = []
        if (labels >= 0).any():
            present, first = np.unique(labels[labels >= 0], return_index=True)
            order = present[np.argsort(first)].tolist()
        renumber = np.full(len(self.parent) + 1, -1, dtype=np.int64)
        renumber[order] = np.arange(len(order))
        return renumber[labels], [self.orbits[number] for number in order], \
            [len(self.orbits[number]) if self.periodic[number] else 0 for number in order]
