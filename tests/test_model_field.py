"""The direction field and the elementwise right-hand side."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from springlab.model import Oscillator, direction_field
from springlab.model.oscillator import MIN_MAGNITUDE

LESSON = Oscillator(m=1.0, k=1.0, b=0.3)


def test_rhs_is_elementwise_on_meshgrid_arrays_like_the_lesson():
    m, k, b = 1.0, 1.0, 0.3
    coords = np.linspace(-4, 4, 11)
    X, Y = np.meshgrid(coords, coords)
    F, G = LESSON.rhs([X, Y])
    assert F.shape == G.shape == X.shape
    np.testing.assert_array_equal(F, Y)
    np.testing.assert_allclose(G, 1 / m * (-k * X - b * Y), rtol=0, atol=1e-15)


def test_rhs_includes_the_driving_force_at_time_t():
    osc = Oscillator(m=2.0, k=3.0, b=0.5, A=0.7, omega=1.3)
    X, Y = np.meshgrid(np.linspace(-2, 2, 4), np.linspace(-1, 1, 3))
    t = 0.9
    F, G = osc.rhs([X, Y], t)
    np.testing.assert_array_equal(F, Y)
    np.testing.assert_allclose(G, (0.7 * np.sin(1.3 * t) - 3.0 * X - 0.5 * Y) / 2.0, rtol=1e-15, atol=1e-15)
    np.testing.assert_allclose(osc.rhs([1.0, 2.0], t), [2.0, (0.7 * np.sin(1.3 * t) - 3.0 - 1.0) / 2.0])


@pytest.mark.parametrize("t", [0.0, 0.9, np.array(2.5)])
def test_rhs_of_the_lesson_laws_is_the_three_laws_arithmetic_to_the_bit(t):
    """The lesson's laws take a short path; it must give what the laws one by one give."""
    osc = Oscillator(m=2.0, k=3.0, b=0.5, A=0.7, omega=1.3)
    X, Y = np.meshgrid(np.linspace(-2, 2, 25), np.linspace(-1, 1, 25))
    _, G = osc.rhs([X, Y], t)
    laws = (osc.driving_force(t) - osc.spring_force(X) - osc.damping_force(Y, X)) / osc.m
    np.testing.assert_array_equal(G, laws)
    assert osc.rhs([1.0, 2.0], t).shape == (2,)


def test_rhs_rejects_a_state_that_is_not_a_pair():
    with pytest.raises(ValueError, match=r"^state must be \[x, v\]"):
        LESSON.rhs([1.0, 2.0, 3.0])


def _unit_where_nonzero(U, V):
    length = np.hypot(U, V)
    nonzero = length > 0
    np.testing.assert_allclose(length[nonzero], 1.0, rtol=0, atol=1e-12)
    return nonzero


def test_field_is_the_normalised_lesson_field_on_a_meshgrid():
    X, Y, U, V = direction_field(LESSON, (-4, 4), (-4, 4), 11)
    coords = np.linspace(-4, 4, 11)
    X_ref, Y_ref = np.meshgrid(coords, coords)
    np.testing.assert_array_equal(X, X_ref)
    np.testing.assert_array_equal(Y, Y_ref)
    F, G = Y_ref, -X_ref - 0.3 * Y_ref
    M = np.hypot(F, G)
    M[M == 0] = 1  # the lesson's guard against zero division
    np.testing.assert_allclose(U, F / M, rtol=0, atol=1e-12)
    np.testing.assert_allclose(V, G / M, rtol=0, atol=1e-12)
    nonzero = _unit_where_nonzero(U, V)
    assert nonzero.sum() == 11 * 11 - 1


def test_field_is_exactly_zero_at_the_equilibrium():
    X, Y, U, V = direction_field(LESSON, (-4, 4), (-4, 4), 11)
    origin = (X == 0) & (Y == 0)
    assert origin.sum() == 1
    assert U[origin][0] == 0.0 and V[origin][0] == 0.0
    assert not np.isnan(U).any() and not np.isnan(V).any()


def test_field_shapes_follow_meshgrid_with_nx_ny_pairs():
    X, Y, U, V = direction_field(LESSON, (-1, 1), (-2, 2), (5, 7))
    assert X.shape == Y.shape == U.shape == V.shape == (7, 5)
    np.testing.assert_array_equal(X[0], np.linspace(-1, 1, 5))
    np.testing.assert_array_equal(Y[:, 0], np.linspace(-2, 2, 7))
    X2, *_ = direction_field(LESSON, (-1, 1), (-2, 2), np.int64(3))
    assert X2.shape == (3, 3)


@pytest.mark.parametrize("limits", [(-1e300, 1e300), (-1e-300, 1e-300), (1e300, 1.5e300)])
def test_field_never_returns_nan_for_extreme_limits(limits):
    for osc in (LESSON, Oscillator(m=1e-6, k=1e6, b=1e6), Oscillator(k=-1, b=-1, A=1e6, omega=1)):
        X, Y, U, V = direction_field(osc, limits, limits, 9, t=0.5)
        for array in (X, Y, U, V):
            assert np.isfinite(array).all()
        _unit_where_nonzero(U, V)


def test_field_at_time_t_includes_driving():
    osc = Oscillator(m=1, k=1, b=0, A=1.0, omega=1.0)
    # At the origin the only force is the driving: the vector points along +v.
    _, _, U, V = direction_field(osc, (-1, 1), (-1, 1), 3, t=np.pi / 2)
    assert (U[1, 1], V[1, 1]) == (0.0, 1.0)


finite = st.floats(min_value=-1e6, max_value=1e6, allow_nan=False)
spring = finite.filter(lambda value: value == 0 or abs(value) >= MIN_MAGNITUDE)  # what Oscillator allows


@settings(max_examples=60, deadline=None)
@given(
    m=st.floats(min_value=1e-3, max_value=1e3),
    k=spring,
    b=finite,
    low=finite,
    width=st.floats(min_value=1e-3, max_value=1e6),
    n=st.integers(min_value=2, max_value=12),
)
def test_field_vectors_are_unit_or_zero(m, k, b, low, width, n):
    osc = Oscillator(m=m, k=k, b=b)
    _, _, U, V = direction_field(osc, (low, low + width), (-width, width), n)
    assert U.shape == (n, n)
    assert np.isfinite(U).all() and np.isfinite(V).all()
    _unit_where_nonzero(U, V)
