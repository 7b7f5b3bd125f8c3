"""What each editable quantity is: symbol, unit, ranges, step and help text."""

from __future__ import annotations

import math
from dataclasses import dataclass

__all__ = ["ParameterSpec", "OSCILLATOR_SPECS", "RUN_SPECS", "SPECS", "constant_spec", "check_constant_range",
           "CONSTANT_LIMITS"]


@dataclass(frozen=True)
class ParameterSpec:
    """An editable number: the slider covers ``slider_range``, the spin box ``limits``."""

    name: str
    symbol: str
    unit: str
    slider_range: tuple[float, float]
    limits: tuple[float, float]
    step: float
    decimals: int
    tooltip: str

    @property
    def label(self) -> str:
        return f"{self.symbol} [{self.unit}]" if self.unit else self.symbol

    @property
    def slider_steps(self) -> int:
        low, high = self.slider_range
        return round((high - low) / self.step)

    def to_slider(self, value: float) -> int:
        """The slider position for ``value``, clamped to the slider's ends (any float, even inf or NaN)."""
        low, _ = self.slider_range
        steps = self.slider_steps
        position = (value - low) / self.step
        if not position > 0:  # below the start, or NaN
            return 0
        return steps if position >= steps else min(round(position), steps)

    def from_slider(self, position: int) -> float:
        return round(self.slider_range[0] + position * self.step, self.decimals)


OSCILLATOR_SPECS: tuple[ParameterSpec, ...] = (
    ParameterSpec("m", "m", "kg", (0.1, 10.0), (0.01, 1000.0), 0.01, 3,
                  "Mass m [kg]: heavier masses oscillate more slowly (ω₀ = √(k/m)). Must be > 0."),
    ParameterSpec("k", "k", "N/m", (0.0, 10.0), (-100.0, 1000.0), 0.01, 3,
                  "Spring constant k [N/m]: the restoring force is −k·x. "
                  "Type a negative value for an inverted spring."),
    ParameterSpec("b", "b", "N·s/m", (0.0, 3.0), (-10.0, 100.0), 0.001, 3,
                  "Damping coefficient b [N·s/m]: the friction force is −b·v. "
                  "Critical damping is b = 2√(k·m)."),
    ParameterSpec("A", "A", "N", (0.0, 5.0), (-100.0, 100.0), 0.01, 3,
                  "Driving amplitude A [N] of the force F(t) = A·sin(ω·t). 0 switches the driving off."),
    ParameterSpec("omega", "ω", "rad/s", (0.0, 5.0), (0.0, 100.0), 0.001, 3,
                  "Driving frequency ω [rad/s]. Resonance is near ω₀ = √(k/m) when damping is light."),
)

RUN_SPECS: tuple[ParameterSpec, ...] = (
    ParameterSpec("x0", "x₀", "m", (-5.0, 5.0), (-1000.0, 1000.0), 0.01, 3,
                  "Initial position x₀ [m] at t = 0."),
    ParameterSpec("v0", "v₀", "m/s", (-5.0, 5.0), (-1000.0, 1000.0), 0.01, 3,
                  "Initial velocity v₀ [m/s] at t = 0."),
    ParameterSpec("t_end", "T", "s", (1.0, 200.0), (0.01, 10000.0), 0.1, 3,
                  "Duration T [s] of the run."),
    ParameterSpec("dt", "dt", "s", (0.0001, 0.5), (0.00001, 10.0), 0.0001, 5,
                  "Time step dt [s]. Smaller is more accurate and slower; "
                  "Euler needs small steps to stay stable."),
)

SPECS: dict[str, ParameterSpec] = {spec.name: spec for spec in OSCILLATOR_SPECS + RUN_SPECS}


#: What a law's own constant may be typed as; its slider covers a range the user can change.
CONSTANT_LIMITS = (-1e6, 1e6)
CONSTANT_SLIDER_STEPS = 1000


def check_constant_range(low: float, high: float) -> None:
    """Refuse, in words, a slider range for a constant that its editor cannot cover (``ValueError``).

    Allowed: finite ends within ``CONSTANT_LIMITS``, low < high, and a width that
    its ``CONSTANT_SLIDER_STEPS`` steps can resolve (each step a normal float that
    the three to six decimals of the spin box can show).
    """
    limit = CONSTANT_LIMITS[1]
    if not (math.isfinite(low) and math.isfinite(high)):
        raise ValueError(f"the range must be two finite numbers; got {low!r} … {high!r}")
    if not (CONSTANT_LIMITS[0] <= low <= limit and CONSTANT_LIMITS[0] <= high <= limit):
        raise ValueError(f"the range must lie within {CONSTANT_LIMITS[0]:g} … {limit:g}; got {low!r} … {high!r}")
    if not low < high:
        raise ValueError(f"the low end must be below the high end (low < high); got {low!r} … {high!r}")
    if (high - low) / CONSTANT_SLIDER_STEPS < MIN_CONSTANT_STEP:
        raise ValueError(f"the range must be at least {MIN_CONSTANT_STEP * CONSTANT_SLIDER_STEPS:g} wide "
                         f"(its {CONSTANT_SLIDER_STEPS} steps must show in the spin box); got {low!r} … {high!r}")


#: The smallest slider step of a constant: the spin box shows at most six decimals.
MIN_CONSTANT_STEP = 1e-6


def constant_spec(name: str, value: float, slider_range: tuple[float, float] | None = None) -> ParameterSpec:
    """The editor of a formula's own constant: by default a slider over −10 … 10, widened to hold ``value``.

    Never raises for a finite ``value``: the default range stops at ``CONSTANT_LIMITS``, and a
    ``slider_range`` that ``check_constant_range`` refuses is replaced by the default.
    """
    if slider_range is not None:
        try:
            check_constant_range(*slider_range)
        except (ValueError, TypeError):
            slider_range = None
    if slider_range is None:
        reach = min(max(10.0, 2.0 * abs(value)), CONSTANT_LIMITS[1]) if math.isfinite(value) else 10.0
        slider_range = (-reach, reach)
    low, high = slider_range
    step = (high - low) / CONSTANT_SLIDER_STEPS
    decimals = max(3, min(6, 1 - math.floor(math.log10(step)) if step > 0 else 3))
    return ParameterSpec(name, name, "", (low, high), CONSTANT_LIMITS, step, decimals,
                         f"{name}: a constant of your force law. Right-click the slider to change its range.")
