"""The ω slider's scale: finest at ω₀ = √(k/m), so a lightly damped resonance peak spans many pixels.

A linear slider over 0 … 5 rad/s in a side column at 1024 × 768 gives the
peak of b = 0.1 (about b/m = 0.1 rad/s wide) 1 to 3 pixels. This scale
covers 0 … 2ω₀ and maps a position p of N to ω₀·(1 + sinh(a·s)/sinh(a))
with s = 2p/N − 1: at ω₀ it is sinh(a)/a (4.1) times finer than a linear
slider of that range, towards 0 and 2ω₀ coarser. The range follows ω₀ as k
and m change; the spin box beside the slider still takes any ω it allows.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from springlab.app.state.specs import SPECS, ParameterSpec

__all__ = ["OmegaSliderSpec", "omega_slider_spec", "OMEGA_SLIDER_STEPS", "SHARPNESS"]

#: Positions of the ω slider: a step of the keyboard's arrows is about 0.001·ω₀ near ω₀, the spin box's last digit
#: at ω₀ = 1 (for a lower ω₀ neighbouring positions may show the same value).
OMEGA_SLIDER_STEPS = 500
#: How much finer than linear the scale is at ω₀ (sinh(a)/a), against coarser ends.
SHARPNESS = 3.3
#: ω₀ the scale centres on when √(k/m) is not a frequency (k ≤ 0, a mass-free limit, NaN).
FALLBACK_CENTRE = 1.0


@dataclass(frozen=True)
class OmegaSliderSpec(ParameterSpec):
    """The ω editor with a slider over 0 … 2·``centre``, finest at ``centre``."""

    centre: float = FALLBACK_CENTRE

    @property
    def slider_steps(self) -> int:
        return OMEGA_SLIDER_STEPS

    def to_slider(self, value: float) -> int:
        """The slider position for ``value``, clamped to the slider's ends (any float, even inf or NaN)."""
        relative = (value / self.centre - 1.0) * math.sinh(SHARPNESS)
        if not relative > -math.sinh(SHARPNESS):  # at or below 0, or NaN
            return 0
        if relative >= math.sinh(SHARPNESS):
            return OMEGA_SLIDER_STEPS
        s = math.asinh(relative) / SHARPNESS
        return min(max(round((s + 1.0) / 2.0 * OMEGA_SLIDER_STEPS), 0), OMEGA_SLIDER_STEPS)

    def from_slider(self, position: int) -> float:
        s = 2.0 * position / OMEGA_SLIDER_STEPS - 1.0
        value = self.centre * (1.0 + math.sinh(SHARPNESS * s) / math.sinh(SHARPNESS))
        return round(min(max(value, 0.0), self.slider_range[1]), self.decimals)


def omega_slider_spec(natural_frequency: float | None) -> OmegaSliderSpec:
    """The ω editor for an oscillator of ω₀ = ``natural_frequency`` (None for an inverted spring)."""
    centre = natural_frequency if natural_frequency is not None and math.isfinite(natural_frequency) else 0.0
    low, high = SPECS["omega"].limits
    if not centre > 0.0:
        centre = FALLBACK_CENTRE
    centre = min(max(centre, 0.01), high / 2.0)  # 0 … 2ω₀ within what the spin box takes
    base = SPECS["omega"]
    tip = (f"{base.tooltip} The slider covers 0 … 2ω₀ = {2 * centre:.3g} rad/s, finest near ω₀; "
           f"type any ω from {low:g} to {high:g} in the box.")
    return OmegaSliderSpec(base.name, base.symbol, base.unit, (0.0, 2.0 * centre), base.limits, base.step,
                           base.decimals, tip, centre=centre)
