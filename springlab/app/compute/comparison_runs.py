"""The scheme comparison's numbers: each chosen scheme, the reference and the errors.

Plain model calls (``simulate``, ``exact_solution``) with no Qt: the
``comparison`` product of the current state and ``panels.comparison``,
computed in the engine's pool for a long run, drawn by the panel. For
laws the exact solution does not cover, the error is measured against RK4
at a ten times smaller step (less when that would exceed the step cap),
and a note says so.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from springlab.app.compute.products import Progress, product
from springlab.app.state.simulation import MAX_INTERACTIVE_STEPS
from springlab.app.state.value import Session
from springlab.model import SCHEMES, Oscillator, Solution, exact_solution, simulate

__all__ = ["Case", "Comparison", "case_of", "compare", "comparison", "comparison_cost", "ERROR_FLOOR",
           "REFERENCE_REFINEMENT"]

#: Errors are drawn no lower than this, so the log scale never meets log(0).
ERROR_FLOOR = 1e-16
#: Reference step divisor when there is no exact solution.
REFERENCE_REFINEMENT = 10
#: Cost of the exact solution per sample, in simulated steps (complex exponentials: about 12 RK4 steps).
EXACT_WEIGHT = 12


@dataclass(frozen=True)
class Case:
    """What one comparison is computed for; a result is current only while its case is."""

    oscillator: Oscillator
    x0: float
    v0: float
    t_end: float
    dt: float
    schemes: tuple[str, ...]

    @property
    def steps(self) -> float:
        return self.t_end / self.dt


@dataclass(frozen=True, eq=False)
class Comparison:
    """The runs of one ``Case``: solutions and errors by scheme, the reference, notes and plot ranges."""

    case: Case
    solutions: dict[str, Solution] = field(default_factory=dict)
    errors: dict[str, np.ndarray] = field(default_factory=dict)
    reference: tuple[np.ndarray, np.ndarray] | None = None
    reference_kind: str = "exact"
    notes: tuple[str, ...] = ()
    x_range: tuple[float, float] | None = None  # of the reference
    error_range: tuple[float, float] | None = None  # log10 of the lowest and highest error drawn


def _refinement(case: Case) -> int:
    refine = REFERENCE_REFINEMENT
    while refine > 1 and case.t_end / (case.dt / refine) > MAX_INTERACTIVE_STEPS:
        refine -= 1
    return refine


def comparison_cost(case: Case) -> float:
    """Work of ``compare(case)`` in simulated steps (the unit of the engine's inline budget)."""
    steps = case.steps
    if not (steps <= MAX_INTERACTIVE_STEPS) or case.dt > case.t_end:
        return 0.0  # refused with a note, nothing is computed
    reference = EXACT_WEIGHT if case.oscillator.has_default_laws else _refinement(case)
    return steps * (len(case.schemes) + reference)


def _reference(case: Case, notes: list[str]) -> tuple[tuple[np.ndarray, np.ndarray], str]:
    t = np.arange(round(case.t_end / case.dt) + 1) * case.dt
    try:
        x, _ = exact_solution(case.oscillator, case.x0, case.v0, t)
        finite = np.isfinite(x)
        if not finite.all():  # an exponential growth that overflows: compare where it is a number
            end = int(np.argmin(finite))
            notes.append(f"The exact solution overflows after t = {t[end - 1]:g} s; errors are shown up to there.")
            t, x = t[:end], x[:end]
        return (t, x), "exact"
    except ValueError as error:
        refine = _refinement(case)
        fine = simulate(case.oscillator, case.x0, case.v0, case.t_end, case.dt / refine, "rk4")
        x = fine.x[::refine]
        notes.append(f"No exact solution here ({error}); errors are against RK4 at dt/{refine}.")
        return (t[: len(x)], x), f"rk4 at dt/{refine}"


def _error_range(errors: dict[str, np.ndarray]) -> tuple[float, float] | None:
    chosen = [e[np.isfinite(e)] for e in errors.values()]
    chosen = [e for e in chosen if len(e)]
    if not chosen:
        return None
    everything = np.concatenate(chosen)
    top = math.log10(float(np.max(everything)))
    bottom = math.log10(float(np.percentile(everything, 2)))
    return max(min(bottom, top - 1.0) - 0.5, math.log10(ERROR_FLOOR)), top


def compare(case: Case, progress: Progress | None = None) -> Comparison:
    """Run each scheme of ``case`` and the reference; the errors over the samples both have."""
    dt, t_end = case.dt, case.t_end
    notes: list[str] = []
    solutions: dict[str, Solution] = {}
    steps = case.steps
    if steps > MAX_INTERACTIVE_STEPS:
        notes.append(f"T/dt = {steps:,.0f} steps is too many to compare live: increase dt or shorten T.")
    elif dt > t_end:
        notes.append(f"dt = {dt:g} s is longer than the duration T = {t_end:g} s.")
    else:
        for number, name in enumerate(case.schemes):
            if progress is not None:
                progress(number / (len(case.schemes) + 1))
            solution = simulate(case.oscillator, case.x0, case.v0, t_end, dt, name)
            solutions[name] = solution
            if not solution.ok:
                notes.append(f"{SCHEMES[name].label}: {solution.message}.")
    if progress is not None:
        progress(len(case.schemes) / (len(case.schemes) + 1))
    reference, kind = _reference(case, notes) if solutions or not notes else (None, "exact")
    errors: dict[str, np.ndarray] = {}
    for name, solution in solutions.items():
        if reference is not None:
            # Over the samples both have: either run may have stopped (diverged) first.
            n = min(len(solution.t), len(reference[1]))
            errors[name] = np.maximum(np.abs(solution.x[:n] - reference[1][:n]), ERROR_FLOOR)
    x_range = None
    if reference is not None and len(reference[1]):
        x_range = float(np.min(reference[1])), float(np.max(reference[1]))
    return Comparison(case, solutions, errors, reference, kind, tuple(notes), x_range, _error_range(errors))


def case_of(doc: Session) -> Case:
    """The case the state asks to compare: its oscillator and start, over its T, at the panel's dt and schemes."""
    run, settings = doc.run, doc.panels.comparison
    return Case(doc.oscillator, run.x0, run.v0, run.t_end, settings.dt, settings.schemes)


@product(reads=("oscillator", "run.x0", "run.v0", "run.t_end", "panels.comparison"),
         cost=lambda doc, view: comparison_cost(case_of(doc)))
def comparison(doc: Session, view, progress: Progress) -> Comparison:
    """Each chosen scheme against the reference, for the state's case."""
    return compare(case_of(doc), progress)
