"""The route to chaos: orbit diagrams, basins and Lyapunov exponents against independent computations.

References: the driven pendulum θ'' + θ'/Q + sin θ = g·cos(ω_D·t), Q = 2,
ω_D = 2/3, of Baker & Gollub, "Chaotic Dynamics: An Introduction" (2nd ed.,
1996, ch. 3-4); the double-well Duffing oscillator x'' + 0.3·x' − x + x³ =
γ·cos(1.2·t) (Jordan & Smith, "Nonlinear Ordinary Differential Equations",
4th ed., 2007, ch. 13: period 1 at γ = 0.20, 2 at 0.28, 4 at 0.29, 5 at
0.37, chaos at 0.50); the Ueda oscillator x'' + 0.05·x' + x³ = 7.5·cos t,
largest exponent 0.1034 (J. C. Sprott, "Chaos and Time-Series Analysis",
2003, table of Lyapunov exponents). Basins are checked point by point
against scipy's DOP853.
"""

from __future__ import annotations

import dataclasses
import math
import os
import signal
import subprocess
import sys
import textwrap
import threading
import time
from pathlib import Path

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from springlab.model import Oscillator, chaos, poincare_section, worker_threads
from springlab.model.chaos import basins, lyapunov_exponent, orbit_diagram
from springlab.model.work import CancelledError, CancelToken, cancellable

ROOT = Path(__file__).resolve().parents[1]
TAU = 2 * math.pi
PENDULUM = Oscillator(k=1, b=0.5, A=1.07, omega=2 / 3, spring="k*sin(x)", forcing="A*cos(omega*t)")
DUFFING = Oscillator(k=1, b=0.3, A=0.2, omega=1.2, spring="-k*x + x**3", forcing="A*cos(omega*t)")
DOUBLE_WELL = Oscillator(k=1, b=0.3, spring="-k*x + x**3")
DRIVEN_WELL = Oscillator(k=1, b=0.3, A=0.3, omega=1.2, spring="-k*x + x**3")
UEDA = Oscillator(k=1, b=0.05, A=7.5, omega=1, spring="k*x**3", forcing="A*cos(omega*t)")


# -- orbit diagrams --------------------------------------------------------------------------------------------
def test_pendulum_period_doubling_cascade_of_baker_and_gollub():
    gs = np.array([0.9, 1.06, 1.07, 1.075, 1.081, 1.085, 1.15, 1.35, 1.45, 1.47, 1.5])
    diagram = orbit_diagram(PENDULUM, "A", gs, transient=1000, periods=200, wrap=TAU)
    assert diagram.points.shape == (gs.size, 200, 2)
    assert np.all(np.abs(diagram.points[:, :, 0]) <= math.pi)
    # Period 1, doubling near 1.066 and again near 1.079, chaos past 1.083; period 1 again
    # at 1.35 (a rotation), then 2 and 4 and chaos at 1.5.
    assert diagram.period(tol=1e-5).tolist() == [1, 1, 2, 2, 4, 0, 0, 1, 2, 4, 0]
    chaotic = diagram.points[gs == 1.5][0]
    assert len(np.unique(np.round(chaotic, 6), axis=0)) == 200  # a strange attractor: no point repeats


def test_duffing_period_doubling_cascade_of_jordan_and_smith():
    gammas = np.array([0.20, 0.28, 0.29, 0.37, 0.50])
    diagram = orbit_diagram(DUFFING, "A", gammas, transient=500, periods=200)
    assert diagram.period(tol=1e-5).tolist() == [1, 2, 4, 5, 0]


def test_counting_points_by_hand_agrees_with_period():
    diagram = orbit_diagram(PENDULUM, "A", [1.07, 1.081], transient=1000, periods=64, wrap=TAU)
    counts = [len(np.unique(np.round(points, 4), axis=0)) for points in diagram.points]
    assert counts == [2, 4]


@pytest.mark.parametrize("parameter, values, field", [("A", [0.9, 1.07, 1.2], "A"),
                                                      ("omega", [0.6, 2 / 3, 0.7], "omega"),
                                                      ("b", [0.45, 0.5], "b"), ("m", [0.9, 1.1], "m")])
def test_restarted_points_are_the_poincare_section_at_each_value(parameter, values, field):
    diagram = orbit_diagram(PENDULUM, parameter, values, x0=0.3, v0=-0.2, transient=20, periods=30,
                            steps_per_period=96, restart=True)
    for value, points in zip(values, diagram.points, strict=True):
        (xs, vs), = poincare_section(dataclasses.replace(PENDULUM, **{field: value}), [0.3], [-0.2], periods=30,
                                     transient=20, steps_per_period=96)
        np.testing.assert_array_equal(points[:, 0], xs[1:])
        np.testing.assert_array_equal(points[:, 1], vs[1:])


def test_a_named_constant_is_a_parameter():
    osc = Oscillator(k=1, b=0.3, A=0.28, omega=1.2, spring="-k*x + eps*x**3", constants={"eps": 1.0})
    diagram = orbit_diagram(osc, "eps", [0.5, 1.0], restart=True, transient=50, periods=20)
    (xs, _), = poincare_section(dataclasses.replace(osc, constants={"eps": 0.5}), [0.0], [0.0], periods=20,
                                 transient=50)
    np.testing.assert_array_equal(diagram.points[0, :, 0], xs[1:])


def test_continuation_carries_the_state_from_value_to_value():
    values = [1.07, 1.078]
    follow = orbit_diagram(PENDULUM, "A", values, transient=1000, periods=100)
    single = orbit_diagram(PENDULUM, "A", values[:1], transient=1000, periods=100)
    np.testing.assert_array_equal(follow.points[0], single.points[0])  # the first value starts from (x0, v0)
    # At 1.078 the state carried from 1.07 stays on the period-2 orbit; from rest it finds another attractor.
    fresh = orbit_diagram(PENDULUM, "A", values[1:], transient=1000, periods=100)
    assert follow.period(tol=1e-5)[1] == 2 and fresh.period(tol=1e-5)[0] != 2


def test_threads_do_not_change_the_results(monkeypatch):
    values = np.linspace(1.0, 1.1, 9)
    together = orbit_diagram(PENDULUM, "A", values, transient=30, periods=20, restart=True)
    grid = basins(DRIVEN_WELL, (-2, 2), (-2, 2), 24, t_end=40 * TAU / 1.2)
    monkeypatch.setattr(worker_threads, "WORKERS", 1)
    alone = orbit_diagram(PENDULUM, "A", values, transient=30, periods=20, restart=True)
    np.testing.assert_array_equal(together.points, alone.points)
    single = basins(DRIVEN_WELL, (-2, 2), (-2, 2), 24, t_end=40 * TAU / 1.2)
    np.testing.assert_array_equal(grid.labels, single.labels)
    np.testing.assert_array_equal(grid.attractors, single.attractors)


def test_a_divergent_value_is_nan_and_the_next_restarts():
    osc = Oscillator(k=1, b=0.1, A=0.5, omega=1.0)
    diagram = orbit_diagram(osc, "b", [-3.0, 0.1], transient=200, periods=5)
    assert np.isnan(diagram.points[0]).all()
    (xs, _), = poincare_section(dataclasses.replace(osc, b=0.1), [0.0], [0.0], periods=5, transient=200)
    np.testing.assert_array_equal(diagram.points[1, :, 0], xs[1:])


# -- basins ----------------------------------------------------------------------------------------------------
def _double_well_rhs(b: float, amplitude: float, omega: float):
    def rhs(t, y):
        x, v = y.reshape(2, -1)
        return np.concatenate([v, -b * v + x - x**3 + amplitude * np.sin(omega * t)])
    return rhs


def _interior(labels: np.ndarray) -> np.ndarray:
    """Grid points whose eight neighbours share their label (away from a basin boundary)."""
    inner = labels[1:-1, 1:-1]
    same = np.ones(inner.shape, dtype=bool)
    for di in (-1, 0, 1):
        for dj in (-1, 0, 1):
            same &= labels[1 + di:labels.shape[0] - 1 + di, 1 + dj:labels.shape[1] - 1 + dj] == inner
    mask = np.zeros(labels.shape, dtype=bool)
    mask[1:-1, 1:-1] = same & (inner >= 0)
    return mask


def _sample(mask: np.ndarray, count: int) -> tuple[np.ndarray, np.ndarray]:
    rows, cols = np.nonzero(mask)
    pick = np.random.default_rng(7).choice(rows.size, size=count, replace=False)
    return rows[pick], cols[pick]


def test_undriven_double_well_basins_are_its_two_equilibria():
    result = basins(DOUBLE_WELL, (-2, 2), (-2, 2), 200)
    assert result.labels.shape == (200, 200) and not result.driven
    assert result.periods.tolist() == [1, 1]
    np.testing.assert_allclose(np.abs(result.attractors), [[1, 0], [1, 0]], atol=1e-6)
    assert (result.labels >= 0).mean() > 0.999
    # Row i is the i-th v from ylim[0] up, column j the j-th x: (1.1, 0) stays in the right well,
    # and a push from the saddle (0, ±0.3) goes the way it points.
    for x, v, end in ((1.1, 0.0, 1.0), (0.0, 0.3, 1.0), (0.0, -0.3, -1.0), (-1.1, 0.0, -1.0)):
        i, j = np.argmin(np.abs(result.v - v)), np.argmin(np.abs(result.x - x))
        assert result.attractors[result.labels[i, j], 0] == pytest.approx(end)
    # The basins' end states against scipy's DOP853 at a sample of points.
    rows, cols = _sample(_interior(result.labels), 40)
    start = np.concatenate([result.x[cols], result.v[rows]])
    end = solve_ivp(_double_well_rhs(0.3, 0.0, 0.0), (0, result.t_end), start, method="DOP853", rtol=1e-10,
                    atol=1e-12).y[:40, -1]
    np.testing.assert_allclose(result.attractors[result.labels[rows, cols], 0], end, atol=1e-6)


def test_driven_double_well_period_one_basins_against_scipy():
    osc = dataclasses.replace(DRIVEN_WELL, A=0.25)
    result = basins(osc, (-2, 2), (-2, 2), 120)
    assert result.driven and result.periods.tolist() == [1, 1]
    assert (result.labels >= 0).mean() > 0.99
    period = TAU / osc.omega
    assert result.t_end == pytest.approx(100 * period)
    rows, cols = _sample(_interior(result.labels), 40)
    start = np.concatenate([result.x[cols], result.v[rows]])
    solution = solve_ivp(_double_well_rhs(0.3, 0.25, 1.2), (0, result.t_end), start, method="DOP853", rtol=1e-10,
                         atol=1e-12)
    end_x, end_v = solution.y[:40, -1], solution.y[40:, -1]
    distance = np.hypot(end_x[:, None] - result.attractors[:, 0], end_v[:, None] - result.attractors[:, 1])
    assert distance.min(axis=1).max() < 1e-5
    np.testing.assert_array_equal(np.argmin(distance, axis=1), result.labels[rows, cols])


def test_period_two_orbits_are_recognised():
    result = basins(dataclasses.replace(DRIVEN_WELL, A=0.28), (-2, 2), (-2, 2), 60)
    assert result.periods.tolist() == [2, 2]
    assert [orbit.shape for orbit in result.orbits] == [(2, 2), (2, 2)]
    assert (result.labels >= 0).mean() > 0.98


def test_driven_double_well_at_a_0_3_has_a_chaotic_attractor_in_each_well():
    result = basins(DRIVEN_WELL, (-2, 2), (-2, 2), 150)
    assert result.periods.tolist() == [0, 0]
    sides = [np.sign(orbit[:, 0]) for orbit in result.orbits]
    assert {float(side[0]) for side in sides} == {-1.0, 1.0} and all((side == side[0]).all() for side in sides)
    counts = np.bincount(result.labels[result.labels >= 0])
    assert abs(counts[0] - counts[1]) < 0.05 * counts.sum()  # the symmetry (x, v, t) -> (-x, -v, t + T/2)
    # Which well each start ends in, against scipy: the chaotic motion never leaves its well.
    rows, cols = _sample(_interior(result.labels), 30)
    start = np.concatenate([result.x[cols], result.v[rows]])
    end = solve_ivp(_double_well_rhs(0.3, 0.3, 1.2), (0, result.t_end), start, method="DOP853", rtol=1e-10,
                    atol=1e-12).y[:30, -1]
    wells = np.array([side[0] for side in sides])
    np.testing.assert_array_equal(wells[result.labels[rows, cols]], np.sign(end))


def test_a_pendulum_needs_wrap_to_see_its_rotations():
    osc = dataclasses.replace(PENDULUM, A=1.35)
    wrapped = basins(osc, (-math.pi, math.pi), (-3, 3), 40, wrap=TAU, t_end=200 * TAU / osc.omega)
    assert wrapped.periods.tolist() and set(wrapped.periods.tolist()) <= {1, 2}
    assert (wrapped.labels >= 0).mean() > 0.95
    assert np.all(np.abs(wrapped.attractors[:, 0]) <= math.pi)


def test_diverging_starts_are_undecided():
    osc = Oscillator(k=1, b=0.3, spring="k*x - x**3")  # a single well: beyond |x| = 1 it runs away
    result = basins(osc, (-3, 3), (-3, 3), 30)
    assert result.diverged[np.argmin(np.abs(result.v)), -1] and result.labels[np.argmin(np.abs(result.v)), -1] == -1
    assert result.labels[result.diverged].max() == -1
    centre = result.labels[np.argmin(np.abs(result.v)), np.argmin(np.abs(result.x))]
    np.testing.assert_allclose(result.attractors[centre], [0, 0], atol=1e-6)


# -- Lyapunov exponents ----------------------------------------------------------------------------------------
@pytest.mark.parametrize("m, k, b", [(1.0, 1.0, 0.2), (2.0, 3.0, 0.5), (1.0, 4.0, 1.0)])
def test_a_damped_linear_oscillator_has_exponent_minus_b_over_2m(m, k, b):
    result = lyapunov_exponent(Oscillator(m=m, k=k, b=b), 1.0, 0.0)
    assert result.exponent == pytest.approx(-b / (2 * m), abs=1e-3)
    assert float(result) == result.exponent and result.running.shape == result.times.shape == (2000,)


def test_a_driven_linear_oscillator_is_periodic_and_negative():
    result = lyapunov_exponent(Oscillator(k=1, b=0.2, A=1.0, omega=1.5), 0.0, 0.0)
    assert result.exponent == pytest.approx(-0.1, abs=1e-3)


def test_the_ueda_oscillator_is_chaotic():
    result = lyapunov_exponent(UEDA, 2.5, 0.0, periods=5000)
    assert result.exponent == pytest.approx(0.1034, abs=0.015)  # Sprott's value
    assert result.error < 0.01 and result.running[-1] == result.exponent


def test_pendulum_exponents_follow_its_orbit_diagram():
    periodic = lyapunov_exponent(dataclasses.replace(PENDULUM, A=0.9), 0.0, 0.0)
    chaotic = lyapunov_exponent(dataclasses.replace(PENDULUM, A=1.5), 0.0, 0.0)
    assert periodic.exponent < -0.05 and chaotic.exponent > 0.05


def test_lyapunov_refuses_bad_arguments():
    with pytest.raises(ValueError, match="omega must be > 0"):
        lyapunov_exponent(Oscillator(forcing="A*cos(2*t)", A=1.0), 0.0, 0.0)
    with pytest.raises(ValueError, match="d0"):
        lyapunov_exponent(UEDA, 0.0, 0.0, d0=0.1)
    with pytest.raises(ValueError, match="x0"):
        lyapunov_exponent(UEDA, math.nan, 0.0)
    with pytest.raises(ValueError, match="periods"):
        lyapunov_exponent(UEDA, 0.0, 0.0, periods=5)
    with pytest.raises(ValueError, match="steps_per_period"):
        lyapunov_exponent(UEDA, 0.0, 0.0, steps_per_period=4)
    with pytest.raises(ValueError, match="osc"):
        lyapunov_exponent("ueda", 0.0, 0.0)


# -- validation ------------------------------------------------------------------------------------------------
@pytest.mark.parametrize("arguments, match", [
    (dict(parameter="x"), "parameter must be one of"),
    (dict(values=[]), "values must be a 1-D"),
    (dict(values=np.ones(6000)), "5000"),
    (dict(values=[1.0, math.inf]), "values must hold finite"),
    (dict(parameter="omega", values=[1.0, 0.0]), "values of omega"),
    (dict(parameter="m", values=[-1.0]), "values of m"),
    (dict(values="abc"), "values must be"),
    (dict(transient=-1), "transient"),
    (dict(periods=0), "periods"),
    (dict(steps_per_period=2), "steps_per_period"),
    (dict(x0=math.nan), "x0"),
    (dict(v0="1"), "v0"),
    (dict(restart=1), "restart"),
    (dict(wrap=0.0), "wrap"),
    (dict(scheme="leapfrog"), "scheme"),
    (dict(values=np.ones(5000), periods=100_000), "values × \\(transient \\+ periods\\)"),
    (dict(values=np.ones(2000), periods=20_000, steps_per_period=8), "values × periods"),
])
def test_orbit_diagram_refuses_bad_arguments(arguments, match):
    call = dict(parameter="A", values=[1.0])
    call.update(arguments)
    with pytest.raises(ValueError, match=match):
        orbit_diagram(PENDULUM, call.pop("parameter"), call.pop("values"), **call)


def test_orbit_diagram_needs_a_driving_period():
    with pytest.raises(ValueError, match="omega must be > 0"):
        orbit_diagram(Oscillator(k=1, b=0.1), "A", [1.0])
    with pytest.raises(ValueError, match="osc"):
        orbit_diagram(None, "A", [1.0])


@pytest.mark.parametrize("arguments, match", [
    (dict(xlim=(1, 1)), "xlim must have low < high"),
    (dict(xlim=5), "xlim must be a pair"),
    (dict(ylim=(0, math.nan)), "ylim\\[1\\]"),
    (dict(n=1), "n must be"),
    (dict(n=2.5), "n must be"),
    (dict(n=5000), "n must be"),
    (dict(t_end=-1.0), "t_end"),
    (dict(t_end=10.0), "t_end must span"),
    (dict(steps_per_period=4), "steps_per_period"),
    (dict(max_period=0), "max_period"),
    (dict(tol=0.0), "tol"),
    (dict(cell=-1.0), "cell"),
    (dict(wrap=math.inf), "wrap"),
    (dict(scheme=None), "scheme"),
    (dict(n=2000, t_end=1e5), "n² × \\(t_end"),
])
def test_basins_refuse_bad_arguments(arguments, match):
    call = dict(xlim=(-2, 2), ylim=(-2, 2), n=10)
    call.update(arguments)
    with pytest.raises(ValueError, match=match):
        basins(DRIVEN_WELL, call.pop("xlim"), call.pop("ylim"), call.pop("n"), **call)


def test_basins_need_a_driving_period_when_driven():
    with pytest.raises(ValueError, match="omega must be > 0"):
        basins(Oscillator(forcing="A*cos(2*t)", A=1.0), (-1, 1), (-1, 1), 10)


def test_period_refuses_bad_arguments():
    diagram = orbit_diagram(PENDULUM, "A", [1.07], transient=10, periods=10)
    with pytest.raises(ValueError, match="tol"):
        diagram.period(tol=-1)
    with pytest.raises(ValueError, match="max_period"):
        diagram.period(max_period=10)


# -- interruption ----------------------------------------------------------------------------------------------
CTRL_C_CALLS = [
    "orbit_diagram(osc, 'A', np.linspace(1.0, 1.5, 5000), transient=2000, periods=1000)",
    "basins(osc, (-3, 3), (-3, 3), 500, t_end=100 * 3 * math.pi)",
]


def _interrupt(call: str) -> tuple[str, int, float]:
    """Run ``call`` in a fresh interpreter, Ctrl-C it a second in: (its stderr, exit status, seconds to stop)."""
    script = textwrap.dedent(f"""
        import signal, math, sys
        # Ctrl-C raises KeyboardInterrupt, as in a terminal, even when this test runs in a background job
        # (which ignores SIGINT, and Python keeps an inherited SIG_IGN).
        signal.signal(signal.SIGINT, signal.default_int_handler)
        import numpy as np
        from springlab.model import Oscillator
        from springlab.model.chaos import basins, lyapunov_exponent, orbit_diagram
        osc = Oscillator(k=1, b=0.5, A=1.5, omega=2 / 3, spring="k*sin(x)", forcing="A*cos(omega*t)")
        # Every kernel the call runs is compiled (a fresh install) or loaded before the clock starts.
        orbit_diagram(osc, "A", np.linspace(1.0, 1.5, 4), transient=1, periods=1)
        basins(osc, (-1, 1), (-1, 1), 4, t_end=40 * 3 * math.pi)
        print("ready", flush=True)
        {call}
        print("finished", flush=True)
    """)
    process = subprocess.Popen([sys.executable, "-c", script], cwd=ROOT, stdout=subprocess.PIPE,
                               stderr=subprocess.PIPE, text=True, env={**os.environ, "PYTHONPATH": str(ROOT)})
    try:
        assert process.stdout.readline().strip() == "ready"
        time.sleep(1.0)
        process.send_signal(signal.SIGINT)
        sent = time.monotonic()
        stdout, stderr = process.communicate(timeout=60)  # a hang guard: the whole call takes minutes
        elapsed = time.monotonic() - sent
    finally:
        process.kill()
    assert "finished" not in stdout
    return stderr, process.returncode, elapsed


@pytest.mark.parametrize("call", CTRL_C_CALLS)
def test_ctrl_c_stops_a_long_computation(call):
    stderr, status, _ = _interrupt(call)
    assert "KeyboardInterrupt" in stderr and status != 0


@pytest.mark.perf
@pytest.mark.parametrize("call", CTRL_C_CALLS)
def test_ctrl_c_stops_a_long_computation_within_a_second_and_a_half(call):
    stderr, status, elapsed = _interrupt(call)
    assert "KeyboardInterrupt" in stderr and status != 0 and elapsed < 1.5


def test_cancel_stops_basins_in_a_worker_thread_and_progress_is_reported():
    token = CancelToken()
    fractions: list[float] = []
    outcome: list[BaseException] = []

    def work() -> None:
        try:
            with cancellable(token, fractions.append):
                basins(DRIVEN_WELL, (-3, 3), (-3, 3), 500, t_end=100 * TAU / 1.2)
        except BaseException as error:
            outcome.append(error)

    thread = threading.Thread(target=work)
    thread.start()
    deadline = time.monotonic() + 30
    while not (fractions and fractions[-1] > 0) and thread.is_alive() and time.monotonic() < deadline:
        time.sleep(0.01)  # under way: a slice done
    token.cancel()
    reported = len(fractions)
    thread.join(timeout=30)
    assert not thread.is_alive()
    # Work after the cancel is at most the slice under way (counted in slices, not seconds: the
    # machine's load sets how long a slice takes, bench figures how long that is).
    assert len(fractions) - reported <= 1
    assert len(outcome) == 1 and isinstance(outcome[0], CancelledError)
    assert fractions and fractions == sorted(fractions) and 0 < fractions[-1] < 0.5


def test_the_public_names_are_exported():
    import springlab.model as model

    for name in ("orbit_diagram", "OrbitDiagram", "basins", "Basins", "lyapunov_exponent", "LyapunovExponent"):
        assert name in model.__all__ and getattr(model, name) is getattr(chaos, name)
