"""The closed-form solution of the linear oscillator, to measure the schemes against.

``exact_solution`` solves  m·x'' + b·x' + k·x = A·sin(ω·t)  from (x0, v0) at
t = 0 in every regime (undamped, under-, critically and over-damped, a free
particle k = 0, an inverted spring k < 0, negative damping) and for driving at
any ω, exactly at resonance with b = 0 included.

Why divided differences: with the roots r1, r2 of m·s² + b·s + k = 0 and the
driving pole a = iω, the free motion is a combination of e^(r·t) and of

    E[r1, r2](t) = (e^(r1·t) − e^(r2·t)) / (r1 − r2),

and the response from rest to the driving is (A/m)·Im E[a, r1, r2](t), the
second divided difference of s ↦ e^(s·t) (the residues of the Laplace
transform). Written with ``expm1`` these stay accurate when nodes come close
— near critical damping (r1 → r2) and near resonance (a → r1), where the
textbook forms cancel catastrophically — and they equal the limits (t·e^(r·t),
the secular t·cos ωt growth) when the nodes coincide, so no regime needs a
formula of its own.
"""

from __future__ import annotations

import math

import numpy as np

from .energy import driving_force
from .oscillator import Oscillator, check_finite

__all__ = ["exact_solution", "has_linear_laws", "CRITICAL_BAND"]

#: Critical damping band: when |b² − 4·m·k| is at most this times max(b², 4·m·|k|),
#: the discriminant is rounding noise and the double root −b/2m is used. Outside
#: the band the expm1 forms are accurate however close to ζ = 1 the case is.
CRITICAL_BAND = 8 * np.finfo(float).eps

#: Points where ``has_linear_laws`` probes the force laws.
_PROBES = np.array([-2.7, -1.0, -0.31, 0.0, 0.45, 1.3, 3.9])


def has_linear_laws(osc: Oscillator) -> bool:
    """True when the oscillator's force laws are k·x, b·v and A·sin(ω·t).

    Uses the oscillator's own ``has_default_laws`` when it has one; otherwise
    probes the law methods at a few points, so laws made nonlinear are
    recognised without knowing how.
    """
    flag = getattr(osc, "has_default_laws", None)
    if isinstance(flag, bool):
        return flag
    with np.errstate(all="ignore"):
        checks = (
            (osc.spring_force(_PROBES), osc.k * _PROBES),
            (osc.damping_force(_PROBES, _PROBES[::-1]), osc.b * _PROBES),
            (driving_force(osc, _PROBES), osc.A * np.sin(osc.omega * _PROBES)),
        )
        return all(np.allclose(got, want, rtol=1e-12, atol=1e-300) for got, want in checks)


def _check_times(t: object) -> np.ndarray:
    try:
        times = np.asarray(t)
    except (TypeError, ValueError) as error:
        raise ValueError(f"t must be an array of finite real times; got {t!r}") from error
    if times.dtype == bool or not (np.issubdtype(times.dtype, np.integer) or np.issubdtype(times.dtype, np.floating)):
        raise ValueError(f"t must be an array of finite real times; got dtype {times.dtype}")
    times = times.astype(float)
    if not np.isfinite(times).all():
        raise ValueError(f"t must be an array of finite real times; got {times[~np.isfinite(times)].flat[0]!r}")
    return times


def _roots(m: float, k: float, b: float) -> tuple[complex, complex]:
    """Roots (r1, r2) of m·s² + b·s + k = 0; r1 is the slower-decaying one when real."""
    gamma = b / (2.0 * m)
    scale = max(b * b, 4.0 * m * abs(k))
    disc = b * b - 4.0 * m * k  # 4m²·(γ² − k/m)
    if abs(disc) <= CRITICAL_BAND * scale:
        return complex(-gamma), complex(-gamma)
    if disc < 0:
        nu = math.sqrt(-disc) / (2.0 * m)
        return complex(-gamma, nu), complex(-gamma, -nu)
    mu = math.sqrt(disc) / (2.0 * m)
    if gamma == 0.0:
        return complex(mu), complex(-mu)
    big = -gamma - math.copysign(mu, gamma)  # no cancellation
    small = (k / m) / big  # Vieta: r1·r2 = k/m
    return complex(max(big, small)), complex(min(big, small))


def _dd1(p: complex, q: complex, t: np.ndarray) -> np.ndarray:
    """(e^(p·t) − e^(q·t)) / (p − q), without cancellation or inf·0; t·e^(p·t) when p = q."""
    d = p - q
    if d == 0:
        return t * np.exp(p * t)
    forward = d.real * t >= 0  # where e^(p·t) is the larger exponential
    out = np.empty(t.shape, dtype=complex)
    tf, tb = t[forward], t[~forward]
    out[forward] = np.exp(p * tf) * (-np.expm1(-d * tf)) / d
    out[~forward] = np.exp(q * tb) * np.expm1(d * tb) / d
    return out


def _dd2(nodes: tuple[complex, complex, complex], t: np.ndarray) -> np.ndarray:
    """Second divided difference of s ↦ e^(s·t) at three nodes.

    Symmetric in the nodes, so the two farthest apart go in the denominator:
    the difference of first divided differences then loses the least.
    """
    pairs = ((0, 1, 2), (0, 2, 1), (1, 2, 0))
    i, j, mid = max(pairs, key=lambda p: abs(nodes[p[0]] - nodes[p[1]]))
    p, q, r = nodes[i], nodes[j], nodes[mid]
    if p == q:  # all three equal
        return 0.5 * t * t * np.exp(p * t)
    return (_dd1(p, r, t) - _dd1(r, q, t)) / (p - q)


def exact_solution(osc: Oscillator, x0: float, v0: float, t) -> tuple[np.ndarray, np.ndarray]:
    """Position and velocity of the linear oscillator at the times ``t``, from (x0, v0) at t = 0.

    Solves m·x'' + b·x' + k·x = A·sin(ω·t) exactly (to rounding) in every
    regime; ``t`` may be any array of finite times (negative ones run
    backward) and the results have its shape. Raises ``ValueError`` naming the
    argument for non-finite x0, v0 or t, and when the oscillator's laws are
    not the linear ones this formula is for.
    """
    if not isinstance(osc, Oscillator):
        raise ValueError(f"osc must be an Oscillator; got {type(osc).__name__}")
    x0 = check_finite("x0", x0)
    v0 = check_finite("v0", v0)
    times = _check_times(t)
    if not has_linear_laws(osc):
        raise ValueError("exact_solution needs the linear laws k·x, b·v and A·sin(ω·t); "
                         "this oscillator's laws are not linear")
    m, k, b = osc.m, osc.k, osc.b
    A, omega = (osc.A, osc.omega) if osc.omega >= 0 else (-osc.A, -osc.omega)  # A·sin(ωt) is odd in ω
    r1, r2 = _roots(m, k, b)
    flat = times.ravel()
    with np.errstate(over="ignore", invalid="ignore", under="ignore"):
        # Free motion: x = x0·e^(r1·t) + (v0 − r1·x0)·E[r1, r2]; v = v0·e^(r1·t) + (v0 − r1·x0)·r2·E[r1, r2].
        e1 = np.exp(r1 * flat)
        e12 = _dd1(r1, r2, flat)
        c = v0 - r1 * x0
        x = (x0 * e1 + c * e12).real
        v = (v0 * e1 + c * r2 * e12).real
        if A != 0.0 and omega != 0.0:
            # Driven from rest: x = (A/m)·Im E[iω, r1, r2], v = (A/m)·Im(iω·E[iω, r1, r2] + E[r1, r2])
            # where E[r1, r2] is real, so v = (A/m)·ω·Re E[iω, r1, r2].
            e3 = _dd2((complex(0.0, omega), r1, r2), flat)
            x = x + (A / m) * e3.imag
            v = v + (A / m) * omega * e3.real
    return x.reshape(times.shape), v.reshape(times.shape)
