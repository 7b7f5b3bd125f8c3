"""Frequency response and the stroboscopic (Poincaré) section of a driven oscillator."""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from . import kernels
from .analysis import steady_state_amplitude
from .jit import compiled
from .oscillator import Oscillator, check_finite
from .schemes import get_scheme
from .simulate import MAX_SAMPLES
from .work import SLICE_STEPS, check_work, checkpoint

__all__ = ["FrequencyResponse", "frequency_response", "poincare_section", "MAX_SWEEP_POINTS"]

#: Most driving frequencies one sweep may visit.
MAX_SWEEP_POINTS = 5000


@dataclass(frozen=True, eq=False)
class FrequencyResponse:
    """Steady-state amplitude of x at each driving frequency of a sweep.

    ``valid`` is False where the motion diverged; ``amplitude`` is NaN there,
    so check ``valid`` before using it. ``method`` says how it was found.
    ``final`` is the state (x, v) after the last frequency swept, to continue
    a sweep in chunks; ``None`` for the closed form.
    """

    omegas: np.ndarray
    amplitude: np.ndarray
    valid: np.ndarray
    sweep: str
    method: str
    final: tuple[float, float] | None = None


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
) -> FrequencyResponse:
    """Steady-state amplitude of x at each driving frequency in ``omegas``.

    ``method="auto"`` uses the closed form for linear laws with sinusoidal
    driving and simulates otherwise; ``"simulate"`` always simulates: for each
    frequency, ``transient_periods`` driving periods settle and the half
    peak-to-peak of x over ``measure_periods`` more is the amplitude. Each
    frequency starts from the previous one's final state, taken in the sweep
    direction ("up": increasing ω, "down": decreasing), so the two sweeps of a
    nonlinear spring show its jump and hysteresis, starting from (x0, v0).
    Results are returned in the order of ``omegas``. (``return_final`` is
    accepted for clarity; ``final`` is always filled when simulating.)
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
    if method == "analytic" or (method == "auto" and analytic_ok):
        amplitude = steady_state_amplitude(osc, values)
        return FrequencyResponse(values, amplitude, np.isfinite(amplitude), sweep, "analytic")
    for name, value, low in (("steps_per_period", steps_per_period, 8), ("transient_periods", transient_periods, 0),
                             ("measure_periods", measure_periods, 1)):
        if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or not low <= value <= 100_000:
            raise ValueError(f"{name} must be an integer from {low} to 100000; got {value!r}")
    x0 = check_finite("x0", x0)
    v0 = check_finite("v0", v0)
    order = np.argsort(values, kind="stable")
    if sweep == "down":
        order = order[::-1]
    swept = np.ascontiguousarray(values[order])
    amplitude = np.empty_like(swept)
    finals = np.empty((swept.size, 2))
    # Whole steps per driving period keep the phase continuous; at low ω the step must
    # still resolve the spring's own period, so slow driving gets more steps per period.
    stiffness = math.sqrt(abs(osc.k) / osc.m) if osc.k else 0.0
    steps = np.maximum(steps_per_period, np.ceil(steps_per_period * stiffness / swept)).astype(np.int64)
    steps = np.minimum(steps, 100_000)
    check_work("frequencies × (transient_periods + measure_periods) × steps per period",
               float(np.sum(steps, dtype=float)) * (transient_periods + measure_periods),
               "use fewer frequencies, periods or steps_per_period")
    run_sweep(osc, get_scheme(scheme).index, "omega", swept, steps, int(transient_periods), int(measure_periods),
              (x0, v0), amplitude, finals)
    result = np.empty_like(amplitude)
    result[order] = amplitude
    final = (float(finals[-1, 0]), float(finals[-1, 1]))
    return FrequencyResponse(values, result, np.isfinite(result), sweep, "simulate", final)


def run_sweep(osc: Oscillator, scheme_index: int, parameter: str, values: np.ndarray, steps: np.ndarray,
              transient_periods: int, measure_periods: int, start: tuple[float, float], amplitudes: np.ndarray,
              finals: np.ndarray) -> None:
    """The sweep kernel over ``values`` of one parameter or constant, in slices (Ctrl-C and Cancel in between)."""
    program = osc.program
    position = np.zeros(2, dtype=np.int64)
    state = np.array([start[0], start[1], np.inf, -np.inf])
    total = float(np.sum(steps, dtype=float)) * (transient_periods + measure_periods)
    done = 0.0
    while not compiled(kernels).sweep(scheme_index, program.kernel_data, program.slots[parameter], values, steps,
                            transient_periods, measure_periods, position, state, SLICE_STEPS, amplitudes, finals):
        done += SLICE_STEPS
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
        compiled(kernels).strobe(index, law, x0s, v0s, status, t0, dt, every, start, min(total, start + per_slice),
                                 skip, x_out, v_out)
        checkpoint(min(total, start + per_slice) / total)
    return x_out, v_out, status == kernels.STATUS_DIVERGED
