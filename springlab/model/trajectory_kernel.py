"""One trajectory in one compiled call: the short runs a slider, a notebook loop and a sweep make most.

``simulate`` of one initial condition calls ``integrate_one`` rather than
the batch loop ``kernels.integrate``: nine arguments to dispatch instead of
fifteen (numba's dispatch costs per argument, several microseconds for the
batch call, more than ten steps of RK4). It runs the batch loop itself on a
batch of one, with the very argument types the batch call uses, so both
share one compiled loop and the same arithmetic.
"""

import numpy as np
from numba import njit

from .kernels import STATUS_RUNNING, integrate

__all__ = ["integrate_one", "STATUS_CODES"]

#: ``integrate_one`` returns ``samples * STATUS_CODES + status``.
STATUS_CODES = 4

_UNBOUNDED = np.inf


@njit(cache=True, nogil=True, error_model="numpy")
def integrate_one(index, registers, restoring, driving, x0, v0, dt, n, samples):
    """Steps 0 to ``n`` from (x0, v0) at t = 0 into ``samples`` (rows t, x, v; n + 1 columns).

    ``registers``, ``restoring`` and ``driving`` are a law program's kernel
    data (see :mod:`springlab.model.program`). Returns the number of valid
    samples times ``STATUS_CODES`` plus the run's ``STATUS_*`` code.
    """
    x0s = np.full(1, x0)
    v0s = np.full(1, v0)
    box = np.array([-_UNBOUNDED, _UNBOUNDED, -_UNBOUNDED, _UNBOUNDED])
    counts = np.zeros(1, dtype=np.int64)
    status = np.full(1, STATUS_RUNNING, dtype=np.int64)
    integrate(index, (registers, restoring, driving), x0s, v0s, 0.0, dt, n, box, 0, n, samples[0], samples[1:2],
              samples[2:3], counts, status)
    return counts[0] * STATUS_CODES + status[0]
