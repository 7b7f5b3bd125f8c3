"""Property-based tests of the model: whatever a student types, it answers or says why.

Hypothesis draws parameters over many orders of magnitude (m from 1e-6 to 1e6,
k and b zero or negative), time steps on both sides of each scheme's
stability limit, and invalid input of every kind. The laws checked:

* ``simulate`` and ``simulate_many`` raise nothing but ``ValueError``;
* they never return NaN or inf, and every run that stops early says so
  through ``status`` and ``message``;
* for an undriven linear system the status agrees with an independent
  prediction of when the state passes the divergence bound;
* ``direction_field``, ``find_equilibria`` and ``nullcline_segments`` never
  yield NaN, even for huge or tiny limits and parameters;
* the law parser raises only ``ValueError`` and evaluates nothing outside
  its grammar.

The examples are drawn from a fixed seed, so a run of the suite is
repeatable; cases found by exploring are kept as ``@example``.
``SPRINGLAB_PROPERTY_SCALE=10 SPRINGLAB_PROPERTY_RANDOM=1 python -m pytest
tests/test_model_properties.py`` explores ten times the examples from a
fresh seed.
"""

from __future__ import annotations

import builtins
import dataclasses
import io
import math
import os
import tokenize
import warnings

import numpy as np
import pytest
from hypothesis import HealthCheck, assume, example, given, settings
from hypothesis import strategies as st

from springlab.model import (
    MAX_STEPS,
    SCHEMES,
    Oscillator,
    direction_field,
    find_equilibria,
    nullcline_segments,
    simulate,
    simulate_many,
)
from springlab.model.equilibria import KINDS
from springlab.model.kernels import DIVERGENCE_BOUND
from springlab.model.oscillator import MASS_RANGE, MAX_MAGNITUDE, MIN_MAGNITUDE

SCALE = max(1, int(os.environ.get("SPRINGLAB_PROPERTY_SCALE", "1")))
EXPLORE = bool(os.environ.get("SPRINGLAB_PROPERTY_RANDOM"))
MAX_TEST_STEPS = 20_000
SCHEME_NAMES = tuple(SCHEMES)


def examples(n: int) -> settings:
    """Hypothesis settings with ``n`` examples (times the scale), no deadline (the first call compiles).

    The seed is fixed unless exploring, so the suite cannot pass on one run and fail on the next.
    """
    return settings(max_examples=n * SCALE, deadline=None, derandomize=not EXPLORE,
                    suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture])


# -- strategies -------------------------------------------------------------
def log_uniform(low: float, high: float) -> st.SearchStrategy[float]:
    """Positive floats spread evenly over the decades from ``low`` to ``high``."""
    return st.floats(math.log10(low), math.log10(high)).map(lambda e: 10.0**e)


def signed(low: float, high: float) -> st.SearchStrategy[float]:
    """Zero, or ± a log-uniform magnitude: the values where arithmetic breaks are at the ends."""
    magnitude = log_uniform(low, high)
    return st.one_of(st.just(0.0), magnitude, magnitude.map(lambda value: -value))


WIDE = signed(1e-6, 1e6)
MASSES = log_uniform(1e-6, 1e6)


@st.composite
def oscillators(draw, driven: bool = True, extreme: bool = False) -> Oscillator:
    """Finite, valid parameters; ``extreme`` adds masses and forces at the ends of the bounds the model allows."""
    masses = st.one_of(MASSES, st.sampled_from(list(MASS_RANGE))) if extreme else MASSES
    ends = st.sampled_from([0.0, MIN_MAGNITUDE, -MIN_MAGNITUDE, MAX_MAGNITUDE, -MAX_MAGNITUDE])
    values = st.one_of(WIDE, ends) if extreme else WIDE
    amplitude = draw(values) if driven else 0.0
    omega = draw(values) if driven else 0.0
    return Oscillator(m=draw(masses), k=draw(values), b=draw(values), A=amplitude, omega=omega)


def rate(osc: Oscillator) -> float:
    """The fastest time scale's rate [1/s]: ω₀, b/m or ω, whichever is largest (1 if all vanish)."""
    fastest = max(math.sqrt(abs(osc.k) / osc.m), abs(osc.b) / osc.m, abs(osc.omega))
    return fastest if math.isfinite(fastest) and fastest > 0 else 1.0


@st.composite
def runs(draw, driven: bool = True, extreme: bool = False):
    """(osc, x0, v0, t_end, dt, scheme, steps) with dt·rate from 0.1 to 3: both sides of every stability limit."""
    osc = draw(oscillators(driven=driven, extreme=extreme))
    h = draw(st.floats(0.1, 3.0))
    dt = h / rate(osc)
    steps = draw(st.integers(1, MAX_TEST_STEPS))
    t_end = dt * steps
    assume(math.isfinite(t_end) and t_end > 0 and dt > 0)
    assume(round(t_end / dt) == steps)
    x0, v0 = draw(WIDE), draw(WIDE)
    return osc, x0, v0, t_end, dt, draw(st.sampled_from(SCHEME_NAMES)), steps


def assert_honest(solution, steps: int | None = None, box=None) -> None:
    """Finite samples, consistent lengths, and any early stop reported with a reason."""
    assert len(solution.t) == len(solution.x) == len(solution.v) >= 1
    for name in ("t", "x", "v"):
        values = getattr(solution, name)
        assert np.isfinite(values).all(), f"{name} holds non-finite values: status {solution.status}"
    allowed = ("complete", "diverged") if box is None else ("complete", "diverged", "escaped")
    assert solution.status in allowed
    if solution.status == "complete":
        assert solution.message == ""
        assert solution.ok
        if steps is not None:
            assert len(solution) == steps + 1
    else:
        assert not solution.ok
        assert solution.message, "a run that stopped early must say why"
        if steps is not None:
            assert len(solution) <= steps + 1
    if solution.status == "diverged":
        assert "diverged at t =" in solution.message
    # Every sample after the first stayed inside the divergence bound: nothing blew up silently.
    assert (np.abs(solution.x[1:]) <= DIVERGENCE_BOUND).all()
    assert (np.abs(solution.v[1:]) <= DIVERGENCE_BOUND).all()


# -- simulate: honest results ------------------------------------------------
@examples(150)
@given(runs(extreme=False))
def test_simulate_is_finite_and_honest(case):
    osc, x0, v0, t_end, dt, scheme, steps = case
    solution = simulate(osc, x0, v0, t_end, dt, scheme)
    assert_honest(solution, steps)
    assert solution.scheme == scheme
    assert solution.t[0] == 0.0
    np.testing.assert_allclose(np.diff(solution.t), dt, rtol=1e-9)
    assert (solution.x[0], solution.v[0]) == (x0, v0)


@examples(100)
@given(runs(extreme=True))
def test_simulate_survives_extreme_parameters(case):
    """Masses down to the smallest float, forces up to 1e300: still finite, still honest."""
    osc, x0, v0, t_end, dt, scheme, steps = case
    assert_honest(simulate(osc, x0, v0, t_end, dt, scheme), steps)


def _linear_map(osc: Oscillator, scheme: str, dt: float) -> np.ndarray:
    """The 2×2 matrix one step of ``scheme`` applies to (x, v) when there is no driving."""
    step = SCHEMES[scheme].step
    p = osc.kernel_parameters
    columns = [step(1.0, 0.0, dt, 0.0, 0.0, 0.0, p), step(0.0, 1.0, dt, 0.0, 0.0, 0.0, p)]
    return np.array(columns, dtype=float).T


def _predicted(matrix: np.ndarray, x0: float, v0: float, steps: int, stop: float) -> tuple[float, int]:
    """Iterate the linear map: (an upper bound on every |x| or |v| the run may reach, first step past ``stop``).

    The bound is max over i of the Frobenius norm of Mⁱ times |s₀|: it holds
    for any start near s₀, so it covers the rounding that pushes a start on a
    saddle's stable manifold off it. The step is of the exact trajectory
    Mⁱ·s₀ (-1 if it never passes ``stop``).
    """
    (a, b), (c, d) = matrix.tolist()
    p, q, r, s = 1.0, 0.0, 0.0, 1.0  # Mⁱ
    x, v = x0, v0
    size0 = math.hypot(x0, v0)
    bound, first_past = size0, -1
    for i in range(1, steps + 1):
        if first_past < 0:
            x, v = a * x + b * v, c * x + d * v
            if not max(abs(x), abs(v)) <= stop:  # also catches NaN
                first_past = i
        if bound <= stop:
            p, q, r, s = a * p + b * r, a * q + b * s, c * p + d * r, c * q + d * s
            bound = max(bound, math.sqrt(p * p + q * q + r * r + s * s) * size0)
            if not bound <= stop:
                bound = math.inf
        if first_past > 0 and bound > stop:
            break
    return bound, first_past


@examples(120)
@given(runs(driven=False))
def test_divergence_is_reported_exactly_when_the_state_blows_up(case):
    """Undriven, every scheme is a linear map M: the run must diverge iff Mⁿ·s₀ passes the bound.

    The prediction is an independent Python loop over M; a factor of 100 of
    margin either side of the bound absorbs rounding differences.
    """
    osc, x0, v0, t_end, dt, scheme, steps = case
    matrix = _linear_map(osc, scheme, dt)
    assume(np.isfinite(matrix).all())
    largest, first_past = _predicted(matrix, x0, v0, steps, 100 * DIVERGENCE_BOUND)
    solution = simulate(osc, x0, v0, t_end, dt, scheme)
    assert_honest(solution, steps)
    if largest < DIVERGENCE_BOUND / 100:
        assert solution.status == "complete", solution.message
    if first_past > 0:
        assert solution.status == "diverged"
        assert len(solution) <= first_past + 1


# -- simulate_many ------------------------------------------------------------
@st.composite
def batches(draw):
    osc, _, _, t_end, dt, scheme, steps = draw(runs())
    assume(steps <= 5000)
    count = draw(st.integers(1, 8))
    x0 = draw(st.lists(WIDE, min_size=count, max_size=count))
    v0 = draw(st.lists(WIDE, min_size=count, max_size=count))
    box = None
    if draw(st.booleans()):
        xs = sorted(draw(st.lists(WIDE, min_size=2, max_size=2, unique=True)))
        vs = sorted(draw(st.lists(WIDE, min_size=2, max_size=2, unique=True)))
        box = (xs[0], xs[1], vs[0], vs[1])
    return osc, x0, v0, t_end, dt, scheme, steps, draw(st.booleans()), box


@examples(100)
@given(batches())
def test_simulate_many_is_finite_honest_and_independent(case):
    """Each trajectory of a batch equals its own run, is finite, and reports how it stopped."""
    osc, x0, v0, t_end, dt, scheme, steps, backward, box = case
    solutions = simulate_many(osc, x0, v0, t_end, dt, scheme, backward=backward, box=box)
    assert len(solutions) == len(x0)
    for j, solution in enumerate(solutions):
        assert_honest(solution, steps, box)
        alone = simulate_many(osc, [x0[j]], [v0[j]], t_end, dt, scheme, backward=backward, box=box)[0]
        np.testing.assert_array_equal(solution.x, alone.x)
        np.testing.assert_array_equal(solution.v, alone.v)
        assert solution.status == alone.status
        if len(solution) > 1:
            assert (np.diff(solution.t) < 0).all() if backward else (np.diff(solution.t) > 0).all()
        if solution.status == "escaped":
            x_min, x_max, v_min, v_max = box
            x, v = solution.x[-1], solution.v[-1]
            assert not (x_min <= x <= x_max and v_min <= v <= v_max), "escaped, but the last sample is inside"
            assert "left the bounding box" in solution.message
        elif box is not None:
            x_min, x_max, v_min, v_max = box
            inside = (solution.x[1:] >= x_min) & (solution.x[1:] <= x_max)
            inside &= (solution.v[1:] >= v_min) & (solution.v[1:] <= v_max)
            assert inside.all(), "left the box without saying so"


# -- invalid input: ValueError and nothing else --------------------------------
NOT_A_NUMBER = st.sampled_from([
    math.nan, math.inf, -math.inf, None, "abc", "1.0", "", b"1", 1j, [1.0], (1.0,), {}, object(), True, False,
    np.array([1.0, 2.0]), np.nan, "nan",
])
NOT_POSITIVE = st.one_of(NOT_A_NUMBER, st.sampled_from([0.0, -0.0, -1.0, -1e-300, -math.inf]))
NOT_A_SCHEME = st.sampled_from(["RK5", "", " ", "euler cromer", None, 3, 2.5, ["rk4"], {"rk4": 1}, object(), b"rk4"])
NOT_AN_OSCILLATOR = st.sampled_from([None, "osc", {"m": 1.0}, 1.0, object(), Oscillator])


@examples(200)
@given(st.data())
def test_simulate_refuses_invalid_input_with_value_error(data):
    arguments = {"osc": Oscillator(), "x0": 1.0, "v0": 0.0, "t_end": 10.0, "dt": 0.01, "scheme": "rk4"}
    for name in data.draw(st.sets(st.sampled_from(sorted(arguments)), min_size=1, max_size=3)):
        arguments[name] = data.draw({
            "osc": NOT_AN_OSCILLATOR, "x0": NOT_A_NUMBER, "v0": NOT_A_NUMBER,
            "t_end": NOT_POSITIVE, "dt": NOT_POSITIVE, "scheme": NOT_A_SCHEME,
        }[name], label=name)
    with pytest.raises(ValueError):
        simulate(**arguments)


@pytest.mark.parametrize("t_end, dt", [
    (1.0, 2.0),  # dt > t_end: no step at all
    (1e6, 1e-3),  # 1e9 steps
    (1e308, 5e-324),  # t_end/dt overflows
    (float(MAX_STEPS) + 10.0, 1.0),
])
def test_simulate_refuses_step_counts_out_of_range(t_end, dt):
    with pytest.raises(ValueError, match="dt"):
        simulate(Oscillator(), 1.0, 0.0, t_end, dt)


@examples(100)
@given(st.data())
def test_oscillator_refuses_invalid_parameters_with_value_error(data):
    values = {"m": 1.0, "k": 1.0, "b": 0.1, "A": 0.0, "omega": 0.0}
    name = data.draw(st.sampled_from(sorted(values)))
    values[name] = data.draw(NOT_POSITIVE if name == "m" else NOT_A_NUMBER)
    assume(not (name != "m" and isinstance(values[name], float) and math.isfinite(values[name])))
    with pytest.raises(ValueError, match=name):
        Oscillator(**values)


# Batch arguments that are not equal-length 1-D sequences of finite numbers.
BAD_BATCH = st.sampled_from([
    [math.nan], [math.inf], [-math.inf], [None], "abc", ["abc"], [[1.0, 2.0], [3.0]], [[1.0], [2.0]],
    np.full((2, 2), 1.0), [1.0, 2.0],  # the other argument has one entry
])


@examples(100)
@given(BAD_BATCH, st.booleans())
def test_simulate_many_refuses_invalid_initial_conditions(bad, as_x0):
    x0, v0 = (bad, [0.0]) if as_x0 else ([0.0], bad)
    with pytest.raises(ValueError):
        simulate_many(Oscillator(), x0, v0, 1.0, 0.1)


@pytest.mark.parametrize("box", [(1.0, 0.0, 0.0, 1.0), (0.0, 1.0, 1.0, 1.0), (0, 1, 0), "abcd", [math.nan] * 4])
def test_simulate_many_refuses_invalid_boxes(box):
    with pytest.raises(ValueError, match=r"box|convert"):
        simulate_many(Oscillator(), [0.0], [0.0], 1.0, 0.1, box=box)


# Starts that are not numbers are a ValueError naming the argument, never a TypeError.
NON_NUMERIC = [({}, "x0"), ([1j], "x0"), ([object()], "v0"), (1j, "v0")]


@pytest.mark.parametrize("bad, name", NON_NUMERIC)
def test_simulate_many_refuses_non_numeric_initial_conditions_with_value_error(bad, name):
    x0, v0 = (bad, [0.0]) if name == "x0" else ([0.0], bad)
    with pytest.raises(ValueError, match=name):
        simulate_many(Oscillator(), x0, v0, 1.0, 0.1)


@pytest.mark.parametrize("box", [[0, 1, 0, 1j], [0, 1, 0, object()], {}])
def test_simulate_many_refuses_non_numeric_boxes_with_value_error(box):
    with pytest.raises(ValueError, match="box"):
        simulate_many(Oscillator(), [0.0], [0.0], 1.0, 0.1, box=box)


# -- the phase plane's helpers -----------------------------------------------
@st.composite
def limits(draw):
    """(low, high) from a centre and a half-width, both anywhere from 1e-300 to 1e300."""
    centre = draw(st.one_of(signed(1e-300, 1e300), WIDE))
    half = draw(st.one_of(log_uniform(1e-300, 1e300), log_uniform(1e-6, 1e6)))
    low, high = centre - half, centre + half
    assume(math.isfinite(low) and math.isfinite(high) and low < high and math.isfinite(high - low))
    return low, high


@examples(150)
@given(oscillators(extreme=True), limits(), limits(),
       st.one_of(st.integers(2, 60), st.tuples(st.integers(2, 40), st.integers(2, 40))), signed(1e-300, 1e300))
def test_direction_field_never_yields_nan(osc, xlim, ylim, n, t):
    X, Y, U, V = direction_field(osc, xlim, ylim, n, t)
    for name, values in zip("XYUV", (X, Y, U, V), strict=True):
        assert np.isfinite(values).all(), f"{name} holds non-finite values"
    length = np.hypot(U, V)
    assert np.all((length == 0) | (np.abs(length - 1) < 1e-12)), "field vectors are unit length or zero"


@examples(100)
@given(oscillators(extreme=True), limits(), signed(1e-300, 1e300))
@example(Oscillator(omega=1e6), (-1.0, 1.0), 1e303)  # ω·t overflows to inf
def test_find_equilibria_never_yields_nan(osc, xlim, t):
    equilibria = find_equilibria(osc, xlim, t, samples=401)
    xs = [eq.x for eq in equilibria]
    assert xs == sorted(xs)
    for eq in equilibria:
        assert math.isfinite(eq.x) and eq.v == 0.0
        assert xlim[0] <= eq.x <= xlim[1]
        assert all(math.isfinite(part) for value in eq.eigenvalues for part in (value.real, value.imag))
        assert eq.kind in KINDS
        assert eq.description


@examples(100)
@given(oscillators(extreme=True), limits(), limits(), st.integers(2, 80), signed(1e-300, 1e300))
def test_nullcline_segments_never_yield_nan(osc, xlim, ylim, n, t):
    segments = nullcline_segments(osc, xlim, ylim, n, t)
    assert set(segments) == {"x", "v"}
    for xs, ys in segments.values():
        assert len(xs) == len(ys) and len(xs) % 2 == 0
        assert np.isfinite(xs).all() and np.isfinite(ys).all()


@examples(100)
@given(st.data())
def test_phase_plane_helpers_refuse_invalid_input_with_value_error(data):
    osc = Oscillator()
    bad = data.draw(st.sampled_from([
        ("xlim", (1.0, -1.0)), ("xlim", (0.0, 0.0)), ("xlim", (math.nan, 1.0)), ("xlim", (-1e308, 1e308)),
        ("xlim", "ab"), ("xlim", None), ("xlim", (1.0,)), ("ylim", (0.0, math.inf)), ("ylim", (None, 1.0)),
        ("t", math.nan), ("t", "0"), ("n", 1), ("n", 10_000), ("n", 2.5), ("n", (3,)), ("n", True),
    ]))
    arguments = {"xlim": (-1.0, 1.0), "ylim": (-1.0, 1.0), "n": 10, "t": 0.0}
    arguments[bad[0]] = bad[1]
    function = data.draw(st.sampled_from(["field", "nullclines", "equilibria"]))
    with pytest.raises(ValueError):
        if function == "field":
            direction_field(osc, **arguments)
        elif function == "nullclines":
            nullcline_segments(osc, **arguments)
        elif bad[0] in ("xlim", "t"):
            find_equilibria(osc, arguments["xlim"], arguments["t"])
        else:
            raise ValueError("find_equilibria takes no ylim or n")


# -- formula laws: fuzz the parser (runs once Oscillator has a ``spring`` formula) ----
#: Every name the formula grammar may contain: variables, parameters, constants, functions.
FORMULA_NAMES = frozenset({
    "x", "v", "t", "m", "k", "b", "A", "omega", "pi", "e",
    "sin", "cos", "tan", "exp", "log", "sqrt", "abs", "sign", "tanh", "sinh", "cosh", "min", "max",
})
FORMULA_FIELDS = ("spring", "damping", "forcing")
GOOD_TOKENS = ["x", "v", "t", "k", "b", "m", "A", "omega", "pi", "e", "1", "0.5", "2", "1e3", "+", "-", "*", "/",
               "**", "(", ")", ",", "sin(", "cos(", "exp(", "log(", "sqrt(", "abs(", "min(", "max(", "tanh("]
EVIL_TOKENS = ["__import__", "__class__", "__builtins__", "__subclasses__", ".", "[", "]", "{", "}", ":", ";",
               "lambda", "for", "in", "if", "else", "import", "os", "sys", "open", "eval", "exec", "getattr",
               "globals", "canary", "canary()", "'", '"', "'os'", "==", "<", ">=", "not", "and", "1j", "@", "...",
               "\n", "\\", "#", "=", ":=", "yield", "x.real", "().__class__", "9**9**9", "x**9**9**9"]


def _formula_fields() -> set[str]:
    return {f.name for f in dataclasses.fields(Oscillator)} & set(FORMULA_FIELDS)


def test_the_oscillator_has_every_formula_field():
    """The formula tests below need the law fields; without them this fails rather than hiding it."""
    assert _formula_fields() == set(FORMULA_FIELDS)


class Tripwire:
    """Counts how often the ``canary`` builtin was touched; the test holds this, never the canary."""

    def __init__(self) -> None:
        self.touched = 0


class _Canary:
    """Installed as the builtin ``canary``: had the parser evaluated the user's text, it would be touched."""

    def __init__(self, tripwire: Tripwire) -> None:
        object.__setattr__(self, "_tripwire", tripwire)

    def __call__(self, *args, **kwargs):
        self._tripwire.touched += 1
        return 0.0

    def __getattr__(self, name):
        self._tripwire.touched += 1
        return self


@pytest.fixture
def canary(monkeypatch) -> Tripwire:
    tripwire = Tripwire()
    monkeypatch.setattr(builtins, "canary", _Canary(tripwire), raising=False)
    return tripwire


def _identifiers(text: str) -> set[str]:
    """The names in ``text`` by Python's tokenizer (numbers such as 1e3 are not names)."""
    names = set()
    try:
        for token in tokenize.generate_tokens(io.StringIO(text).readline):
            if token.type == tokenize.NAME:
                names.add(token.string)
    except (tokenize.TokenError, SyntaxError, IndentationError):
        pass
    return names


def _check_formula(field_name: str, text: str, bird: Tripwire, run: bool = False) -> None:
    """Either a ValueError, or an accepted law that uses only the grammar and runs."""
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", SyntaxWarning)  # see test_formula_parser_is_silent
            osc = Oscillator(**{field_name: text})
    except ValueError:
        assert bird.touched == 0
        return
    assert bird.touched == 0, f"{text!r} was evaluated"
    outside = _identifiers(text) - FORMULA_NAMES
    assert not outside, f"{text!r} was accepted though it names {sorted(outside)}"
    for forbidden in ("[", "{", ";", ":", "@", "lambda", "__", "'", '"', "\\"):
        assert forbidden not in text, f"{text!r} was accepted though it contains {forbidden!r}"
    # An accepted law evaluates on arrays (NaN or inf allowed, never an exception) and draws a field.
    X, V = np.meshgrid(np.linspace(-2.0, 2.0, 5), np.linspace(-2.0, 2.0, 5))
    assert np.shape(osc.rhs([X, V], 0.3)) == (2, 5, 5)
    assert np.isfinite(direction_field(osc, (-2.0, 2.0), (-2.0, 2.0), 5, 0.3)[2]).all()
    if run:  # compiling a law takes a moment: only the fixed cases below run one
        assert_honest(simulate(osc, 0.5, 0.1, 1.0, 0.01, "rk4"), 100)
    assert bird.touched == 0


@examples(200)
@given(st.sampled_from(FORMULA_FIELDS), st.lists(st.sampled_from(GOOD_TOKENS + EVIL_TOKENS), max_size=12),
       st.sampled_from(["", " "]))
def test_formula_token_sequences_raise_only_value_error(canary, field_name, tokens, joiner):
    assume(field_name in _formula_fields())
    _check_formula(field_name, joiner.join(tokens), canary)


@examples(200)
@given(st.sampled_from(FORMULA_FIELDS), st.text(max_size=40))
def test_formula_random_text_raises_only_value_error(canary, field_name, text):
    assume(field_name in _formula_fields())
    _check_formula(field_name, text, canary)


@pytest.mark.parametrize("text", [
    "__import__('os').system('echo hacked')", "canary()", "canary.x", "().__class__.__bases__[0]",
    "(lambda: canary())()", "[canary() for _ in 'ab']", "x if canary() else x", "open('f')", "x.real",
    "k*x; canary()", "x**9**9**9", "9**9**9**9", "x" * 10_000, "(" * 500 + "x" + ")" * 500, "1j*x", "'x'",
    "sin(x, canary())", "max()", "", "   ", "x#__import__", "x # canary()", "x\\\n+ canary()", "(x\n+1)",
])
def test_formula_injections_are_refused_or_harmless(canary, text):
    """Each kind of injection (calls, attributes, statements, huge powers) is refused without being evaluated."""
    for field_name in sorted(_formula_fields()):
        _check_formula(field_name, text, canary, run=True)


@pytest.mark.parametrize("text", ["1if x else 2", "1and x", "2or x"])
def test_formula_parser_is_silent(text):
    """A refused formula is a ValueError only: no SyntaxWarning leaks to the terminal."""
    field_name = sorted(_formula_fields())[0]
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        with pytest.raises(ValueError):
            Oscillator(**{field_name: text})
    assert [str(w.message) for w in caught] == []
