"""What Apply of a fit writes: the fitted quantities on the sliders and the run started where the recording is.

A fit gives the state at the first measured sample (``x0``, ``v0``) with the
driving's clock at ``t0`` there. The window's run starts at t = 0 with the
clock at 0, so for a driven fit the state is carried back from t0 to 0
(``simulate_many(..., backward=True)``) and the points are drawn from t0 on.
The fitted quantities, the start and a run long enough for the recording are
one ``update``: one undo step. Only what the fit freed changes; a slider
moved meanwhile keeps its value.
"""

from __future__ import annotations

import math

from springlab.app.state.simulation import MAX_INTERACTIVE_STEPS, OSCILLATOR_FIELDS, SimulationState
from springlab.model import Fit, Measurement, simulate_many

__all__ = ["apply_fit", "applied_values", "BACK_STEPS_PER_SECOND"]

#: Steps per second of the run back from t0 to the run's start (t0 is at most a driving period).
BACK_STEPS_PER_SECOND = 2000


def applied_values(result: Fit, measurement: Measurement, run_t_end: float, run_dt: float,
                   constants: dict[str, float], max_steps: int) -> tuple[dict[str, object], float]:
    """The fields ``update`` gets, and the run's time ``t0`` at the first measured sample."""
    values: dict[str, object] = {name: result.values[name] for name in result.free if name in OSCILLATOR_FIELDS}
    fitted_constants = {name: result.values[name] for name in result.free if name in result.oscillator.constants}
    if fitted_constants:
        values["constants"] = {**constants, **fitted_constants}
    x0, v0, t0 = result.x0, result.v0, 0.0
    if result.oscillator.is_driven and result.t0 > 0.0:
        t0 = result.t0
        steps = max(16, math.ceil(t0 * BACK_STEPS_PER_SECOND))
        back = simulate_many(result.oscillator, [x0], [v0], t0, t0 / steps, "rk4", t0=t0, backward=True)[0]
        x0, v0 = float(back.x[-1]), float(back.v[-1])
    values["x0"], values["v0"] = x0, v0
    t_end = math.ceil(t0 + measurement.duration)
    if t_end > run_t_end and t_end / run_dt <= max_steps:
        values["t_end"] = float(t_end)
    return values, t0


def apply_fit(state: SimulationState, result: Fit, measurement: Measurement) -> bool:
    """Set the sliders and the start to the fit (one undo step) and line the points up; False if refused."""
    values, t0 = applied_values(result, measurement, state.run.t_end, state.run.dt,
                                dict(state.oscillator.constants), MAX_INTERACTIVE_STEPS)
    if not state.update(**values):
        return False
    x_eq = result.x_eq if measurement.quantity == "x" else None
    return state.set_panel("fit", x_eq=x_eq, t0=t0)
