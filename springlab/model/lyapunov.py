"""The largest Lyapunov exponent by Benettin's method: a companion stepped with the same driving."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numba import njit

from springlab.jit_cache import NUMBA_CAN_CACHE

from . import kernels
from .chaos_checks import check_int, check_oscillator, sampling_period
from .checks import check_finite
from .oscillator import Oscillator
from .schemes import get_scheme
from .work import SLICE_STEPS, check_work, checkpoint

__all__ = ["LyapunovExponent", "lyapunov_exponent", "MIN_SEPARATION", "MAX_SEPARATION"]

DIVERGENCE_BOUND, driving_table, own_law, step = kernels.DIVERGENCE_BOUND, kernels.driving_table, kernels.own_law, \
    kernels.step

#: The separations ``lyapunov_exponent`` allows as ``d0``: below, rounding swamps the growth it measures.
MIN_SEPARATION, MAX_SEPARATION = 1e-12, 1e-3


@njit(cache=NUMBA_CAN_CACHE, nogil=True, error_model="numpy")
def _benettin(index, law, state, dt, every, r_from, r_to, d0, logs):
    """Records ``r_from`` to ``r_to`` of a trajectory and a companion ``d0`` away, renormalised after each.

    ``state`` is (x, v, δx, δv), the companion at (x + δx, v + δv), and is
    updated. Record r spans steps r·every to (r + 1)·every from t = 0; both
    step with the same driving. ``logs[r]`` gets ln(|δ| / d0) at its end,
    then δ is scaled back to length d0. Returns the first record that
    diverged, or ``r_to``.
    """
    own = own_law(law)
    table = np.empty((every, 3))
    x = state[0]
    v = state[1]
    dx = state[2]
    dv = state[3]
    for r in range(r_from, r_to):
        driving_table(index, own, 0.0, dt, r * every, (r + 1) * every, table)
        y = x + dx
        w = v + dv
        for i in range(every):
            x, v = step(index, x, v, dt, table[i, 0], table[i, 1], table[i, 2], own)
            y, w = step(index, y, w, dt, table[i, 0], table[i, 1], table[i, 2], own)
        dx = y - x
        dv = w - v
        distance = math.sqrt(dx * dx + dv * dv)
        if not (abs(x) <= DIVERGENCE_BOUND and abs(v) <= DIVERGENCE_BOUND and 0.0 < distance < math.inf):
            return r
        logs[r] = math.log(distance / d0)
        dx *= d0 / distance
        dv *= d0 / distance
        state[0] = x
        state[1] = v
        state[2] = dx
        state[3] = dv
    return r_to


@dataclass(frozen=True, eq=False)
class LyapunovExponent:
    """The largest Lyapunov exponent [1/s] and how its estimate converged.

    ``running[r]`` is the estimate after ``times[r]`` seconds of averaging;
    ``error`` the standard error of ``exponent`` from ten batch means of
    the growth per period (the statistical spread of a chaotic motion; it
    omits the O(1/t) bias of regular motion). ``float(result)`` is the
    exponent. NaN if the motion diverged.
    """

    exponent: float
    running: np.ndarray
    times: np.ndarray
    error: float
    interval: float
    d0: float
    method: str = "benettin"

    def __float__(self) -> float:
        return self.exponent


def lyapunov_exponent(
    osc: Oscillator,
    x0: float,
    v0: float,
    *,
    periods: int = 2000,
    transient: int = 100,
    steps_per_period: int = 128,
    d0: float = 1e-8,
    scheme: str = "rk4",
) -> LyapunovExponent:
    """The largest Lyapunov exponent of the motion from (x0, v0): > 0 for chaos, < 0 for a stable orbit.

    Benettin's method: a companion starts d0·max(1, |(x0, v0)|) away and both
    step with the same scheme and driving; after each sampling period T
    (the driving period, see the module docstring) the growth of their
    distance in the (x, v) plane is logged and the companion is brought
    back to that distance along the same direction. The exponent is the
    mean log growth per second over ``periods`` periods after
    ``transient`` (which also aligns the companion). Rounding perturbs each
    period's log growth by about 1e-16·|state|/d0 (1e-8 at d0 = 1e-8), which
    averages out; ``d0`` may be from 1e-12 to 1e-3. The limit is the
    averaging time: an O(1/(periods·T)) bias for regular motion, the
    ``error`` for chaos. For a linear oscillator the exponent is the larger
    real part of the roots of m·s² + b·s + k: −b/2m when underdamped, within
    ln(max(ω₀, 1/ω₀))/(periods·T) + 1e-6 (the separation turns with the
    orbit's ellipse, whose axes differ by the factor ω₀ = √(k/m): 6.7e-5 for
    k = 4, b = 0.05 over the default 2000 periods, 5e-4 for k = 100);
    (−b + √(b² − 4mk))/2m when overdamped; −b/2m with an O(ln(t)/t) bias when
    critically damped.
    """
    osc = check_oscillator(osc)
    x0 = check_finite("x0", x0)
    v0 = check_finite("v0", v0)
    periods = check_int("periods", periods, 10, 10_000_000)
    transient = check_int("transient", transient, 0, 10_000_000)
    steps_per_period = check_int("steps_per_period", steps_per_period, 8, 4096)
    d0 = check_finite("d0", d0, positive=True)
    if not MIN_SEPARATION <= d0 <= MAX_SEPARATION:
        raise ValueError(f"d0 must be from 1e-12 to 1e-3 (a separation small against the motion, yet large "
                         f"against its rounding, about 1e-16 of the state); got {d0!r}")
    index = get_scheme(scheme).index
    period, _ = sampling_period(osc, "the Lyapunov exponent")
    total = transient + periods
    check_work("2 × (transient + periods) × steps_per_period", 2.0 * total * steps_per_period,
               "use fewer periods or steps_per_period")
    program = osc.program
    law = program.kernel_data
    dt = period / steps_per_period
    distance = d0 * max(1.0, math.hypot(x0, v0))
    state = np.array([x0, v0, distance / math.sqrt(2.0), distance / math.sqrt(2.0)])
    logs = np.full(total, np.nan)
    per_slice = max(1, SLICE_STEPS // (2 * steps_per_period))
    reached = total
    for start in range(0, total, per_slice):
        end = min(total, start + per_slice)
        reached = _benettin(index, law, state, dt, steps_per_period, start, end, distance, logs)
        checkpoint(end / total)
        if reached < end:
            break
    growth = logs[transient:]
    times = period * np.arange(1, periods + 1)
    running = np.cumsum(growth) / times
    if reached < total:
        return LyapunovExponent(math.nan, running, times, math.nan, period, distance)
    batches = growth[: periods - periods % 10].reshape(10, -1).mean(axis=1) / period
    error = float(np.std(batches, ddof=1) / math.sqrt(10))
    return LyapunovExponent(float(running[-1]), running, times, error, period, distance)
