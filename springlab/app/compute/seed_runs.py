"""Integrate every seed in batches and say in words why each one stopped.

A seed stops where it leaves a region around the view (``escape_box``); when
the view later grows or moves past that point, ``outgrown`` says so and
``rerun_when_view_grows`` asks for the seeds to be run again.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable, Iterable
from dataclasses import dataclass

import numpy as np

from springlab.app.state.seeds import Seed
from springlab.model import Oscillator, RunSettings, Solution, simulate_many

__all__ = ["SeedRun", "run_seeds", "escape_box", "seed_duration", "outgrown", "rerun_when_view_grows",
           "ESCAPE_FACTOR", "SEED_SAMPLE_BUDGET"]

#: A trajectory stops once it leaves a box this many times the view's size.
ESCAPE_FACTOR = 10.0
#: Most samples all seeds together may take per redraw, so a redraw stays well under 250 ms.
SEED_SAMPLE_BUDGET = 1_000_000


@dataclass(frozen=True, eq=False)
class SeedRun:
    """A seed's trajectory, backward part (if any) reversed in front of the forward part.

    ``start`` is the index of the seed's own sample (t = 0). ``escaped_at`` holds
    the (x, v) where each part that left the escape box stopped: the first
    sample outside it.
    """

    seed_id: int
    t: np.ndarray
    x: np.ndarray
    v: np.ndarray
    start: int
    stop_reason: str
    escaped_at: tuple[tuple[float, float], ...] = ()


def escape_box(xlim: tuple[float, float], ylim: tuple[float, float], factor: float = ESCAPE_FACTOR):
    """(x_min, x_max, v_min, v_max) of a box ``factor`` times the view, on the same centre."""
    (x0, x1), (y0, y1) = xlim, ylim
    cx, cy = 0.5 * (x0 + x1), 0.5 * (y0 + y1)
    hx, hy = 0.5 * factor * (x1 - x0), 0.5 * factor * (y1 - y0)
    return (cx - hx, cx + hx, cy - hy, cy + hy)


def _inside(point: tuple[float, float], box) -> bool:
    x, v = point
    return box[0] < x < box[1] and box[2] < v < box[3]


def outgrown(runs: dict[int, SeedRun], box) -> bool:
    """True when some run stopped at the escape box and ``box`` now holds the point where it stopped.

    Such a run would go on in ``box``: the view has grown (or moved) past
    where it was cut, so the seeds should be run again.
    """
    return any(_inside(point, box) for run in runs.values() for point in run.escaped_at)


def rerun_when_view_grows(plot, runs: Callable[[], dict[int, SeedRun]], rerun: Callable[[], None]) -> None:
    """Call ``rerun()`` whenever ``plot``'s view changes so that a seed cut at its edge could go on.

    ``plot`` is the ``PhasePlot`` (its ``escape_box()`` follows the view);
    ``runs()`` gives the seed runs on screen. The check is a few comparisons
    per escaped seed, cheap enough for every step of a wheel zoom.
    """
    def check(*_args) -> None:
        if outgrown(runs(), plot.escape_box()):
            rerun()

    plot.getPlotItem().getViewBox().sigRangeChanged.connect(check)


def _escape_point(solution: Solution | None) -> tuple[tuple[float, float], ...]:
    if solution is None or solution.status != "escaped" or not len(solution.t):
        return ()
    return ((float(solution.x[-1]), float(solution.v[-1])),)


def _reason(solution: Solution, run: RunSettings, label: str, asked: float, budget: int | None) -> str:
    if solution.status == "complete" and run.t_end < asked:
        return (f"{label}ran {run.t_end:g} s of T = {asked:g} s (all seeds together take at most "
                f"{budget:,} samples)")
    if solution.status == "complete":
        return f"{label}ran the full duration T = {run.t_end:g} s"
    if solution.status == "escaped":
        return f"{label}left the region {ESCAPE_FACTOR:g}× the view at t = {solution.t[-1]:.3g} s"
    return f"{label}{solution.message}"


def seed_duration(seeds: Iterable[Seed], run: RunSettings, budget: int = SEED_SAMPLE_BUDGET) -> float:
    """How long the seeds can run within ``budget`` samples: T, or less when there are many."""
    runs = sum(2 if s.direction == "both" else 1 for s in seeds if s.visible)
    steps = round(run.t_end / run.dt)
    if runs == 0 or runs * (steps + 1) <= budget:
        return run.t_end
    return max(budget // runs - 1, 1) * run.dt


def run_seeds(osc: Oscillator, seeds: Iterable[Seed], run: RunSettings, box,
              budget: int | None = SEED_SAMPLE_BUDGET) -> dict[int, SeedRun]:
    """Trajectories of the visible seeds, one compiled batch per direction.

    All seeds together take at most ``budget`` samples: with very many seeds
    and steps they run for ``seed_duration`` instead of T (``None``: always T,
    for a file that must hold every sample; the caller sizes the batch).
    """
    visible = [seed for seed in seeds if seed.visible]
    asked = run.t_end
    if budget is not None:
        run = dataclasses.replace(run, t_end=seed_duration(visible, run, budget))
    forward = [s for s in visible if s.direction in ("forward", "both")]
    backward = [s for s in visible if s.direction in ("backward", "both")]
    results: dict[int, dict[str, Solution]] = {s.id: {} for s in visible}
    for group, is_backward in ((forward, False), (backward, True)):
        if not group:
            continue
        solutions = simulate_many(osc, [s.x0 for s in group], [s.v0 for s in group], run.t_end, run.dt,
                                  run.scheme, backward=is_backward, box=box)
        for seed, solution in zip(group, solutions, strict=True):
            results[seed.id]["backward" if is_backward else "forward"] = solution
    runs = {}
    for seed in visible:
        parts = results[seed.id]
        fwd, back = parts.get("forward"), parts.get("backward")
        escaped = _escape_point(fwd) + _escape_point(back)
        if fwd is not None and back is not None:
            t = np.concatenate([back.t[::-1], fwd.t[1:]])
            x = np.concatenate([back.x[::-1], fwd.x[1:]])
            v = np.concatenate([back.v[::-1], fwd.v[1:]])
            reason = (f"{_reason(fwd, run, 'forward: ', asked, budget)}; "
                      f"{_reason(back, run, 'backward: ', asked, budget)}")
            runs[seed.id] = SeedRun(seed.id, t, x, v, len(back.t) - 1, reason, escaped)
        elif back is not None:
            runs[seed.id] = SeedRun(seed.id, back.t[::-1], back.x[::-1], back.v[::-1], len(back.t) - 1,
                                    _reason(back, run, "backward: ", asked, budget), escaped)
        else:
            runs[seed.id] = SeedRun(seed.id, fwd.t, fwd.x, fwd.v, 0, _reason(fwd, run, "", asked, budget), escaped)
    return runs
