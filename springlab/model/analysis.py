"""Closed-form answers about the linear oscillator: steady state and energy."""

from __future__ import annotations

import math

import numpy as np

from .oscillator import Oscillator

__all__ = ["steady_state_amplitude", "steady_state_phase", "energy"]


def _response_terms(osc: Oscillator) -> tuple[float, float]:
    if not osc.has_default_laws:
        raise ValueError("the closed-form steady state needs the linear laws k*x, b*v and A*sin(omega*t); "
                         "use frequency_response for other laws")
    return osc.k - osc.m * osc.omega**2, osc.b * osc.omega


def steady_state_amplitude(osc: Oscillator) -> float:
    """Amplitude X = A / √((k − m·ω²)² + (b·ω)²) [m] of the driven steady state.

    ``math.inf`` when driven exactly at resonance without damping, where the
    amplitude grows without bound.
    """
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
