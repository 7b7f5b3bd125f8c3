"""The spring-mass-damper as an immutable, validated parameter value.

``Oscillator`` holds m, k, b, A and omega and three force laws as formulas of
m·x'' = F(t) − b(v) − k(x): by default the lesson's linear spring k·x, linear
damper b·v and driving F(t) = A·sin(ω·t). It answers the questions a student
asks of the linear oscillator (natural frequency, damping ratio, regime,
quality factor, resonance frequency) from m, k and b.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Callable, Iterator, Mapping
from dataclasses import dataclass, field
from types import ModuleType

import numpy as np

from . import kernels, period_kernels
from .checks import check_finite
from .formula import Formula, check_constant_name, parse_formula
from .program import LawLayout, LawProgram, lay_out_laws

__all__ = ["Oscillator", "Constants", "check_finite", "MAX_CONSTANTS", "MAX_MAGNITUDE", "MIN_MAGNITUDE",
           "MASS_RANGE"]

#: Most named constants one oscillator's laws may declare.
MAX_CONSTANTS = 16

#: Largest |value| of k, b, A, ω and of a law's constant; with m in ``MASS_RANGE`` every product the model and
#: the app form stays finite and far from overflow: ω² and k/m below 1e12, m·ω² and the step counts of a slider
#: (a step of 0.001 over the whole range) below 1e18, and the energy of any state inside the kernels'
#: divergence bound of 1e100 below 1e207.
MAX_MAGNITUDE = 1e6
#: Smallest |value| of a non-zero k or ω: the periods 2π/ω and 2π·√(m/|k|) stay below 1e13 s.
MIN_MAGNITUDE = 1e-12
#: The masses allowed [kg]: 1/m, k/m and b/m stay below 1e12.
MASS_RANGE = (1e-6, 1e6)

#: Relative tolerance under which a damping ratio counts as exactly critical.
CRITICAL_TOLERANCE = 1e-9
#: The lesson's laws: the defaults of ``spring``, ``damping`` and ``forcing``.
LINEAR_LAWS = {"spring": "k*x", "damping": "b*v", "forcing": "A*sin(omega*t)"}
NUMBER_FIELDS = ("m", "k", "b", "A", "omega")
LAW_FIELDS = ("spring", "damping", "forcing")

# Gauss-Legendre nodes on [0, 1] for the spring potential ∫₀ˣ k(s) ds.
_GL_NODES, _GL_WEIGHTS = np.polynomial.legendre.leggauss(24)
_GL_NODES = 0.5 * (_GL_NODES + 1.0)
_GL_WEIGHTS = 0.5 * _GL_WEIGHTS


class Constants(Mapping):
    """A law's named constants, name → value: an immutable, hashable mapping (so an Oscillator stays a value).

    Built from any mapping; names are checked by the formula rules and
    values must be finite. Compares equal to a dict with the same items.
    """

    __slots__ = ("_items",)

    def __init__(self, values: Mapping[str, float] | None = None) -> None:
        values = dict(values or {})
        if len(values) > MAX_CONSTANTS:
            raise ValueError(f"constants: at most {MAX_CONSTANTS} named constants are allowed; got {len(values)}")
        items = []
        for name, value in values.items():
            check_constant_name(name)
            items.append((name, _check_magnitude(f"constants[{name!r}]", check_finite(f"constants[{name!r}]", value))))
        self._items = tuple(sorted(items))

    def __getitem__(self, name: str) -> float:
        for key, value in self._items:
            if key == name:
                return value
        raise KeyError(name)

    def __iter__(self) -> Iterator[str]:
        return (key for key, _ in self._items)

    def __len__(self) -> int:
        return len(self._items)

    def __hash__(self) -> int:
        return hash(self._items)

    def __eq__(self, other: object) -> bool:
        if isinstance(other, Constants):
            return self._items == other._items
        return isinstance(other, Mapping) and dict(self._items) == dict(other)

    def __repr__(self) -> str:
        return repr(dict(self._items))


def _power(value: float) -> str:
    """A bound as a message shows it: 1e6, -1e6, 1e-12."""
    mantissa, exponent = f"{value:.0e}".split("e")
    return f"{mantissa}e{int(exponent)}"


def _check_mass(value: float) -> float:
    low, high = MASS_RANGE
    if not low <= value <= high:
        raise ValueError(f"m must be between {_power(low)} and {_power(high)} kg; got {value!r}")
    return value


def _check_magnitude(name: str, value: float, *, small: bool = False) -> float:
    """``value`` if its size is at most ``MAX_MAGNITUDE`` (and, with ``small``, 0 or at least ``MIN_MAGNITUDE``)."""
    size = abs(value)
    if size > MAX_MAGNITUDE or (small and 0.0 < size < MIN_MAGNITUDE):
        allowed = (f"0 or between {_power(MIN_MAGNITUDE)} and {_power(MAX_MAGNITUDE)} in size (either sign)"
                   if small else f"between {_power(-MAX_MAGNITUDE)} and {_power(MAX_MAGNITUDE)}")
        raise ValueError(f"{name} must be {allowed}; got {value!r}")
    return value


@functools.lru_cache(maxsize=128)
def _is_default_law(name: str, text: str) -> bool:
    return parse_formula(name, text).canonical() == parse_formula(name, LINEAR_LAWS[name]).canonical()


@dataclass(frozen=True)
class Oscillator:
    """A driven, damped spring-mass system, validated on construction.

    Parameters are keyword arguments with SI units: ``m`` mass [kg] (from
    1e-6 to 1e6), ``k`` spring constant [N/m], ``b`` damping coefficient
    [N·s/m], ``A`` driving amplitude [N] and ``omega`` driving frequency
    [rad/s], each from −1e6 to 1e6 (a non-zero k or ω at least 1e-12 in
    size), as is a law's constant: bounds under which no product of them
    (ω², k/m, an energy, a slider's step count) can overflow. ``k`` and
    ``b`` may be zero or negative (an inverted spring, negative damping).

    The laws are formulas (see :mod:`springlab.model.formula`): ``spring`` is
    the restoring force k(x) in x, ``damping`` the friction force b(v) in v
    (and x), ``forcing`` the driving F(t) in t; each may use m, k, b, A and
    omega, and constants of its own declared in ``constants``. Example:
    ``Oscillator(k=1, b=0.1, A=0.5, omega=1.2, spring="k*x + eps*x**3",
    constants={"eps": 0.2})``. Use ``dataclasses.replace(osc, b=0.1)`` for a
    changed copy.
    """

    m: float = 1.0
    k: float = 1.0
    b: float = 0.0
    A: float = 0.0
    omega: float = 0.0
    spring: str = LINEAR_LAWS["spring"]
    damping: str = LINEAR_LAWS["damping"]
    forcing: str = LINEAR_LAWS["forcing"]
    constants: Mapping[str, float] = field(default_factory=dict)

    def __post_init__(self) -> None:
        for name in NUMBER_FIELDS:
            value = check_finite(name, getattr(self, name), positive=name == "m")
            object.__setattr__(self, name, _check_mass(value) if name == "m" else
                               _check_magnitude(name, value, small=name in ("k", "omega")))
        if not isinstance(self.constants, Mapping):
            raise ValueError(f"constants must be a mapping of names to numbers, e.g. {{'eps': 0.3}}; "
                             f"got {type(self.constants).__name__}")
        object.__setattr__(self, "constants", Constants(self.constants))
        for name in LAW_FIELDS:
            text = getattr(self, name)
            check = _checked_law if isinstance(text, str) else _checked_law.__wrapped__  # refused below, by name
            object.__setattr__(self, name, check(name, text, self.constants))

    # -- the laws ---------------------------------------------------------
    def law(self, name: str) -> Formula:
        """The parsed formula of law ``name`` ("spring", "damping" or "forcing")."""
        return parse_formula(name, getattr(self, name))

    def _is_default(self, name: str) -> bool:
        return _is_default_law(name, getattr(self, name))

    @property
    def is_linear(self) -> bool:
        """True when the spring and damper are the lesson's k·x and b·v (any driving is allowed)."""
        return self._is_default("spring") and self._is_default("damping")

    @property
    def has_default_laws(self) -> bool:
        """True for the lesson's three laws, which run in the built-in kernels."""
        return self.is_linear and self._is_default("forcing")

    @property
    def kernels(self) -> ModuleType:
        """The compiled kernel module: one for every law, since laws reach it as data."""
        return kernels

    def kernel(self, name: str) -> Callable[..., None]:
        """Compiled kernel ``name`` ("integrate", "sweep" or "strobe"), ready to call with ``kernel_parameters``."""
        return getattr(period_kernels if name in period_kernels.__all__ else kernels, name)

    @property
    def program(self) -> LawProgram:
        """The laws as a register program with native code, for the kernels; hold it while they run."""
        return self._layout.program()

    @functools.cached_property
    def _layout(self) -> LawLayout:
        """The laws' code and registers, built once: an oscillator is immutable."""
        return _layout(self)

    # -- dynamics ---------------------------------------------------------
    # The three laws, elementwise, by the kernels' own interpreter of the laws' program. Everything else
    # (rhs, field, energy, equilibria, nullclines) goes through them.
    def _law_values(self, law: str, shape: tuple[int, ...], x: object = 0.0, v: object = 0.0,
                    t: object = 0.0) -> float | np.ndarray:
        columns = [np.ascontiguousarray(np.broadcast_to(value, shape), dtype=float).reshape(-1)
                   for value in (x, v, t)]
        return self.program.values(law, *columns).reshape(shape)[()]

    def driving_force(self, t: float | np.ndarray) -> float | np.ndarray:
        """The driving force F(t) [N], by default A·sin(ω·t)."""
        t = np.asarray(t, dtype=float)
        if self._is_default("forcing"):
            return self.A * np.sin(self.omega * t)
        return self._law_values("forcing", t.shape, t=t)

    def spring_force(self, x: float | np.ndarray) -> float | np.ndarray:
        """The restoring force k(x) [N], by default k·x (it acts as −k(x))."""
        x = np.asarray(x, dtype=float)
        if self._is_default("spring"):
            return self.k * x
        return self._law_values("spring", x.shape, x=x)

    def damping_force(self, v: float | np.ndarray, x: float | np.ndarray = 0.0) -> float | np.ndarray:
        """The damping force b(v) [N], by default b·v (it acts as −b(v)); a law may also use x."""
        v = np.asarray(v, dtype=float)
        if self._is_default("damping"):
            return self.b * v
        x = np.asarray(x, dtype=float)
        shape = np.broadcast_shapes(v.shape, x.shape)
        return self._law_values("damping", shape, x=x, v=v)

    def potential_energy(self, x: float | np.ndarray) -> float | np.ndarray:
        """Spring potential energy ∫₀ˣ k(s) ds [J]: ½·k·x² for the linear spring,
        24-point Gauss-Legendre quadrature of the spring law otherwise."""
        x = np.asarray(x, dtype=float)
        if self._is_default("spring"):
            return 0.5 * self.k * x * x
        with np.errstate(all="ignore"):
            forces = self.spring_force(x[..., None] * _GL_NODES)
            return x * np.sum(forces * _GL_WEIGHTS, axis=-1)

    def rhs(self, state, t: float = 0.0) -> np.ndarray:
        """Derivatives [v, a] of the state [x, v] at time ``t``.

        Works elementwise: ``osc.rhs([X, Y])`` with meshgrid arrays gives the
        field on the whole grid, as the lesson's ``dampedspring([X, Y])`` does.
        """
        state = np.asarray(state, dtype=float)
        if state.shape[:1] != (2,):
            raise ValueError(f"state must be [x, v] (first dimension 2); got shape {state.shape}")
        x, v = state[0], state[1]
        with np.errstate(all="ignore"):
            if self.has_default_laws:  # the three laws' arithmetic, without their dispatch, into one array
                force = self.A * np.sin(self.omega * np.asarray(t, dtype=float))
                out = np.empty((2, *np.broadcast_shapes(x.shape, v.shape, force.shape)))
                out[0] = v
                a = out[1, ...]  # a view, also where the state is one point
                np.multiply(self.k, x, out=a)
                np.subtract(force, a, out=a)
                np.subtract(a, self.b * v, out=a)
                np.divide(a, self.m, out=a)
                return out
            a = (self.driving_force(t) - self.spring_force(x) - self.damping_force(v, x)) / self.m
        return np.stack(np.broadcast_arrays(v, a))

    @property
    def kernel_parameters(self) -> tuple:
        """What the compiled kernels read: the laws' program with its registers set to this oscillator.

        ``(registers, code, info)``: data only, valid as long as it is held.
        """
        return self.program.kernel_data

    @property
    def is_driven(self) -> bool:
        """True when the driving depends on time (so the phase plane changes with t)."""
        if self._is_default("forcing"):
            return self.A != 0.0 and self.omega != 0.0
        return "t" in self.law("forcing").names()

    # -- analysis of the linear system ------------------------------------
    @property
    def natural_frequency(self) -> float | None:
        """ω₀ = √(k/m) [rad/s]; ``None`` for an inverted spring (k < 0)."""
        if self.k < 0:
            return None
        return math.sqrt(self.k / self.m)

    @property
    def period(self) -> float | None:
        """Undamped period 2π/ω₀ [s]; ``None`` when the spring does not restore (k <= 0)."""
        w0 = self.natural_frequency
        return 2 * math.pi / w0 if w0 else None

    @property
    def damping_ratio(self) -> float | None:
        """ζ = b / (2√(k·m)); ``None`` when k <= 0, where ζ is not defined."""
        if self.k <= 0:
            return None
        return self.b / (2.0 * math.sqrt(self.k * self.m))

    @property
    def damped_frequency(self) -> float | None:
        """ω_d = ω₀√(1 − ζ²) [rad/s] of free oscillation; ``None`` if it does not oscillate."""
        zeta = self.damping_ratio
        if zeta is None or abs(zeta) >= 1.0:
            return None
        return self.natural_frequency * math.sqrt(1.0 - zeta * zeta)

    @property
    def quality_factor(self) -> float | None:
        """Q = 1/(2ζ); ``math.inf`` without damping, ``None`` when ζ is undefined or ζ < 0."""
        zeta = self.damping_ratio
        if zeta is None or zeta < 0:
            return None
        return math.inf if zeta == 0 else 1.0 / (2.0 * zeta)

    @property
    def resonance_frequency(self) -> float | None:
        """Driving frequency of peak steady-state amplitude, ω₀√(1 − 2ζ²) [rad/s].

        ``None`` when there is no peak above ω = 0 (ζ ≥ 1/√2, k <= 0 or b < 0).
        """
        zeta = self.damping_ratio
        if zeta is None or zeta < 0 or 2.0 * zeta * zeta >= 1.0:
            return None
        return self.natural_frequency * math.sqrt(1.0 - 2.0 * zeta * zeta)

    @property
    def regime(self) -> str:
        """How free motion behaves, from the roots of m·s² + b·s + k = 0.

        One of "undamped", "underdamped", "critically damped", "overdamped"
        for a restoring spring with b >= 0; otherwise "negatively damped"
        (b < 0, motion grows), "no restoring force" (k = 0) or
        "inverted spring" (k < 0, the origin is a saddle).
        """
        if self.k < 0:
            return "inverted spring"
        if self.k == 0:
            return "no restoring force"
        if self.b < 0:
            return "negatively damped"
        zeta = self.damping_ratio
        if zeta == 0:
            return "undamped"
        if abs(zeta - 1.0) <= CRITICAL_TOLERANCE:
            return "critically damped"
        return "underdamped" if zeta < 1.0 else "overdamped"


def _layout(osc: Oscillator) -> LawLayout:
    """The code is cached per law text, only the registers are this oscillator's."""
    parameters = {name: getattr(osc, name) for name in NUMBER_FIELDS}
    return lay_out_laws(osc.law("spring"), osc.law("damping"), osc.law("forcing"), parameters, osc.constants,
                        linear_restoring=osc.is_linear, sine_driving=osc._is_default("forcing"))


#: Where a law is tried at construction: a law that is not a number at any of these points is refused.
_PROBES = {"spring": ("x", np.linspace(-10.0, 10.0, 41)), "damping": ("v", np.linspace(-10.0, 10.0, 41)),
           "forcing": ("t", np.linspace(0.0, 20.0, 41))}


@functools.lru_cache(maxsize=256)
def _checked_law(law: str, text: object, constants: Constants) -> str:
    """The law's formula text, once its names are declared and it is a number somewhere; else ``ValueError``.

    Cached: a slider moving m, k, b, A or ω builds a new oscillator each step with the same laws.
    """
    formula = parse_formula(law, text)
    for constant in formula.constant_names():
        if constant not in constants:
            raise ValueError(f"{law}: the name {constant!r} is not defined; declare it as a constant of "
                             f"the law, e.g. Oscillator(..., constants={{{constant!r}: 1.0}})")
    _check_somewhere_finite(law, formula, constants)
    return formula.text


def _check_somewhere_finite(law: str, formula: Formula, constants: Constants) -> None:
    """Refuse a law that is not a number anywhere it is tried (``1/(x-x)``, ``log(-1) + x``), in words about the law.

    The parameters are taken as 1 here: the check is about the formula, and
    a law that is finite for some parameter values is accepted.
    """
    variable, points = _PROBES[law]
    values = {**dict.fromkeys(("m", "k", "b", "A", "omega", "x", "v", "t"), 1.0), **constants, variable: points}
    result = np.broadcast_to(formula.evaluate(values), points.shape)
    if not np.isfinite(result).any():
        at_one = float(np.asarray(formula.evaluate({**values, variable: 1.0})))
        what = "not a number" if math.isnan(at_one) else "infinite"
        raise ValueError(f"{law}: the {law} law is {what} at {variable} = 1, and not finite anywhere from "
                         f"{variable} = {points[0]:g} to {points[-1]:g}")
