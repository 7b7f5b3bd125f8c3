"""One trajectory in one compiled call: the short runs a slider, a notebook loop and a sweep make most.

``simulate`` of one initial condition calls ``integrate_one`` rather than
the batch loop ``kernels.integrate``: nine arguments to dispatch instead of
fifteen and no per-call arrays but the driving table (numba's dispatch and
each small allocation cost about as much as a step of RK4). It steps with
the batch loop's own parts (``driving_table`` in blocks of ``BLOCK`` steps,
then ``step``), so both do the same arithmetic to the last bit.
"""

import numpy as np
from numba import njit

from springlab.jit_cache import NUMBA_CAN_CACHE

from .kernels import BLOCK, DIVERGENCE_BOUND, STATUS_COMPLETE, STATUS_DIVERGED, driving_table, step

__all__ = ["integrate_one", "STATUS_CODES"]

#: ``integrate_one`` returns ``samples * STATUS_CODES + status``.
STATUS_CODES = 4


@njit(cache=NUMBA_CAN_CACHE, nogil=True, error_model="numpy")
def integrate_one(index, registers, restoring, driving, x0, v0, dt, n, samples):
    """Steps 0 to ``n`` from (x0, v0) at t = 0 into ``samples`` (rows t, x, v; n + 1 columns).

    ``registers``, ``restoring`` and ``driving`` are a law program's kernel
    data (see :mod:`springlab.model.program`). Returns the number of valid
    samples times ``STATUS_CODES`` plus the run's ``STATUS_*`` code.
    """
    law = (registers, restoring, driving)
    ts = samples[0]
    xs = samples[1]
    vs = samples[2]
    for i in range(n + 1):
        ts[i] = 0.0 + i * dt
    xs[0] = x0
    vs[0] = v0
    x = x0
    v = v0
    table = np.empty((min(BLOCK, max(n, 1)), 3))
    for block in range(0, n, BLOCK):
        block_end = min(block + BLOCK, n)
        driving_table(index, law, 0.0, dt, block, block_end, table)
        for i in range(block, block_end):
            row = i - block
            x, v = step(index, x, v, dt, table[row, 0], table[row, 1], table[row, 2], law)
            if not (abs(x) <= DIVERGENCE_BOUND and abs(v) <= DIVERGENCE_BOUND):
                return (i + 1) * STATUS_CODES + STATUS_DIVERGED
            xs[i + 1] = x
            vs[i + 1] = v
    return (n + 1) * STATUS_CODES + STATUS_COMPLETE
