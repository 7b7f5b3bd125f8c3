"""The compiled integration loop shared by every scheme.

One loop steps a batch of initial conditions with the chosen scheme, samples
the sinusoidal driving with a rotating phasor (re-anchored with exact sin/cos
every ``ANCHOR`` steps, so no trigonometry runs in the inner loop), and stops
each trajectory on its own when it diverges or leaves a bounding box.
Compiled by numba once and cached on disk.
"""

from __future__ import annotations

from math import cos, sin

from numba import njit

from .schemes import euler_cromer_step, euler_step, rk2_step, rk4_step

__all__ = ["integrate", "DIVERGENCE_BOUND", "STATUS_COMPLETE", "STATUS_DIVERGED", "STATUS_ESCAPED"]

#: |x| or |v| beyond this, or a non-finite value, ends a run as diverged.
DIVERGENCE_BOUND = 1e100
#: Steps between exact re-evaluations of the driving phasor.
ANCHOR = 64

STATUS_COMPLETE = 0
STATUS_DIVERGED = 1
STATUS_ESCAPED = 2


@njit(cache=True, inline="always")
def step(index, x, v, dt, f0, fh, f1, p):
    """Dispatch to the step of scheme number ``index`` (see ``schemes.SCHEMES``)."""
    if index == 0:
        return euler_step(x, v, dt, f0, fh, f1, p)
    if index == 1:
        return euler_cromer_step(x, v, dt, f0, fh, f1, p)
    if index == 2:
        return rk2_step(x, v, dt, f0, fh, f1, p)
    return rk4_step(x, v, dt, f0, fh, f1, p)


@njit(cache=True)
def integrate(index, p, x0s, v0s, t0, dt, n, box, ts, xs, vs, counts, status):
    """Step every (x0s[j], v0s[j]) ``n`` times from ``t0`` into rows of ``xs``/``vs``.

    ``ts`` receives the sample times t0 + i·dt (filled here, where it is free).
    ``box`` is (x_min, x_max, v_min, v_max): the first sample outside it is
    kept and the run stops as escaped. ``counts[j]`` receives the number of
    valid samples and ``status[j]`` one of the ``STATUS_*`` codes. A negative
    ``dt`` integrates backward in time.
    """
    amplitude = p[3]
    omega = p[4]
    sin_half, cos_half = sin(0.5 * omega * dt), cos(0.5 * omega * dt)
    sin_full, cos_full = sin(omega * dt), cos(omega * dt)
    for i in range(n + 1):
        ts[i] = t0 + i * dt
    for j in range(x0s.shape[0]):
        x = x0s[j]
        v = v0s[j]
        xs[j, 0] = x
        vs[j, 0] = v
        count = n + 1
        code = STATUS_COMPLETE
        s = sin(omega * t0)
        c = cos(omega * t0)
        for i in range(n):
            if i % ANCHOR == 0 and i > 0:
                phase = omega * (t0 + i * dt)
                s = sin(phase)
                c = cos(phase)
            s_next = s * cos_full + c * sin_full
            c_next = c * cos_full - s * sin_full
            f0 = amplitude * s
            fh = amplitude * (s * cos_half + c * sin_half)
            f1 = amplitude * s_next
            x, v = step(index, x, v, dt, f0, fh, f1, p)
            if not (abs(x) <= DIVERGENCE_BOUND and abs(v) <= DIVERGENCE_BOUND):
                count = i + 1
                code = STATUS_DIVERGED
                break
            xs[j, i + 1] = x
            vs[j, i + 1] = v
            if x < box[0] or x > box[1] or v < box[2] or v > box[3]:
                count = i + 2
                code = STATUS_ESCAPED
                break
            s = s_next
            c = c_next
        counts[j] = count
        status[j] = code
