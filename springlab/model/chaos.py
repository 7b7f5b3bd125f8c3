"""The route to chaos: orbit (bifurcation) diagrams, basins of attraction and the largest Lyapunov exponent.

All three sample the motion stroboscopically, at whole driving periods
T = 2π/ω (the driving must repeat with that period). The orbit diagram and
the basins step through the strobe kernel of :mod:`springlab.model.kernels`,
so at the same step they take the very samples of
:func:`~springlab.model.response.poincare_section`; the Lyapunov exponent
has a kernel here that steps a companion with the same driving. A system
that is not driven has no such period: its samples are T = 2π·√(m/|k|)
apart (2π when k = 0), a time scale only.

Long work runs in slices and calls :func:`~springlab.model.work.checkpoint`
between them, so Ctrl-C and a Cancel button stop it within a slice. Work
that splits into independent starts runs on up to ``WORKERS`` threads (the
kernels release the GIL); the calling thread waits for them, checking for
Ctrl-C and Cancel and reporting progress, and stops them on either.
"""

from __future__ import annotations

import itertools
import math
import os
import threading
from collections.abc import Callable, Sequence
from concurrent.futures import ThreadPoolExecutor, wait
from dataclasses import dataclass

import numpy as np
from numba import njit

from springlab.jit_cache import NUMBA_CAN_CACHE

from . import kernels
from .checks import check_finite
from .equilibria import _jacobians
from .orbit_index import OrbitIndex
from .oscillator import Oscillator
from .registers import INV_M
from .schemes import get_scheme
from .simulate import MAX_SAMPLES
from .work import SLICE_STEPS, check_work, checkpoint

DIVERGENCE_BOUND, driving_table, own_law, step = kernels.DIVERGENCE_BOUND, kernels.driving_table, kernels.own_law, \
    kernels.step

__all__ = ["OrbitDiagram", "orbit_diagram", "Basins", "basins", "LyapunovExponent", "lyapunov_exponent",
           "MAX_ORBIT_VALUES", "MAX_BASIN_SIDE", "WORKERS"]

#: Most parameter values one orbit diagram may visit.
MAX_ORBIT_VALUES = 5000
#: Most grid points along each side of a basin picture.
MAX_BASIN_SIDE = 2000
#: Threads for work that splits into independent starts (the kernels release the GIL).
WORKERS = max(1, min(8, len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else os.cpu_count() or 1))
#: The separations ``lyapunov_exponent`` allows as ``d0``: below, rounding swamps the growth it measures.
MIN_SEPARATION, MAX_SEPARATION = 1e-12, 1e-3
#: Most lattice cells one non-repeating set of a chunk may visit (16 times a 64 × 64 view); beyond, undecided.
MAX_CELLS = 65_536


# -- validation --------------------------------------------------------------------------------------------------
def _check_oscillator(osc: object) -> Oscillator:
    if not isinstance(osc, Oscillator):
        raise ValueError(f"osc must be an Oscillator; got {type(osc).__name__}")
    return osc


def _check_int(name: str, value: object, low: int, high: int) -> int:
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or not low <= value <= high:
        raise ValueError(f"{name} must be an integer from {low} to {high}; got {value!r}")
    return int(value)


def _check_wrap(wrap: object) -> float | None:
    return None if wrap is None else check_finite("wrap", wrap, positive=True)


def _check_limits(name: str, limits: object) -> tuple[float, float]:
    try:
        low, high = limits  # type: ignore[misc]
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a pair (low, high) of finite numbers; got {limits!r}") from None
    low = check_finite(f"{name}[0]", low)
    high = check_finite(f"{name}[1]", high)
    if not low < high:
        raise ValueError(f"{name} must have low < high; got {limits!r}")
    if not math.isfinite(high - low):
        raise ValueError(f"{name} must span a finite range (high - low representable); got {limits!r}")
    return low, high


def _sampling_period(osc: Oscillator, what: str) -> tuple[float, bool]:
    """The time between samples and whether it is the driving period (see the module docstring)."""
    if osc.is_driven:
        if not osc.omega > 0:
            raise ValueError(f"omega must be > 0 for {what} of a driven system, which samples at whole driving "
                             f"periods 2π/ω; got omega={osc.omega!r}")
        return 2.0 * math.pi / osc.omega, True
    return (2.0 * math.pi * math.sqrt(osc.m / abs(osc.k)) if osc.k else 2.0 * math.pi), False


def _wrapped(x: np.ndarray, wrap: float | None) -> np.ndarray:
    """x reduced to [-wrap/2, wrap/2) (an angle's period), or x itself."""
    return x if wrap is None else (x + 0.5 * wrap) % wrap - 0.5 * wrap


def _x_difference(a: np.ndarray, b: np.ndarray, wrap: float | None) -> np.ndarray:
    return np.abs(_wrapped(a - b, wrap))


def _periods_of(x: np.ndarray, v: np.ndarray, tol: float, max_period: int, wrap: float | None) -> np.ndarray:
    """The smallest p <= max_period with which each row's samples repeat within ``tol``, else 0.

    Rows are trajectories, columns successive samples; every pair p apart
    in the row must agree (x modulo ``wrap``). NaN (diverged) gives 0.
    """
    period = np.zeros(x.shape[0], dtype=np.int64)
    for p in range(min(max_period, x.shape[1] - 1), 0, -1):
        gap = np.maximum(_x_difference(x[:, p:], x[:, :-p], wrap), np.abs(v[:, p:] - v[:, :-p]))
        period[np.all(gap <= tol, axis=1)] = p
    return period


# -- threads -----------------------------------------------------------------------------------------------------
class _StoppedError(Exception):
    """A worker saw the stop flag: the caller was interrupted or cancelled."""


def _run_jobs(jobs: list[Callable[[Callable[[float], None]], object]], total: float) -> list[object]:
    """Run ``jobs`` on up to ``WORKERS`` threads; each calls ``tick(steps)`` between its slices.

    The calling thread waits, calling ``checkpoint`` with the fraction done
    every 50 ms, so Ctrl-C (delivered to the main thread) and Cancel reach
    it; it then sets a flag that makes every ``tick`` raise, and waits for
    the workers, which stop at their next slice. Results are in job order.
    """
    done = [0.0] * len(jobs)
    total = max(total, 1.0)
    if WORKERS == 1 or len(jobs) == 1:
        results = []
        for number, job in enumerate(jobs):
            def tick(steps: float, number: int = number) -> None:
                done[number] += steps
                checkpoint(sum(done) / total)
            results.append(job(tick))
        return results
    stop = threading.Event()

    def ticker(number: int) -> Callable[[float], None]:
        def tick(steps: float) -> None:
            done[number] += steps
            if stop.is_set():
                raise _StoppedError
        return tick

    with ThreadPoolExecutor(max_workers=min(WORKERS, len(jobs)), thread_name_prefix="springlab-chaos") as pool:
        futures = [pool.submit(job, ticker(number)) for number, job in enumerate(jobs)]
        try:
            pending = set(futures)
            while pending:
                _, pending = wait(pending, timeout=0.05)
                checkpoint(sum(done) / total)
                for future in futures:  # a worker's error surfaces at once, not after the others finish
                    if future.done() and future.exception() is not None:
                        raise future.exception()
        except BaseException:
            stop.set()
            for future in futures:
                future.cancel()
            raise
        return [future.result() for future in futures]


# -- kernels -----------------------------------------------------------------------------------------------------
@njit(cache=NUMBA_CAN_CACHE, nogil=True, error_model="numpy")
def _benettin(index, law, state, dt, every, r_from, r_to, d0, logs):
    """Records ``r_from`` to ``r_to`` of a trajectory and a companion ``d0`` away, renormalised after each.

    ``state`` is (x, v, δx, δv), the companion at (x + δx, v + δv), and is
    updated. Record r spans steps r·every to (r + 1)·every from t = 0; both
    step with the same driving. ``logs[r]`` gets ln(|δ| / d0) at its end,
    then δ is scaled back to length d0. Returns the first record that
    diverged, or ``r_to``.
    """
    own = own_law(law)
    table = np.empty((every, 3))
    x = state[0]
    v = state[1]
    dx = state[2]
    dv = state[3]
    for r in range(r_from, r_to):
        driving_table(index, own, 0.0, dt, r * every, (r + 1) * every, table)
        y = x + dx
        w = v + dv
        for i in range(every):
            x, v = step(index, x, v, dt, table[i, 0], table[i, 1], table[i, 2], own)
            y, w = step(index, y, w, dt, table[i, 0], table[i, 1], table[i, 2], own)
        dx = y - x
        dv = w - v
        distance = math.sqrt(dx * dx + dv * dv)
        if not (abs(x) <= DIVERGENCE_BOUND and abs(v) <= DIVERGENCE_BOUND and 0.0 < distance < math.inf):
            return r
        logs[r] = math.log(distance / d0)
        dx *= d0 / distance
        dv *= d0 / distance
        state[0] = x
        state[1] = v
        state[2] = dx
        state[3] = dv
    return r_to


@njit(cache=NUMBA_CAN_CACHE, nogil=True)
def _components(keys):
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


def _strobe_slices(law: tuple, index: int, x: np.ndarray, v: np.ndarray, status: np.ndarray, dt: float,
                   every: int, r_from: int, r_to: int, skip: int, out_x: np.ndarray, out_v: np.ndarray,
                   tick: Callable[[float], None]) -> None:
    """The strobe kernel over records ``r_from`` to ``r_to``, in slices of about ``SLICE_STEPS`` steps."""
    per_slice = max(1, SLICE_STEPS // max(1, x.size * every))
    for start in range(r_from, r_to, per_slice):
        end = min(r_to, start + per_slice)
        kernels.strobe(index, law, x, v, status, 0.0, dt, every, start, end, skip, out_x, out_v)
        tick(float(end - start) * x.size * every)


# -- orbit diagram -----------------------------------------------------------------------------------------------
@dataclass(frozen=True, eq=False)
class OrbitDiagram:
    """Poincaré points after the transient at each value of one parameter: the bifurcation diagram.

    ``points[j]`` has shape (periods, 2): (x, v) at the ends of the driving
    periods transient + 1, ..., transient + periods at ``values[j]``, NaN
    from where the motion diverged. Plot ``points[j, :, 0]`` against
    ``values[j]``.
    """

    parameter: str
    values: np.ndarray
    points: np.ndarray
    transient: int
    periods: int
    steps_per_period: int
    restart: bool
    wrap: float | None = None

    def period(self, tol: float = 1e-6, max_period: int = 32) -> np.ndarray:
        """The period of the motion at each value, in driving periods: the smallest p <= ``max_period``
        with which the points repeat within ``tol``; 0 for none (chaos, a longer period, divergence)."""
        tol = check_finite("tol", tol, positive=True)
        max_period = _check_int("max_period", max_period, 1, max(1, self.periods - 1))
        return _periods_of(self.points[:, :, 0], self.points[:, :, 1], tol, max_period, self.wrap)


def _check_values(osc: Oscillator, parameter: object, values: object) -> tuple[int, np.ndarray]:
    slots = osc.program.slots
    if not isinstance(parameter, str) or parameter not in slots:
        names = ", ".join(repr(name) for name in slots)
        raise ValueError(f"parameter must be one of {names}; got {parameter!r}")
    try:
        array = np.atleast_1d(np.asarray(values, dtype=float))
    except (TypeError, ValueError):
        raise ValueError(f"values must be a 1-D sequence of real numbers; got {values!r}") from None
    if array.ndim != 1 or not 1 <= array.size <= MAX_ORBIT_VALUES:
        raise ValueError(f"values must be a 1-D sequence of 1 to {MAX_ORBIT_VALUES} numbers; got shape {array.shape}")
    if not np.isfinite(array).all():
        raise ValueError("values must hold finite real numbers")
    if parameter in ("m", "omega") and not (array > 0).all():
        raise ValueError(f"values of {parameter} must all be greater than 0")
    if parameter != "omega" and not osc.omega > 0:
        raise ValueError(f"omega must be > 0: the orbit diagram samples at whole driving periods 2π/ω; "
                         f"got omega={osc.omega!r}")
    return slots[parameter], np.ascontiguousarray(array)


def orbit_diagram(
    osc: Oscillator,
    parameter: str,
    values: Sequence[float] | np.ndarray,
    *,
    x0: float = 0.0,
    v0: float = 0.0,
    transient: int = 200,
    periods: int = 100,
    steps_per_period: int = 128,
    restart: bool = False,
    wrap: float | None = None,
    scheme: str = "rk4",
) -> OrbitDiagram:
    """The Poincaré points at each value of ``parameter``, to see period doubling and chaos as it changes.

    ``parameter`` is "m", "k", "b", "A", "omega" or a named constant of the
    laws. For each value in turn, ``transient`` driving periods settle and
    the state at the end of each of ``periods`` more is kept. Each value
    continues from the state the previous one left (the driving phase is
    the same at whole periods), so the diagram follows one attractor as a
    slow change of the parameter would, hysteresis included; after a
    divergence, and for every value with ``restart=True``, the motion starts
    from (x0, v0) at t = 0, which is then :func:`poincare_section` at that
    value. A period has ``steps_per_period`` steps of 2π/(ω·steps): for low
    ω, raise it. ``wrap`` (e.g. 2π for a pendulum) reduces the x of the
    points to [-wrap/2, wrap/2). With ``restart=True`` the values run in
    parallel threads.
    """
    osc = _check_oscillator(osc)
    slot, swept = _check_values(osc, parameter, values)
    transient = _check_int("transient", transient, 0, 100_000)
    periods = _check_int("periods", periods, 1, 100_000)
    steps_per_period = _check_int("steps_per_period", steps_per_period, 8, 4096)
    x0 = check_finite("x0", x0)
    v0 = check_finite("v0", v0)
    if not isinstance(restart, bool):
        raise ValueError(f"restart must be True or False; got {restart!r}")
    wrap = _check_wrap(wrap)
    index = get_scheme(scheme).index
    check_work("values × (transient + periods) × steps_per_period",
               float(swept.size) * (transient + periods) * steps_per_period,
               "use fewer values, periods or steps_per_period")
    if swept.size * periods > MAX_SAMPLES:
        raise ValueError(f"values × periods must be at most {MAX_SAMPLES:,} points; got {swept.size} × {periods}")
    program = osc.program  # its native code stays valid while this reference lives
    mass, omega = program.slots["m"], program.slots["omega"]
    points = np.full((swept.size, periods, 2), np.nan)

    def run(first: int, last: int, tick: Callable[[float], None]) -> None:
        registers = program.registers.copy()
        law = (registers, *program.kernel_data[1:])
        x = np.array([x0])
        v = np.array([v0])
        out_x = np.empty((1, periods))
        out_v = np.empty((1, periods))
        for j in range(first, last):
            registers[slot] = swept[j]
            if slot == mass:
                registers[INV_M] = 1.0 / swept[j]
            status = np.full(1, kernels.STATUS_RUNNING, dtype=np.int64)
            if restart or not (np.isfinite(x[0]) and np.isfinite(v[0])):
                x[0], v[0] = x0, v0
            out_x.fill(np.nan)
            out_v.fill(np.nan)
            dt = 2.0 * math.pi / registers[omega] / steps_per_period  # as poincare_section's
            _strobe_slices(law, index, x, v, status, dt, steps_per_period, 0, transient + periods, transient, out_x,
                           out_v, tick)
            points[j, :, 0] = _wrapped(out_x[0], wrap)
            points[j, :, 1] = out_v[0]
            if status[0] == kernels.STATUS_DIVERGED:
                x[0] = np.nan

    if restart:
        bounds = np.linspace(0, swept.size, min(swept.size, 4 * WORKERS) + 1).astype(int)
        jobs = [lambda tick, a=a, b=b: run(a, b, tick) for a, b in itertools.pairwise(bounds)]
    else:
        jobs = [lambda tick: run(0, swept.size, tick)]
    _run_jobs(jobs, float(swept.size) * (transient + periods) * steps_per_period)
    return OrbitDiagram(parameter, swept, points, transient, periods, steps_per_period, restart, wrap)


# -- basins ------------------------------------------------------------------------------------------------------
@dataclass(frozen=True, eq=False)
class Basins:
    """Which attractor each start of a grid ends on.

    ``labels[i, j]`` is the attractor of the start (x[j], v[i]), -1 where
    undecided (diverged, as ``diverged`` shows, or still on its way at
    ``t_end``: see :func:`basins`). Attractor number
    ``a`` has the representative point ``attractors[a]`` (x, v), the period
    ``periods[a]`` (its number of stroboscopic points: 1 for a fixed point
    or an equilibrium; 0 for an attractor that does not repeat: chaotic,
    quasi-periodic, or a limit cycle of an undriven system) and the sample
    ``orbits[a]`` of its points, shape (count, 2). ``driven`` says whether
    the samples were at whole driving periods.
    """

    x: np.ndarray
    v: np.ndarray
    labels: np.ndarray
    attractors: np.ndarray
    periods: np.ndarray
    orbits: list[np.ndarray]
    diverged: np.ndarray
    t_end: float
    driven: bool


@dataclass
class _Chunk:
    """One chunk's results: local labels, its periodic orbits, its non-repeating components with their cells."""

    labels: np.ndarray
    orbits: list[np.ndarray]
    cells: list[np.ndarray]
    samples: list[np.ndarray]
    diverged: np.ndarray


def _cell_keys(x: np.ndarray, v: np.ndarray, cell: tuple[float, float], wrap: float | None) -> np.ndarray:
    ix = np.clip(np.floor(_wrapped(x, wrap) / cell[0]), -2**30, 2**30).astype(np.int64)
    iv = np.clip(np.floor(v / cell[1]), -2**30, 2**30).astype(np.int64)
    return ix * 2**32 + iv


def _same_orbit(a: np.ndarray, b: np.ndarray, tol: float, wrap: float | None) -> bool:
    """Two period-p orbits are the same when every point of each is within ``tol`` of a point of the other."""
    gap = np.maximum(_x_difference(a[:, None, 0], b[None, :, 0], wrap), np.abs(a[:, None, 1] - b[None, :, 1]))
    return bool(gap.min(axis=1).max() <= tol and gap.min(axis=0).max() <= tol)


def _classify(x: np.ndarray, v: np.ndarray, tol: float, max_period: int, cell: tuple[float, float],
              wrap: float | None) -> _Chunk:
    """Label one chunk's final samples: periodic orbits matched within ``tol``, the rest joined by shared cells."""
    count = x.shape[0]
    diverged = ~(np.isfinite(x).all(axis=1) & np.isfinite(v).all(axis=1))
    period = _periods_of(x, v, tol, max_period, wrap)
    labels = np.full(count, -1, dtype=np.int64)
    orbits: list[np.ndarray] = []
    for p in np.unique(period[period > 0]):
        members = np.flatnonzero(period == p)
        index = OrbitIndex((tol, tol), wrap)
        tails_x, tails_v = _wrapped(x[members, -p:], wrap), v[members, -p:]
        for j, orbit in zip(members.tolist(), np.stack([tails_x, tails_v], axis=-1), strict=True):
            for number in index.near(orbit[0]):
                if _same_orbit(orbit, orbits[number], tol, wrap):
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
        keys = _cell_keys(x[rest], v[rest], cell, wrap)
        component = _components(keys)
        order = np.argsort(component, kind="stable")
        groups = np.split(order, np.flatnonzero(np.diff(component[order])) + 1)
        for rows in groups:  # in component order, each group's rows in grid order
            visited = np.unique(keys[rows])
            if visited.size > MAX_CELLS:  # spread far beyond the view: no attractor to show, and bounded memory
                continue
            labels[rest[rows]] = len(orbits) + len(cells)
            cells.append(visited)
            samples.append(np.column_stack([_wrapped(x[rest[rows[0]]], wrap), v[rest[rows[0]]]]))
    return _Chunk(labels, orbits, cells, samples, diverged)


class _Merge:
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

    def add(self, chunk: _Chunk) -> np.ndarray:
        mapping = []
        for orbit in chunk.orbits:
            for number in self.index.near(orbit[0]):
                known = self.orbits[number]
                if len(known) == len(orbit) and _same_orbit(orbit, known, self.tol, self.wrap):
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
        gap = np.maximum(_x_difference(orbit[:, None, 0], lower[None, :, 0], self.wrap) / cell[0],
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
            for key in _cell_keys(points[:, 0], points[:, 1], cell, self.wrap).tolist():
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


def _without_unstable_equilibria(osc: Oscillator, labels: np.ndarray, orbits: list[np.ndarray],
                                 kinds: list) -> tuple[np.ndarray, list[np.ndarray], list]:
    """The attractors less the equilibria with an eigenvalue of positive real part (a saddle, say): only a
    start exactly on one stays there, and it is not an attractor, so such starts are undecided."""
    points = [number for number, kind in enumerate(kinds) if kind == 1]
    unstable: list[int] = []
    if points:
        where = np.array([orbits[number][-1] for number in points])
        with np.errstate(all="ignore"):
            values = np.linalg.eigvals(np.nan_to_num(_jacobians(osc, where[:, 0], where[:, 1], 0.0)))
        scale = np.maximum(1.0, np.max(np.abs(values), axis=1))
        unstable = [number for number, grows in zip(points, np.max(values.real, axis=1) > 1e-6 * scale, strict=True)
                    if grows]
    if not unstable:
        return labels, orbits, kinds
    kept = [number for number in range(len(orbits)) if number not in set(unstable)]
    renumber = np.full(len(orbits) + 1, -1, dtype=np.int64)
    renumber[kept] = np.arange(len(kept))
    return renumber[labels], [orbits[number] for number in kept], [kinds[number] for number in kept]


def basins(
    osc: Oscillator,
    xlim: tuple[float, float],
    ylim: tuple[float, float],
    n: int,
    *,
    t_end: float | None = None,
    steps_per_period: int = 64,
    max_period: int = 8,
    tol: float | None = None,
    cell: float | None = None,
    wrap: float | None = None,
    scheme: str = "rk4",
) -> Basins:
    """The attractor each start (x, v) of an n × n grid over ``xlim`` × ``ylim`` ends on, to see the basins.

    Every start runs to ``t_end`` (default 100 sampling periods, rounded up
    to whole ones; see the module docstring) and its last max(16,
    2·max_period) samples decide: samples that repeat with a period p <=
    ``max_period`` within ``tol`` (default 1e-6 of the larger side of the
    grid) are a periodic orbit of the stroboscopic map, and starts whose
    orbits match point for point share an attractor; without driving only
    p = 1, an equilibrium, is looked for. Samples that do not repeat
    (chaos) are joined when they visit a common cell of a lattice of side
    ``cell`` (default 1/64 of each side of the grid), so each connected set
    is one attractor; such a set that touches a periodic orbit's cell is
    a slow approach to it, and one reached by fewer than max(3, n²/10⁴)
    starts a chaotic transient: their starts stay undecided (-1), as do
    starts that diverge. Distinct attractors closer than a cell may be
    joined. An equilibrium of an undriven system with an eigenvalue of
    positive real part (a saddle) is no attractor: a start exactly on it is
    undecided. ``wrap`` compares x modulo an angle's period (2π for a
    pendulum). A start stops as soon as its samples repeat; chunks of the
    grid run in parallel threads.

    Work: at most n²·(t_end/T)·``steps_per_period`` scheme steps (refused
    beyond ``MAX_WORK_STEPS``, a few minutes), and telling the attractors
    apart costs about 50 µs of CPU per start however many there are (each
    is compared only with the attractors within a cell of it): even where
    every start has an attractor of its own (a line of equilibria, k = 0
    with damping), n = 200 takes about 2 s of CPU.
    """
    osc = _check_oscillator(osc)
    x_low, x_high = _check_limits("xlim", xlim)
    v_low, v_high = _check_limits("ylim", ylim)
    n = _check_int("n", n, 2, MAX_BASIN_SIDE)
    steps_per_period = _check_int("steps_per_period", steps_per_period, 8, 4096)
    max_period = _check_int("max_period", max_period, 1, 32)
    wrap = _check_wrap(wrap)
    index = get_scheme(scheme).index
    period, driven = _sampling_period(osc, "basins")
    if not driven:
        max_period = 1
    periods = 100 if t_end is None else math.ceil(check_finite("t_end", t_end, positive=True) / period - 1e-9)
    keep = max(16, 2 * max_period)
    if periods < keep:
        raise ValueError(f"t_end must span at least {keep} sampling periods of {period:.4g} s (the samples that "
                         f"decide); got t_end={t_end!r}")
    span = max(x_high - x_low, v_high - v_low)
    tol = 1e-6 * span if tol is None else check_finite("tol", tol, positive=True)
    side = ((x_high - x_low) / 64, (v_high - v_low) / 64) if cell is None else \
        (check_finite("cell", cell, positive=True),) * 2
    check_work("n² × (t_end / sampling period) × steps_per_period", float(n) * n * periods * steps_per_period,
               "use a smaller n, t_end or steps_per_period")
    xs = np.linspace(x_low, x_high, n)
    vs = np.linspace(v_low, v_high, n)
    start_x = np.tile(xs, n)
    start_v = np.repeat(vs, n)
    program = osc.program  # its native code stays valid while this reference lives
    law = program.kernel_data
    dt = period / steps_per_period
    chunk = int(np.clip(math.ceil(n * n / (8 * WORKERS)), 64, 4096))

    def run(first: int, tick: Callable[[float], None]) -> _Chunk:
        x = start_x[first:first + chunk].copy()
        v = start_v[first:first + chunk].copy()
        status = np.full(x.size, kernels.STATUS_RUNNING, dtype=np.int64)
        out_x = np.full((x.size, keep), np.nan)
        out_v = np.full((x.size, keep), np.nan)
        # Rounds of ``keep`` records ending at ``periods``: a start whose last ``keep`` samples already
        # repeat has settled, and stops (the kernel steps only running starts).
        for end in range(periods % keep or keep, periods + 1, keep):
            begin = max(0, end - keep)
            _strobe_slices(law, index, x, v, status, dt, steps_per_period, begin, end, begin, out_x, out_v, tick)
            if end == periods or not (status == kernels.STATUS_RUNNING).any():
                tick(float(periods - end) * x.size * steps_per_period)
                break
            running = np.flatnonzero(status == kernels.STATUS_RUNNING)
            settled = _periods_of(out_x[running], out_v[running], tol, max_period, wrap) > 0
            status[running[settled]] = kernels.STATUS_COMPLETE
        diverged = status == kernels.STATUS_DIVERGED
        out_x[diverged] = np.nan  # the kernel leaves the records a diverged start did not reach as they were
        out_v[diverged] = np.nan
        return _classify(out_x, out_v, tol, max_period, side, wrap)

    jobs = [lambda tick, first=first: run(first, tick) for first in range(0, n * n, chunk)]
    chunks = _run_jobs(jobs, float(n) * n * periods * steps_per_period)
    merge = _Merge(tol, wrap)
    labels = np.concatenate([merge.add(result) for result in chunks])
    labels, orbits, kinds = merge.finish(labels, side, max(3, n * n // 10_000))
    if not driven:
        labels, orbits, kinds = _without_unstable_equilibria(osc, labels, orbits, kinds)
    attractors = np.array([orbit[-1] for orbit in orbits]).reshape(-1, 2)
    diverged = np.concatenate([result.diverged for result in chunks]).reshape(n, n)
    return Basins(xs, vs, labels.reshape(n, n), attractors, np.array(kinds, dtype=np.int64), orbits, diverged,
                  periods * period, driven)


# -- Lyapunov exponent -------------------------------------------------------------------------------------------
@dataclass(frozen=True, eq=False)
class LyapunovExponent:
    """The largest Lyapunov exponent [1/s] and how its estimate converged.

    ``running[r]`` is the estimate after ``times[r]`` seconds of averaging;
    ``error`` the standard error of ``exponent`` from ten batch means of
    the growth per period (the statistical spread of a chaotic motion; it
    omits the O(1/t) bias of regular motion). ``float(result)`` is the
    exponent. NaN if the motion diverged.
    """

    exponent: float
    running: np.ndarray
    times: np.ndarray
    error: float
    interval: float
    d0: float
    method: str = "benettin"

    def __float__(self) -> float:
        return self.exponent


def lyapunov_exponent(
    osc: Oscillator,
    x0: float,
    v0: float,
    *,
    periods: int = 2000,
    transient: int = 100,
    steps_per_period: int = 128,
    d0: float = 1e-8,
    scheme: str = "rk4",
) -> LyapunovExponent:
    """The largest Lyapunov exponent of the motion from (x0, v0): > 0 for chaos, < 0 for a stable orbit.

    Benettin's method: a companion starts d0·max(1, |(x0, v0)|) away and both
    step with the same scheme and driving; after each sampling period T
    (the driving period, see the module docstring) the growth of their
    distance in the (x, v) plane is logged and the companion is brought
    back to that distance along the same direction. The exponent is the
    mean log growth per second over ``periods`` periods after
    ``transient`` (which also aligns the companion). Rounding perturbs each
    period's log growth by about 1e-16·|state|/d0 (1e-8 at d0 = 1e-8), which
    averages out; ``d0`` may be from 1e-12 to 1e-3. The limit is the
    averaging time: an O(1/(periods·T)) bias for regular motion, the
    ``error`` for chaos. For a linear oscillator the exponent is the larger
    real part of the roots of m·s² + b·s + k: −b/2m when underdamped, within
    ln(max(ω₀, 1/ω₀))/(periods·T) + 1e-6 (the separation turns with the
    orbit's ellipse, whose axes differ by the factor ω₀ = √(k/m): 6.7e-5 for
    k = 4, b = 0.05 over the default 2000 periods, 5e-4 for k = 100);
    (−b + √(b² − 4mk))/2m when overdamped; −b/2m with an O(ln(t)/t) bias when
    critically damped.
    """
    osc = _check_oscillator(osc)
    x0 = check_finite("x0", x0)
    v0 = check_finite("v0", v0)
    periods = _check_int("periods", periods, 10, 10_000_000)
    transient = _check_int("transient", transient, 0, 10_000_000)
    steps_per_period = _check_int("steps_per_period", steps_per_period, 8, 4096)
    d0 = check_finite("d0", d0, positive=True)
    if not MIN_SEPARATION <= d0 <= MAX_SEPARATION:
        raise ValueError(f"d0 must be from 1e-12 to 1e-3 (a separation small against the motion, yet large "
                         f"against its rounding, about 1e-16 of the state); got {d0!r}")
    index = get_scheme(scheme).index
    period, _ = _sampling_period(osc, "the Lyapunov exponent")
    total = transient + periods
    check_work("2 × (transient + periods) × steps_per_period", 2.0 * total * steps_per_period,
               "use fewer periods or steps_per_period")
    program = osc.program
    law = program.kernel_data
    dt = period / steps_per_period
    distance = d0 * max(1.0, math.hypot(x0, v0))
    state = np.array([x0, v0, distance / math.sqrt(2.0), distance / math.sqrt(2.0)])
    logs = np.full(total, np.nan)
    per_slice = max(1, SLICE_STEPS // (2 * steps_per_period))
    reached = total
    for start in range(0, total, per_slice):
        end = min(total, start + per_slice)
        reached = _benettin(index, law, state, dt, steps_per_period, start, end, distance, logs)
        checkpoint(end / total)
        if reached < end:
            break
    growth = logs[transient:]
    times = period * np.arange(1, periods + 1)
    running = np.cumsum(growth) / times
    if reached < total:
        return LyapunovExponent(math.nan, running, times, math.nan, period, distance)
    batches = growth[: periods - periods % 10].reshape(10, -1).mean(axis=1) / period
    error = float(np.std(batches, ddof=1) / math.sqrt(10))
    return LyapunovExponent(float(running[-1]), running, times, error, period, distance)
