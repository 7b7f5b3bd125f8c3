"""How a trajectory is run: its start, duration, time step and scheme, and the one rule for its steps.

``RunSettings`` is the value the app edits, a session file stores and a
preset names; ``step_count`` is the rule every one of them (and
``simulate``) applies to T and dt: n = round(T/dt) steps, at least one and
at most a limit, refused with the same words wherever the limit is hit.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from .checks import check_finite
from .schemes import get_scheme

__all__ = ["RunSettings", "step_count", "LESSON_T", "LESSON_DT", "format_figure", "format_count"]

#: The lesson's run: 12π seconds in 5,000 steps.
LESSON_T = 12 * math.pi
LESSON_DT = LESSON_T / 5000


def format_figure(value: float) -> str:
    """A number for a message: its shortest exact form when that is short (1e-300, 0.01), else 10 digits."""
    text = repr(float(value))
    return text if len(text) <= 12 else f"{value:.10g}"


def format_count(value: float) -> str:
    """A count for a message: with thousands separators, or as a power of ten when that would be long."""
    return f"{value:,.0f}" if value < 1e15 else f"about {value:.2g}"


def step_count(t_end: float, dt: float, max_steps: int | None) -> int:
    """n = round(t_end/dt) for finite t_end, dt > 0, or ``ValueError`` if under 1 or over ``max_steps`` (if given).

    The ratio is checked before rounding, so t_end/dt that overflows to inf
    is refused too. A message starts with the argument it is about (``dt``
    or ``t_end/dt``), for callers that prefix a field path.
    """
    ratio = t_end / dt
    if max_steps is not None and not ratio <= max_steps + 0.5:
        raise ValueError(f"t_end/dt must be at most {max_steps:,} steps; t_end = {format_figure(t_end)} s with "
                         f"dt = {format_figure(dt)} s is {format_count(ratio)}: use a larger dt or a shorter t_end")
    steps = round(ratio)
    if steps < 1:
        raise ValueError(f"dt must not exceed t_end (one step at least); got dt = {format_figure(dt)} s, "
                         f"t_end = {format_figure(t_end)} s")
    return steps


@dataclass(frozen=True)
class RunSettings:
    """The initial state (x0, v0), the duration ``t_end`` and step ``dt`` [s], and the scheme's name.

    Validated on construction: finite numbers, t_end and dt > 0, a known
    scheme (stored by its name) and at least one step; the upper limit on
    steps depends on who runs it, so it is checked by ``steps_within``.
    """

    x0: float = 1.0
    v0: float = 0.0
    t_end: float = LESSON_T
    dt: float = LESSON_DT
    scheme: str = "euler-cromer"

    def __post_init__(self) -> None:
        for name in ("x0", "v0"):
            object.__setattr__(self, name, check_finite(name, getattr(self, name)))
        for name in ("t_end", "dt"):
            object.__setattr__(self, name, check_finite(name, getattr(self, name), positive=True))
        object.__setattr__(self, "scheme", get_scheme(self.scheme).name)
        step_count(self.t_end, self.dt, max_steps=None)  # at least one step; callers bound the count

    @property
    def steps(self) -> int:
        """The number of steps: the one rule, round(t_end/dt)."""
        return round(self.t_end / self.dt)

    def steps_within(self, max_steps: int) -> int:
        """``steps``, or ``ValueError`` (the words of ``step_count``) when past ``max_steps``."""
        return step_count(self.t_end, self.dt, max_steps)
