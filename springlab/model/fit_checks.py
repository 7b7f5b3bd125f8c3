"""What a fit refuses before it starts: names it does not know, and quantities the data cannot decide.

From free motion only ω₀ = √(k/m) and ζ = b/(2√(km)) are defined, so m, k
and b scale together unseen; without driving there is no ω or t0 to find;
an accelerometer does not see where equilibrium sits, a position sensor has
no accelerometer zero. Each refusal is a ``FitError`` whose sentence says
what to fix instead.
"""

from __future__ import annotations

from collections.abc import Iterable

import numpy as np

from .fit_model import OFFSET_NAMES, QUANTITIES, STATE_NAMES
from .oscillator import NUMBER_FIELDS, Oscillator

__all__ = ["FitError", "check_free", "fittable_names", "degenerate", "degenerate_message"]


class FitError(ValueError):
    """A fit that cannot be made as asked; ``str()`` is the whole sentence for the user."""


def fittable_names(osc: Oscillator, quantity: str) -> tuple[str, ...]:
    """Every name a fit of ``osc`` to a recording of ``quantity`` ("x" or "a") may free."""
    offset = "x_eq" if quantity == "x" else "a_offset"
    return (*NUMBER_FIELDS, *osc.constants, *STATE_NAMES, offset, "t0")


def _described(name: str) -> str:
    return f"{name} ({QUANTITIES[name]})" if name in QUANTITIES else f"{name} (a constant of the laws)"


def check_free(osc: Oscillator, quantity: str, free: object, samples: int) -> tuple[str, ...]:
    """``free`` as a tuple of distinct known names, or ``FitError`` saying what is wrong and what is allowed."""
    if isinstance(free, str):
        free = [part.strip() for part in free.split(",") if part.strip()]
    try:
        names = tuple(free)  # type: ignore[arg-type]
    except TypeError:
        raise FitError(f"free must be a sequence of names such as ('k', 'b', 'x0', 'v0'); got {free!r}") from None
    allowed = fittable_names(osc, quantity)
    for name in names:
        if not isinstance(name, str) or name not in allowed:
            if name in OFFSET_NAMES:
                raise FitError(_wrong_offset(str(name), quantity))
            raise FitError(f"{name!r} is not a quantity of this fit; the free quantities may be any of "
                           f"{', '.join(allowed)}")
    if len(set(names)) != len(names):
        twice = next(name for name in names if names.count(name) > 1)
        raise FitError(f"{twice} is named twice in free; name each quantity once")
    if not names:
        raise FitError("nothing is free: name at least one quantity to fit, e.g. k")
    if samples <= len(names):
        raise FitError(f"{len(names)} free quantities need more than {len(names)} samples; the recording has "
                       f"{samples}")
    _check_decidable(osc, set(names))
    return names


def _wrong_offset(name: str, quantity: str) -> str:
    if name == "x_eq":
        return ("x_eq cannot be found from an accelerometer: it does not see where equilibrium sits; free "
                "a_offset, its reading at rest, instead")
    return "a_offset belongs to an accelerometer's recording; for positions free x_eq, where equilibrium sits"


def _check_decidable(osc: Oscillator, free: set[str]) -> None:
    default_forcing = osc._is_default("forcing")
    driven = osc.is_driven or (default_forcing and "A" in free and osc.omega != 0.0)
    if {"m", "k", "b"} <= free:
        if not driven:
            raise FitError("m, k and b cannot all be found from free motion: fix one (usually m, weighed)")
        if default_forcing and "A" in free:
            raise FitError("m, k, b and A cannot all be found: scaled together they give the same motion; fix "
                           "one (usually m, weighed)")
    if not driven:
        for name in ("omega", "t0"):
            if name in free:
                what = "the driving's frequency" if name == "omega" else "the driving's clock"
                raise FitError(f"{name} cannot be found from free motion ({what}, and there is no driving): "
                               "fix it, or give the oscillator its driving (A and omega)")
        if "A" in free and default_forcing:
            raise FitError("A cannot be found without a driving frequency: give omega (fixed or free, not 0)")


def degenerate(jacobian: np.ndarray, names: Iterable[str], tolerance: float = 1e-5) -> list[str] | None:
    """The free quantities the data cannot tell apart, or ``None`` when each is decided.

    The Jacobian's columns, scaled to unit length, are nearly dependent
    when their smallest singular value is below ``tolerance`` times the
    largest; the names returned weigh most in that combination. Finite
    differences leave about 1e-6 where two quantities act exactly alike;
    two columns whose cosine is c give √(1 − c), above 1e-5 up to
    c = 1 − 1e-10, far past any correlation a fit could still report.
    """
    names = list(names)
    norms = np.linalg.norm(jacobian, axis=0)
    dead = [name for name, norm in zip(names, norms, strict=True) if not norm > 0.0]
    if dead:
        return dead
    _, singular, vt = np.linalg.svd(jacobian / norms, full_matrices=False)
    if singular[-1] >= tolerance * singular[0]:
        return None
    weights = np.abs(vt[-1])
    return [name for name, weight in zip(names, weights, strict=True) if weight > 0.2 * weights.max()]


def degenerate_message(names: list[str]) -> str:
    """The sentence for quantities ``degenerate`` found."""
    listed = ", ".join(_described(name) for name in names)
    if len(names) == 1:
        return (f"{listed} does not change the motion this recording shows, so it cannot be found: fix it, "
                "or record a motion that depends on it")
    return (f"{listed} change the motion in the same way here, so they cannot all be found from this "
            "recording: fix one of them")
