"""Force laws compiled for the kernels: the linear spring, damper and driving.

The schemes call ``acceleration(x, v, f, p)`` with the driving force already
sampled, so a law is the only thing that changes when k(x) or b(v) become
nonlinear. ``p`` is ``Oscillator.kernel_parameters``: (m, k, b, A, omega, 1/m).
"""

from __future__ import annotations

from numba import njit

__all__ = ["acceleration"]


@njit(cache=True, inline="always")
def acceleration(x, v, f, p):
    """a = (1/m)·(F − k·x − b·v), the lesson's arithmetic; ``p[5]`` holds 1/m."""
    return p[5] * (f - p[1] * x - p[2] * v)
