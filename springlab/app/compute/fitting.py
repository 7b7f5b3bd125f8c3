"""The model fitted to the state's measurement: the ``model_fit`` product the Fit panel asks for.

A fit runs the model tens of times over the whole recording, so it runs in
the engine's pool and only when asked (Fit). It reads the oscillator, the
measurement and the Fit panel's settings: the quantities ticked free (those
this oscillator and recording have), the scheme, and the alignment held
when ``x_eq`` or ``t0`` is not free. The model's checkpoints move the
progress bar and stop the fit on Cancel or when a newer request replaces it.
"""

from __future__ import annotations

from springlab.app.compute.products import Progress, Result, product
from springlab.app.state.value import Session
from springlab.model import Fit, Measurement, fit
from springlab.model.fit_checks import fittable_names
from springlab.model.fit_model import QUANTITIES

__all__ = ["model_fit", "free_names", "fit_session", "fittable", "described", "measurement_of"]


def fittable(doc: Session) -> tuple[str, ...]:
    """Every quantity a fit of this oscillator to this measurement (a position's without one) may free."""
    measurement = doc.measurement
    return fittable_names(doc.oscillator, measurement.quantity if measurement is not None else "x")


def free_names(doc: Session) -> tuple[str, ...]:
    """The ticked quantities a fit of this oscillator to this measurement may free, in the panel's order."""
    chosen = doc.panels.fit.free
    return tuple(name for name in fittable(doc) if name in chosen)


def described(name: str) -> str:
    """What a free quantity is, with its unit in brackets ("spring constant k [N/m]"); a law's constant by name."""
    return QUANTITIES.get(name, f"{name}, a constant of the laws")


def fit_session(doc: Session) -> Fit:
    """Fit ``doc``'s oscillator to its measurement as its Fit settings say (``FitError`` in words)."""
    measurement, settings = doc.measurement, doc.panels.fit
    if measurement is None:
        raise ValueError("there is no measurement to fit: import one first (File ▸ Import measurement…)")
    free = free_names(doc)
    x_eq = settings.x_eq if "x_eq" not in free and measurement.quantity == "x" else None
    t0 = settings.t0 if "t0" not in free else 0.0
    return fit(doc.oscillator, measurement, free, x_eq=x_eq, t0=t0, scheme=settings.scheme)


@product(reads=("oscillator", "measurement", "panels.fit"), cost="background")
def model_fit(doc: Session, view, progress: Progress) -> Fit:
    """The fit of the state's settings; progress and cancellation through the model's checkpoints."""
    return fit_session(doc)


def measurement_of(result: Result) -> Measurement | None:
    """The measurement a ``model_fit`` result was fitted to (from the inputs it was computed for)."""
    return result.inputs[model_fit.reads.index("measurement")]
