"""The loops over whole driving periods: a frequency sweep (``sweep``) and stroboscopic samples (``strobe``).

Both table the driving F once per period (``period_table``) or per record,
and step with the scheme steps of :mod:`springlab.model.kernels`; like its
loops they are resumable, for Ctrl-C and Cancel between slices.
"""

from math import cos, pi, sin

import numpy as np
from numba import njit

from springlab.jit_cache import NUMBA_CAN_CACHE

from .kernels import DIVERGENCE_BOUND, STATUS_DIVERGED, STATUS_RUNNING, driving_table, own_law, step, table_row
from .registers import INV_M as _INV_M
from .registers import OMEGA as _OMEGA
from .registers import M as _M

__all__ = ["period_table", "sweep", "strobe"]


@njit(cache=NUMBA_CAN_CACHE, error_model="numpy")
def period_table(index, law, dt, steps_per_period, table):
    """F at the start, middle and end of each step of one driving period, at t = (i mod steps)·dt."""
    w = law[0][_OMEGA]
    sin_half, cos_half = sin(0.5 * w * dt), cos(0.5 * w * dt)
    for i in range(steps_per_period):
        t = i * dt
        t1 = t + dt
        table_row(index, law, table, i, t, t1, dt, sin(w * t), cos(w * t), sin(w * t1), cos(w * t1), sin_half,
                  cos_half)


@njit(cache=NUMBA_CAN_CACHE, nogil=True, error_model="numpy")
def sweep(index, law, slot, values, steps, transient_periods, measure_periods, position, state, budget,
          amplitudes, finals):
    """Steady-state amplitude at each value of one register, continuing state from one value to the next.

    Register ``slot`` (ω for a frequency response) takes ``values[j]`` in
    turn, and ``steps[j]`` is the steps per driving period 2π/ω there. For
    each: ``transient_periods`` periods are stepped, then (max x − min x)/2
    over ``measure_periods`` more. Whole periods keep the driving phase
    continuous between values. A non-finite state gives NaN there and
    restarts the next value from rest. ``finals[j]`` is the state after value j.

    Resumable: ``position`` is (value index, step within it) and ``state``
    is (x, v, min x, max x); at most about ``budget`` steps run per call.
    Returns True when every value is done.
    """
    own = own_law(law)
    reg = own[0]
    j = position[0]
    i = position[1]
    x = state[0]
    v = state[1]
    x_min = state[2]
    x_max = state[3]
    done = 0
    while j < values.shape[0]:
        reg[slot] = values[j]
        if slot == _M:
            reg[_INV_M] = 1.0 / values[j]
        steps_per_period = steps[j]
        dt = 2.0 * pi / reg[_OMEGA] / steps_per_period
        table = np.empty((steps_per_period, 3))
        period_table(index, own, dt, steps_per_period, table)
        total = (transient_periods + measure_periods) * steps_per_period
        measure_from = transient_periods * steps_per_period
        ok = True
        while i < total:
            if done >= budget:
                position[0] = j
                position[1] = i
                state[0] = x
                state[1] = v
                state[2] = x_min
                state[3] = x_max
                return False
            row = i % steps_per_period
            x, v = step(index, x, v, dt, table[row, 0], table[row, 1], table[row, 2], own)
            done += 1
            if not (abs(x) <= DIVERGENCE_BOUND and abs(v) <= DIVERGENCE_BOUND):
                ok = False
                break
            if i >= measure_from:
                x_max = max(x_max, x)
                x_min = min(x_min, x)
            i += 1
        if ok:
            amplitudes[j] = 0.5 * (x_max - x_min)
        else:
            amplitudes[j] = np.nan
            x = 0.0
            v = 0.0
        finals[j, 0] = x
        finals[j, 1] = v
        x_max = -np.inf
        x_min = np.inf
        i = 0
        j += 1
    position[0] = j
    position[1] = 0
    return True


@njit(cache=NUMBA_CAN_CACHE, nogil=True, error_model="numpy")
def strobe(index, law, xs, vs, status, t0, dt, every, r_from, r_to, skip, out_x, out_v):
    """Stroboscopic samples: every ``every`` steps, the state of each running trajectory.

    ``xs``/``vs`` hold each trajectory's current state and are updated.
    Records ``r_from`` to ``r_to`` are stepped (record r spans steps
    r·every to (r + 1)·every from ``t0``); the state at the end of record
    r, for r >= ``skip``, goes to ``out_x[j, r - skip]``. A trajectory that
    diverges gets ``STATUS_DIVERGED`` and keeps the records it did not reach
    as they were (fill them with NaN first).
    """
    own = own_law(law)
    table = np.empty((every, 3))
    for r in range(r_from, r_to):
        driving_table(index, own, t0, dt, r * every, (r + 1) * every, table)
        for j in range(xs.shape[0]):
            if status[j] != STATUS_RUNNING:
                continue
            x = xs[j]
            v = vs[j]
            for i in range(every):
                x, v = step(index, x, v, dt, table[i, 0], table[i, 1], table[i, 2], own)
            if not (abs(x) <= DIVERGENCE_BOUND and abs(v) <= DIVERGENCE_BOUND):
                status[j] = STATUS_DIVERGED
                continue
            xs[j] = x
            vs[j] = v
            if r >= skip:
                out_x[j, r - skip] = x
                out_v[j, r - skip] = v
