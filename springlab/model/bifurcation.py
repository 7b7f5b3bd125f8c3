"""The orbit (bifurcation) diagram: Poincaré points after the transient at each value of one parameter.

At the same step it takes the very samples of
:func:`~springlab.model.response.poincare_section`, through the strobe
kernel; with ``restart=True`` the values run on worker threads.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

from . import kernels, worker_threads
from .chaos_checks import check_int, check_oscillator, check_wrap
from .checks import check_finite
from .oscillator import Oscillator
from .registers import INV_M
from .schemes import get_scheme
from .simulate import MAX_SAMPLES
from .strobe import periods_of, strobe_slices, wrapped
from .work import check_work

__all__ = ["OrbitDiagram", "orbit_diagram", "MAX_ORBIT_VALUES"]

#: Most parameter values one orbit diagram may visit.
MAX_ORBIT_VALUES = 5000


@dataclass(frozen=True, eq=False)
class OrbitDiagram:
    """Poincaré points after the transient at each value of one parameter: the bifurcation diagram.

    ``points[j]`` has shape (periods, 2): (x, v) at the ends of the driving
    periods transient + 1, ..., transient + periods at ``values[j]``, NaN
    from where the motion diverged. Plot ``points[j, :, 0]`` against
    ``values[j]``.
    """

    parameter: str
    values: np.ndarray
    points: np.ndarray
    transient: int
    periods: int
    steps_per_period: int
    restart: bool
    wrap: float | None = None

    def period(self, tol: float = 1e-6, max_period: int = 32) -> np.ndarray:
        """The period of the motion at each value, in driving periods: the smallest p <= ``max_period``
        with which the points repeat within ``tol``; 0 for none (chaos, a longer period, divergence)."""
        tol = check_finite("tol", tol, positive=True)
        max_period = check_int("max_period", max_period, 1, max(1, self.periods - 1))
        return periods_of(self.points[:, :, 0], self.points[:, :, 1], tol, max_period, self.wrap)


def _check_values(osc: Oscillator, parameter: object, values: object) -> tuple[int, np.ndarray]:
    slots = osc.program.slots
    if not isinstance(parameter, str) or parameter not in slots:
        names = ", ".join(repr(name) for name in slots)
        raise ValueError(f"parameter must be one of {names}; got {parameter!r}")
    try:
        array = np.atleast_1d(np.asarray(values, dtype=float))
    except (TypeError, ValueError):
        raise ValueError(f"values must be a 1-D sequence of real numbers; got {values!r}") from None
    if array.ndim != 1 or not 1 <= array.size <= MAX_ORBIT_VALUES:
        raise ValueError(f"values must be a 1-D sequence of 1 to {MAX_ORBIT_VALUES} numbers; got shape {array.shape}")
    if not np.isfinite(array).all():
        raise ValueError("values must hold finite real numbers")
    if parameter in ("m", "omega") and not (array > 0).all():
        raise ValueError(f"values of {parameter} must all be greater than 0")
    if parameter != "omega" and not osc.omega > 0:
        raise ValueError(f"omega must be > 0: the orbit diagram samples at whole driving periods 2π/ω; "
                         f"got omega={osc.omega!r}")
    return slots[parameter], np.ascontiguousarray(array)


def orbit_diagram(
    osc: Oscillator,
    parameter: str,
    values: Sequence[float] | np.ndarray,
    *,
    x0: float = 0.0,
    v0: float = 0.0,
    transient: int = 200,
    periods: int = 100,
    steps_per_period: int = 128,
    restart: bool = False,
    wrap: float | None = None,
    scheme: str = "rk4",
) -> OrbitDiagram:
    """The Poincaré points at each value of ``parameter``, to see period doubling and chaos as it changes.

    ``parameter`` is "m", "k", "b", "A", "omega" or a named constant of the
    laws. For each value in turn, ``transient`` driving periods settle and
    the state at the end of each of ``periods`` more is kept. Each value
    continues from the state the previous one left (the driving phase is
    the same at whole periods), so the diagram follows one attractor as a
    slow change of the parameter would, hysteresis included; after a
    divergence, and for every value with ``restart=True``, the motion starts
    from (x0, v0) at t = 0, which is then :func:`poincare_section` at that
    value. A period has ``steps_per_period`` steps of 2π/(ω·steps): for low
    ω, raise it. ``wrap`` (e.g. 2π for a pendulum) reduces the x of the
    points to [-wrap/2, wrap/2). With ``restart=True`` the values run in
    parallel threads.
    """
    osc = check_oscillator(osc)
    slot, swept = _check_values(osc, parameter, values)
    transient = check_int("transient", transient, 0, 100_000)
    periods = check_int("periods", periods, 1, 100_000)
    steps_per_period = check_int("steps_per_period", steps_per_period, 8, 4096)
    x0 = check_finite("x0", x0)
    v0 = check_finite("v0", v0)
    if not isinstance(restart, bool):
        raise ValueError(f"restart must be True or False; got {restart!r}")
    wrap = check_wrap(wrap)
    index = get_scheme(scheme).index
    check_work("values × (transient + periods) × steps_per_period",
               float(swept.size) * (transient + periods) * steps_per_period,
               "use fewer values, periods or steps_per_period")
    if swept.size * periods > MAX_SAMPLES:
        raise ValueError(f"values × periods must be at most {MAX_SAMPLES:,} points; got {swept.size} × {periods}")
    program = osc.program  # its native code stays valid while this reference lives
    mass, omega = program.slots["m"], program.slots["omega"]
    points = np.full((swept.size, periods, 2), np.nan)

    def run(first: int, last: int, tick: Callable[[float], None]) -> None:
        registers = program.registers.copy()
        law = (registers, *program.kernel_data[1:])
        x = np.array([x0])
        v = np.array([v0])
        out_x = np.empty((1, periods))
        out_v = np.empty((1, periods))
        for j in range(first, last):
            registers[slot] = swept[j]
            if slot == mass:
                registers[INV_M] = 1.0 / swept[j]
            status = np.full(1, kernels.STATUS_RUNNING, dtype=np.int64)
            if restart or not (np.isfinite(x[0]) and np.isfinite(v[0])):
                x[0], v[0] = x0, v0
            out_x.fill(np.nan)
            out_v.fill(np.nan)
            dt = 2.0 * math.pi / registers[omega] / steps_per_period  # as poincare_section's
            strobe_slices(law, index, x, v, status, dt, steps_per_period, 0, transient + periods, transient, out_x,
                           out_v, tick)
            points[j, :, 0] = wrapped(out_x[0], wrap)
            points[j, :, 1] = out_v[0]
            if status[0] == kernels.STATUS_DIVERGED:
                x[0] = np.nan

    if restart:
        bounds = np.linspace(0, swept.size, min(swept.size, 4 * worker_threads.WORKERS) + 1).astype(int)
        jobs = [lambda tick, a=a, b=b: run(a, b, tick) for a, b in itertools.pairwise(bounds)]
    else:
        jobs = [lambda tick: run(0, swept.size, tick)]
    worker_threads.run_jobs(jobs, float(swept.size) * (transient + periods) * steps_per_period)
    return OrbitDiagram(parameter, swept, points, transient, periods, steps_per_period, restart, wrap)
