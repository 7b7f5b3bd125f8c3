"""Run the oscillator in time: validated inputs in, a ``Solution`` out.

``simulate`` is the one-trajectory call of the lesson; ``simulate_many`` runs a
batch of initial conditions in one compiled loop (the phase-plane seeds) and
can stop each one at a bounding box. Every call runs the compiled kernels
(the first in a process loads them from numba's disk cache, or compiles
them once); the Python around them is kept to a few microseconds, since a
slider and a sweep call them thousands of times with short runs.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Sequence
from dataclasses import dataclass
from math import isfinite

import numpy as np

from . import kernels
from .oscillator import Oscillator, check_finite
from .run import step_count
from .schemes import SCHEMES, Scheme, get_scheme
from .trajectory_kernel import STATUS_CODES, integrate_one
from .work import SLICE_STEPS, checkpoint

__all__ = ["Solution", "simulate", "simulate_many", "MAX_STEPS", "MAX_SAMPLES"]

#: Most time steps one trajectory may take.
MAX_STEPS = 10_000_000
#: Most samples a batch may hold in all (trajectories × (steps + 1)).
MAX_SAMPLES = 20_000_000

COMPLETE = "complete"
DIVERGED = "diverged"
ESCAPED = "escaped"
_STATUS_NAMES = {
    kernels.STATUS_COMPLETE: COMPLETE,
    kernels.STATUS_DIVERGED: DIVERGED,
    kernels.STATUS_ESCAPED: ESCAPED,
}


@dataclass(frozen=True, eq=False, init=False)
class Solution:
    """A computed trajectory: samples t_i = t0 + i·dt with x and v at each.

    ``status`` is "complete", "diverged" (the state blew up; the arrays hold
    the finite part) or "escaped" (it left the bounding box). ``message``
    explains a status other than "complete" for a person; it is "" otherwise.
    """

    t: np.ndarray
    x: np.ndarray
    v: np.ndarray
    scheme: str
    status: str = COMPLETE
    message: str = ""

    def __init__(self, t: np.ndarray, x: np.ndarray, v: np.ndarray, scheme: str, status: str = COMPLETE,
                 message: str = "") -> None:
        # Straight into the instance's dict (a frozen dataclass's own __init__ calls object.__setattr__ six
        # times): every simulate builds one.
        fields = self.__dict__
        fields["t"], fields["x"], fields["v"] = t, x, v
        fields["scheme"], fields["status"], fields["message"] = scheme, status, message

    @property
    def ok(self) -> bool:
        """True when the run reached its end time."""
        return self.status == COMPLETE

    def __len__(self) -> int:
        return len(self.t)

    @functools.cached_property
    def extent(self) -> tuple[float, float, float, float]:
        """(x_min, x_max, v_min, v_max) over the finite samples, (0, 0, 0, 0) for none: computed once,
        for the several views that fit their ranges to one run."""
        bounds = []
        for values in (np.asarray(self.x, dtype=float), np.asarray(self.v, dtype=float)):
            low, high = (float(np.minimum.reduce(values)), float(np.maximum.reduce(values))) if len(values) \
                else (0.0, 0.0)
            if not (math.isfinite(low) and math.isfinite(high)):  # finite by contract; a hand-made one may not be
                finite = values[np.isfinite(values)]
                low, high = (float(np.min(finite)), float(np.max(finite))) if len(finite) else (0.0, 0.0)
            bounds += [low, high]
        return bounds[0], bounds[1], bounds[2], bounds[3]


def _step_count(t_end: object, dt: object) -> tuple[float, float, int]:
    t_end = check_finite("t_end", t_end, positive=True)
    dt = check_finite("dt", dt, positive=True)
    return t_end, dt, step_count(t_end, dt, MAX_STEPS)


def _check_box(box: Sequence[float] | None) -> np.ndarray:
    if box is None:
        return _NO_BOX
    try:
        values = np.asarray(box, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f"box must be (x_min, x_max, v_min, v_max) of real numbers; got {box!r}") from None
    if values.shape != (4,) or np.isnan(values).any() or values[0] >= values[1] or values[2] >= values[3]:
        raise ValueError(f"box must be (x_min, x_max, v_min, v_max) with min < max; got {box!r}")
    return values


def _as_floats(name: str, values: object) -> np.ndarray:
    try:
        floats = np.asarray(values, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a real number or a sequence of real numbers; got {values!r}") from None
    return floats.reshape(1) if floats.ndim == 0 else floats


#: Up to this many values, a check in Python beats numpy's per-call cost (the window's run is one).
_FEW = 32


def _all_finite(values: np.ndarray) -> bool:
    if values.size <= _FEW:
        return all(map(math.isfinite, values.tolist()))
    return bool(np.isfinite(values).all())


#: The schemes by name, as a plain dict: the look-up of every call.
_SCHEMES = dict(SCHEMES)

#: The box of a run without one (the kernels only read it).
_NO_BOX = np.array([-math.inf, math.inf, -math.inf, math.inf])


def _check_oscillator(osc: object) -> Oscillator:
    if not isinstance(osc, Oscillator):
        raise ValueError(f"osc must be an Oscillator; got {type(osc).__name__}")
    return osc


def _message(status: str, t_stop: float, scheme: Scheme, osc: Oscillator | None = None,
             last: tuple[float, float, float] | None = None, dt: float = 0.0) -> str:
    if status == DIVERGED:
        if osc is not None and last is not None:
            blame = _law_not_finite(osc, *last, dt)
            if blame:
                return blame
        hint = "use a smaller dt or a stable scheme" if scheme.name != "rk4" else "use a smaller dt"
        return f"diverged at t = {t_stop:.4g} s: {hint}"
    if status == ESCAPED:
        return f"left the bounding box at t = {t_stop:.4g} s"
    return ""


def _law_not_finite(osc: Oscillator, t: float, x: float, v: float, dt: float) -> str:
    """Words about the law when a run stopped because a law is not a number near its last state, else "".

    Tried at the last finite state and at the Euler guesses of a step ahead
    (where the scheme's stages evaluate the laws), so ``1/(x-x)`` or
    ``log(x)`` past x = 0 is named as the law's fault, not the time step's.
    """
    with np.errstate(all="ignore"):
        return _first_law_not_finite(osc, t, x, v, dt)


#: Below this |x| and |v|, an infinite law value is the law's pole, not an overflow of a diverging motion.
MODERATE_STATE = 1e6


def _first_law_not_finite(osc: Oscillator, t: float, x: float, v: float, dt: float) -> str:
    a = float(osc.rhs(np.array([x, v]), t)[1])
    for fraction in (0.0, 0.5, 1.0):
        xi, vi, ti = x + fraction * dt * v, v + fraction * dt * a if math.isfinite(a) else v, t + fraction * dt
        for law, value, where in (("spring", osc.spring_force(xi), f"x = {xi:.4g}"),
                                  ("damping", osc.damping_force(vi, xi), f"v = {vi:.4g}, x = {xi:.4g}"),
                                  ("forcing", osc.driving_force(ti), f"t = {ti:.4g} s")):
            value = float(value)
            # A NaN is the law's own (log of a negative, 0/0); an infinity counts only at a moderate state,
            # where it is a pole of the law (1/(x-1)) rather than the overflow of a motion that blew up.
            moderate = max(abs(xi), abs(vi)) < MODERATE_STATE
            if math.isnan(value) or (math.isinf(value) and moderate):
                what = "not a number" if math.isnan(value) else "infinite"
                name = {"spring": "spring law k(x)", "damping": "damping law b(v)", "forcing": "driving law F(t)"}
                return f"stopped at t = {t:.4g} s: the {name[law]} is {what} at {where}"
    return ""


def simulate_many(
    osc: Oscillator,
    x0: Sequence[float] | np.ndarray,
    v0: Sequence[float] | np.ndarray,
    t_end: float,
    dt: float,
    scheme: str | Scheme = "rk4",
    *,
    t0: float = 0.0,
    backward: bool = False,
    box: Sequence[float] | None = None,
) -> list[Solution]:
    """Integrate several initial conditions (x0[j], v0[j]) in one compiled batch.

    Same rules as :func:`simulate`; ``backward=True`` steps from ``t0`` toward
    ``t0 - t_end``; ``box = (x_min, x_max, v_min, v_max)`` stops a trajectory
    when it leaves that region (status "escaped"). Each ``Solution`` holds
    views into one shared array, trimmed to its valid samples.
    """
    osc = _check_oscillator(osc)
    scheme = get_scheme(scheme)
    t_end, dt, n = _step_count(t_end, dt)
    t0 = check_finite("t0", t0)
    box_values = _check_box(box)
    x0s = _as_floats("x0", x0)
    v0s = _as_floats("v0", v0)
    if x0s.ndim != 1 or x0s.shape != v0s.shape:
        raise ValueError(f"x0 and v0 must be equal-length 1-D sequences; got shapes {x0s.shape} and {v0s.shape}")
    for name, values in (("x0", x0s), ("v0", v0s)):
        if not _all_finite(values):
            raise ValueError(f"{name} must hold finite real numbers; got {values[~np.isfinite(values)][0]!r}")
    count = len(x0s)
    if count == 0:  # no initial conditions: no trajectories
        return []
    if count * (n + 1) > MAX_SAMPLES:
        raise ValueError(
            f"a batch may hold at most {MAX_SAMPLES:,} samples; {count} trajectories × {n + 1:,} samples is too many"
        )
    signed_dt = -dt if backward else dt
    samples = np.empty((2 * count + 1, n + 1))  # x rows, v rows and t: one allocation
    xs, vs, t = samples[:count], samples[count:2 * count], samples[2 * count]
    counts = np.zeros(count, dtype=np.int64)
    codes = np.full(count, kernels.STATUS_RUNNING, dtype=np.int64)
    held, law = osc._layout.kernel_law()  # held: its native code runs in the kernel
    integrate = kernels.integrate
    per_slice = max(kernels.ANCHOR, SLICE_STEPS // count // kernels.ANCHOR * kernels.ANCHOR)
    start = 0
    while True:  # slices on multiples of ANCHOR: the same arithmetic as one call, and Ctrl-C in between
        stop = min(n, start + per_slice)
        integrate(scheme.index, law, x0s, v0s, t0, signed_dt, n, box_values, start, stop, t, xs, vs, counts, codes)
        if stop == n:
            break
        if not (codes == kernels.STATUS_RUNNING).any():
            t[stop + 1:] = t0 + np.arange(stop + 1, n + 1) * signed_dt
            break
        start = stop
        checkpoint(stop / n)
    solutions = []
    for j, (used, code) in enumerate(zip(counts.tolist(), codes.tolist(), strict=True)):
        status = _STATUS_NAMES[code]
        message = ""
        if status != COMPLETE:
            t_stop = float(t[min(used, n)]) if status == DIVERGED else float(t[used - 1])
            message = _message(status, t_stop, scheme, osc, (float(t[used - 1]), float(xs[j, used - 1]),
                                                             float(vs[j, used - 1])), signed_dt)
        solutions.append(Solution(t[:used], xs[j, :used], vs[j, :used], scheme.name, status, message))
    del held
    return solutions


def simulate(
    osc: Oscillator,
    x0: float,
    v0: float,
    t_end: float,
    dt: float,
    scheme: str | Scheme = "rk4",
) -> Solution:
    """Integrate from (x0, v0) at t = 0 to ``t_end`` in n = round(t_end/dt) steps.

    Returns a ``Solution`` of n + 1 samples t_i = i·dt. ``scheme`` is a name
    in ``SCHEMES``. A run that blows up stops there: the ``Solution`` holds the
    finite part, with ``status == "diverged"`` and a ``message`` saying where.
    Raises ``ValueError`` naming the argument for non-finite input,
    t_end <= 0, dt <= 0, or more than ``MAX_STEPS`` steps.
    """
    # The checks of a call with float arguments inline (a loop's and a slider's call); any other call gets
    # the full checks, with their messages. Both accept the same arguments and count the same steps.
    if not (type(x0) is float and type(v0) is float and isfinite(x0) and isfinite(v0)):
        x0, v0 = check_finite("x0", x0), check_finite("v0", v0)
    if type(osc) is not Oscillator:
        osc = _check_oscillator(osc)
    scheme = (type(scheme) is str and _SCHEMES.get(scheme)) or get_scheme(scheme)
    if type(t_end) is float and type(dt) is float and dt > 0.0 and 1.0 <= t_end / dt <= MAX_STEPS:
        n = round(t_end / dt)
    else:
        t_end, dt, n = _step_count(t_end, dt)
    if n > SLICE_STEPS:  # a long run goes in slices, for Ctrl-C and Cancel
        return simulate_many(osc, [x0], [v0], t_end, dt, scheme)[0]
    held, (registers, restoring, driving) = osc._layout.kernel_law()  # held: its native code runs in the kernel
    samples = np.empty((3, n + 1))  # t, x and v: one allocation
    used, code = divmod(integrate_one(scheme.index, registers, restoring, driving, x0, v0, dt, n, samples),
                        STATUS_CODES)
    del held
    if used > n:  # every sample: the rows themselves (a slice of each costs as much again)
        t, x, v = samples[0], samples[1], samples[2]
    else:
        t, x, v = samples[0, :used], samples[1, :used], samples[2, :used]
    if code == kernels.STATUS_COMPLETE:
        return Solution(t, x, v, scheme.name)
    status = _STATUS_NAMES[code]
    t_stop = float(samples[0, min(used, n)]) if status == DIVERGED else float(t[used - 1])
    last = (float(t[used - 1]), float(x[used - 1]), float(v[used - 1]))
    return Solution(t, x, v, scheme.name, status, _message(status, t_stop, scheme, osc, last, dt))
