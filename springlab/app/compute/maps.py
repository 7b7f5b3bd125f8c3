"""The products sampled once per driving period: Poincaré sections, the orbit diagram, basins and λ.

Each is a pure function of the state slice it reads (the oscillator, the
start, the panel's settings in ``panels.*``) and, for the section and the
basins, of the panel's own input (the orbits clicked, the region). They run
in the engine's pool: the model's checkpoints move the progress bar and a
newer request stops the older one at its next slice. The orbit diagram,
the basins and λ take seconds, so their panels ask for them once (Compute).
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from springlab.app.compute.products import Progress, product
from springlab.app.state.value import Session
from springlab.model import Oscillator, poincare_section

__all__ = ["BUILT_IN_PARAMETERS", "POSITIVE", "TRANSIENT_PERIODS", "angle_wrap", "basins", "default_range",
           "lyapunov", "orbit_diagram", "orbit_range", "parameter_value", "poincare", "sections_of",
           "with_parameter"]

#: Driving periods left out before a Poincaré section's points.
TRANSIENT_PERIODS = 50
#: The oscillator's own parameters an orbit diagram may sweep, in the order offered.
BUILT_IN_PARAMETERS = ("A", "omega", "b", "k", "m")
#: Parameters that must stay above zero over the whole range.
POSITIVE = ("m", "omega")


def angle_wrap(osc: Oscillator) -> float | None:
    """2π when the forces repeat every 2π in x (a pendulum: x is an angle), else None.

    Points of a rotating pendulum are then folded into [−π, π) instead of
    running off along x.
    """
    x = np.linspace(-2.9, 3.3, 7)
    try:
        with np.errstate(all="ignore"):
            spring = np.asarray(osc.spring_force(x), dtype=float) * np.ones_like(x)
            shifted = np.asarray(osc.spring_force(x + 2 * math.pi), dtype=float) * np.ones_like(x)
            damping = np.asarray(osc.damping_force(0.7, x), dtype=float) * np.ones_like(x)
            damping_shifted = np.asarray(osc.damping_force(0.7, x + 2 * math.pi), dtype=float) * np.ones_like(x)
    except (ValueError, ArithmeticError):
        return None
    if not (np.isfinite(spring).all() and np.isfinite(shifted).all()):
        return None
    varies = np.ptp(spring) > 1e-9 * (1.0 + np.abs(spring).max())
    repeats = np.allclose(spring, shifted, rtol=1e-9, atol=1e-12) and np.allclose(
        damping, damping_shifted, rtol=1e-9, atol=1e-12, equal_nan=True)
    return 2 * math.pi if varies and repeats else None


def _driven(osc: Oscillator) -> bool:
    return osc.omega > 0 and osc.is_driven


# -- the Poincaré section ------------------------------------------------------------
def sections_of(osc: Oscillator, starts: list[tuple[float, float]], periods: int,
                progress: Progress | None = None) -> list[tuple[np.ndarray, np.ndarray]]:
    """The section of each start, one orbit at a time (bounded memory, cancellable between orbits)."""
    sections = []
    for number, (x0, v0) in enumerate(starts):
        if progress is not None:
            progress(number / max(len(starts), 1))
        sections.extend(poincare_section(osc, [x0], [v0], periods=periods, transient=TRANSIENT_PERIODS))
    return sections


@product(reads=("oscillator", "run.x0", "run.v0", "panels.poincare.periods"),
         cost=lambda doc, view: float("inf") if _driven(doc.oscillator) else 0.0)
def poincare(doc: Session, view, progress: Progress) -> list[tuple[np.ndarray, np.ndarray]] | None:
    """The main orbit's section and one per clicked start (``view``); None without periodic driving."""
    osc, run = doc.oscillator, doc.run
    if not _driven(osc):
        return None
    starts = [(run.x0, run.v0), *(view or ())]
    return sections_of(osc, starts, doc.panels.poincare.periods, progress)


# -- the orbit diagram ----------------------------------------------------------------
def with_parameter(osc: Oscillator, name: str, value: float) -> Oscillator:
    """``osc`` with the parameter (or law constant) ``name`` set to ``value``."""
    if name in BUILT_IN_PARAMETERS:
        return dataclasses.replace(osc, **{name: value})
    return dataclasses.replace(osc, constants={**osc.constants, name: value})


def parameter_value(osc: Oscillator, name: str) -> float:
    return float(getattr(osc, name)) if name in BUILT_IN_PARAMETERS else float(osc.constants[name])


def default_range(name: str, value: float) -> tuple[float, float]:
    """A range around the current value (±25 %), or from 0 to 1 when it is 0; positive where it must be."""
    if value == 0.0:
        return (0.01, 1.0) if name in POSITIVE else (0.0, 1.0)
    half = 0.25 * abs(value)
    return float(f"{value - half:.3g}"), float(f"{value + half:.3g}")


def orbit_range(doc: Session) -> tuple[float, float]:
    """The orbit diagram's range: the one set, else a range around the parameter's current value."""
    settings = doc.panels.orbit
    if settings.value_range is not None:
        return settings.value_range
    return default_range(settings.parameter, parameter_value(doc.oscillator, settings.parameter))


def _orbit_key(doc: Session) -> tuple:
    """The diagram does not depend on the swept parameter's own value (a click on it sets that value)."""
    settings = doc.panels.orbit
    osc = doc.oscillator
    if settings.parameter in BUILT_IN_PARAMETERS or settings.parameter in osc.constants:
        osc = with_parameter(osc, settings.parameter, 1.0)
    return settings, orbit_range(doc) if settings.value_range is None else None, osc, doc.run.x0, doc.run.v0


@product(reads=("oscillator", "run.x0", "run.v0", "panels.orbit"), key=_orbit_key, cost="background")
def orbit_diagram(doc: Session, view, progress: Progress):
    """The Poincaré points x at each value of the chosen parameter over its range."""
    from springlab.model import orbit_diagram as diagram

    settings, osc, run = doc.panels.orbit, doc.oscillator, doc.run
    low, high = orbit_range(doc)
    return diagram(osc, settings.parameter, np.linspace(low, high, settings.values), x0=run.x0, v0=run.v0,
                   transient=settings.transient, periods=settings.periods, restart=settings.restart,
                   wrap=angle_wrap(osc))


# -- basins and λ ------------------------------------------------------------------------
@product(reads=("oscillator", "panels.basins"), cost="background")
def basins(doc: Session, view, progress: Progress):
    """Which attractor each start of the grid over the region ``view`` ((x₀ range), (v₀ range)) ends on."""
    from springlab.model import basins as compute_basins

    xlim, ylim = view
    return compute_basins(doc.oscillator, xlim, ylim, doc.panels.basins.grid, wrap=angle_wrap(doc.oscillator))


@product(reads=("oscillator", "run.x0", "run.v0", "panels.spectrum.lyapunov_periods"), cost="background")
def lyapunov(doc: Session, view, progress: Progress):
    """The largest Lyapunov exponent of the motion from the start, over the periods set."""
    from springlab.model import lyapunov_exponent

    run = doc.run
    return lyapunov_exponent(doc.oscillator, run.x0, run.v0, periods=doc.panels.spectrum.lyapunov_periods)
