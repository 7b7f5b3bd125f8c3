"""The spring-mass-damper as an immutable, validated parameter value.

``Oscillator`` holds m, k, b, A and omega of  m·x'' = F(t) − b·v − k·x  with the
lesson's driving F(t) = A·sin(ω·t), and answers the questions a student asks of
a linear oscillator: natural frequency, damping ratio, regime, quality factor
and resonance frequency.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields
from numbers import Real

import numpy as np

__all__ = ["Oscillator", "check_finite"]

#: Relative tolerance under which a damping ratio counts as exactly critical.
CRITICAL_TOLERANCE = 1e-9


def check_finite(name: str, value: object, *, positive: bool = False) -> float:
    """Return ``value`` as a float, or raise ``ValueError`` naming ``name``.

    Shared by every validating entry point so that messages read the same:
    the argument, the value given, and what is allowed.
    """
    allowed = "a finite real number" + (" greater than 0" if positive else "")
    if isinstance(value, bool) or not isinstance(value, (Real, np.floating, np.integer)):
        raise ValueError(f"{name} must be {allowed}; got {value!r} ({type(value).__name__})")
    number = float(value)
    if not math.isfinite(number) or (positive and number <= 0.0):
        raise ValueError(f"{name} must be {allowed}; got {value!r}")
    return number


@dataclass(frozen=True)
class Oscillator:
    """A driven, damped linear spring-mass system, validated on construction.

    Parameters are keyword arguments with SI units: ``m`` mass [kg] (> 0),
    ``k`` spring constant [N/m], ``b`` damping coefficient [N·s/m], ``A``
    driving amplitude [N] and ``omega`` driving frequency [rad/s]. ``k`` and
    ``b`` may be zero or negative (an inverted spring, negative damping).
    Use ``dataclasses.replace(osc, b=0.1)`` for a changed copy.
    """

    m: float = 1.0
    k: float = 1.0
    b: float = 0.0
    A: float = 0.0
    omega: float = 0.0

    def __post_init__(self) -> None:
        for field in fields(self):
            value = check_finite(field.name, getattr(self, field.name), positive=field.name == "m")
            object.__setattr__(self, field.name, value)

    # -- dynamics ---------------------------------------------------------
    # The three laws, elementwise. Everything else (rhs, energy, equilibria)
    # goes through them, so a nonlinear law changes them alone.
    def forcing(self, t: float | np.ndarray) -> float | np.ndarray:
        """The driving force F(t) = A·sin(ω·t) [N]."""
        return self.A * np.sin(self.omega * np.asarray(t, dtype=float))

    def spring_force(self, x: float | np.ndarray) -> float | np.ndarray:
        """The restoring force k(x) = k·x [N] (it acts as −k(x))."""
        return self.k * np.asarray(x, dtype=float)

    def damping_force(self, v: float | np.ndarray, x: float | np.ndarray = 0.0) -> float | np.ndarray:
        """The damping force b(v) = b·v [N] (it acts as −b(v)); a law may also use x."""
        return self.b * np.asarray(v, dtype=float)

    def potential_energy(self, x: float | np.ndarray) -> float | np.ndarray:
        """Spring potential energy ∫₀ˣ k(s) ds = ½·k·x² [J]."""
        x = np.asarray(x, dtype=float)
        return 0.5 * self.k * x * x

    def rhs(self, state, t: float = 0.0) -> np.ndarray:
        """Derivatives [v, a] of the state [x, v] at time ``t``.

        Works elementwise: ``osc.rhs([X, Y])`` with meshgrid arrays gives the
        field on the whole grid, as the lesson's ``dampedspring([X, Y])`` does.
        """
        state = np.asarray(state, dtype=float)
        if state.shape[:1] != (2,):
            raise ValueError(f"state must be [x, v] (first dimension 2); got shape {state.shape}")
        x, v = state[0], state[1]
        with np.errstate(over="ignore", invalid="ignore"):
            a = (self.forcing(t) - self.spring_force(x) - self.damping_force(v, x)) / self.m
        return np.stack(np.broadcast_arrays(v, a))

    @property
    def kernel_parameters(self) -> tuple[float, ...]:
        """``(m, k, b, A, omega, 1/m)``: what the compiled laws read, as a tuple
        so the values live in registers inside the loop."""
        return (self.m, self.k, self.b, self.A, self.omega, 1.0 / self.m)

    @property
    def is_driven(self) -> bool:
        """True when the driving force is not identically zero."""
        return self.A != 0.0 and self.omega != 0.0

    # -- analysis of the linear system ------------------------------------
    @property
    def natural_frequency(self) -> float | None:
        """ω₀ = √(k/m) [rad/s]; ``None`` for an inverted spring (k < 0)."""
        if self.k < 0:
            return None
        return math.sqrt(self.k / self.m)

    @property
    def period(self) -> float | None:
        """Undamped period 2π/ω₀ [s]; ``None`` when the spring does not restore (k <= 0)."""
        w0 = self.natural_frequency
        return 2 * math.pi / w0 if w0 else None

    @property
    def damping_ratio(self) -> float | None:
        """ζ = b / (2√(k·m)); ``None`` when k <= 0, where ζ is not defined."""
        if self.k <= 0:
            return None
        return self.b / (2.0 * math.sqrt(self.k * self.m))

    @property
    def damped_frequency(self) -> float | None:
        """ω_d = ω₀√(1 − ζ²) [rad/s] of free oscillation; ``None`` if it does not oscillate."""
        zeta = self.damping_ratio
        if zeta is None or abs(zeta) >= 1.0:
            return None
        return self.natural_frequency * math.sqrt(1.0 - zeta * zeta)

    @property
    def quality_factor(self) -> float | None:
        """Q = 1/(2ζ); ``math.inf`` without damping, ``None`` when ζ is undefined or ζ < 0."""
        zeta = self.damping_ratio
        if zeta is None or zeta < 0:
            return None
        return math.inf if zeta == 0 else 1.0 / (2.0 * zeta)

    @property
    def resonance_frequency(self) -> float | None:
        """Driving frequency of peak steady-state amplitude, ω₀√(1 − 2ζ²) [rad/s].

        ``None`` when there is no peak above ω = 0 (ζ ≥ 1/√2, k <= 0 or b < 0).
        """
        zeta = self.damping_ratio
        if zeta is None or zeta < 0 or 2.0 * zeta * zeta >= 1.0:
            return None
        return self.natural_frequency * math.sqrt(1.0 - 2.0 * zeta * zeta)

    @property
    def regime(self) -> str:
        """How free motion behaves, from the roots of m·s² + b·s + k = 0.

        One of "undamped", "underdamped", "critically damped", "overdamped"
        for a restoring spring with b >= 0; otherwise "negatively damped"
        (b < 0, motion grows), "no restoring force" (k = 0) or
        "inverted spring" (k < 0, the origin is a saddle).
        """
        if self.k < 0:
            return "inverted spring"
        if self.k == 0:
            return "no restoring force"
        if self.b < 0:
            return "negatively damped"
        zeta = self.damping_ratio
        if zeta == 0:
            return "undamped"
        if abs(zeta - 1.0) <= CRITICAL_TOLERANCE:
            return "critically damped"
        return "underdamped" if zeta < 1.0 else "overdamped"
