"""The energy budget of the main run as a product: K, U, E and the works of damping and driving.

A long run's budget with formula laws (24 law evaluations per sample for the
potential, half a second at 200,000 samples) is costed by its samples, so
the lesson's short runs are drawn in the same event-loop turn and a long
one is computed in the engine's pool.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from springlab.app.compute.products import Progress, product
from springlab.app.compute.runs import main_run
from springlab.app.state.value import Session
from springlab.model import EnergyBudget, Oscillator, Solution, energy_budget

__all__ = ["EnergyView", "energy_view", "energy_cost", "energy", "TERM_KEYS", "FORMULA_LAW_WEIGHT"]

#: Cost per sample of a budget with formula laws, relative to the lesson's laws
#: (the potential alone evaluates the spring law at 24 quadrature nodes).
FORMULA_LAW_WEIGHT = 30
#: The budget's terms, in drawing order.
TERM_KEYS = ("kinetic", "potential", "total", "dissipated", "driving_work")


@dataclass(frozen=True, eq=False)
class EnergyView:
    """What the panel draws for one trajectory: the budget, each term's array and the y range."""

    solution: Solution
    budget: EnergyBudget
    terms: dict[str, np.ndarray]
    low: float
    high: float


def energy_cost(osc: Oscillator, samples: int) -> int:
    """Work of a budget over ``samples`` samples, in the engine's inline units (samples touched)."""
    return samples * (1 if osc.has_default_laws else FORMULA_LAW_WEIGHT)


def energy_view(osc: Oscillator, solution: Solution, progress: Progress | None = None) -> EnergyView:
    """The budget of ``solution`` and everything drawing it needs."""
    budget = energy_budget(osc, solution)
    if progress is not None:
        progress(0.9)
    terms = {key: getattr(budget, key) for key in TERM_KEYS}  # ``dissipated`` is made once, here
    low, high = 0.0, 0.0
    for values in terms.values():
        finite = values[np.isfinite(values)]
        low = min(low, float(np.min(finite, initial=0.0)))
        high = max(high, float(np.max(finite, initial=0.0)))
    return EnergyView(solution, budget, terms, low, high)


@product(reads=("oscillator", "run"), cost=lambda doc, view: energy_cost(doc.oscillator, doc.run.steps + 1))
def energy(doc: Session, view, progress: Progress) -> EnergyView:
    """The budget of the state's main run (the same solution the main plots draw)."""
    return energy_view(doc.oscillator, main_run(doc), progress)
