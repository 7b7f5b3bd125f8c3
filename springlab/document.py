"""The session document: everything a window shows and a session file keeps, as one immutable value.

One definition serves the live state and the file: the app's store holds a
``Session`` and saving writes it (``springlab.session``); nothing is copied
field by field between two shapes. Each part checks itself when it is made
(``__post_init__``), with a message naming the setting and what is allowed,
so the store, a widget and the file reader refuse the same values. Plain
Python over ``springlab.model``: no Qt.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field

from springlab.model import SCHEMES, Measurement, Oscillator
from springlab.model.run import RunSettings

__all__ = [
    "SeedRecord",
    "RunRecord",
    "ViewRecord",
    "PhaseOptions",
    "Display",
    "PoincareSettings",
    "BasinsSettings",
    "OrbitSettings",
    "SpectrumSettings",
    "ComparisonSettings",
    "PlaybackSettings",
    "FitSettings",
    "PanelSettings",
    "ConstantRange",
    "Session",
    "DEFAULT_WORKSPACE",
    "MAX_BASINS_GRID",
    "COMPARISON_DT_RANGE",
    "MAX_SESSION_SAMPLES",
    "MAX_FIT_FREE",
]

#: The workspace a new window opens in.
DEFAULT_WORKSPACE = "phase_plane"
#: Largest basins grid (starts per side).
MAX_BASINS_GRID = 1000
#: The time steps the scheme comparison offers [s].
COMPARISON_DT_RANGE = (0.001, 0.5)
#: Largest magnitude a constant slider's end may have, and the narrowest range it may cover.
MAX_CONSTANT_RANGE = 1e6
MIN_CONSTANT_WIDTH = 1e-3  # 1000 slider steps, each one the spin box can show
#: Most samples of a measurement a session embeds: a phone at 100 Hz for a quarter of an hour.
MAX_SESSION_SAMPLES = 100_000
#: Most names a fit may free (every parameter, the state, the offsets and the laws' constants).
MAX_FIT_FREE = 40


def _whole(name: str, value: object, low: int, high: int) -> None:
    if isinstance(value, bool) or not isinstance(value, int) or not low <= value <= high:
        raise ValueError(f"{name} must be a whole number from {low:,} to {high:,}; got {value!r}")


def _flag(name: str, value: object) -> None:
    if not isinstance(value, bool):
        raise ValueError(f"{name} must be true or false; got {value!r}")


def _span(name: str, value: object, *, limit: float = 1e12, min_width: float = 0.0) -> None:
    """``value`` is ``None`` (chosen by the app) or an increasing pair of finite numbers."""
    if value is None:
        return
    if (not isinstance(value, tuple) or len(value) != 2
            or not all(isinstance(v, int | float) and not isinstance(v, bool) for v in value)):
        raise ValueError(f"{name} must be a pair (from, to) of numbers; got {value!r}")
    low, high = value
    if not (math.isfinite(low) and math.isfinite(high) and -limit <= low < high <= limit):
        raise ValueError(f"{name} must go from a smaller to a larger number within ±{limit:g}; "
                         f"got [{low!r}, {high!r}]")
    if not math.isfinite(high - low) or high - low <= max(abs(low), abs(high)) * 1e-12 or high - low < min_width:
        wide = f"at least {min_width:g} wide" if min_width else "wider than the rounding of its ends"
        raise ValueError(f"{name} must be {wide}; got [{low!r}, {high!r}]")


@dataclass(frozen=True)
class SeedRecord:
    """A seeded initial condition and its palette slot (colour, then dash pattern).

    ``id`` names a seed in the running window (the views key their curves by
    it); it is no part of the value: two seeds that differ only in ``id`` are
    equal, and the file does not keep it.
    """

    x0: float
    v0: float
    direction: str = "forward"
    style: int = 0
    visible: bool = True
    id: int = field(default=0, compare=False)


#: The run of a session is the model's ``RunSettings``, validated by the same one rule for steps.
RunRecord = RunSettings


@dataclass(frozen=True)
class ViewRecord:
    """One plot's visible ranges; ``automatic`` means the app fits them to the data."""

    x: tuple[float, float]
    y: tuple[float, float]
    automatic: bool = True


@dataclass(frozen=True)
class PhaseOptions:
    """The phase plane's panel choices."""

    field: bool = True
    density: int = 25
    scaled: bool = False
    nullclines: bool = False
    equilibria: bool = True
    manifolds: bool = False
    field_time: float = 0.0


@dataclass(frozen=True)
class Display:
    """How the window looks: plot theme, presentation zoom, the workspace it is arranged as and its open docks.

    ``docks`` names the docks that are open (``None``: as the workspace arranges them). It is the
    window's layout, which the app keeps with the window's geometry in its settings, not in a session
    file: a session opened on another screen is arranged as its workspace.
    """

    theme: str = "light"
    zoom: float = 1.0
    workspace: str = DEFAULT_WORKSPACE
    docks: tuple[str, ...] | None = None


@dataclass(frozen=True)
class PoincareSettings:
    """The Poincaré panel: driving periods sampled per orbit."""

    periods: int = 400

    def __post_init__(self) -> None:
        _whole("Poincaré periods", self.periods, 20, 3000)


@dataclass(frozen=True)
class BasinsSettings:
    """The basins panel: starts per side and the region; ``None`` ranges follow the phase plane."""

    grid: int = 200
    x_range: tuple[float, float] | None = None
    v_range: tuple[float, float] | None = None

    def __post_init__(self) -> None:
        _whole("The basins grid", self.grid, 10, MAX_BASINS_GRID)
        _span("The basins x₀ range", self.x_range)
        _span("The basins v₀ range", self.v_range)


@dataclass(frozen=True)
class OrbitSettings:
    """The orbit diagram: which parameter changes, over what range, and how it is sampled."""

    parameter: str = "A"
    value_range: tuple[float, float] | None = None
    values: int = 200
    periods: int = 100
    transient: int = 200
    restart: bool = False

    def __post_init__(self) -> None:
        if not isinstance(self.parameter, str) or not 0 < len(self.parameter) <= 40:
            raise ValueError(f"The orbit diagram's parameter must be a name; got {self.parameter!r}")
        _span("The orbit diagram's range", self.value_range)
        _whole("The orbit diagram's values", self.values, 2, 2000)
        _whole("The orbit diagram's periods", self.periods, 1, 2000)
        _whole("The orbit diagram's transient", self.transient, 0, 10_000)
        _flag("Restart each", self.restart)


@dataclass(frozen=True)
class SpectrumSettings:
    """The spectrum panel: the share of the run left out, and the periods λ averages over."""

    skip_percent: int = 50
    lyapunov_periods: int = 2000

    def __post_init__(self) -> None:
        _whole("The spectrum's skipped share", self.skip_percent, 0, 90)
        _whole("The λ periods", self.lyapunov_periods, 100, 100_000)


@dataclass(frozen=True)
class ComparisonSettings:
    """The scheme comparison: which schemes run side by side, at which time step."""

    schemes: tuple[str, ...] = ("euler", "euler-cromer")
    dt: float = 0.1

    def __post_init__(self) -> None:
        unknown = [name for name in self.schemes if name not in SCHEMES]
        if not isinstance(self.schemes, tuple) or unknown:
            raise ValueError(f"The compared schemes must be among {', '.join(SCHEMES)}; got {self.schemes!r}")
        low, high = COMPARISON_DT_RANGE
        if not isinstance(self.dt, int | float) or isinstance(self.dt, bool) or not low <= self.dt <= high:
            raise ValueError(f"The comparison's dt must be from {low:g} s to {high:g} s; got {self.dt!r}")


@dataclass(frozen=True)
class PlaybackSettings:
    """The classroom animation: whether it loops, and whether the plots show its time cursor."""

    loop: bool = False
    time_cursor: bool = True

    def __post_init__(self) -> None:
        _flag("Loop", self.loop)
        _flag("Time cursor", self.time_cursor)


def _real(name: str, value: object, *, low: float = -1e12, high: float = 1e12) -> None:
    if isinstance(value, bool) or not isinstance(value, int | float) or not (
            math.isfinite(value) and low <= value <= high):
        raise ValueError(f"{name} must be a finite number from {low:g} to {high:g}; got {value!r}")


@dataclass(frozen=True)
class FitSettings:
    """The Fit panel: the quantities a fit frees, its scheme, and how the measurement lines up with the run.

    ``scheme`` integrates the model during a fit (one of ``SCHEMES``).
    ``x_eq`` is where equilibrium sits in the sensor's coordinates (``None``:
    read off the recording's tail) and ``t0`` the run's time at the first
    measured sample: the points are drawn at (t0 + t − t₁, x − x_eq), and a
    fit that does not free them holds them there. Names the current laws do
    not have are kept and left out of a fit.
    """

    free: tuple[str, ...] = ("k", "b", "x0", "v0", "x_eq", "a_offset")
    scheme: str = "rk4"
    x_eq: float | None = None
    t0: float = 0.0

    def __post_init__(self) -> None:
        if (not isinstance(self.free, tuple) or len(self.free) > MAX_FIT_FREE
                or not all(isinstance(n, str) and n.isidentifier() and len(n) <= 40 for n in self.free)
                or len(set(self.free)) != len(self.free)):
            raise ValueError(f"The fit's free quantities must be at most {MAX_FIT_FREE} distinct names such as "
                             f"('k', 'b'); got {self.free!r}")
        if self.scheme not in SCHEMES:
            raise ValueError(f"The fit's scheme must be one of {', '.join(SCHEMES)}; got {self.scheme!r}")
        if self.x_eq is not None:
            _real("The measurement's equilibrium x_eq", self.x_eq)
        _real("The measurement's start t0", self.t0, low=0.0)


@dataclass(frozen=True)
class PanelSettings:
    """Every side panel's own settings, so a session keeps them."""

    poincare: PoincareSettings = PoincareSettings()
    basins: BasinsSettings = BasinsSettings()
    orbit: OrbitSettings = OrbitSettings()
    spectrum: SpectrumSettings = SpectrumSettings()
    comparison: ComparisonSettings = ComparisonSettings()
    playback: PlaybackSettings = PlaybackSettings()
    fit: FitSettings = FitSettings()


@dataclass(frozen=True)
class ConstantRange:
    """The range a law constant's slider covers (its spin box takes any value within its limits)."""

    name: str
    low: float
    high: float

    def __post_init__(self) -> None:
        _span(f"The range of {self.name}'s slider", (self.low, self.high), limit=MAX_CONSTANT_RANGE,
              min_width=MIN_CONSTANT_WIDTH)


@dataclass(frozen=True)
class Session:
    """Everything a session holds, validated: what the user made and how the window looks at it."""

    oscillator: Oscillator
    run: RunRecord
    seeds: tuple[SeedRecord, ...] = ()
    time_view: ViewRecord | None = None
    phase_view: ViewRecord | None = None
    phase: PhaseOptions = PhaseOptions()
    display: Display = Display()
    #: The preset the session still equals, or ``None`` once edited.
    preset: str | None = None
    panels: PanelSettings = PanelSettings()
    constant_ranges: tuple[ConstantRange, ...] = ()
    #: A recorded motion shown beside the model and fitted in the Fit panel, embedded in the file.
    measurement: Measurement | None = None

    def __post_init__(self) -> None:
        if self.measurement is not None:
            if not isinstance(self.measurement, Measurement):
                raise ValueError(f"The measurement must be a Measurement; got {type(self.measurement).__name__}")
            if len(self.measurement) > MAX_SESSION_SAMPLES:
                name = self.measurement.source.partition(": ")[0] or "The measurement"
                raise ValueError(f"{name} holds "
                                 f"{len(self.measurement):,} samples; a session keeps at most "
                                 f"{MAX_SESSION_SAMPLES:,}: export a shorter stretch or at a lower rate")

    def replace(self, **fields: object) -> Session:
        return dataclasses.replace(self, **fields)

    def constant_range(self, name: str) -> tuple[float, float] | None:
        """The slider range chosen for constant ``name``, or ``None`` for the app's default."""
        for entry in self.constant_ranges:
            if entry.name == name:
                return entry.low, entry.high
        return None
