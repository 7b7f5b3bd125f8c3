"""Basins of attraction: which attractor each start of a grid ends on.

The starts step in chunks on worker threads through the strobe kernel and
stop once their samples repeat; :mod:`springlab.model.attractor_labels`
tells the attractors apart.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from . import kernels, worker_threads
from .attractor_labels import Chunk, Merge, label_chunk
from .chaos_checks import check_int, check_limits, check_oscillator, check_wrap, sampling_period
from .checks import check_finite
from .linearisation import jacobians
from .oscillator import Oscillator
from .schemes import get_scheme
from .strobe import periods_of, strobe_slices
from .work import check_work

__all__ = ["Basins", "basins", "MAX_BASIN_SIDE"]

#: Most grid points along each side of a basin picture.
MAX_BASIN_SIDE = 2000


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


def _without_unstable_equilibria(osc: Oscillator, labels: np.ndarray, orbits: list[np.ndarray],
                                 kinds: list) -> tuple[np.ndarray, list[np.ndarray], list]:
    """The attractors less the equilibria with an eigenvalue of positive real part (a saddle, say): only a
    start exactly on one stays there, and it is not an attractor, so such starts are undecided."""
    points = [number for number, kind in enumerate(kinds) if kind == 1]
    unstable: list[int] = []
    if points:
        where = np.array([orbits[number][-1] for number in points])
        with np.errstate(all="ignore"):
            values = np.linalg.eigvals(np.nan_to_num(jacobians(osc, where[:, 0], where[:, 1], 0.0)))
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
    undecided. Where the attractors are chaotic a start's attractor depends
    on the step (93 % of starts agree with DOP853 at the default 64 steps for
    the double well at F = 0.3, ω = 1.2): ``uncertain_starts`` marks those
    whose attractor changes at twice the steps. ``wrap`` compares x modulo
    an angle's period (2π for a pendulum). A start stops as soon as its samples repeat; chunks of the
    grid run in parallel threads.

    Work: at most n²·(t_end/T)·``steps_per_period`` scheme steps (refused
    beyond ``MAX_WORK_STEPS``, a few minutes: n = 559 at the default t_end
    and steps), and telling the attractors
    apart costs about 50 µs of CPU per start however many there are (each
    is compared only with the attractors within a cell of it): even where
    every start has an attractor of its own (a line of equilibria, k = 0
    with damping), n = 200 takes about 2 s of CPU.
    """
    osc = check_oscillator(osc)
    x_low, x_high = check_limits("xlim", xlim)
    v_low, v_high = check_limits("ylim", ylim)
    n = check_int("n", n, 2, MAX_BASIN_SIDE)
    steps_per_period = check_int("steps_per_period", steps_per_period, 8, 4096)
    max_period = check_int("max_period", max_period, 1, 32)
    wrap = check_wrap(wrap)
    index = get_scheme(scheme).index
    period, driven = sampling_period(osc, "basins")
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
    chunk = int(np.clip(math.ceil(n * n / (8 * worker_threads.WORKERS)), 64, 4096))

    def run(first: int, tick: Callable[[float], None]) -> Chunk:
        x = start_x[first:first + chunk].copy()
        v = start_v[first:first + chunk].copy()
        status = np.full(x.size, kernels.STATUS_RUNNING, dtype=np.int64)
        out_x = np.full((x.size, keep), np.nan)
        out_v = np.full((x.size, keep), np.nan)
        # Rounds of ``keep`` records ending at ``periods``: a start whose last ``keep`` samples already
        # repeat has settled, and stops (the kernel steps only running starts).
        for end in range(periods % keep or keep, periods + 1, keep):
            begin = max(0, end - keep)
            strobe_slices(law, index, x, v, status, dt, steps_per_period, begin, end, begin, out_x, out_v, tick)
            if end == periods or not (status == kernels.STATUS_RUNNING).any():
                tick(float(periods - end) * x.size * steps_per_period)
                break
            running = np.flatnonzero(status == kernels.STATUS_RUNNING)
            settled = periods_of(out_x[running], out_v[running], tol, max_period, wrap) > 0
            status[running[settled]] = kernels.STATUS_COMPLETE
        diverged = status == kernels.STATUS_DIVERGED
        out_x[diverged] = np.nan  # the kernel leaves the records a diverged start did not reach as they were
        out_v[diverged] = np.nan
        return label_chunk(out_x, out_v, tol, max_period, side, wrap)

    jobs = [lambda tick, first=first: run(first, tick) for first in range(0, n * n, chunk)]
    chunks = worker_threads.run_jobs(jobs, float(n) * n * periods * steps_per_period)
    merge = Merge(tol, wrap)
    labels = np.concatenate([merge.add(result) for result in chunks])
    labels, orbits, kinds = merge.finish(labels, side, max(3, n * n // 10_000))
    if not driven:
        labels, orbits, kinds = _without_unstable_equilibria(osc, labels, orbits, kinds)
    attractors = np.array([orbit[-1] for orbit in orbits]).reshape(-1, 2)
    diverged = np.concatenate([result.diverged for result in chunks]).reshape(n, n)
    return Basins(xs, vs, labels.reshape(n, n), attractors, np.array(kinds, dtype=np.int64), orbits, diverged,
                  periods * period, driven)
