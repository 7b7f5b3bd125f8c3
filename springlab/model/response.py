"""Frequency response and the stroboscopic (Poincaré) section of a driven oscillator."""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from . import kernels, period_kernels
from .analysis import steady_state_amplitude
from .oscillator import MAX_MAGNITUDE, MIN_MAGNITUDE, Oscillator, check_finite
from .schemes import get_scheme
from .simulate import MAX_SAMPLES, simulate
from .work import SLICE_STEPS, check_work, checkpoint

__all__ = ["FrequencyResponse", "frequency_response", "lowest_simulated_omega", "measured_phases", "poincare_section",
           "MAX_SWEEP_POINTS"]

#: Most driving frequencies one sweep may visit.
MAX_SWEEP_POINTS = 5000
#: Most steps per driving period a simulated sweep takes (slow driving of a stiff spring needs many).
MAX_STEPS_PER_PERIOD = 100_000
#: Decay times 2m/b a simulated sweep lets settle at each frequency, beside ``transient_periods``: the free
#: motion left from the previous frequency shrinks by e^(−SETTLE_DECAYS) = 6e-6 over them.
SETTLE_DECAYS = 12
#: Most driving periods one frequency may settle for, whatever the decay time (it bounds the work).
MAX_TRANSIENT_PERIODS = 100_000


@dataclass(frozen=True, eq=False)
class FrequencyResponse:
    """Steady-state amplitude of x at each driving frequency of a sweep.

    ``valid`` is False where the motion diverged; ``amplitude`` is NaN there,
    so check ``valid`` before using it. ``method`` says how it was found.
    ``final`` is the state (x, v) after the last frequency swept, to continue
    a sweep in chunks; ``None`` for the closed form.

    ``phase`` [rad] is how far x lags behind the driving force at each
    frequency: the angle by which the fundamental (the component at ω) of
    x(t) trails that of F(t), from 0 (in step) through π/2 (a linear
    oscillator at resonance) to π (in opposition), wrapped into [−π/2, 3π/2).
    The closed form always fills it (``steady_state_phase`` for A ≥ 0); a
    simulated sweep fills it when asked (``with_phase=True``), NaN where the
    motion diverged or the force has no component at ω; otherwise ``None``.
    """

    omegas: np.ndarray
    amplitude: np.ndarray
    valid: np.ndarray
    sweep: str
    method: str
    final: tuple[float, float] | None = None
    phase: np.ndarray | None = None


def lowest_simulated_omega(osc: Oscillator, steps_per_period: int = 64) -> float:
    """The lowest driving frequency [rad/s] a simulated sweep of ``osc`` takes at ``steps_per_period``.

    Whole steps per period keep the phase continuous; at low ω the step must still resolve the spring's
    own period 2π·√(m/|k|), so slow driving gets more steps per period, up to ``MAX_STEPS_PER_PERIOD``.
    """
    stiffness = math.sqrt(abs(osc.k) / osc.m) if osc.k else 0.0
    return max(MIN_MAGNITUDE, steps_per_period * stiffness / MAX_STEPS_PER_PERIOD)


def _check_simulated_omegas(osc: Oscillator, values: np.ndarray, steps_per_period: int) -> np.ndarray:
    """The steps per driving period at each frequency, or ``ValueError`` naming the frequencies allowed."""
    stiffness = math.sqrt(abs(osc.k) / osc.m) if osc.k else 0.0
    low = lowest_simulated_omega(osc, steps_per_period)
    outside = values[(values < low) | (values > MAX_MAGNITUDE)]
    if outside.size:
        why = (f" (below that a driving period would need more than {MAX_STEPS_PER_PERIOD:,} steps to give the "
               f"spring's own period, ω₀ = {stiffness:.6g} rad/s, {steps_per_period} steps)"
               if low > MIN_MAGNITUDE else "")
        raise ValueError(f"omegas of a simulated sweep must be from {low:.6g} to {MAX_MAGNITUDE:,.0f} rad/s{why}; "
                         f"got {float(outside[0])!r}")
    steps = np.ceil(np.maximum(steps_per_period, steps_per_period * stiffness / values))
    return np.minimum(steps, MAX_STEPS_PER_PERIOD).astype(np.int64)


def _settle_periods(osc: Oscillator, omegas: np.ndarray, transient_periods: int) -> np.ndarray:
    """Driving periods to settle at each frequency: ``transient_periods``, and ``SETTLE_DECAYS`` decay times
    2m/b when b > 0, at most ``MAX_TRANSIENT_PERIODS``."""
    periods = np.full(omegas.size, transient_periods, dtype=np.int64)
    if osc.b > 0:
        decay = SETTLE_DECAYS * 2.0 * osc.m / osc.b
        periods = np.maximum(periods, np.ceil(decay * omegas / (2.0 * math.pi)).astype(np.int64))
    return np.minimum(periods, max(MAX_TRANSIENT_PERIODS, transient_periods))


def _check_omegas(omegas: Sequence[float] | np.ndarray) -> np.ndarray:
    values = np.atleast_1d(np.asarray(omegas, dtype=float))
    if values.ndim != 1 or values.size == 0 or values.size > MAX_SWEEP_POINTS:
        raise ValueError(
            f"omegas must be a 1-D sequence of 1 to {MAX_SWEEP_POINTS} frequencies; got shape {values.shape}"
        )
    if not (np.isfinite(values).all() and (values > 0).all()):
        raise ValueError("omegas must be finite driving frequencies greater than 0 rad/s")
    return values


def frequency_response(
    osc: Oscillator,
    omegas: Sequence[float] | np.ndarray,
    sweep: str = "up",
    *,
    method: str = "auto",
    x0: float = 0.0,
    v0: float = 0.0,
    steps_per_period: int = 64,
    transient_periods: int = 60,
    measure_periods: int = 10,
    scheme: str = "rk4",
    return_final: bool = False,
    with_phase: bool = False,
) -> FrequencyResponse:
    """Steady-state amplitude of x at each driving frequency in ``omegas``.

    ``method="auto"`` uses the closed form for linear laws with sinusoidal
    driving and simulates otherwise; ``"simulate"`` always simulates: for each
    frequency, the motion settles for ``transient_periods`` driving periods
    or ``SETTLE_DECAYS`` (12) decay times 2m/b when b > 0, whichever is
    longer (at most ``MAX_TRANSIENT_PERIODS`` periods), and the half
    peak-to-peak of x over ``measure_periods`` more is the amplitude: for a
    linear law within the sampling's 1 − cos(π/steps) (1.2e-3 at 64 steps) of
    ``steady_state_amplitude``, and the phase within 1e-4 rad of
    ``steady_state_phase``, in either sweep direction. The omegas of a
    simulated sweep must lie from ``steps_per_period``·ω₀/100000 (slow driving
    gets more steps per period, to resolve the spring's own ω₀ = √(|k|/m)) to
    1e6 rad/s; the closed form takes any ω > 0. Each
    frequency starts from the previous one's final state, taken in the sweep
    direction ("up": increasing ω, "down": decreasing), so the two sweeps of a
    nonlinear spring show its jump and hysteresis, starting from (x0, v0).
    Results are returned in the order of ``omegas``. (``return_final`` is
    accepted for clarity; ``final`` is always filled when simulating.)

    ``with_phase=True`` also measures the phase lag of a simulated sweep:
    from each frequency's final state, ``measure_periods`` more periods are
    run with the same steps and scheme, and the lag is read off the
    fundamental Fourier components of x(t) and F(t) over them (the sweep
    itself, its amplitudes and ``final``, are the same with or without it).
    It costs about ``measure_periods``/(settling + ``measure_periods``) more
    work plus a short run per frequency.
    """
    if not isinstance(osc, Oscillator):
        raise ValueError(f"osc must be an Oscillator; got {type(osc).__name__}")
    values = _check_omegas(omegas)
    if sweep not in ("up", "down"):
        raise ValueError(f"sweep must be 'up' or 'down'; got {sweep!r}")
    if method not in ("auto", "simulate", "analytic"):
        raise ValueError(f"method must be 'auto', 'simulate' or 'analytic'; got {method!r}")
    analytic_ok = osc.has_default_laws
    if method == "analytic" and not analytic_ok:
        raise ValueError("method='analytic' needs the linear laws k*x, b*v and A*sin(omega*t)")
    if not isinstance(with_phase, bool):
        raise ValueError(f"with_phase must be True or False; got {with_phase!r}")
    if method == "analytic" or (method == "auto" and analytic_ok):
        amplitude = steady_state_amplitude(osc, values)
        # steady_state_phase's atan2, at every frequency at once; the lag behind F(t) whatever the sign of A.
        with np.errstate(over="ignore", invalid="ignore"):
            lag = np.arctan2(osc.b * values, osc.k - osc.m * values * values)
        phase = np.where(np.isfinite(lag), (lag + 0.5 * math.pi) % (2.0 * math.pi) - 0.5 * math.pi, math.pi)
        return FrequencyResponse(values, amplitude, np.isfinite(amplitude), sweep, "analytic", phase=phase)
    for name, value, low in (("steps_per_period", steps_per_period, 8), ("transient_periods", transient_periods, 0),
                             ("measure_periods", measure_periods, 1)):
        if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or not low <= value <= 100_000:
            raise ValueError(f"{name} must be an integer from {low} to 100000; got {value!r}")
    x0 = check_finite("x0", x0)
    v0 = check_finite("v0", v0)
    steps = _check_simulated_omegas(osc, values, int(steps_per_period))
    order = np.argsort(values, kind="stable")
    if sweep == "down":
        order = order[::-1]
    swept = np.ascontiguousarray(values[order])
    steps = np.ascontiguousarray(steps[order])
    settle = _settle_periods(osc, swept, int(transient_periods))
    amplitude = np.empty_like(swept)
    finals = np.empty((swept.size, 2))
    phase_periods = measure_periods if with_phase else 0
    check_work("frequencies × (transient_periods + measure_periods) × steps per period",
               float(np.sum(steps * (settle + measure_periods + phase_periods), dtype=float)),
               "use fewer frequencies, periods or steps_per_period")
    run_sweep(osc, get_scheme(scheme).index, "omega", swept, steps, settle, int(measure_periods), (x0, v0),
              amplitude, finals)
    result = np.empty_like(amplitude)
    result[order] = amplitude
    final = (float(finals[-1, 0]), float(finals[-1, 1]))
    phase = None
    if with_phase:
        phase = np.empty_like(amplitude)
        starts = np.where(np.isfinite(amplitude)[:, None], finals, np.nan)  # a diverged ω restarts from rest
        phase[order] = measured_phases(osc, swept, steps, starts, int(measure_periods), scheme)
    return FrequencyResponse(values, result, np.isfinite(result), sweep, "simulate", final, phase)


def measured_phases(osc: Oscillator, omegas: np.ndarray, steps: np.ndarray, starts: np.ndarray, periods: int,
                    scheme: str) -> np.ndarray:
    """The lag [rad] of x behind F at each of ``omegas``, over ``periods`` periods from ``starts[j]`` at t = 0.

    Each start is a state at a whole number of driving periods (as the sweep
    kernel leaves it), so the run from t = 0 continues the steady state.
    Over whole periods of ``steps[j]`` equal steps, the sums Σ x·e^(−iωt)
    and Σ F·e^(−iωt) are the fundamentals exactly (for any harmonic content
    below the Nyquist frequency); the lag is the angle between them, wrapped
    into [−π/2, 3π/2). NaN for a non-finite start, a run that diverges, or a
    force without a component at ω.
    """
    lags = np.full(len(omegas), np.nan)
    for j, omega in enumerate(omegas):
        x0, v0 = float(starts[j, 0]), float(starts[j, 1])
        if not (math.isfinite(x0) and math.isfinite(v0)):
            continue
        checkpoint()
        driven = dataclasses.replace(osc, omega=float(omega))
        dt = 2.0 * math.pi / float(omega) / int(steps[j])
        run = simulate(driven, x0, v0, dt * int(steps[j]) * periods, dt, scheme)
        if not run.ok:
            continue
        t = run.t[:-1]  # whole periods: the last sample is the first one's phase again
        basis = np.exp(-1j * float(omega) * t)
        with np.errstate(all="ignore"):
            force = np.asarray(driven.driving_force(t), dtype=float) * np.ones_like(t)
        x1, f1 = complex(run.x[:-1] @ basis), complex(force @ basis)
        scale = float(np.max(np.abs(force))) * len(t) if len(t) else 0.0
        if not (math.isfinite(f1.real) and math.isfinite(f1.imag)) or abs(f1) <= 1e-9 * scale or x1 == 0:
            continue
        lag = math.atan2(f1.imag, f1.real) - math.atan2(x1.imag, x1.real)
        lags[j] = (lag + 0.5 * math.pi) % (2.0 * math.pi) - 0.5 * math.pi
    return lags


def run_sweep(osc: Oscillator, scheme_index: int, parameter: str, values: np.ndarray, steps: np.ndarray,
              transient_periods: int | np.ndarray, measure_periods: int, start: tuple[float, float],
              amplitudes: np.ndarray, finals: np.ndarray) -> None:
    """The sweep kernel over ``values`` of one parameter or constant, in slices (Ctrl-C and Cancel in between).

    ``transient_periods`` is one count for every value or one per value; each run of values with the same
    count is one kernel sweep, continuing from the state the previous run left.
    """
    program = osc.program
    settle = np.broadcast_to(np.asarray(transient_periods, dtype=np.int64), values.shape)
    total = float(np.sum(steps * (settle + measure_periods), dtype=float))
    done = 0.0
    state = np.array([start[0], start[1], np.inf, -np.inf])
    edges = np.flatnonzero(np.diff(settle)) + 1
    for first, last in zip(np.concatenate([[0], edges]), np.concatenate([edges, [values.size]]), strict=True):
        position = np.zeros(2, dtype=np.int64)
        state[2:] = (np.inf, -np.inf)
        part = slice(int(first), int(last))
        values_part, steps_part = np.ascontiguousarray(values[part]), np.ascontiguousarray(steps[part])
        amplitudes_part, finals_part = np.empty(last - first), np.empty((last - first, 2))
        while not period_kernels.sweep(scheme_index, program.kernel_data, program.slots[parameter],
                                values_part, steps_part, int(settle[first]), measure_periods, position,
                                state, SLICE_STEPS, amplitudes_part, finals_part):
            done += SLICE_STEPS
            checkpoint(done / total)
        amplitudes[part] = amplitudes_part
        finals[part] = finals_part
        state[:2] = finals_part[-1]
        done = float(np.sum(steps[:last] * (settle[:last] + measure_periods), dtype=float))
        checkpoint(done / total)


def poincare_section(
    osc: Oscillator,
    x0: Sequence[float] | np.ndarray,
    v0: Sequence[float] | np.ndarray,
    *,
    periods: int = 300,
    transient: int = 50,
    steps_per_period: int = 128,
    scheme: str = "rk4",
) -> list[tuple[np.ndarray, np.ndarray]]:
    """Stroboscopic samples (x, v) at t = j·2π/ω for each start (x0[j], v0[j]), after ``transient`` periods.

    The driving period is 2π/ω, so the driving must be periodic with that
    frequency (ω > 0). A start that diverges gives only its finite samples.
    """
    if not isinstance(osc, Oscillator):
        raise ValueError(f"osc must be an Oscillator; got {type(osc).__name__}")
    if not (osc.omega > 0):
        raise ValueError(f"the Poincaré section needs a driving frequency omega > 0; got {osc.omega!r}")
    for name, value, low, high in (("periods", periods, 1, 20_000), ("transient", transient, 0, 20_000),
                                   ("steps_per_period", steps_per_period, 8, 4096)):
        if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or not low <= value <= high:
            raise ValueError(f"{name} must be an integer from {low} to {high}; got {value!r}")
    period = 2.0 * math.pi / osc.omega
    x0s = np.atleast_1d(np.asarray(x0, dtype=float))
    v0s = np.atleast_1d(np.asarray(v0, dtype=float))
    # Samples at t = transient·T, ..., (transient + periods)·T: records end at (r + 1)·T.
    skip, records = (transient - 1, periods + 1) if transient else (0, periods)
    x_out, v_out, _ = stroboscope(osc, x0s, v0s, period / steps_per_period, steps_per_period, skip, records,
                                  scheme)
    if not transient:
        x_out = np.column_stack([x0s, x_out])
        v_out = np.column_stack([v0s, v_out])
    sections = []
    for xs, vs in zip(x_out, v_out, strict=True):
        reached = np.isfinite(xs)
        sections.append((xs[reached], vs[reached]))
    return sections


def stroboscope(osc: Oscillator, x0: Sequence[float] | np.ndarray, v0: Sequence[float] | np.ndarray, dt: float,
                every: int, skip: int, records: int, scheme: str = "rk4", *,
                t0: float = 0.0) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The state of each start every ``every`` steps of ``dt``, after ``skip`` such records: the strobe kernel.

    Returns ``(x, v, diverged)``: arrays of shape (starts, records), NaN
    where a start diverged before that record, and a flag per start. Runs in
    slices (Ctrl-C and Cancel in between). Shared by the Poincaré section,
    the orbit diagram and the basins.
    """
    x0s = np.array(np.atleast_1d(np.asarray(x0, dtype=float)))
    v0s = np.array(np.atleast_1d(np.asarray(v0, dtype=float)))
    if x0s.ndim != 1 or x0s.shape != v0s.shape:
        raise ValueError(f"x0 and v0 must be equal-length 1-D sequences; got shapes {x0s.shape} and {v0s.shape}")
    if not (np.isfinite(x0s).all() and np.isfinite(v0s).all()):
        raise ValueError("x0 and v0 must hold finite real numbers")
    count = x0s.size
    check_work("starts × (skip + records) × steps per record", float(count) * (skip + records) * every,
               "use fewer starts, records or steps")
    if count * records > MAX_SAMPLES:
        raise ValueError(f"at most {MAX_SAMPLES:,} records may be kept; {count} starts × {records} records is too many")
    program = osc.program
    law = program.kernel_data
    index = get_scheme(scheme).index
    x_out = np.full((count, records), np.nan)
    v_out = np.full((count, records), np.nan)
    status = np.full(count, kernels.STATUS_RUNNING, dtype=np.int64)
    per_slice = max(1, SLICE_STEPS // max(1, count * every))
    total = skip + records
    for start in range(0, total, per_slice):
        period_kernels.strobe(index, law, x0s, v0s, status, t0, dt, every, start, min(total, start + per_slice),
                                 skip, x_out, v_out)
        checkpoint(min(total, start + per_slice) / total)
    return x_out, v_out, status == kernels.STATUS_DIVERGED
