"""The lesson's cases as named starting points, plain data with no Qt.

Names, descriptions and run settings need nothing else, so ``springlab
--list-presets`` reads them without loading the numerical model (numpy and
numba, most of a start): each preset's ``Oscillator`` is built from its
keyword arguments the first time ``preset.oscillator`` is read.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from springlab.model import Oscillator

__all__ = ["RunSettings", "Preset", "PRESETS", "DEFAULT_PRESET", "find_preset"]

LESSON_T = 12 * math.pi
LESSON_DT = LESSON_T / 5000


@dataclass(frozen=True)
class RunSettings:
    """How to run a trajectory: initial state, duration, time step and scheme."""

    x0: float = 1.0
    v0: float = 0.0
    t_end: float = LESSON_T
    dt: float = LESSON_DT
    scheme: str = "euler-cromer"


@dataclass(frozen=True)
class Preset:
    """A named oscillator and run settings, as one of the lesson's figures.

    ``laws`` are the ``Oscillator`` keyword arguments as (name, value) pairs; the
    ``oscillator`` itself is made (once) when first read.
    """

    name: str
    description: str
    laws: tuple[tuple[str, object], ...]
    run: RunSettings
    _oscillator: Oscillator | None = field(default=None, init=False, repr=False, compare=False)

    @property
    def oscillator(self) -> Oscillator:
        if self._oscillator is None:
            from springlab.model import Oscillator

            object.__setattr__(self, "_oscillator", Oscillator(**dict(self.laws)))
        return self._oscillator


def _laws(**values: object) -> tuple[tuple[str, object], ...]:
    return tuple(values.items())


PRESETS: tuple[Preset, ...] = (
    Preset("Damped", "Linear damping, no driving: the oscillation dies down (lesson, Fig. 4.27).",
           _laws(m=1.0, k=1.0, b=0.3), RunSettings()),
    Preset("Driven", "Damped and driven at ω = 3: the driving takes over (lesson, Fig. 4.28).",
           _laws(m=1.0, k=1.0, b=0.3, A=0.5, omega=3.0), RunSettings()),
    Preset("Resonance", "Light damping, driven at the natural frequency: the amplitude grows (Fig. 4.29).",
           _laws(m=1.0, k=1.0, b=0.1, A=0.5, omega=1.0), RunSettings()),
    Preset("Phase plane, damped", "The lesson's phase-plane case: a spiral into the origin.",
           _laws(m=1.0, k=1.0, b=0.3), RunSettings(x0=3.0, v0=3.0)),
    Preset("Phase plane, undamped", "No damping: a closed orbit around the origin.",
           _laws(m=1.0, k=1.0, b=0.0), RunSettings(x0=3.0, v0=3.0)),
    Preset("Duffing, hardening", "A stiffening spring driven near resonance: sweep ω both ways to see the jump.",
           _laws(m=1.0, k=1.0, b=0.1, A=0.3, omega=1.4, spring="k*x + 0.5*x**3"),
           RunSettings(x0=0.0, v0=0.0, t_end=120.0, dt=0.01, scheme="rk4")),
    Preset("Duffing, period 1", "Moderate driving: the Poincaré section settles on a single point.",
           _laws(m=1.0, k=1.0, b=0.3, A=0.5, omega=1.2, spring="k*x + 0.2*x**3"),
           RunSettings(x0=1.0, v0=0.0, t_end=80.0, dt=0.01, scheme="rk4")),
    Preset("Ueda, chaotic", "Ueda's oscillator x'' + 0.05x' + x³ = 7.5 cos t: a strange attractor.",
           _laws(m=1.0, k=1.0, b=0.05, A=7.5, omega=1.0, spring="k*x**3", forcing="A*cos(omega*t)"),
           RunSettings(x0=2.5, v0=0.0, t_end=150.0, dt=0.01, scheme="rk4")),
    Preset("Pendulum", "A damped pendulum started near the top: k·sin(x) instead of k·x.",
           _laws(m=1.0, k=1.0, b=0.1, spring="k*sin(x)"),
           RunSettings(x0=3.0, v0=0.0, t_end=60.0, dt=0.01, scheme="rk4")),
)

DEFAULT_PRESET = PRESETS[0]


def find_preset(name: str) -> Preset:
    """The preset called ``name`` (case and spacing ignored), or ``ValueError`` listing them."""
    wanted = " ".join(name.replace(",", " ").split()).lower()
    for preset in PRESETS:
        if " ".join(preset.name.replace(",", " ").split()).lower() == wanted:
            return preset
    names = ", ".join(repr(p.name) for p in PRESETS)
    raise ValueError(f"preset must be one of {names}; got {name!r}")
