"""Reading a computed motion's samples for measuring it: validated, uniform, within the work bound."""

from __future__ import annotations

import numpy as np

from .checks import check_finite

__all__ = ["MAX_MEASURE_SAMPLES", "CHUNK", "read_samples"]

#: Most samples (or times) any function here takes: the batch limit of ``simulate_many``.
MAX_MEASURE_SAMPLES = 20_000_000

#: Samples handled at a time where a whole-length temporary is not needed.
CHUNK = 1 << 20
#: Largest relative departure of uniform sample times from t_0 + i·dt that still counts as uniform.
UNIFORM_TOLERANCE = 1e-6


def read_samples(solution: object, skip: object, *, minimum: int) -> tuple[float, float, np.ndarray]:
    """(t_start, dt, x) of the samples at and after ``skip`` seconds, validated.

    ``dt`` is 0.0 when fewer than two samples remain. Refuses, naming the
    argument: an object without ``t`` and ``x``, unequal or non-1-D arrays,
    non-finite values, times not uniformly increasing, more than
    ``MAX_MEASURE_SAMPLES`` samples, and a ``skip`` outside [0, duration) or
    leaving fewer than ``minimum`` samples.
    """
    if not (hasattr(solution, "t") and hasattr(solution, "x")):
        raise ValueError(f"solution must be a Solution (arrays t and x); got {type(solution).__name__}")
    skip = check_finite("skip", skip)
    for name in ("t", "x"):
        size = np.size(getattr(solution, name))
        if size > MAX_MEASURE_SAMPLES:
            raise ValueError(f"solution.{name} may hold at most {MAX_MEASURE_SAMPLES:,} samples; got {size:,}: "
                             "measure a shorter stretch or a coarser run")
    try:
        t = np.asarray(solution.t, dtype=float)
        x = np.asarray(solution.x, dtype=float)
    except (TypeError, ValueError):
        raise ValueError("solution.t and solution.x must be arrays of real numbers") from None
    if t.ndim != 1 or t.shape != x.shape:
        raise ValueError(f"solution.t and solution.x must be 1-D arrays of equal length; got shapes {t.shape} "
                         f"and {x.shape}")
    n = len(t)
    if n == 0:
        raise ValueError("solution has no samples")
    for name, values in (("t", t), ("x", x)):
        if not np.isfinite(values).all():
            raise ValueError(f"solution.{name} must hold finite numbers; got {values[~np.isfinite(values)][0]!r}")
    dt = 0.0
    if n > 1:
        dt = (t[-1] - t[0]) / (n - 1)
        if not dt > 0.0:
            raise ValueError("solution.t must increase (t_i = t_0 + i·dt with dt > 0); for a backward run, pass "
                             "its samples in time order (t[::-1], x[::-1])")
        for start in range(0, n - 1, CHUNK):  # in chunks: no temporary as long as t
            gaps = np.diff(t[start:start + CHUNK + 1])
            if np.max(np.abs(gaps - dt)) > UNIFORM_TOLERANCE * dt:
                raise ValueError("solution.t must be uniformly spaced (t_i = t_0 + i·dt), as simulate returns it")
    duration = t[-1] - t[0]
    if skip < 0.0 or (skip > 0.0 and skip >= duration):
        raise ValueError(f"skip must be in [0, duration) = [0, {duration:.6g}) s; got {skip!r}")
    start = 0 if skip == 0.0 else int(np.searchsorted(t, t[0] + skip - 1e-9 * dt, side="left"))
    if n < minimum:
        raise ValueError(f"solution has {n} samples; at least {minimum} are needed")
    if n - start < minimum:
        raise ValueError(f"skip = {skip!r} s leaves {n - start} of the solution's {n} samples; at least {minimum} "
                         "are needed")
    return float(t[start]), float(dt), x[start:]
