"""The model's prediction of a recording, for the fit: one run of ``simulate_many``, read at the measured times.

A recording's times are unevenly spaced and may have gaps, so the motion is
integrated on a uniform grid fine enough for the scheme (``grid_steps``) and
read between grid points by cubic Hermite interpolation from x and v (and v
from v and a), which is exact to O(dt⁴) like RK4 itself. The quantities a
fit may free are named here too (``QUANTITIES``), with what they mean.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from .oscillator import NUMBER_FIELDS, Oscillator
from .schemes import Scheme
from .simulate import simulate_many

__all__ = ["QUANTITIES", "STATE_NAMES", "OFFSET_NAMES", "MAX_FIT_STEPS", "Prediction", "grid_steps", "predict",
           "with_values"]

#: The initial state at the first measured time, and the recording's two offsets.
STATE_NAMES = ("x0", "v0")
OFFSET_NAMES = ("x_eq", "a_offset", "t0")
#: What each quantity a fit may free means, for messages and the command line.
QUANTITIES = {
    "m": "mass [kg]", "k": "spring constant [N/m]", "b": "damping coefficient [N·s/m]",
    "A": "driving amplitude [N]", "omega": "driving frequency [rad/s]",
    "x0": "position at the first measured time [m], from equilibrium",
    "v0": "velocity at the first measured time [m/s]",
    "x_eq": "where equilibrium sits in the sensor's coordinates [m]",
    "a_offset": "the accelerometer's reading at rest [m/s²] (its zero, and gravity along its axis)",
    "t0": "the driving's clock at the first measured time [s]",
}
#: Most grid steps one prediction integrates: the fit calls it once per evaluation.
MAX_FIT_STEPS = 400_000
#: Grid steps per shortest period of the motion: RK4 is then good to about 1e-7 of the amplitude per period.
STEPS_PER_PERIOD = 100
#: Fewest grid steps over a whole recording.
MIN_GRID_STEPS = 64


def grid_steps(duration: float, period: float) -> int:
    """Steps of the uniform grid over ``duration`` for motion with the shortest ``period`` [s]."""
    wanted = math.ceil(duration / period * STEPS_PER_PERIOD) if period > 0 and math.isfinite(period) else 0
    return int(min(MAX_FIT_STEPS, max(MIN_GRID_STEPS, wanted)))


def with_values(osc: Oscillator, values: Mapping[str, float]) -> Oscillator:
    """``osc`` with the numbers and law constants among ``values`` replaced (other names are ignored)."""
    numbers = {name: float(values[name]) for name in NUMBER_FIELDS if name in values}
    constants = {name: float(values[name]) for name in osc.constants if name in values}
    if constants:
        numbers["constants"] = {**osc.constants, **constants}
    return dataclasses.replace(osc, **numbers) if numbers else osc


@dataclass(frozen=True, eq=False)
class Prediction:
    """The model at the measured times: x and v (from equilibrium), and a when asked; ``ok`` False if it blew up."""

    x: np.ndarray
    v: np.ndarray
    a: np.ndarray | None
    ok: bool
    message: str = ""


def _hermite(y0: np.ndarray, y1: np.ndarray, d0: np.ndarray, d1: np.ndarray, s: np.ndarray,
             h: float) -> np.ndarray:
    s2 = s * s
    s3 = s2 * s
    return ((2 * s3 - 3 * s2 + 1) * y0 + (s3 - 2 * s2 + s) * h * d0 + (-2 * s3 + 3 * s2) * y1
            + (s3 - s2) * h * d1)


def predict(osc: Oscillator, x0: float, v0: float, t0: float, tau: np.ndarray, steps: int,
            scheme: str | Scheme, *, acceleration: bool = False) -> Prediction:
    """Run ``osc`` from (x0, v0) at driving time ``t0`` and read it at ``tau`` [s] after the start.

    ``tau`` is sorted, from 0 to its last value, which the grid of ``steps``
    steps spans exactly. The driving reads the clock t0 + tau.
    """
    duration = float(tau[-1])
    dt = duration / steps
    solution = simulate_many(osc, [x0], [v0], duration, dt, scheme, t0=t0)[0]
    if not solution.ok or len(solution.t) != steps + 1:
        return Prediction(np.empty(0), np.empty(0), None, False, solution.message or "the run stopped early")
    xs, vs = solution.x, solution.v
    with np.errstate(all="ignore"):
        accelerations = osc.rhs(np.array([xs, vs]), solution.t)[1]
    if not np.isfinite(accelerations).all():
        return Prediction(np.empty(0), np.empty(0), None, False, "the laws are not finite along the motion")
    position = tau / dt
    index = np.minimum(position.astype(np.int64), steps - 1)
    s = position - index
    nxt = index + 1
    x = _hermite(xs[index], xs[nxt], vs[index], vs[nxt], s, dt)
    v = _hermite(vs[index], vs[nxt], accelerations[index], accelerations[nxt], s, dt)
    a = None
    if acceleration:
        with np.errstate(all="ignore"):
            a = np.asarray(osc.rhs(np.array([x, v]), t0 + tau)[1], dtype=float)
        if not np.isfinite(a).all():
            return Prediction(x, v, None, False, "the laws are not finite along the motion")
    return Prediction(x, v, a, True)
