"""Invalid input raises ValueError naming the field; odd-but-valid input works."""

import dataclasses
import math

import numpy as np
import pytest

from springlab.model import MAX_FIELD_POINTS, MAX_STEPS, Oscillator, direction_field, simulate, simulate_many

FIELDS = ["m", "k", "b", "A", "omega"]
BAD_VALUES = [math.nan, math.inf, -math.inf, "1.0", None, True, False, 1 + 2j, [1.0]]
OSC = Oscillator(m=1.0, k=1.0, b=0.3)


@pytest.mark.parametrize("name", FIELDS)
@pytest.mark.parametrize("value", BAD_VALUES, ids=repr)
def test_oscillator_rejects_non_finite_and_non_numbers(name, value):
    with pytest.raises(ValueError, match=rf"^{name} must be a finite real number"):
        Oscillator(**{name: value})


@pytest.mark.parametrize("mass", [0, 0.0, -0.0, -1.0, -1e-300])
def test_oscillator_mass_must_be_positive(mass):
    with pytest.raises(ValueError, match=r"^m must be a finite real number greater than 0"):
        Oscillator(m=mass)


def test_oscillator_accepts_numpy_and_integer_numbers_and_stores_floats():
    osc = Oscillator(m=np.float32(2.0), k=np.int64(3), b=1, A=np.float64(0.5), omega=2)
    assert (osc.m, osc.k, osc.b, osc.A, osc.omega) == (2.0, 3.0, 1.0, 0.5, 2.0)
    assert all(type(getattr(osc, name)) is float for name in FIELDS)


@pytest.mark.parametrize(("k", "b"), [(0.0, 0.0), (-1.0, 0.0), (1.0, -0.2), (-2.0, -0.5), (0.0, 0.3)])
def test_zero_or_negative_spring_and_damping_are_valid(k, b):
    osc = Oscillator(m=1.0, k=k, b=b)
    sol = simulate(osc, 0.5, 0.1, 2.0, 0.01, "rk4")
    assert sol.status == "complete"
    assert len(sol) == 201
    assert np.isfinite(sol.x).all() and np.isfinite(sol.v).all()


def test_replace_gives_a_changed_validated_copy():
    changed = dataclasses.replace(OSC, b=0.1)
    assert changed.b == 0.1 and OSC.b == 0.3
    assert (changed.m, changed.k) == (OSC.m, OSC.k)
    with pytest.raises(ValueError, match=r"^m must"):
        dataclasses.replace(OSC, m=-1)
    with pytest.raises(ValueError, match=r"^k must"):
        dataclasses.replace(OSC, k="stiff")


def test_oscillator_is_frozen_and_compares_by_value():
    with pytest.raises(dataclasses.FrozenInstanceError):
        OSC.m = 2.0  # type: ignore[misc]
    assert Oscillator(m=1, k=1, b=0.3) == OSC
    assert hash(Oscillator(m=1, k=1, b=0.3)) == hash(OSC)


# -- simulate ----------------------------------------------------------------
GOOD = {"x0": 1.0, "v0": 0.0, "t_end": 1.0, "dt": 0.01}


def _simulate(**changes):
    return simulate(OSC, **{**GOOD, **changes})


@pytest.mark.parametrize("name", ["x0", "v0"])
@pytest.mark.parametrize("value", [math.nan, math.inf, -math.inf, "0", None, True], ids=repr)
def test_simulate_rejects_bad_initial_state(name, value):
    with pytest.raises(ValueError, match=rf"^{name} must be a finite real number"):
        _simulate(**{name: value})


@pytest.mark.parametrize("value", [0, 0.0, -1.0, math.nan, math.inf, "1", None], ids=repr)
def test_simulate_rejects_bad_t_end(value):
    with pytest.raises(ValueError, match=r"^t_end must be a finite real number greater than 0"):
        _simulate(t_end=value)


@pytest.mark.parametrize("value", [0, 0.0, -0.01, math.inf, math.nan, "0.01", None], ids=repr)
def test_simulate_rejects_bad_dt(value):
    with pytest.raises(ValueError, match=r"^dt must be a finite real number greater than 0"):
        _simulate(dt=value)


def test_simulate_rejects_dt_longer_than_the_run():
    with pytest.raises(ValueError, match=r"^dt must not exceed t_end"):
        _simulate(t_end=1.0, dt=5.0)


@pytest.mark.parametrize(("t_end", "dt"), [(1.0, 1.0 / (MAX_STEPS + 10)), (1.0, 1e-9), (1e300, 1e-10)])
def test_simulate_rejects_too_many_steps(t_end, dt):
    # 1e300 / 1e-10 overflows to inf: still a ValueError, not an OverflowError.
    with pytest.raises(ValueError, match=r"^t_end/dt must be at most 10,000,000 steps"):
        _simulate(t_end=t_end, dt=dt)


def test_simulate_accepts_exactly_max_steps_worth_of_ratio():
    # Validation only: the boundary is checked without running ten million steps.
    from springlab.model.simulate import _step_count

    assert _step_count(1.0, 1.0 / MAX_STEPS)[2] == MAX_STEPS


@pytest.mark.parametrize("scheme", ["leapfrog", "", None, 3, "rk 4"], ids=repr)
def test_simulate_rejects_unknown_scheme_listing_valid_names(scheme):
    with pytest.raises(ValueError, match=r"^scheme must be one of 'euler', 'euler-cromer', 'rk2', 'rk4'"):
        _simulate(scheme=scheme)


def test_simulate_rejects_a_non_oscillator():
    with pytest.raises(ValueError, match=r"^osc must be an Oscillator"):
        simulate({"m": 1.0}, **GOOD)


def test_simulate_many_rejects_bad_batches():
    with pytest.raises(ValueError, match=r"^x0 must hold finite"):
        simulate_many(OSC, [0.0, math.nan], [0.0, 0.0], 1.0, 0.1)
    with pytest.raises(ValueError, match=r"^v0 must hold finite"):
        simulate_many(OSC, [0.0], [math.inf], 1.0, 0.1)
    with pytest.raises(ValueError, match=r"^x0 and v0 must be equal-length"):
        simulate_many(OSC, [0.0, 1.0], [0.0], 1.0, 0.1)
    with pytest.raises(ValueError, match=r"^t0 must"):
        simulate_many(OSC, [0.0], [0.0], 1.0, 0.1, t0=math.nan)
    with pytest.raises(ValueError, match=r"^a batch may hold at most"):
        simulate_many(OSC, np.zeros(1000), np.zeros(1000), 1.0, 1e-5)


@pytest.mark.parametrize("box", [(0, 1, 0), (1, 0, 0, 1), (0, 1, 1, 1), (0, math.nan, 0, 1)], ids=repr)
def test_simulate_many_rejects_bad_box(box):
    with pytest.raises(ValueError, match=r"^box must be"):
        simulate_many(OSC, [0.0], [0.0], 1.0, 0.1, box=box)


# -- direction_field ---------------------------------------------------------
@pytest.mark.parametrize("name", ["xlim", "ylim"])
@pytest.mark.parametrize(
    "limits",
    [(1.0, 1.0), (2.0, 1.0), (math.nan, 1.0), (0.0, math.inf), ("a", "b"), (0.0, 1.0, 2.0), 5.0, None,
     (-1.7e308, 1.7e308)],
    ids=repr,
)
def test_direction_field_rejects_bad_limits(name, limits):
    args = {"xlim": (-1.0, 1.0), "ylim": (-1.0, 1.0), name: limits}
    with pytest.raises(ValueError, match=rf"^{name}"):
        direction_field(OSC, args["xlim"], args["ylim"], 5)


@pytest.mark.parametrize("n", [1, 0, -3, MAX_FIELD_POINTS + 1, 2.5, True, "10", None, (5,), (5, 1), (5, 5, 5)],
                         ids=repr)
def test_direction_field_rejects_bad_counts(n):
    with pytest.raises(ValueError, match=r"^n must be"):
        direction_field(OSC, (-1.0, 1.0), (-1.0, 1.0), n)


def test_direction_field_rejects_bad_time():
    with pytest.raises(ValueError, match=r"^t must"):
        direction_field(OSC, (-1.0, 1.0), (-1.0, 1.0), 5, t=math.inf)
