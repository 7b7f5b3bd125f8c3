"""Time-stepping schemes: each is data (name, order, index) plus one small step.

A step (in :mod:`springlab.model.kernels`, beside the laws it calls) advances
(x, v) by ``dt`` given the driving force sampled at the start, middle and end
of the step (``f0``, ``fh``, ``f1``). Adding a scheme: write its step there,
add one branch to ``kernels.step``, and a ``Scheme`` below.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass
from types import MappingProxyType

__all__ = ["Scheme", "SCHEMES", "get_scheme"]


@dataclass(frozen=True)
class Scheme:
    """A time-stepping scheme: its identity, its accuracy, and its step.

    The registry is plain data; ``step`` is the compiled step, for tests
    and scripts.
    """

    name: str
    label: str
    order: int
    index: int
    step_name: str
    description: str

    @property
    def step(self) -> Callable:
        from . import kernels

        return getattr(kernels, self.step_name)


_ALL = (
    Scheme("euler", "Euler", 1, 0, "euler_step",
           "Explicit Euler: simple, but energy grows without damping."),
    Scheme("euler-cromer", "Euler-Cromer", 1, 1, "euler_cromer_step",
           "Semi-implicit Euler from the lesson: energy stays bounded without damping."),
    Scheme("rk2", "RK2 (midpoint)", 2, 2, "rk2_step",
           "Second-order Runge-Kutta, explicit midpoint rule."),
    Scheme("rk4", "RK4", 4, 3, "rk4_step",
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
