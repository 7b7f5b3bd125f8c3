"""The compiled kernels: force laws, the scheme steps and the integration loops.

This file is also the template for formula laws: ``compiled_laws`` copies it
with the block between the ``laws:`` markers replaced by code rendered from a
validated formula, so every law runs through the very same schemes and loops.
Keep it free of relative imports for that reason.

The loop steps a batch of initial conditions with the chosen scheme and stops
each trajectory on its own when it diverges or leaves a bounding box. The
loop carries sin(ω·t) and cos(ω·t) as a rotating phasor (re-anchored with
exact sin/cos every ``ANCHOR`` steps), so no trigonometry runs in the inner
loop: the driving law receives them, and a formula's sin(omega*t) and
cos(omega*t) become those values. Compiled by numba once, cached on disk.
"""

from math import cos, pi, sin

import numpy as np
from numba import njit

#: |x| or |v| beyond this, or a non-finite value, ends a run as diverged.
DIVERGENCE_BOUND = 1e100
#: Steps between exact re-evaluations of the driving phasor.
ANCHOR = 64

STATUS_COMPLETE = 0
STATUS_DIVERGED = 1
STATUS_ESCAPED = 2

# p is Oscillator.kernel_parameters: (m, k, b, A, omega, 1/m).
# --- laws: begin ---
@njit(cache=True, inline="always", error_model="numpy")
def acceleration(x, v, f, p):
    """a = (1/m)·(F − k·x − b·v), the lesson's arithmetic."""
    return p[5] * (f - p[1] * x - p[2] * v)


@njit(cache=True, inline="always", error_model="numpy")
def forcing(t, s, c, p):
    """F(t) = A·sin(ω·t); ``s`` and ``c`` are sin(ω·t) and cos(ω·t), supplied by the loop."""
    return p[3] * s


# --- laws: end ---


@njit(cache=True, inline="always", error_model="numpy")
def forcing_samples(index, t, dt, s, c, s1, c1, sin_half, cos_half, p):
    """F at the start, middle and end of a step, evaluated only where scheme ``index`` uses them.

    (s, c) and (s1, c1) are sin and cos of ω·t at the start and end of the step.
    """
    f0 = forcing(t, s, c, p)
    if index < 2:
        return f0, f0, f0
    fh = forcing(t + 0.5 * dt, s * cos_half + c * sin_half, c * cos_half - s * sin_half, p)
    if index == 2:
        return f0, fh, f0
    return f0, fh, forcing(t + dt, s1, c1, p)


@njit(cache=True, inline="always", error_model="numpy")
def euler_step(x, v, dt, f0, fh, f1, p):
    """Explicit Euler: both updates use the derivatives at the start."""
    a = acceleration(x, v, f0, p)
    return x + v * dt, v + a * dt


@njit(cache=True, inline="always", error_model="numpy")
def euler_cromer_step(x, v, dt, f0, fh, f1, p):
    """The lesson's ``euler_cromer``: an Euler step to a mid state, then the
    velocity is updated with the acceleration of that mid state at t_n."""
    a = acceleration(x, v, f0, p)
    x_mid = x + v * dt
    v_mid = v + a * dt
    a_mid = acceleration(x_mid, v_mid, f0, p)
    return x_mid, v + a_mid * dt


@njit(cache=True, inline="always", error_model="numpy")
def rk2_step(x, v, dt, f0, fh, f1, p):
    """Explicit midpoint rule (second-order Runge-Kutta)."""
    a1 = acceleration(x, v, f0, p)
    x_mid = x + 0.5 * dt * v
    v_mid = v + 0.5 * dt * a1
    a2 = acceleration(x_mid, v_mid, fh, p)
    return x + dt * v_mid, v + dt * a2


@njit(cache=True, inline="always", error_model="numpy")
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


@njit(cache=True, inline="always", error_model="numpy")
def step(index, x, v, dt, f0, fh, f1, p):
    """Dispatch to the step of scheme number ``index`` (see ``schemes.SCHEMES``)."""
    if index == 0:
        return euler_step(x, v, dt, f0, fh, f1, p)
    if index == 1:
        return euler_cromer_step(x, v, dt, f0, fh, f1, p)
    if index == 2:
        return rk2_step(x, v, dt, f0, fh, f1, p)
    return rk4_step(x, v, dt, f0, fh, f1, p)


@njit(cache=True, nogil=True, error_model="numpy")
def integrate(index, p, x0s, v0s, t0, dt, n, box, ts, xs, vs, counts, status):
    """Step every (x0s[j], v0s[j]) ``n`` times from ``t0`` into rows of ``xs``/``vs``.

    ``ts`` receives the sample times t0 + i·dt (filled here, where it is free).
    ``box`` is (x_min, x_max, v_min, v_max): the first sample outside it is
    kept and the run stops as escaped. ``counts[j]`` receives the number of
    valid samples and ``status[j]`` one of the ``STATUS_*`` codes. A negative
    ``dt`` integrates backward in time.
    """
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
            f0, fh, f1 = forcing_samples(index, t0 + i * dt, dt, s, c, s_next, c_next, sin_half, cos_half, p)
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


@njit(cache=True, nogil=True, error_model="numpy")
def sweep(index, p, omegas, x0, v0, steps, transient_periods, measure_periods, amplitudes, finals):
    """Steady-state amplitude at each driving frequency, continuing state from one to the next.

    For each ω (``steps[j]`` steps per driving period): ``transient_periods`` periods are stepped, then
    (max x − min x)/2 over ``measure_periods`` more. Whole periods keep the
    driving phase continuous between frequencies. A non-finite state gives
    NaN there and restarts the next frequency from rest. ``finals[j]`` is the
    state after frequency j.
    """
    x = x0
    v = v0
    for j in range(omegas.shape[0]):
        w = omegas[j]
        q = (p[0], p[1], p[2], p[3], w, p[5])
        steps_per_period = steps[j]
        dt = 2.0 * pi / w / steps_per_period
        sin_half, cos_half = sin(0.5 * w * dt), cos(0.5 * w * dt)
        x_max = -np.inf
        x_min = np.inf
        total = (transient_periods + measure_periods) * steps_per_period
        measure_from = transient_periods * steps_per_period
        ok = True
        for i in range(total):
            t = (i % steps_per_period) * dt
            t1 = t + dt
            f0, fh, f1 = forcing_samples(index, t, dt, sin(w * t), cos(w * t), sin(w * t1), cos(w * t1),
                                         sin_half, cos_half, q)
            x, v = step(index, x, v, dt, f0, fh, f1, q)
            if not (abs(x) <= DIVERGENCE_BOUND and abs(v) <= DIVERGENCE_BOUND):
                ok = False
                break
            if i >= measure_from:
                x_max = max(x_max, x)
                x_min = min(x_min, x)
        if ok:
            amplitudes[j] = 0.5 * (x_max - x_min)
        else:
            amplitudes[j] = np.nan
            x = 0.0
            v = 0.0
        finals[j, 0] = x
        finals[j, 1] = v
