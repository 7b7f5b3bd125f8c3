"""Equilibria: the numerical Jacobian, classification, root finding and saddle manifolds."""

import dataclasses
import math

import numpy as np
import pytest

from springlab.model import Equilibrium, Oscillator, classify, find_equilibria, jacobian, saddle_manifolds
from springlab.model import equilibria as equilibria_module


class Pendulum:
    """A nonlinear stand-in with only an ``rhs``: a = −sin(x) − 0.2·v."""

    def rhs(self, state, t=0.0):
        x, v = np.asarray(state, dtype=float)
        return np.stack([v, -np.sin(x) - 0.2 * v])


def _only(osc, xlim=(-5.0, 5.0), **kwargs):
    found = find_equilibria(osc, xlim, **kwargs)
    assert len(found) == 1, found
    return found[0]


# -- classification of the linear oscillator (m = 1) ----------------------
@pytest.mark.parametrize(
    ("k", "b", "kind"),
    [
        (1.0, 0.3, "stable spiral"),
        (1.0, 0.0, "centre"),
        (1.0, 3.0, "stable node"),
        (1.0, 2.0, "stable node"),  # critically damped: a repeated eigenvalue, a degenerate node
        (4.0, 4.0, "stable node"),
        (-1.0, 0.0, "saddle"),
        (-1.0, 0.5, "saddle"),
        (1.0, -0.3, "unstable spiral"),
        (1.0, -3.0, "unstable node"),
        (1.0, -2.0, "unstable node"),
        (0.0, 0.3, "degenerate"),
    ],
)
def test_linear_oscillator_classification(k, b, kind):
    # An asymmetric view so the origin is not a sample: it is found by refinement.
    eq = _only(Oscillator(m=1.0, k=k, b=b), xlim=(-3.7, 4.2))
    assert eq.kind == kind
    assert abs(eq.x) < 1e-11 and eq.v == 0.0


def test_the_lesson_spiral_has_the_expected_eigenvalues_and_description():
    eq = _only(Oscillator(m=1.0, k=1.0, b=0.3))
    expected = -0.15 + 1j * math.sqrt(1 - 0.15**2)
    assert eq.eigenvalues[0] == pytest.approx(expected, abs=1e-9)
    assert eq.eigenvalues[1] == pytest.approx(expected.conjugate(), abs=1e-9)
    assert eq.description == "stable spiral at (0, 0): λ = −0.15 ± 0.989i"


def test_descriptions_of_other_kinds_read_well():
    assert _only(Oscillator(k=1.0, b=0.0)).description == "centre at (0, 0): λ = ±1i"
    assert _only(Oscillator(k=-1.0, b=0.0)).description == "saddle at (0, 0): λ = 1, −1"
    assert _only(Oscillator(k=1.0, b=2.0)).description == "stable node at (0, 0): λ = −1 (repeated)"


def test_saddle_at_origin_has_eigenvalues_plus_minus_one_and_diagonal_eigenvectors():
    eq = _only(Oscillator(m=1.0, k=-1.0, b=0.0))
    assert eq.eigenvalues == pytest.approx((1.0, -1.0), abs=1e-9)
    assert not np.iscomplexobj(eq.eigenvectors)
    s = 1 / math.sqrt(2)
    # Columns match the eigenvalues and point toward +x.
    np.testing.assert_allclose(eq.eigenvectors, [[s, s], [s, -s]], atol=1e-9)


def test_mass_scales_the_eigenvalues():
    eq = _only(Oscillator(m=4.0, k=1.0, b=0.0))
    assert eq.kind == "centre"
    assert abs(eq.eigenvalues[0].imag) == pytest.approx(0.5, rel=1e-9)


# -- classify on its own --------------------------------------------------
@pytest.mark.parametrize(
    ("eigenvalues", "kind"),
    [
        ((1j, -1j), "centre"),
        ((1e-9 + 1j, 1e-9 - 1j), "centre"),  # finite-difference noise on a centre
        ((1e3 * (1e-8 + 1j), 1e3 * (1e-8 - 1j)), "centre"),  # relative, whatever the units
        ((-1e-3 + 1j, -1e-3 - 1j), "stable spiral"),
        ((1e-3 + 1j, 1e-3 - 1j), "unstable spiral"),
        ((-1.0, -1.0), "stable node"),
        ((-1 + 1e-8j, -1 - 1e-8j), "stable node"),  # a critically damped Jacobian with noise
        ((2.0, 1.0), "unstable node"),
        ((2.0, -1.0), "saddle"),
        ((0.0, -1.0), "degenerate"),
        ((1e-12, -1.0), "degenerate"),
        ((0.0, 0.0), "degenerate"),
    ],
)
def test_classify(eigenvalues, kind):
    assert classify(eigenvalues) == kind


@pytest.mark.parametrize("bad", [(1.0,), (1.0, 2.0, 3.0), ("a", 1.0), (math.nan, 1.0), (complex(1, math.inf), 1.0)])
def test_classify_rejects_anything_but_two_finite_numbers(bad):
    with pytest.raises(ValueError, match="eigenvalues"):
        classify(bad)


# -- the Jacobian -----------------------------------------------------------
@pytest.mark.parametrize(("m", "k", "b"), [(1.0, 1.0, 0.3), (2.0, -3.0, 0.5), (0.5, 4.0, -1.0), (1.0, 0.0, 0.0)])
@pytest.mark.parametrize(("x", "v"), [(0.0, 0.0), (1.3, -0.7), (-250.0, 1e4)])
def test_jacobian_of_the_linear_system(m, k, b, x, v):
    J = jacobian(Oscillator(m=m, k=k, b=b, A=0.4, omega=1.2), x, v, t=0.3)
    np.testing.assert_allclose(J, [[0.0, 1.0], [-k / m, -b / m]], rtol=0, atol=1e-6)


@pytest.mark.parametrize("x", [0.0, 1.0, -2.5, math.pi, 6.0])
def test_jacobian_of_a_nonlinear_rhs(x):
    J = jacobian(Pendulum(), x, 0.4)
    np.testing.assert_allclose(J, [[0.0, 1.0], [-math.cos(x), -0.2]], rtol=0, atol=1e-8)


def test_jacobian_validates_its_point():
    with pytest.raises(ValueError, match=r"^x must be a finite real number"):
        jacobian(Oscillator(), math.nan, 0.0)
    with pytest.raises(ValueError, match=r"^osc must have an rhs"):
        jacobian(object(), 0.0, 0.0)


# -- finding equilibria -----------------------------------------------------
@pytest.mark.parametrize("t", [0.0, 0.8, 2.0, 4.5])
def test_driven_system_equilibrium_is_that_of_the_frozen_field(t):
    osc = Oscillator(m=1.0, k=2.0, b=0.3, A=1.5, omega=1.1)
    eq = _only(osc, xlim=(-3.7, 4.2), t=t)
    assert eq.x == pytest.approx(1.5 * math.sin(1.1 * t) / 2.0, rel=1e-12, abs=1e-12)
    assert eq.kind == "stable spiral"


def test_an_equilibrium_outside_the_range_is_not_found():
    osc = Oscillator(k=1.0, b=0.3, A=2.0, omega=1.0)
    assert find_equilibria(osc, (-1.0, 1.0), t=math.pi / 2) == []  # at x = 2
    assert find_equilibria(osc, (1.5, 2.5), t=math.pi / 2)[0].x == pytest.approx(2.0, rel=1e-12)


def test_a_line_of_equilibria_gives_one_degenerate_point_nearest_zero():
    for xlim, expected in (((-3.0, 4.0), 0.0), ((2.0, 5.0), 2.0), ((-5.0, -1.5), -1.5)):
        eq = _only(Oscillator(k=0.0, b=0.3), xlim=xlim)
        assert eq.kind == "degenerate"
        assert eq.x == expected and eq.v == 0.0
    assert _only(Oscillator(k=0.0, b=0.0)).kind == "degenerate"


def test_a_nonlinear_rhs_finds_every_equilibrium_of_the_pendulum():
    found = find_equilibria(Pendulum(), (-7.0, 7.0))
    np.testing.assert_allclose([eq.x for eq in found], np.pi * np.arange(-2, 3), rtol=0, atol=1e-11)
    assert [eq.kind for eq in found] == ["stable spiral", "saddle", "stable spiral", "saddle", "stable spiral"]
    saddle = found[3]
    expected = (-0.1 + math.sqrt(0.01 + 1.0), -0.1 - math.sqrt(0.01 + 1.0))
    assert saddle.eigenvalues == pytest.approx(expected, abs=1e-8)


def test_equilibria_are_sorted_unique_and_within_the_range():
    found = find_equilibria(Pendulum(), (-20.0, 13.0), samples=501)
    xs = [eq.x for eq in found]
    assert xs == sorted(xs)
    assert np.all(np.diff(xs) > 1.0)
    assert len(found) == 11 and all(-20.0 <= x <= 13.0 for x in xs)


@pytest.mark.parametrize(
    ("xlim", "message"), [((1.0, 1.0), "xlim"), ((0.0, math.inf), r"xlim\[1\]"), ((2.0, 1.0), "xlim"), ((1.0,), "xlim")]
)
def test_find_equilibria_validates_xlim(xlim, message):
    with pytest.raises(ValueError, match=message):
        find_equilibria(Oscillator(), xlim)


@pytest.mark.parametrize("samples", [1, 2.5, True, 10**7])
def test_find_equilibria_validates_samples(samples):
    with pytest.raises(ValueError, match="samples"):
        find_equilibria(Oscillator(), (-1.0, 1.0), samples=samples)


def test_equilibrium_is_a_frozen_value():
    eq = _only(Oscillator(k=-1.0))
    with pytest.raises(dataclasses.FrozenInstanceError):
        eq.x = 1.0
    with pytest.raises(ValueError):
        eq.eigenvectors[0, 0] = 2.0
    assert eq == _only(Oscillator(k=-1.0)) and hash(eq) == hash(_only(Oscillator(k=-1.0)))
    with pytest.raises(ValueError, match="kind"):
        Equilibrium(0.0, 0.0, (1.0, -1.0), np.eye(2), "whirlpool")


# -- saddle manifolds -------------------------------------------------------
BOX = (-5.0, 5.0, -4.0, 4.0)


def _saddle(k=-1.0, b=0.0):
    osc = Oscillator(m=1.0, k=k, b=b)
    return osc, _only(osc)


def test_saddle_manifolds_of_the_linear_saddle_lie_on_the_diagonals():
    osc, eq = _saddle()
    branches = saddle_manifolds(osc, eq, t_end=40.0, dt=0.01, box=BOX)
    assert set(branches) == {"unstable", "stable"}
    for name, slope in (("unstable", 1.0), ("stable", -1.0)):
        assert len(branches[name]) == 2
        for sol in branches[name]:
            assert np.isfinite(sol.t).all() and np.isfinite(sol.x).all() and np.isfinite(sol.v).all()
            np.testing.assert_allclose(sol.v, slope * sol.x, rtol=0, atol=1e-9)
            assert sol.status == "escaped"  # each branch runs out of the box
            assert max(abs(sol.x[-1]), abs(sol.v[-1])) >= 4.0


def test_branches_start_close_to_the_saddle_and_move_away_along_their_eigenvectors():
    osc, eq = _saddle(k=-1.0, b=0.5)
    offset = 1e-6
    branches = saddle_manifolds(osc, eq, t_end=40.0, dt=0.01, box=BOX, offset=offset)
    start_distance = offset * 10.0  # the larger side of the box
    unstable_vector = eq.eigenvectors[:, 0]
    stable_vector = eq.eigenvectors[:, 1]
    for name, vector in (("unstable", unstable_vector), ("stable", stable_vector)):
        plus, minus = branches[name]
        for sol, sign in ((plus, 1.0), (minus, -1.0)):
            start = np.array([sol.x[0] - eq.x, sol.v[0] - eq.v])
            assert np.hypot(*start) == pytest.approx(start_distance, rel=1e-9)
            np.testing.assert_allclose(start, sign * start_distance * vector, atol=1e-15)
            distance = np.hypot(sol.x - eq.x, sol.v - eq.v)
            assert np.all(np.diff(distance) > 0)  # always away from the saddle, in the run's own time direction
            # Early on it is still along its eigenvector, on its own side.
            early = np.array([sol.x[100] - eq.x, sol.v[100] - eq.v])
            assert np.dot(early, sign * vector) / np.hypot(*early) > 1 - 1e-6
    assert np.all(np.diff(branches["unstable"][0].t) > 0)
    assert np.all(np.diff(branches["stable"][0].t) < 0)  # the stable manifold is traced backward in time


def test_saddle_manifolds_without_a_box_scale_the_offset_by_the_point():
    osc, eq = _saddle()
    plus, _ = saddle_manifolds(osc, eq, t_end=1.0, dt=0.01, offset=1e-3)["unstable"]
    assert np.hypot(plus.x[0], plus.v[0]) == pytest.approx(1e-3, rel=1e-9)
    assert plus.ok


def test_saddle_manifolds_need_a_saddle():
    osc = Oscillator(k=1.0, b=0.3)
    with pytest.raises(ValueError, match="saddle"):
        saddle_manifolds(osc, _only(osc), t_end=1.0, dt=0.1)
    osc, eq = _saddle()
    with pytest.raises(ValueError, match="offset"):
        saddle_manifolds(osc, eq, t_end=1.0, dt=0.1, offset=0.0)


def test_find_equilibria_can_keep_only_the_nearest_to_the_middle():
    pendulum = Oscillator(k=1.0, b=0.1, spring="k*sin(x)")
    every = find_equilibria(pendulum, (-100.0, 120.0))
    assert len(every) == 70  # x = nπ for n = -31 ... 38: every multiple of π in the window
    nearest = find_equilibria(pendulum, (-100.0, 120.0), max_count=5)
    middle = 10.0
    expected = sorted(every, key=lambda eq: abs(eq.x - middle))[:5]
    assert [eq.x for eq in nearest] == sorted(eq.x for eq in expected)
    assert [eq.kind for eq in nearest] == [eq.kind for eq in sorted(expected, key=lambda eq: eq.x)]
    assert find_equilibria(pendulum, (-1.0, 1.0), max_count=5) == find_equilibria(pendulum, (-1.0, 1.0))
    for bad in (0, -1, 2.5, True, "3"):
        with pytest.raises(ValueError, match="max_count"):
            find_equilibria(pendulum, (-1.0, 1.0), max_count=bad)


@pytest.mark.parametrize("k, b, A, omega, t", [(1.0, 0.1, 0.0, 0.0, 0.0), (4.0, 0.5, 1.5, 2.0, 0.7),
                                                 (-2.0, 0.2, 0.3, 1.0, 2.5), (0.5, 3.0, -1.0, 0.4, 10.0)])
def test_the_linear_laws_exact_equilibrium_is_the_one_the_root_finder_finds(k, b, A, omega, t):
    lesson = Oscillator(m=2.0, k=k, b=b, A=A, omega=omega)
    written = Oscillator(m=2.0, k=k, b=b, A=A, omega=omega, spring="1*k*x")  # the same law, by the general search
    assert lesson.has_default_laws and not written.has_default_laws
    exact, searched = find_equilibria(lesson, (-5, 5), t), find_equilibria(written, (-5, 5), t)
    assert len(exact) == len(searched) == 1
    assert exact[0].x == pytest.approx(searched[0].x, abs=1e-10)
    assert exact[0].x == pytest.approx(A * math.sin(omega * t) / k, rel=1e-15, abs=1e-300)
    assert exact[0].kind == searched[0].kind
    np.testing.assert_allclose(exact[0].eigenvalues, searched[0].eigenvalues, rtol=1e-9)


@pytest.mark.parametrize("k", [-2.0, -1e-3, 1e-6, 0.3, 10.0, 1e4])
@pytest.mark.parametrize("b", [-0.5, 0.0, 1e-9, 0.1, 2.0, 2 * math.sqrt(10.0), 50.0])
@pytest.mark.parametrize("m", [0.5, 3.7])
def test_closed_form_linearisation_of_the_lessons_laws_matches_finite_differences(m, k, b):
    """The lesson's laws are classified in closed form; the general path (finite differences, eig) agrees."""
    osc = Oscillator(m=m, k=k, b=b, A=1.3, omega=0.7)
    (closed,) = find_equilibria(osc, (-5.0, 5.0), 0.0)
    (general,) = equilibria_module._classified(osc, [(closed.x, None)], -5.0, 5.0, 0.0, None)
    assert closed.kind == general.kind
    np.testing.assert_allclose(closed.eigenvalues, general.eigenvalues, rtol=1e-6, atol=1e-9)
    np.testing.assert_allclose(np.abs(closed.eigenvectors), np.abs(general.eigenvectors), rtol=1e-5, atol=1e-6)
    np.testing.assert_allclose(np.linalg.norm(closed.eigenvectors, axis=0), 1.0)


def test_closed_form_linearisation_at_the_ends_of_the_parameter_bounds():
    (eq,) = find_equilibria(Oscillator(m=1e-6, k=1e-12, b=1e6), (-1.0, 1.0))
    assert eq.kind == "degenerate"  # -1e-18 beside -1e12 is zero at any relative tolerance
    assert eq.eigenvalues[0] == pytest.approx(-1e-18) and eq.eigenvalues[1] == pytest.approx(-1e12)
    with pytest.raises(ValueError, match=r"^m must be between"):
        Oscillator(m=5e-324, k=1.0, b=1.0)  # 1/m would overflow: refused before any linearisation
