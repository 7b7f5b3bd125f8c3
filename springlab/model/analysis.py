"""Closed-form answers about the linear oscillator: steady state and energy."""

from __future__ import annotations

import math

import numpy as np

from .oscillator import Oscillator

__all__ = ["steady_state_amplitude", "steady_state_phase", "energy"]


def _response_terms(osc: Oscillator) -> tuple[float, float]:
    _require_linear(osc)
    return osc.k - osc.m * osc.omega**2, osc.b * osc.omega


def _require_linear(osc: Oscillator) -> None:
    if not osc.has_default_laws:
        raise ValueError("the closed-form steady state needs the linear laws k*x, b*v and A*sin(omega*t); "
                         "use frequency_response for other laws")


def steady_state_amplitude(osc: Oscillator, omega=None):
    """Amplitude X = A / √((k − m·ω²)² + (b·ω)²) [m] of the driven steady state.

    At the oscillator's own ω, or at each frequency of ``omega`` (a number or
    an array: the whole resonance curve in one call). ``math.inf`` when driven
    exactly at resonance without damping, where the amplitude grows without bound.
    """
    if omega is not None:
        _require_linear(osc)
        w = np.asarray(omega, dtype=float)
        with np.errstate(divide="ignore", invalid="ignore"):
            denominator = np.hypot(osc.k - osc.m * w * w, osc.b * w)
            amplitude = np.where(denominator == 0.0, 0.0 if osc.A == 0.0 else np.inf,
                                 abs(osc.A) / np.where(denominator == 0.0, 1.0, denominator))
        return float(amplitude) if amplitude.ndim == 0 else amplitude
    stiffness, damping = _response_terms(osc)
    denominator = math.hypot(stiffness, damping)
    if denominator == 0.0:
        return 0.0 if osc.A == 0.0 else math.inf
    return abs(osc.A) / denominator


def steady_state_phase(osc: Oscillator) -> float:
    """Phase lag δ [rad] in x(t) = X·sin(ω·t − δ), from 0 (below resonance) to π.

    π/2 at resonance; for b = 0 it is 0 below and π above ω₀.
    """
    stiffness, damping = _response_terms(osc)
    phase = math.atan2(damping, stiffness)
    return phase + math.pi if osc.A < 0 else phase


def energy(osc: Oscillator, x, v):
    """Mechanical energy ½·m·v² + potential of the spring [J], elementwise for arrays."""
    x = np.asarray(x, dtype=float)
    v = np.asarray(v, dtype=float)
    result = 0.5 * osc.m * v * v + osc.potential_energy(x)
    return float(result) if result.ndim == 0 else result
