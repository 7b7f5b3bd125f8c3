"""One state turned into what the main plots draw: the main run, the seeds' runs and what goes with them.

The ``frame`` product reads only the ``Session`` value (never a widget)
and the escape box the seeds stop at, and returns a ``Frame`` that the
plots, the seed table and the readout (its ``figures``) all draw. The main run and the seeds
are one product: every view of them draws both, and the seeds' box falls
back on the run's extent. The work is bounded (the state allows at most
``MAX_INTERACTIVE_STEPS`` per run and the seeds share ``SEED_SAMPLE_BUDGET``),
so a frame takes milliseconds and runs on the GUI thread.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from types import MappingProxyType

import numpy as np

from springlab.app.compute.figures import Figures, figures_of
from springlab.app.compute.products import product
from springlab.app.compute.runs import main_run
from springlab.app.compute.seed_runs import SeedRun, escape_box, run_seeds, seed_duration
from springlab.app.drawing.auto_range import growth_cap
from springlab.app.state.value import Session
from springlab.model import Solution, steady_state_amplitude

__all__ = ["Frame", "compute_frame", "field_time_of", "frame"]


@dataclass(frozen=True, eq=False)
class Frame:
    """The results of one state: every view draws from the same frame."""

    state: Session
    solution: Solution
    seed_runs: Mapping[int, SeedRun]
    #: The time the seeds reach (less than the run's T when their budget ran out).
    seed_time: float
    #: The time a driven field is frozen at (0 for an undriven system).
    field_time: float
    #: Half-size beyond which automatic ranges stop following a growing run.
    cap: float
    #: What the readout says about the oscillator, linearised near the start.
    figures: Figures

    @property
    def messages(self) -> tuple[str, ...]:
        """What the window must say about this frame: a scheme that failed, seeds cut short."""
        run, solution = self.state.run, self.solution
        found = [] if solution.ok else [f"{solution.scheme}: {solution.message}"]
        if self.seed_time < run.t_end:
            found.append(f"Seeds are drawn to t = {self.seed_time:.3g} s only: {len(self.state.seeds)} seeds × "
                         f"{run.steps:,} steps is more than a live redraw can take; "
                         "increase dt, shorten T or delete seeds")
        return tuple(found)


def field_time_of(state: Session) -> float:
    """The time the field is drawn at: the state's, within the run; 0 for an undriven system."""
    if not state.oscillator.is_driven:
        return 0.0
    return min(max(state.phase.field_time, 0.0), state.run.t_end)


def compute_frame(state: Session, box: tuple[float, float, float, float] | None = None) -> Frame:
    """Simulate ``state``'s run and its seeds (``ValueError`` if the model refuses the run).

    The seeds stop where they leave ``box`` (x_min, x_max, v_min, v_max): ten
    times the phase plane's view; without one, ten times the run's extent.
    """
    osc, run = state.oscillator, state.run
    solution = main_run(state)
    steady = steady_state_amplitude(osc) if osc.is_driven and osc.has_default_laws else None
    cap = growth_cap(run.x0, run.v0, steady)
    if state.seeds and box is None:
        box = _extent_box(solution, cap)
    runs = run_seeds(osc, state.seeds, run, box) if state.seeds else {}
    return Frame(state, solution, MappingProxyType(runs), seed_duration(state.seeds, run), field_time_of(state), cap,
                 figures_of(osc, (run.x0, run.v0)))


@product(reads=("oscillator", "run", "seeds"))
def frame(doc: Session, box, progress) -> Frame:
    """The main plots' frame; its view input is the seeds' escape box (None: from the run's extent)."""
    return compute_frame(doc, box)


def _extent_box(solution: Solution, cap: float) -> tuple[float, float, float, float]:
    """Ten times the run's extent (each side within ``cap``), for seeds drawn before the plane has a view."""
    with np.errstate(all="ignore"):
        x, v = np.asarray(solution.x), np.asarray(solution.v)
        x, v = x[np.isfinite(x)], v[np.isfinite(v)]
    reach_x = min(float(np.max(np.abs(x), initial=1.0)), cap)
    reach_v = min(float(np.max(np.abs(v), initial=1.0)), cap)
    reach_x, reach_v = (r if math.isfinite(r) and r > 0 else 1.0 for r in (reach_x, reach_v))
    return escape_box((-reach_x, reach_x), (-reach_v, reach_v))
