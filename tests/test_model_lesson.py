"""The lesson's printed numbers, and its own loop, reproduced by ``simulate``."""

import math

import numpy
import pytest

from springlab.model import Oscillator, simulate

T = 12 * numpy.pi
N = 5000
DT = T / N


def lesson_euler_cromer(state, rhs, time, dt):
    """The lesson's ``euler_cromer`` (time as explicit argument), verbatim."""
    mid_state = state + rhs(state, time) * dt  # Euler step
    mid_derivs = rhs(mid_state, time)  # update derivatives
    next_state = numpy.array([mid_state[0], state[1] + mid_derivs[1] * dt])
    return next_state


def lesson_run(rhs, x0, v0, times):
    """The lesson's loop: N samples, N - 1 steps, passing ``times[i]`` to the step."""
    num_sol = numpy.zeros([N, 2])
    num_sol[0, 0] = x0
    num_sol[0, 1] = v0
    for i in range(N - 1):
        num_sol[i + 1] = lesson_euler_cromer(num_sol[i], rhs, times[i], DT)
    return num_sol


def test_lesson_maxima_of_phase_plane_case():
    sol = simulate(Oscillator(m=1, k=1, b=0.3), x0=3, v0=3, t_end=T, dt=DT, scheme="euler-cromer")
    assert sol.status == "complete"
    assert len(sol) == N + 1
    assert numpy.max(sol.x) == pytest.approx(4.0948277569088525, abs=1e-12)
    assert numpy.max(sol.v) == pytest.approx(3.0, abs=1e-12)


def test_lesson_loop_with_dampedspring_matches_simulate():
    m, k, b = 1.0, 1.0, 0.3

    def dampedspring(state, time=0):
        derivs = numpy.array([state[1], 1 / m * (-k * state[0] - b * state[1])])
        return derivs

    num_sol = lesson_run(dampedspring, 3, 3, numpy.linspace(0, T, N))
    sol = simulate(Oscillator(m=m, k=k, b=b), 3, 3, T, DT, "euler-cromer")
    # The lesson takes N - 1 steps; simulate takes N. Compare the common prefix.
    numpy.testing.assert_allclose(sol.x[:N], num_sol[:, 0], rtol=0, atol=1e-12)
    numpy.testing.assert_allclose(sol.v[:N], num_sol[:, 1], rtol=0, atol=1e-12)
    assert numpy.max(num_sol[:, 0]) == 4.0948277569088525


def test_lesson_loop_with_drivenspring_matches_simulate():
    """Driven case: the compiled phasor driving equals A·sin(ω·t) step by step.

    The lesson passes ``t = linspace(0, T, N)``, spaced T/(N-1) while it steps
    dt = T/N; here the loop is given the true sample times i·dt instead.
    """
    m, k, b, A, ω = 1.0, 1.0, 0.3, 0.5, 3.0

    def F(time):
        return A * math.sin(ω * time)

    def drivenspring(state, time):
        derivs = numpy.array([state[1], 1 / m * (F(time) - k * state[0] - b * state[1])])
        return derivs

    num_sol = lesson_run(drivenspring, 3, 3, numpy.arange(N) * DT)
    sol = simulate(Oscillator(m=m, k=k, b=b, A=A, omega=ω), 3, 3, T, DT, "euler-cromer")
    numpy.testing.assert_allclose(sol.t[:N], numpy.arange(N) * DT, rtol=0, atol=1e-12)
    numpy.testing.assert_allclose(sol.x[:N], num_sol[:, 0], rtol=0, atol=1e-12)
    numpy.testing.assert_allclose(sol.v[:N], num_sol[:, 1], rtol=0, atol=1e-12)


def test_solution_samples_are_multiples_of_dt():
    sol = simulate(Oscillator(m=1, k=1, b=0.3), 3, 3, T, DT, "euler-cromer")
    numpy.testing.assert_allclose(sol.t, numpy.arange(N + 1) * DT, rtol=0, atol=1e-12)
    assert sol.t[-1] == pytest.approx(T, abs=1e-12)
    assert sol.scheme == "euler-cromer"
    assert sol.ok and sol.message == ""
