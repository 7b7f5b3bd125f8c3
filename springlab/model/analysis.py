"""Closed-form answers about the linear oscillator: steady state and energy."""

from __future__ import annotations

import math

import numpy as np

from .oscillator import Oscillator

__all__ = ["steady_state_amplitude", "steady_state_phase", "energy"]


def _response_terms(osc: Oscillator, w):
    """(k − m·ω², b·ω) divided by max(1, ω²): the same angle and ratio, never an overflow however large ω is."""
    w = np.asarray(w, dtype=float)
    with np.errstate(over="ignore", divide="ignore", invalid="ignore"):
        size = np.abs(w)
        scale = np.where(size > 1.0, size, 1.0)  # |ω|, or 1 where |ω| <= 1 (no division then)
        stiffness = (osc.k / scale) / scale - osc.m * ((w / scale) * (w / scale))
        damping = osc.b * (w / scale) / scale
    return stiffness, damping, scale


def _require_linear(osc: Oscillator) -> None:
    if not osc.has_default_laws:
        raise ValueError("the closed-form steady state needs the linear laws k*x, b*v and A*sin(omega*t); "
                         "use frequency_response for other laws")


def steady_state_amplitude(osc: Oscillator, omega=None):
    """Amplitude X = A / √((k − m·ω²)² + (b·ω)²) [m] of the driven steady state.

    At the oscillator's own ω, or at each frequency of ``omega`` (a number or
    an array: the whole resonance curve in one call). ``math.inf`` when driven
    exactly at resonance without damping, where the amplitude grows without
    bound. Computed with both terms divided by ω² for |ω| > 1, so no
    frequency overflows (far above resonance X tends to |A|/(m·ω²), down to 0).
    """
    _require_linear(osc)
    w = osc.omega if omega is None else omega
    stiffness, damping, scale = _response_terms(osc, w)
    with np.errstate(over="ignore", under="ignore", divide="ignore", invalid="ignore"):
        denominator = np.hypot(stiffness, damping)
        amplitude = np.where(denominator == 0.0, 0.0 if osc.A == 0.0 else np.inf,
                             (abs(osc.A) / scale / scale) / np.where(denominator == 0.0, 1.0, denominator))
    return float(amplitude) if amplitude.ndim == 0 else amplitude


def steady_state_phase(osc: Oscillator) -> float:
    """Phase lag δ [rad] in x(t) = X·sin(ω·t − δ), X >= 0 from ``steady_state_amplitude``.

    δ = atan2(b·ω, k − m·ω²), plus π when A < 0 (the force −|A|·sin(ω·t) is
    itself half a period behind sin(ω·t)). For A >= 0 and b·ω >= 0 it runs
    from 0 (below resonance) through π/2 (at resonance) to π; for b = 0 it
    is 0 below and π above ω₀. With b·ω < 0 (negative damping) x leads the
    force: δ in (−π, 0). With A < 0 the same values plus π, in (0, 2π].
    ``FrequencyResponse.phase`` is the lag behind F(t) itself, without the π.
    """
    _require_linear(osc)
    stiffness, damping, _ = _response_terms(osc, osc.omega)
    phase = math.atan2(float(damping), float(stiffness))
    return phase + math.pi if osc.A < 0 else phase


def energy(osc: Oscillator, x, v):
    """Mechanical energy ½·m·v² + potential of the spring [J], elementwise for arrays."""
    x = np.asarray(x, dtype=float)
    v = np.asarray(v, dtype=float)
    result = 0.5 * osc.m * v * v + osc.potential_energy(x)
    return float(result) if result.ndim == 0 else result
