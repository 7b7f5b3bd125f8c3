"""Fitting the model to a recorded motion: the equation of motion itself, with its laws and driving.

``fit`` adjusts the free quantities (any of m, k, b, A, ω, the laws'
constants, the initial state x0 and v0, and the recording's offsets x_eq,
a_offset and t0) until ``simulate``'s motion, read at the measured times,
matches the recording in the least-squares sense. The optimiser is
``scipy.optimize.least_squares`` (trust-region reflective, the Jacobian by
finite differences through the same compiled kernels); the standard errors
and correlations come from its Jacobian at the solution.

Long fits report progress and stop on Cancel through ``work.checkpoint``
(run it under ``work.cancellable``), and through the ``progress`` callback,
which receives a ``FitStep`` per evaluation and may raise to stop.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

from .checks import check_finite
from .fit_checks import FitError, check_free, degenerate, degenerate_message
from .fit_guess import effective_stiffness, read_recording
from .fit_model import Prediction, grid_steps, predict, with_values
from .oscillator import Oscillator
from .recording import Measurement
from .schemes import get_scheme
from .simulate import Solution
from .work import checkpoint

__all__ = ["Fit", "FitStep", "FitError", "fit", "MAX_ITERATIONS_PER_FREE"]

#: Trust-region iterations allowed per free quantity before the fit stops unconverged.
MAX_ITERATIONS_PER_FREE = 50


@dataclass(frozen=True)
class FitStep:
    """One evaluation of the model during a fit: how far it got and how well it matches so far."""

    evaluations: int
    max_evaluations: int
    residual_rms: float
    values: dict[str, float]

    @property
    def fraction(self) -> float:
        """Evaluations done over the most allowed: a pessimistic progress figure (most fits stop far sooner)."""
        return min(1.0, self.evaluations / self.max_evaluations)


@dataclass(frozen=True, eq=False)
class Fit:
    """The model fitted to a recording.

    ``oscillator`` has the fitted m, k, b, A, ω and constants; ``x0`` and
    ``v0`` are the state at the first measured time, from equilibrium;
    ``x_eq``, ``a_offset`` and ``t0`` the recording's offsets. ``values`` and
    ``stderr`` give each free quantity's value and standard error by name,
    ``correlation`` their correlation matrix in the order of ``free``.
    ``solution`` is the fitted motion at the measured times, its x in the
    sensor's coordinates (x_eq + x), to draw over the measurement;
    ``fitted`` is the model's value of the recorded quantity (x or a) there,
    ``residuals`` the measurement minus it, ``residual_rms`` their RMS.
    ``converged`` is False when the optimiser stopped at its limit of
    evaluations, and ``message`` then says so.
    """

    oscillator: Oscillator
    x0: float
    v0: float
    x_eq: float
    a_offset: float
    t0: float
    free: tuple[str, ...]
    values: dict[str, float]
    stderr: dict[str, float]
    correlation: np.ndarray
    residual_rms: float
    residuals: np.ndarray
    fitted: np.ndarray
    solution: Solution
    evaluations: int
    converged: bool
    message: str = ""


def _starting_values(osc: Oscillator, measurement: Measurement, free: tuple[str, ...], x0: float | None,
                     v0: float | None, offset: float | None, t0: float) -> tuple[dict[str, float], float]:
    """Every quantity's starting (or fixed) value, and the shortest period the grid must resolve."""
    values = {name: float(getattr(osc, name)) for name in ("m", "k", "b", "A", "omega")}
    values.update({name: float(value) for name, value in osc.constants.items()})
    reading = read_recording(measurement, osc.damped_frequency or osc.natural_frequency)
    offset_name = "x_eq" if measurement.quantity == "x" else "a_offset"
    values[offset_name] = reading.offset if offset is None else offset
    values["x_eq" if offset_name == "a_offset" else "a_offset"] = 0.0
    shift = reading.offset - values[offset_name] if offset_name == "x_eq" else 0.0
    values["x0"] = reading.x0 + shift if x0 is None else x0
    values["v0"] = reading.v0 if v0 is None else v0
    values["t0"] = t0
    w0 = reading.omega0
    if w0 is not None and not osc.is_driven:  # free motion: the data's frequency and decay set m or k, and b
        stiffness = effective_stiffness(osc, reading.amplitude)
        if "k" in free:
            values["k"] = osc.k + (values["m"] * w0 * w0 - stiffness)
        elif "m" in free and stiffness > 0.0:
            values["m"] = stiffness / (w0 * w0)
        if "b" in free and reading.decay is not None and osc._is_default("damping"):
            values["b"] = 2.0 * reading.decay * values["m"]
    frequencies = [w for w in (reading.omega_d, osc.natural_frequency, w0) if w]
    if osc.is_driven and osc.omega:
        frequencies.append(abs(osc.omega))
    period = 2.0 * math.pi / max(frequencies) if frequencies else measurement.duration / 20.0
    return values, period


def fit(
    osc: Oscillator,
    measurement: Measurement,
    free: Sequence[str] = ("k", "b", "x0", "v0"),
    *,
    x0: float | None = None,
    v0: float | None = None,
    x_eq: float | None = None,
    a_offset: float | None = None,
    t0: float = 0.0,
    scheme: str = "rk4",
    progress: Callable[[FitStep], None] | None = None,
) -> Fit:
    """Fit ``osc``'s motion to ``measurement`` by freeing the quantities named in ``free``.

    Quantities not free keep ``osc``'s values (m, k, b, A, ω, constants) or
    the ones given here: ``x0`` and ``v0`` (the state at the first measured
    time, from equilibrium), ``x_eq`` (where equilibrium sits in the
    sensor's coordinates) or, for an accelerometer, ``a_offset``, and
    ``t0`` (the driving's clock at the first measured time, default 0).
    Left as ``None``, x0, v0, x_eq and a_offset are read off the data
    (equilibrium from the tail, the state from the first samples); free
    m or k and b start from the data's period and decrement when the motion
    is free; a driven fit starts from ``osc``'s values, so set them near.

    Raises ``FitError`` (a ``ValueError``) in words for unknown names and
    for what the data cannot decide (m, k and b together from free motion,
    ω or t0 without driving, quantities whose effects coincide), and
    ``work.CancelledError`` when cancelled; ``progress`` gets a ``FitStep``
    per evaluation and may raise to stop the fit. A free t0 of the sine
    driving is returned in [0, 2π/ω), with A >= 0 when A is free too: the
    driving repeats itself after a period (and after half of one with −A).
    """
    if not isinstance(osc, Oscillator):
        raise FitError(f"osc must be an Oscillator; got {type(osc).__name__}")
    if not isinstance(measurement, Measurement):
        raise FitError(f"measurement must be a Measurement; got {type(measurement).__name__}")
    names = check_free(osc, measurement.quantity, free, len(measurement))
    scheme_name = get_scheme(scheme).name
    given = {name: None if value is None else check_finite(name, value)
             for name, value in (("x0", x0), ("v0", v0), ("x_eq", x_eq), ("a_offset", a_offset))}
    offset = given["x_eq"] if measurement.quantity == "x" else given["a_offset"]
    values, period = _starting_values(osc, measurement, names, given["x0"], given["v0"], offset,
                                      check_finite("t0", t0))
    tau = measurement.t - measurement.t[0]
    steps = grid_steps(float(tau[-1]), period)
    data = np.asarray(measurement.values, dtype=float)
    acceleration = measurement.quantity == "a"
    penalty = 1e3 * max(float(np.ptp(data)), 1e-12)
    max_iterations = MAX_ITERATIONS_PER_FREE * len(names)
    max_evaluations = max_iterations * (len(names) + 1)
    count = [0]

    def evaluate(point: dict[str, float]) -> tuple[Prediction, np.ndarray, Oscillator | None]:
        try:
            model = with_values(osc, point)
        except ValueError as error:  # m <= 0 on the way, or a law not finite there
            return Prediction(np.empty(0), np.empty(0), None, False, str(error)), np.full(len(data), penalty), None
        prediction = predict(model, point["x0"], point["v0"], point["t0"], tau, steps, scheme_name,
                             acceleration=acceleration)
        if not prediction.ok:
            return prediction, np.full(len(data), penalty), model
        seen = prediction.a + point["a_offset"] if acceleration else prediction.x + point["x_eq"]
        return prediction, seen - data, model

    def residuals(p: np.ndarray) -> np.ndarray:
        point = {**values, **dict(zip(names, map(float, p), strict=True))}
        _, r, _ = evaluate(point)
        count[0] += 1
        checkpoint(count[0] / max_evaluations)
        if progress is not None:
            progress(FitStep(count[0], max_evaluations, float(np.sqrt(np.mean(r * r))),
                             {name: point[name] for name in names}))
        return r

    from scipy.optimize import least_squares  # loaded when a fit runs: it takes longer than the model's import

    start = np.array([values[name] for name in names])
    first, _, _ = evaluate(values)
    if not first.ok:
        raise FitError(f"the model cannot start from the values given ({_listed(values, names)}): "
                       f"{first.message}; start nearer the recording")
    lower = np.array([start[i] * 1e-6 if name == "m" else -np.inf for i, name in enumerate(names)])
    result = least_squares(residuals, start, bounds=(lower, np.full(len(names), np.inf)), method="trf",
                           x_scale="jac", max_nfev=max_iterations)
    stuck = degenerate(result.jac, names)
    if stuck:
        raise FitError(degenerate_message(stuck))
    final = {**values, **dict(zip(names, map(float, result.x), strict=True))}
    flipped = _canonical_phase(osc, final, names)
    prediction, r, model = evaluate(final)
    if not prediction.ok or model is None:
        raise FitError(f"the fit ended where the model does not run ({prediction.message}); fix more quantities "
                       "or start nearer the recording")
    stderr, correlation = _uncertainties(result.jac, r, len(names))
    if flipped:  # A's sign changed: so do its correlations with the others
        i = names.index("A")
        correlation[i, :] *= -1.0
        correlation[:, i] *= -1.0
    seen = r + data
    solution = Solution(measurement.t, prediction.x + final["x_eq"], prediction.v, scheme_name)
    return Fit(model, final["x0"], final["v0"], final["x_eq"], final["a_offset"], final["t0"], names,
               {name: final[name] for name in names}, dict(zip(names, stderr, strict=True)), correlation,
               float(np.sqrt(np.mean(r * r))), -r, seen, solution, count[0], result.status > 0,
               "" if result.status > 0 else f"stopped after {max_iterations} iterations without converging: "
               "fix more quantities or start nearer the recording")


def _canonical_phase(osc: Oscillator, final: dict[str, float], names: tuple[str, ...]) -> bool:
    """Put a free t0 in [0, 2π/ω) and, when A is free too, A >= 0; True when A's sign was changed.

    A·sin(ω·(t0 + t)) is the same driving for t0 a whole period later, and
    for −A half a period later, so the optimiser may end on any of these;
    the result names one of them.
    """
    if "t0" not in names or not osc._is_default("forcing") or final["omega"] == 0.0:
        return False
    period = 2.0 * math.pi / abs(final["omega"])
    flipped = "A" in names and final["A"] < 0.0
    if flipped:
        final["A"] = -final["A"]
        final["t0"] += 0.5 * period
    final["t0"] %= period
    return flipped


def _listed(values: dict[str, float], names: tuple[str, ...]) -> str:
    return ", ".join(f"{name} = {values[name]:.4g}" for name in names)


def _uncertainties(jacobian: np.ndarray, r: np.ndarray, free: int) -> tuple[list[float], np.ndarray]:
    """Standard errors and correlations from the Jacobian: cov = s²·(JᵀJ)⁻¹, s² = Σr²/(N − p)."""
    _, singular, vt = np.linalg.svd(jacobian, full_matrices=False)
    inverse = (vt.T / singular**2) @ vt
    s2 = float(r @ r) / max(len(r) - free, 1)
    covariance = inverse * s2
    stderr = np.sqrt(np.diag(covariance))
    with np.errstate(invalid="ignore", divide="ignore"):
        correlation = covariance / np.outer(stderr, stderr)
    return [float(e) for e in stderr], correlation
