"""``springlab --prepare``: compile every numerical kernel once, ahead of need, into numba's disk cache.

The kernels are ``numba.njit(cache=True)`` functions: the first call on a
machine compiles them (seconds each, some tens of seconds in all), every
later process loads them from the cache in a fraction of a second. This
command makes each call the app and the model make, small, so that no
window, sweep or typed law ever waits for a compile. The install runs it;
the app runs it in a child process on a start that finds the cache empty
(:mod:`springlab.app.shell.features.first_start`). It prints one line per
group, the first of which (``FIRST_CURVES``) is all a window's first
curves need (the main run and its drawing; the field and the seeds follow
with the second).
"""

from __future__ import annotations

import argparse
import math
import sys
import time
from collections.abc import Callable, Sequence

__all__ = ["STAGES", "FIRST_CURVES", "FIELD_AND_SEEDS", "FORMULA_LAWS", "prepare", "main"]

#: The line printed once the kernels of the lesson's main run and of drawing curves are cached.
FIRST_CURVES = "first curves"
#: The line printed once the kernels of the field and of the seeds' runs are cached too.
FIELD_AND_SEEDS = "field and seeds"
#: The line printed once every kind of formula law runs and draws without compiling.
FORMULA_LAWS = "formula laws"

#: A formula law of each kind the kernels are compiled for (the lesson's laws are the fourth).
_KINDS = ({"spring": "k*x + eps*x**3", "constants": {"eps": 0.2}},
          {"forcing": "A*cos(omega*t)"},
          {"spring": "k*x + eps*x**3", "forcing": "A*cos(omega*t)", "constants": {"eps": 0.2}})


def _first_curves() -> None:
    """What a window's first curves need: the main run of the lesson's laws and curve thinning; and the
    evaluation of a formula law at many points, which the readout does on the GUI thread."""
    import numpy as np

    from springlab.app.drawing.polyline import column_extrema_indices, thin_indices
    from springlab.model import Oscillator, simulate

    Oscillator(**_KINDS[2]).rhs(np.array([[0.5, 1.0], [0.0, 0.2]]), 0.5)
    solution = simulate(Oscillator(b=0.1, A=0.5, omega=1.2), 1.0, 0.0, 1.0, 0.01)
    thin_indices(solution.t, solution.x, (0.01, 0.01))
    column_extrema_indices(solution.t, solution.x, 0.01)


def _field_and_seeds() -> None:
    """The rest of a window's first draw, for the lesson's laws: the field, and seeds in a box (the batch loop,
    which also runs very long runs and the saddles' manifolds)."""
    import numpy as np

    from springlab.app.drawing.field_segments import field_segments
    from springlab.model import Oscillator, simulate_many

    simulate_many(Oscillator(b=0.1, A=0.5, omega=1.2), [1.0, 0.5], [0.0, 0.5], 1.0, 0.01, box=(-5.0, 5.0, -5.0, 5.0))
    grid = np.ones((2, 2))
    for scaled in (False, True):
        field_segments(np.ones(2), np.ones(2), grid, grid, (0.1, 0.1), 10.0, scaled)


def _laws() -> None:
    """Both integration loops for each kind of law, and the laws' evaluation at many points."""
    from springlab.model import Oscillator, direction_field, simulate, simulate_many

    for kind in _KINDS:
        osc = Oscillator(b=0.1, A=0.5, omega=1.2, **kind)
        simulate(osc, 1.0, 0.0, 1.0, 0.01)
        simulate_many(osc, [1.0, 0.5], [0.0, 0.5], 1.0, 0.01, box=(-5.0, 5.0, -5.0, 5.0))
        direction_field(osc, (-1.0, 1.0), (-1.0, 1.0), 3, t=0.5)
        osc.driving_force([0.0, 0.5])


def _analysis() -> None:
    """Frequency responses, Poincaré sections and the chaos tools, for each kind of law."""
    from springlab.model import (
        Oscillator,
        basins,
        frequency_response,
        lyapunov_exponent,
        orbit_diagram,
        poincare_section,
    )

    for kind in ({}, *_KINDS):
        osc = Oscillator(b=0.2, A=0.5, omega=1.2, **kind)
        frequency_response(osc, [0.8, 1.2], transient_periods=1, measure_periods=1, steps_per_period=16)
        poincare_section(osc, [1.0], [0.0], periods=2, transient=1, steps_per_period=16)
        orbit_diagram(osc, "A", [0.4, 0.5], transient=1, periods=2, steps_per_period=16)
        basins(osc, (-1.0, 1.0), (-1.0, 1.0), 2, t_end=17 * 2 * math.pi / 1.2, steps_per_period=16, max_period=1)
        lyapunov_exponent(osc, 1.0, 0.0, periods=10, transient=1, steps_per_period=16)


#: The groups in the order they run: the first is what a window's first curves need, the second the rest of its
#: first draw.
STAGES: tuple[tuple[str, Callable[[], None]], ...] = (
    (FIRST_CURVES, _first_curves), (FIELD_AND_SEEDS, _field_and_seeds), (FORMULA_LAWS, _laws),
    ("sweeps and chaos", _analysis))


def prepare(report: Callable[[str], None] = print) -> float:
    """Run every group, reporting ``"<group> <seconds> s"`` after each; returns the total wall time [s]."""
    started = time.perf_counter()
    for name, stage in STAGES:
        begun = time.perf_counter()
        stage()
        report(f"{name} {time.perf_counter() - begun:.1f} s")
    return time.perf_counter() - started


def main(argv: Sequence[str] = ()) -> int:
    """``springlab --prepare``: fill numba's cache with every kernel; exit status 0."""
    parser = argparse.ArgumentParser(prog="springlab --prepare",
                                     description="Compile the numerical kernels once, so that no start waits.")
    parser.parse_args(list(argv))
    print("springlab: preparing the numerical kernels (once per install)…", flush=True)
    total = prepare(lambda line: print(f"  {line}", flush=True))
    print(f"springlab: the kernels are ready ({total:.1f} s)", file=sys.stdout, flush=True)
    return 0
