"""The lesson's cases as named starting points, plain data with no Qt."""

from __future__ import annotations

import math
from dataclasses import dataclass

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
    """A named oscillator and run settings, as one of the lesson's figures."""

    name: str
    description: str
    oscillator: Oscillator
    run: RunSettings


PRESETS: tuple[Preset, ...] = (
    Preset("Damped", "Linear damping, no driving: the oscillation dies down (lesson, Fig. 4.27).",
           Oscillator(m=1.0, k=1.0, b=0.3), RunSettings()),
    Preset("Driven", "Damped and driven at ω = 3: the driving takes over (lesson, Fig. 4.28).",
           Oscillator(m=1.0, k=1.0, b=0.3, A=0.5, omega=3.0), RunSettings()),
    Preset("Resonance", "Light damping, driven at the natural frequency: the amplitude grows (Fig. 4.29).",
           Oscillator(m=1.0, k=1.0, b=0.1, A=0.5, omega=1.0), RunSettings()),
    Preset("Phase plane, damped", "The lesson's phase-plane case: a spiral into the origin.",
           Oscillator(m=1.0, k=1.0, b=0.3), RunSettings(x0=3.0, v0=3.0)),
    Preset("Phase plane, undamped", "No damping: a closed orbit around the origin.",
           Oscillator(m=1.0, k=1.0, b=0.0), RunSettings(x0=3.0, v0=3.0)),
    Preset("Duffing, hardening", "A stiffening spring driven near resonance: sweep ω both ways to see the jump.",
           Oscillator(m=1.0, k=1.0, b=0.1, A=0.3, omega=1.4, spring="k*x + 0.5*x**3"),
           RunSettings(x0=0.0, v0=0.0, t_end=120.0, dt=0.01, scheme="rk4")),
    Preset("Duffing, period 1", "Moderate driving: the Poincaré section settles on a single point.",
           Oscillator(m=1.0, k=1.0, b=0.3, A=0.5, omega=1.2, spring="k*x + 0.2*x**3"),
           RunSettings(x0=1.0, v0=0.0, t_end=80.0, dt=0.01, scheme="rk4")),
    Preset("Ueda, chaotic", "Ueda's oscillator x'' + 0.05x' + x³ = 7.5 cos t: a strange attractor.",
           Oscillator(m=1.0, k=1.0, b=0.05, A=7.5, omega=1.0, spring="k*x**3", forcing="A*cos(omega*t)"),
           RunSettings(x0=2.5, v0=0.0, t_end=150.0, dt=0.01, scheme="rk4")),
    Preset("Pendulum", "A damped pendulum started near the top: k·sin(x) instead of k·x.",
           Oscillator(m=1.0, k=1.0, b=0.1, spring="k*sin(x)"),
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
