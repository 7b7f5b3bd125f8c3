"""springlab.model: the spring-mass-damper as a numerical library, free of Qt.

    >>> from springlab.model import Oscillator, simulate
    >>> sol = simulate(Oscillator(m=1, k=1, b=0.3), x0=3, v0=3, t_end=37.7, dt=0.0075, scheme="euler-cromer")
    >>> sol.status
    'complete'
"""

from .analysis import steady_state_amplitude, steady_state_phase
from .energy import EnergyBudget, energy, energy_balance_error, energy_budget
from .equilibria import Equilibrium, classify, find_equilibria, jacobian, saddle_manifolds
from .exact import exact_solution, has_linear_laws
from .field import MAX_FIELD_POINTS, direction_field
from .fit import Fit, FitError, FitStep, fit
from .formula import Formula, parse_formula, pretty
from .measurement import (
    MAX_MEASURE_SAMPLES,
    PeakMeasurement,
    Peaks,
    Spectrum,
    decrement,
    measure,
    peaks,
    spectrum,
    transient_and_steady,
)
from .nullclines import nullcline_segments, nullclines
from .oscillator import LINEAR_LAWS, Oscillator
from .recording import Measurement, RecordingError
from .response import FrequencyResponse, frequency_response, lowest_simulated_omega, poincare_section
from .run import RunSettings, step_count
from .schemes import SCHEMES, Scheme, get_scheme
from .simulate import MAX_SAMPLES, MAX_STEPS, Solution, simulate, simulate_many

__all__ = [
    "orbit_diagram",
    "OrbitDiagram",
    "basins",
    "uncertain_starts",
    "Basins",
    "lyapunov_exponent",
    "LyapunovExponent",
    "RunSettings",
    "step_count",
    "Oscillator",
    "Solution",
    "simulate",
    "simulate_many",
    "direction_field",
    "SCHEMES",
    "Scheme",
    "get_scheme",
    "steady_state_amplitude",
    "steady_state_phase",
    "energy",
    "EnergyBudget",
    "energy_budget",
    "energy_balance_error",
    "exact_solution",
    "has_linear_laws",
    "MAX_STEPS",
    "MAX_SAMPLES",
    "MAX_FIELD_POINTS",
    "Equilibrium",
    "find_equilibria",
    "classify",
    "jacobian",
    "saddle_manifolds",
    "nullclines",
    "nullcline_segments",
    "LINEAR_LAWS",
    "Formula",
    "parse_formula",
    "pretty",
    "FrequencyResponse",
    "frequency_response",
    "lowest_simulated_omega",
    "poincare_section",
    "Spectrum",
    "spectrum",
    "Peaks",
    "peaks",
    "PeakMeasurement",
    "Measurement",
    "RecordingError",
    "fit",
    "Fit",
    "FitError",
    "FitStep",
    "measure",
    "decrement",
    "transient_and_steady",
    "MAX_MEASURE_SAMPLES",
]

#: Names of modules that compile numba code of their own at import: loaded on first use.
_ON_FIRST_USE = {name: "chaos" for name in ("Basins", "LyapunovExponent", "OrbitDiagram", "basins",
                                             "lyapunov_exponent", "orbit_diagram")}
_ON_FIRST_USE["uncertain_starts"] = "basin_confirm"


def __getattr__(name: str) -> object:
    if name not in _ON_FIRST_USE:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    import importlib

    value = getattr(importlib.import_module(f"{__name__}.{_ON_FIRST_USE[name]}"), name)
    globals()[name] = value
    return value

