"""The resonance curves as a product: amplitude and phase lag against the driving frequency.

Linear laws get the closed form at once; nonlinear laws get an up- and a
down-sweep simulated chunk by chunk in the engine's pool (progress after
each chunk, and a newer state cancels between chunks). The curves do not
depend on the current ω, so dragging ω leaves them alone.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from springlab.app.compute.products import Progress, product
from springlab.app.state.specs import SPECS
from springlab.app.state.value import Session
from springlab.model import Oscillator, frequency_response, lowest_simulated_omega
from springlab.model.oscillator import MAX_MAGNITUDE

__all__ = ["Sweeps", "Resonance", "sweeps", "sweep_both_ways", "sweep_omegas", "has_driving", "resonance",
           "SWEEP_POINTS", "CHUNK"]

#: Driving frequencies per sweep.
SWEEP_POINTS = 200
#: Frequencies per chunk between progress reports and cancellation checks.
CHUNK = 20
#: Times at which a driving law is tried, over a few periods of the frequencies swept.
_PROBE_TIMES = np.linspace(0.0, 20.0, 201)


def has_driving(osc: Oscillator) -> bool:
    """True when the driving force is not zero at every time tried, at two frequencies (a sweep changes ω).

    ``Oscillator.is_driven`` is False for ω = 0, yet a sweep drives at other
    frequencies; what leaves nothing to sweep is a force that is always 0 (A = 0).
    """
    for omega in (1.0, 2.3):
        with np.errstate(all="ignore"):
            force = np.asarray(dataclasses.replace(osc, omega=omega).driving_force(_PROBE_TIMES), dtype=float)
        if np.any(force != 0.0):
            return True
    return False


def sweep_omegas(osc: Oscillator) -> np.ndarray:
    """The frequencies swept: the ω slider's range, and past 2.5·ω₀ when that is higher, from the lowest a
    simulated sweep of this spring takes (a stiff one needs ω above 64·ω₀/100000) up to 1e6 rad/s."""
    low, high = SPECS["omega"].slider_range
    w0 = osc.natural_frequency or 0.0
    start = max(low, 0.02, lowest_simulated_omega(osc))
    return np.linspace(start, min(max(high, 2.5 * w0, 2.0 * start), MAX_MAGNITUDE), SWEEP_POINTS)


@dataclasses.dataclass(frozen=True, eq=False)
class Sweeps:
    """Amplitudes [m] and phase lags [rad] of the up- and down-sweeps, in the order of the frequencies."""

    up: np.ndarray
    down: np.ndarray
    up_phase: np.ndarray | None = None
    down_phase: np.ndarray | None = None


def sweeps(osc: Oscillator, omegas: np.ndarray, progress: Progress | None = None, *,
           with_phase: bool = True) -> Sweeps:
    """Up- and down-sweeps, continued chunk by chunk (``progress`` after each), with their phase lags.

    The phase is measured after each chunk's amplitudes, so the amplitudes
    are the same with or without it.
    """
    results: dict[str, np.ndarray] = {}
    for direction in ("up", "down"):
        order = omegas if direction == "up" else omegas[::-1]
        amplitudes, phases = [], []
        state = (0.0, 0.0)
        for start in range(0, len(order), CHUNK):
            chunk = order[start:start + CHUNK]
            response = frequency_response(osc, chunk, direction, method="simulate", x0=state[0], v0=state[1],
                                          return_final=True, with_phase=with_phase)
            amplitudes.append(response.amplitude)
            if response.phase is not None:
                phases.append(response.phase)
            state = response.final
            if progress is not None:
                done = (start + len(chunk)) / len(order)
                progress(0.5 * done + (0.5 if direction == "down" else 0.0))
        flip = slice(None) if direction == "up" else slice(None, None, -1)
        results[direction] = np.concatenate(amplitudes)[flip]
        if phases:
            results[f"{direction}_phase"] = np.concatenate(phases)[flip]
    return Sweeps(**results)


def sweep_both_ways(osc: Oscillator, omegas: np.ndarray,
                    progress: Progress | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Up- and down-sweep amplitudes alone (no phase measured): the same as ``sweeps`` gives."""
    result = sweeps(osc, omegas, progress, with_phase=False)
    return result.up, result.down


@dataclasses.dataclass(frozen=True, eq=False)
class Resonance:
    """The curves of one oscillator: ``kind`` is "none" (no driving), "analytic" or "sweeps"."""

    kind: str
    omegas: np.ndarray
    amplitude: np.ndarray | None = None  # the closed form's (NaN where it is not valid)
    phase: np.ndarray | None = None
    sweeps: Sweeps | None = None


def _needs_sweeps(osc: Oscillator) -> bool:
    return not osc.has_default_laws and has_driving(osc)


@product(reads=("oscillator",), key=lambda doc: (dataclasses.replace(doc.oscillator, omega=1.0),),
         cost=lambda doc, view: float("inf") if _needs_sweeps(doc.oscillator) else 0.0)
def resonance(doc: Session, view, progress: Progress) -> Resonance:
    """The closed-form curves of linear laws, else the simulated sweeps both ways."""
    osc = doc.oscillator
    omegas = sweep_omegas(osc)
    if not has_driving(osc):
        return Resonance("none", omegas)
    if osc.has_default_laws:
        response = frequency_response(osc, omegas, method="analytic")
        return Resonance("analytic", omegas, np.where(response.valid, response.amplitude, np.nan), response.phase)
    return Resonance("sweeps", omegas, sweeps=sweeps(osc, omegas, progress))
