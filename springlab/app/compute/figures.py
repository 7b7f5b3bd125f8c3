"""The readout's figures: what the parameters mean, as the text the readout shows.

The numbers come from the model (``Oscillator`` properties,
``steady_state_amplitude``, ``find_equilibria`` and ``jacobian``). For
nonlinear laws they are those of the linearisation at the stable equilibrium
nearest the start (x₀, v₀), and the note says where, or that there is nothing
linear to describe. Computed with each frame; the readout only shows them.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from springlab.model import Oscillator, find_equilibria, jacobian, steady_state_amplitude
from springlab.model.equilibria import JACOBIAN_ABS_STEP, JACOBIAN_REL_STEP

__all__ = ["Figures", "figures_of", "Linearisation", "describe", "is_at_resonance", "linearised", "NOTE_TIP"]

#: ω within this fraction of the resonance frequency counts as "at resonance".
RESONANCE_BAND = 0.05
#: Damping ratio below which a resonance peak is sharp enough to call out.
LIGHT_DAMPING = 0.25
#: The note's tooltip: where the numbers of nonlinear laws come from, and what a driven system's equilibria are.
NOTE_TIP = ("These readouts use the linear theory. For nonlinear laws they are those of the linearisation at "
            "the stable equilibrium nearest the start (x₀, v₀), or \"—\" where the spring has no linear term. "
            "With driving, the numbers are those of the undriven oscillator; the equilibria marked in the phase "
            "plane are those of the field frozen at the field time t: they move as t changes and are not "
            "fixed points of the motion.")


def _number(value: float | None, unit: str = "", digits: int = 3) -> str:
    if value is None:
        return "—"
    if math.isinf(value):
        return "∞"
    text = f"{value:.{digits}f}"
    return f"{text} {unit}".rstrip()


def is_at_resonance(osc: Oscillator) -> bool:
    """Driven near the resonance frequency with light damping."""
    zeta = osc.damping_ratio
    w_r = osc.resonance_frequency
    if not osc.is_driven or zeta is None or w_r is None or zeta >= LIGHT_DAMPING or w_r == 0:
        return False
    return abs(osc.omega - w_r) <= RESONANCE_BAND * w_r


#: Half-width of the search for equilibria around x₀: at least this, or 10·|x₀| when that is wider.
SEARCH_HALF_WIDTH = 10.0
#: Most equilibria looked at, those nearest x₀ (a periodic law in a wide window has hundreds).
SEARCH_COUNT = 64
#: The stiffness is taken as zero when a slope over this many times the Jacobian's step differs by more
#: than ``ZERO_STIFFNESS_SPREAD`` of it: then all it measures is the curvature (a pure x³ spring gives ~1e-14).
WIDE_STEP = 16.0
ZERO_STIFFNESS_SPREAD = 0.01
#: Kinds of equilibrium near which small motions stay small.
STABLE_KINDS = ("stable node", "stable spiral", "centre")


@dataclass(frozen=True)
class Linearisation:
    """What the readout's numbers mean for nonlinear laws, and the one-line note that says so.

    ``oscillator`` is the linear oscillator matching the laws near the equilibrium at ``x``
    (``None`` when there is no equilibrium, or no linear restoring force there);
    ``stable`` is False when no equilibrium nearby is stable and the nearest one was taken.
    """

    x: float | None
    oscillator: Oscillator | None
    stable: bool
    note: str


def _acceleration_slope(osc: Oscillator, x: float, t: float, step: float) -> float:
    """∂a/∂x at (x, 0) by a central difference over ±``step``."""
    with np.errstate(all="ignore"):
        a = osc.rhs(np.array([[x + step, x - step], [0.0, 0.0]]), t)[1]
        return float((a[0] - a[1]) / ((x + step) - (x - step)))


def _stiffness(osc: Oscillator, x: float, t: float) -> tuple[float, float, bool]:
    """k_eff = −m·∂a/∂x and b_eff = −m·∂a/∂v at (x, 0), and whether k_eff is really zero.

    The Jacobian's central difference gives a pure cubic spring a stiffness of
    about step² (1e-14), not 0; a slope over a wider step then differs from it
    by a large factor, which a true linear term does not.
    """
    J = jacobian(osc, x, 0.0, t)
    k_eff, b_eff = -osc.m * float(J[1, 0]), -osc.m * float(J[1, 1])
    step = WIDE_STEP * max(JACOBIAN_REL_STEP * abs(x), JACOBIAN_ABS_STEP)
    wide = -osc.m * _acceleration_slope(osc, x, t, step)
    vanishes = k_eff == 0.0 or not math.isfinite(wide) or abs(wide - k_eff) > ZERO_STIFFNESS_SPREAD * abs(k_eff)
    return k_eff, b_eff, vanishes


def _restores(osc: Oscillator, x: float, t: float, reach: float) -> bool:
    """True when the force pushes the mass back towards x from both sides, ``reach`` away."""
    with np.errstate(all="ignore"):
        a = osc.rhs(np.array([[x - reach, x + reach], [0.0, 0.0]]), t)[1]
    return bool(a[0] > 0.0 > a[1])


def _place(x: float) -> str:
    return f"x = {0.0 if abs(x) < 5e-13 else x:.3g} m"


def linearised(osc: Oscillator, state: tuple[float, float] = (0.0, 0.0)) -> Linearisation:
    """Linearise nonlinear laws at the stable equilibrium nearest the state (x₀, v₀).

    The numbers of a linear oscillator (ω₀, ζ, Q) say how small motions about
    a rest state behave, so they are taken where the mass would settle from
    ``state``: the nearest stable equilibrium (every equilibrium lies on
    v = 0). A driven oscillator is linearised without its driving, since ω₀
    belongs to the free spring; a time-independent force stays, as a load
    that moves the rest state. An equilibrium whose spring has no linear term
    (``k*x**3``) gets no numbers, only that statement; when none nearby is
    stable the nearest is linearised and the note says it is unstable.
    """
    x0, _v0 = state
    driven = osc.is_driven
    free = dataclasses.replace(osc, forcing="0") if driven else osc
    reach = max(SEARCH_HALF_WIDTH, SEARCH_HALF_WIDTH * abs(x0))
    found = find_equilibria(free, (x0 - reach, x0 + reach), max_count=SEARCH_COUNT)
    if not found:
        return Linearisation(None, None, False, f"no equilibrium within {reach:.3g} m of x₀")
    judged = []
    for eq in found:
        k_eff, b_eff, vanishes = _stiffness(free, eq.x, 0.0)
        if not (math.isfinite(k_eff) and math.isfinite(b_eff)):
            continue
        holds = _restores(free, eq.x, 0.0, 1e-3 * max(1.0, abs(eq.x))) and b_eff >= 0 if vanishes else False
        stable = holds or (not vanishes and eq.kind in STABLE_KINDS)
        judged.append((abs(eq.x - x0), not stable, eq, k_eff, b_eff, vanishes))
    if not judged:
        return Linearisation(None, None, False, "no equilibrium to linearise at")
    stable_ones = [item for item in judged if not item[1]]
    _distance, _unstable, eq, k_eff, b_eff, vanishes = min(stable_ones or judged, key=lambda item: item[0])
    stable = bool(stable_ones)
    where = _place(eq.x)
    if vanishes:
        prefix = "" if stable else "no stable equilibrium; "
        return Linearisation(eq.x, None, stable, f"{prefix}no linear restoring force at {where}")
    try:  # a force that jumps there (dry friction's b·sign(v)) has a slope past what the model takes
        linear = Oscillator(m=osc.m, k=k_eff, b=b_eff)
    except ValueError:
        prefix = "" if stable else "no stable equilibrium; "
        return Linearisation(eq.x, None, stable, f"{prefix}no linear part at {where}: the force jumps there "
                                                 f"(slopes k = {k_eff:.3g}, b = {b_eff:.3g})")
    if stable:
        return Linearisation(eq.x, linear, True, f"nonlinear laws: linearised at {where}")
    return Linearisation(eq.x, linear, False, f"no stable equilibrium; linearised at the {eq.kind} at {where}")


def describe(osc: Oscillator, state: tuple[float, float] | None = None) -> dict[str, str]:
    """The readout's entries as text, keyed by the objectName suffix of each label.

    For nonlinear laws ω₀, ζ, Q and ω_r are those of the linearisation at the
    stable equilibrium nearest ``state`` = (x₀, v₀) (the origin when not
    given), and the "note" entry says where; with no linear restoring force
    there they are "—", never the huge figures a zero stiffness would give.
    The steady-state amplitude of nonlinear laws is left to the resonance
    panel's simulated sweeps.
    """
    note = ""
    amplitude = None
    driven = osc.is_driven
    constants = ", ".join(f"{name} = {value:.4g}" for name, value in osc.constants.items())
    if osc.has_default_laws:
        amplitude = steady_state_amplitude(osc) if osc.is_driven else None
    linear: Oscillator | None = osc
    why = ""
    if not osc.is_linear:
        found = linearised(osc, state if state is not None else (0.0, 0.0))
        linear, note = found.oscillator, found.note
        why = "no equilibrium" if found.x is None else "no linear restoring force"
    if constants:
        note = f"{note} · {constants}" if note else constants
    if amplitude is None:
        amplitude_text = "X(ω) = — (no driving)" if not driven else "X(ω): see Resonance"
    else:
        amplitude_text = f"X(ω) = {_number(amplitude, 'm')}"
    if linear is None:
        numbers = {"omega0": "ω₀ = —", "period": "T₀ = —", "zeta": f"ζ = —  ({why})", "quality": "Q = —",
                   "resonance": "ω_r = —"}
    else:
        numbers = {
            "omega0": f"ω₀ = {_number(linear.natural_frequency, 'rad/s')}",
            "period": f"T₀ = {_number(linear.period, 's', 2)}",
            "zeta": f"ζ = {_number(linear.damping_ratio)}  ({linear.regime})",
            "quality": f"Q = {_number(linear.quality_factor, digits=2)}",
            "resonance": f"ω_r = {_number(linear.resonance_frequency, 'rad/s')}",
        }
    return {
        "omega0": numbers["omega0"],
        "period": numbers["period"],
        "zeta": numbers["zeta"],
        "quality": numbers["quality"],
        "amplitude": amplitude_text,
        "resonance": numbers["resonance"],
        "note": note,
    }


@dataclass(frozen=True)
class Figures:
    """The readout's text by label (``describe``) and whether the resonance badge shows."""

    texts: Mapping[str, str]
    at_resonance: bool


def figures_of(osc: Oscillator, state: tuple[float, float] | None = None) -> Figures:
    """What the readout shows for ``osc`` started at ``state`` = (x₀, v₀)."""
    return Figures(describe(osc, state), osc.has_default_laws and is_at_resonance(osc))
