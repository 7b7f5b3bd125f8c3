"""Time-stepping schemes: each is data (name, order, stages) plus one small step.

A step advances (x, v) by ``dt`` given the driving force sampled at the start,
middle and end of the step (``f0``, ``fh``, ``f1``); the integration loop in
:mod:`springlab.model.kernels` supplies those samples and the acceleration law.
Adding a scheme: write its step, add a ``Scheme`` below, and add one branch to
``kernels.step``.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass
from types import MappingProxyType

from numba import njit

from .laws import acceleration

__all__ = ["Scheme", "SCHEMES", "get_scheme"]


@njit(cache=True, inline="always")
def euler_step(x, v, dt, f0, fh, f1, p):
    """Explicit Euler: both updates use the derivatives at the start."""
    a = acceleration(x, v, f0, p)
    return x + v * dt, v + a * dt


@njit(cache=True, inline="always")
def euler_cromer_step(x, v, dt, f0, fh, f1, p):
    """The lesson's ``euler_cromer``: an Euler step to a mid state, then the
    velocity is updated with the acceleration of that mid state at t_n."""
    a = acceleration(x, v, f0, p)
    x_mid = x + v * dt
    v_mid = v + a * dt
    a_mid = acceleration(x_mid, v_mid, f0, p)
    return x_mid, v + a_mid * dt


@njit(cache=True, inline="always")
def rk2_step(x, v, dt, f0, fh, f1, p):
    """Explicit midpoint rule (second-order Runge-Kutta)."""
    a1 = acceleration(x, v, f0, p)
    x_mid = x + 0.5 * dt * v
    v_mid = v + 0.5 * dt * a1
    a2 = acceleration(x_mid, v_mid, fh, p)
    return x + dt * v_mid, v + dt * a2


@njit(cache=True, inline="always")
def rk4_step(x, v, dt, f0, fh, f1, p):
    """Classical fourth-order Runge-Kutta."""
    h = 0.5 * dt
    k1x = v
    k1v = acceleration(x, v, f0, p)
    k2x = v + h * k1v
    k2v = acceleration(x + h * k1x, k2x, fh, p)
    k3x = v + h * k2v
    k3v = acceleration(x + h * k2x, k3x, fh, p)
    k4x = v + dt * k3v
    k4v = acceleration(x + dt * k3x, k4x, f1, p)
    sixth = dt / 6.0
    return (
        x + sixth * (k1x + 2.0 * k2x + 2.0 * k3x + k4x),
        v + sixth * (k1v + 2.0 * k2v + 2.0 * k3v + k4v),
    )


@dataclass(frozen=True)
class Scheme:
    """A time-stepping scheme: its identity, its accuracy, and its step."""

    name: str
    label: str
    order: int
    index: int
    step: Callable
    description: str


_ALL = (
    Scheme("euler", "Euler", 1, 0, euler_step,
           "Explicit Euler: simple, but energy grows without damping."),
    Scheme("euler-cromer", "Euler-Cromer", 1, 1, euler_cromer_step,
           "Semi-implicit Euler from the lesson: energy stays bounded without damping."),
    Scheme("rk2", "RK2 (midpoint)", 2, 2, rk2_step,
           "Second-order Runge-Kutta, explicit midpoint rule."),
    Scheme("rk4", "RK4", 4, 3, rk4_step,
           "Classical fourth-order Runge-Kutta: accurate at moderate dt."),
)

#: Registry of the schemes by name, read-only.
SCHEMES: Mapping[str, Scheme] = MappingProxyType({s.name: s for s in _ALL})


def get_scheme(name: str | Scheme) -> Scheme:
    """Look a scheme up by name, or raise ``ValueError`` listing the valid names."""
    if isinstance(name, Scheme):
        return name
    key = name.strip().lower() if isinstance(name, str) else name
    try:
        return SCHEMES[key]
    except (KeyError, TypeError):
        valid = ", ".join(repr(n) for n in SCHEMES)
        raise ValueError(f"scheme must be one of {valid}; got {name!r}") from None
