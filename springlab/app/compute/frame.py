"""One state turned into what the window draws: the main run, the seeds' runs and what goes with them.

``compute_frame`` is the one compute path of a redraw: it reads only the
``Session`` value (never a widget) and returns a ``Frame``, which
``Results`` hands to every view that subscribes. The work is bounded (the
state allows at most ``MAX_INTERACTIVE_STEPS`` per run and the seeds share
``SEED_SAMPLE_BUDGET``), so a frame takes milliseconds on the GUI thread;
the panels' long work (sweeps, sections, diagrams) goes to their own
background workers through ``PanelJobs``, newest job winning.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from types import MappingProxyType

import numpy as np
from PySide6.QtCore import QObject, Signal

from springlab.app.compute.seed_runs import SeedRun, escape_box, run_seeds, seed_duration
from springlab.app.drawing.auto_range import growth_cap
from springlab.app.state.value import Session
from springlab.model import Solution, simulate, steady_state_amplitude

__all__ = ["Frame", "compute_frame", "field_time_of", "Results"]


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


def compute_frame(state: Session) -> Frame:
    """Simulate ``state``'s run and its seeds (``ValueError`` if the model refuses the run)."""
    osc, run = state.oscillator, state.run
    solution = simulate(osc, run.x0, run.v0, run.t_end, run.dt, run.scheme)
    steady = steady_state_amplitude(osc) if osc.is_driven and osc.has_default_laws else None
    cap = growth_cap(run.x0, run.v0, steady)
    runs = run_seeds(osc, state.seeds, run, _escape_box(state, solution, cap)) if state.seeds else {}
    return Frame(state, solution, MappingProxyType(runs), seed_duration(state.seeds, run), field_time_of(state), cap)


def _escape_box(state: Session, solution: Solution, cap: float) -> tuple[float, float, float, float]:
    """Seeds stop ten times the phase plane's view away: the view the user chose, else the run's extent."""
    view = state.phase_view
    if view is not None and not view.automatic:
        return escape_box(view.x, view.y)
    with np.errstate(all="ignore"):
        x, v = np.asarray(solution.x), np.asarray(solution.v)
        x, v = x[np.isfinite(x)], v[np.isfinite(v)]
    reach_x = min(float(np.max(np.abs(x), initial=1.0)), cap)
    reach_v = min(float(np.max(np.abs(v), initial=1.0)), cap)
    reach_x, reach_v = (r if math.isfinite(r) and r > 0 else 1.0 for r in (reach_x, reach_v))
    return escape_box((-reach_x, reach_x), (-reach_v, reach_v))


class Results(QObject):
    """The newest frame; ``ready`` hands each new one to the views that subscribe."""

    ready = Signal(object)

    def __init__(self, parent: QObject | None = None) -> None:
        super().__init__(parent)
        self.frame: Frame | None = None

    def publish(self, frame: Frame) -> None:
        self.frame = frame
        self.ready.emit(frame)
