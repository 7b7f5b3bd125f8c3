"""The lesson's cases as named starting points, plain data with no Qt.

Names and descriptions need nothing else, so ``springlab --list-presets``
reads them without loading the numerical model (numpy and numba, most of a
start): each preset's ``Oscillator`` and ``RunSettings`` are built from
their keyword arguments the first time they are read.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from springlab.model import Oscillator, RunSettings

__all__ = ["Preset", "PRESETS", "DEFAULT_PRESET", "find_preset", "LESSON_DT"]

#: The lesson's time step (its run: 12π s in 5,000 steps, the defaults of ``RunSettings``).
LESSON_DT = 12 * math.pi / 5000


@dataclass(frozen=True)
class Preset:
    """A named oscillator and run settings, as one of the lesson's figures.

    ``laws`` are the ``Oscillator`` keyword arguments as (name, value) pairs; the
    ``oscillator`` itself is made (once) when first read.
    """

    name: str
    description: str
    laws: tuple[tuple[str, object], ...]
    run_values: tuple[tuple[str, object], ...] = ()
    _oscillator: Oscillator | None = field(default=None, init=False, repr=False, compare=False)
    _run: RunSettings | None = field(default=None, init=False, repr=False, compare=False)

    @property
    def oscillator(self) -> Oscillator:
        if self._oscillator is None:
            from springlab.model import Oscillator

            object.__setattr__(self, "_oscillator", Oscillator(**dict(self.laws)))
        return self._oscillator

    @property
    def run(self) -> RunSettings:
        if self._run is None:
            from springlab.model import RunSettings

            object.__setattr__(self, "_run", RunSettings(**dict(self.run_values)))
        return self._run


def _values(**values: object) -> tuple[tuple[str, object], ...]:
    return tuple(values.items())



PRESETS: tuple[Preset, ...] = (
    Preset("Damped", "Linear damping, no driving: the oscillation dies down (lesson, Fig. 4.27).",
           _values(m=1.0, k=1.0, b=0.3), _values()),
    Preset("Driven", "Damped and driven at ω = 3: the driving takes over (lesson, Fig. 4.28).",
           _values(m=1.0, k=1.0, b=0.3, A=0.5, omega=3.0), _values()),
    Preset("Resonance", "Light damping, driven at the natural frequency: the amplitude grows (Fig. 4.29).",
           _values(m=1.0, k=1.0, b=0.1, A=0.5, omega=1.0), _values()),
    Preset("Phase plane, damped", "The lesson's phase-plane case: a spiral into the origin.",
           _values(m=1.0, k=1.0, b=0.3), _values(x0=3.0, v0=3.0)),
    Preset("Phase plane, undamped", "No damping: a closed orbit around the origin.",
           _values(m=1.0, k=1.0, b=0.0), _values(x0=3.0, v0=3.0)),
    Preset("Duffing, hardening", "A stiffening spring driven near resonance: sweep ω both ways to see the jump.",
           _values(m=1.0, k=1.0, b=0.1, A=0.3, omega=1.4, spring="k*x + 0.5*x**3"),
           _values(x0=0.0, v0=0.0, t_end=120.0, dt=0.01, scheme="rk4")),
    Preset("Duffing, period 1", "Moderate driving: the Poincaré section settles on a single point.",
           _values(m=1.0, k=1.0, b=0.3, A=0.5, omega=1.2, spring="k*x + 0.2*x**3"),
           _values(x0=1.0, v0=0.0, t_end=80.0, dt=0.01, scheme="rk4")),
    Preset("Ueda, chaotic", "Ueda's oscillator x'' + 0.05x' + x³ = 7.5 cos t: a strange attractor.",
           _values(m=1.0, k=1.0, b=0.05, A=7.5, omega=1.0, spring="k*x**3", forcing="A*cos(omega*t)"),
           _values(x0=2.5, v0=0.0, t_end=150.0, dt=0.01, scheme="rk4")),
    Preset("Pendulum", "A damped pendulum started near the top: k·sin(x) instead of k·x.",
           _values(m=1.0, k=1.0, b=0.1, spring="k*sin(x)"),
           _values(x0=3.0, v0=0.0, t_end=60.0, dt=0.01, scheme="rk4")),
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
