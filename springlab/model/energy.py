"""Where the energy goes: kinetic, potential, and the work of damping and driving.

Along a computed trajectory the mechanical energy E = ½·m·v² + U(x) changes
only by the work of the non-conservative forces:

    E(t) = E(0) + W_drive(t) + W_damp(t),   W_drive = ∫ F(t)·v dt,   W_damp = −∫ b(v)·v dt.

``energy_budget`` evaluates every term through the oscillator's own law
methods (so it holds for nonlinear laws too), the works by the cumulative
trapezoid rule; ``EnergyBudget.residual`` is what is left over, which measures
the scheme's error (and the O(dt²) of the quadrature).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .analysis import energy
from .oscillator import Oscillator

__all__ = ["EnergyBudget", "energy_budget", "energy_balance_error", "driving_force", "energy"]


def driving_force(osc: Oscillator, t: float | np.ndarray) -> np.ndarray:
    """The driving force F(t) [N] through the oscillator's law method.

    The method is ``driving_force`` (``forcing`` in versions where that name
    was not yet taken by the law's formula).
    """
    law = getattr(osc, "driving_force", None)
    if not callable(law):
        law = osc.forcing
    return np.asarray(law(t), dtype=float)


@dataclass(frozen=True, eq=False)
class EnergyBudget:
    """Energy terms at each sample of a trajectory [J], arrays of equal length.

    ``damping_work`` is the work done by the damping force (negative while it
    takes energy out), ``driving_work`` the work done by the driving force;
    both are zero at the first sample.
    """

    t: np.ndarray
    kinetic: np.ndarray
    potential: np.ndarray
    total: np.ndarray
    damping_work: np.ndarray
    driving_work: np.ndarray

    @property
    def initial(self) -> float:
        """Mechanical energy at the first sample [J]."""
        return float(self.total[0])

    @property
    def dissipated(self) -> np.ndarray:
        """Energy the damping has turned into heat so far, −W_damp [J]."""
        return -self.damping_work

    @property
    def expected(self) -> np.ndarray:
        """What the total should be by the work-energy theorem: E(0) + W_drive + W_damp [J]."""
        return self.total[0] + self.driving_work + self.damping_work

    @property
    def residual(self) -> np.ndarray:
        """total − expected [J]: zero for the exact motion, the scheme's energy error otherwise."""
        return self.total - self.expected

    @property
    def scale(self) -> float:
        """The largest magnitude among the terms [J], what relative errors are measured against."""
        terms = (self.total, self.kinetic, self.potential, self.damping_work, self.driving_work)
        biggest = max(float(np.max(np.abs(term), initial=0.0)) for term in terms)
        return biggest if biggest > 0 else 1.0


def _cumulative_trapezoid(y: np.ndarray, t: np.ndarray) -> np.ndarray:
    out = np.zeros_like(y, dtype=float)
    if len(y) > 1:
        np.cumsum(0.5 * (y[1:] + y[:-1]) * np.diff(t), out=out[1:])
    return out


def energy_budget(osc: Oscillator, solution) -> EnergyBudget:
    """The energy terms along ``solution`` (anything with arrays ``t``, ``x``, ``v``).

    Kinetic ½·m·v², potential ``osc.potential_energy(x)``, and the cumulative
    works −∫ b(v, x)·v dt and ∫ F(t)·v dt by the trapezoid rule on the samples.
    """
    t = np.asarray(solution.t, dtype=float)
    x = np.asarray(solution.x, dtype=float)
    v = np.asarray(solution.v, dtype=float)
    if not (t.shape == x.shape == v.shape) or t.ndim != 1 or len(t) == 0:
        raise ValueError(f"solution must have 1-D t, x and v of one non-zero length; got {t.shape}, {x.shape}, "
                         f"{v.shape}")
    with np.errstate(over="ignore", invalid="ignore"):
        kinetic = 0.5 * osc.m * v * v
        potential = np.broadcast_to(np.asarray(osc.potential_energy(x), dtype=float), x.shape)
        damping_power = -np.asarray(osc.damping_force(v, x), dtype=float) * v
        driving_power = np.broadcast_to(driving_force(osc, t), t.shape) * v
        return EnergyBudget(
            t=t,
            kinetic=kinetic,
            potential=np.array(potential),
            total=kinetic + potential,
            damping_work=_cumulative_trapezoid(damping_power, t),
            driving_work=_cumulative_trapezoid(driving_power, t),
        )


def energy_balance_error(budget: EnergyBudget) -> float:
    """max |total − (E(0) + W_drive + W_damp)| relative to the budget's scale.

    About the scheme's global error for a good scheme at small dt (1e-6 or
    less for rk4 at dt = 1e-3 on the lesson's cases); large when a scheme
    creates or destroys energy, as explicit Euler does.
    """
    return float(np.max(np.abs(budget.residual))) / budget.scale
