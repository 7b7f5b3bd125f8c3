"""Long runs never block the GUI thread: each analysis panel's product is computed in the engine's pool.

Structural checks, no timings: a state change returns with the panel in a
pending state (old curves faded, a note saying so), the model call ran in a
worker thread, the data finally drawn equals what the model returns for the
final parameters, and results of superseded requests (older state versions) are never drawn. Timings
are in tests/perf/bench_panels.py.
"""

from __future__ import annotations

import dataclasses
import gc
import threading
import weakref

import numpy as np
import pytest
from gui import engine_over, show_every_dock

from springlab.app import MainWindow
from springlab.app.compute import comparison_runs, maps
from springlab.app.compute import energy as compute_energy
from springlab.app.compute import resonance as compute_resonance
from springlab.app.compute.comparison_runs import Case, comparison_cost
from springlab.app.compute.energy import energy_cost
from springlab.app.compute.maps import TRANSIENT_PERIODS, sections_of
from springlab.app.compute.products import INLINE_COST
from springlab.app.drawing.theme import LIGHT
from springlab.app.state.presets import find_preset
from springlab.app.state.simulation import MAX_INTERACTIVE_STEPS, SimulationState
from springlab.app.views.comparison_panel import ERROR_FLOOR, ComparisonPanel
from springlab.app.views.energy_panel import EnergyPanel
from springlab.app.views.poincare_panel import PoincarePanel
from springlab.app.views.resonance_panel import ResonancePanel, sweep_both_ways, sweep_omegas
from springlab.app.views.side_panel import PENDING_OPACITY
from springlab.model import Oscillator, RunSettings, energy_budget, exact_solution, poincare_section, simulate
from springlab.model.work import CancelledError
from springlab.pg_setup import configure_pyqtgraph

configure_pyqtgraph()

DRIVEN = Oscillator(m=1.0, k=1.0, b=0.3, A=0.5, omega=3.0)
DUFFING = Oscillator(m=1.0, k=1.0, b=0.3, A=0.5, omega=1.2, spring="k*x + 0.2*x**3")
#: The step cap: 200,000 steps.
LONG = RunSettings(x0=1.0, v0=0.0, t_end=20.0, dt=20.0 / MAX_INTERACTIVE_STEPS, scheme="euler-cromer")


def in_worker() -> bool:
    return threading.current_thread() is not threading.main_thread()


@pytest.fixture
def threads(monkeypatch):
    """Records, per wrapped model call, whether it ran in a worker thread."""
    seen: dict[str, list[bool]] = {}

    def wrap(module, name: str) -> None:
        original = getattr(module, name)

        def recorded(*args, **kwargs):
            seen.setdefault(name, []).append(in_worker())
            return original(*args, **kwargs)

        monkeypatch.setattr(module, name, recorded)

    seen["wrap"] = wrap  # type: ignore[assignment]
    return seen


def long_solution(osc: Oscillator, b: float | None = None):
    osc = osc if b is None else dataclasses.replace(osc, b=b)
    return osc, simulate(osc, LONG.x0, LONG.v0, LONG.t_end, LONG.dt, LONG.scheme)


def shown(qtbot, panel, width: int, height: int):
    """``panel`` on screen at ``width`` × ``height``, closed with the test."""
    qtbot.addWidget(panel)
    panel.resize(width, height)
    panel.show()
    return panel


def set_case(state: SimulationState, osc: Oscillator, run: RunSettings) -> None:
    """Make ``osc`` and ``run`` the state's, in one edit."""
    state.update(**{name: getattr(osc, name) for name in ("m", "k", "b", "A", "omega", "spring")},
                 x0=run.x0, v0=run.v0, t_end=run.t_end, dt=run.dt, scheme=run.scheme)


# -- energy -------------------------------------------------------------------------------------
def energy_panel_for(qtbot, osc: Oscillator, run: RunSettings = LONG) -> EnergyPanel:
    """An energy panel on screen, wanting the budget of ``osc`` over ``run`` from an engine of its own."""
    state = SimulationState()
    set_case(state, osc, run)
    panel = shown(qtbot, EnergyPanel(LIGHT, engine_over(state)), 800, 300)
    assert panel.state is state
    return panel


def current_budget(panel: EnergyPanel):
    osc, run = panel.state.oscillator, panel.state.run
    return energy_budget(osc, simulate(osc, run.x0, run.v0, run.t_end, run.dt, run.scheme))


@pytest.mark.parametrize("osc", [DRIVEN, DUFFING], ids=["linear", "formula"])
def test_a_long_energy_budget_is_computed_in_the_worker_and_drawn_when_ready(qtbot, threads, osc):
    threads["wrap"](compute_energy, "energy_budget")
    assert energy_cost(osc, LONG.steps + 1) > INLINE_COST
    energy = energy_panel_for(qtbot, osc)
    energy.set_active(True)
    assert energy.pending and energy.budget is None
    assert "Computing the energy of 200,001 samples" in energy.note.text() and energy.note.isVisible()
    qtbot.waitUntil(lambda: not energy.pending, timeout=20000)
    assert threads["energy_budget"] == [True]
    expected = current_budget(energy)
    for key in ("kinetic", "potential", "total", "dissipated", "driving_work"):
        np.testing.assert_array_equal(energy.curves[key].samples[1], getattr(expected, key))
        assert energy.curves[key].opacity() == 1.0
    assert not energy.note.isVisible()


def test_a_short_energy_budget_is_drawn_at_once(qtbot, threads):
    threads["wrap"](compute_energy, "energy_budget")
    energy = energy_panel_for(qtbot, DRIVEN, RunSettings(1.0, 0.0, 10.0, 0.01, "rk4"))
    energy.set_active(True)
    assert not energy.pending and threads["energy_budget"] == [False]
    np.testing.assert_array_equal(energy.curves["total"].samples[1], current_budget(energy).total)


def test_while_computing_the_old_energy_curves_are_faded_and_stale_results_dropped(qtbot):
    energy = energy_panel_for(qtbot, dataclasses.replace(DRIVEN, b=0.1))
    energy.set_active(True)
    qtbot.waitUntil(lambda: not energy.pending, timeout=20000)
    old = weakref.ref(energy.budget)
    drawn = []
    energy.product.ready.connect(lambda result: drawn.append(result.version))
    for b in (0.2, 0.3, 0.4):
        energy.state.set_value("b", b)
        qtbot.wait(1)  # each edit on a turn of its own: each one supersedes the budget in the pool
    assert all(curve.opacity() == PENDING_OPACITY for curve in energy.curves.values())
    assert "previous run" in energy.note.text()
    qtbot.waitUntil(lambda: not energy.pending, timeout=20000)
    qtbot.wait(50)
    assert drawn == [energy.state.version] and energy.state.oscillator.b == 0.4  # only the newest drawn
    np.testing.assert_array_equal(energy.budget.total, current_budget(energy).total)
    gc.collect()
    assert old() is None  # the panel keeps one budget, not one per run


# -- schemes ------------------------------------------------------------------------------------
@pytest.fixture
def comparison(qtbot):
    state = SimulationState()
    panel = shown(qtbot, ComparisonPanel(engine_over(state), LIGHT), 900, 300)
    for box in panel.checks.values():
        box.setChecked(True)
    panel.set_dt(0.001)
    panel.set_active(True)
    qtbot.waitUntil(lambda: not panel.pending, timeout=30000)
    assert panel.state is state
    yield panel
    panel.shutdown()


@pytest.mark.parametrize("osc", [DRIVEN, DUFFING], ids=["exact", "rk4-reference"])
def test_a_long_comparison_runs_in_the_worker_and_equals_the_model(qtbot, comparison, threads, osc):
    threads["wrap"](comparison_runs, "simulate")
    run = dataclasses.replace(LONG, t_end=200.0, dt=0.01)  # 200,000 steps at the panel's dt
    case = Case(osc, run.x0, run.v0, run.t_end, comparison.dt, tuple(comparison.chosen))
    assert comparison_cost(case) > INLINE_COST
    set_case(comparison.state, osc, run)
    assert comparison.pending and "Computing 4 scheme(s)" in comparison.pending_note.text()
    qtbot.waitUntil(lambda: not comparison.pending, timeout=30000)
    assert threads["simulate"] and all(threads["simulate"])
    # Without an exact solution the reference is RK4 at dt/1 here: dt/10 would pass the step cap.
    reference = None if osc.has_default_laws else simulate(osc, run.x0, run.v0, run.t_end, 0.001, "rk4").x
    for name, solution in comparison.solutions.items():
        expected = simulate(osc, run.x0, run.v0, run.t_end, 0.001, name)
        np.testing.assert_array_equal(solution.x, expected.x)
        np.testing.assert_array_equal(comparison.curves[name].samples[1], expected.x)
        truth = exact_solution(osc, run.x0, run.v0, expected.t)[0] if reference is None else reference
        n = min(len(expected.x), len(truth))
        np.testing.assert_array_equal(comparison.errors[name], np.maximum(np.abs(expected.x[:n] - truth[:n]),
                                                                          ERROR_FLOOR))
        assert comparison.curves[name].opacity() == 1.0
    assert not comparison.pending_note.isVisible()
    assert set(comparison.solutions) == {"euler", "euler-cromer", "rk2", "rk4"}
    if osc.has_default_laws:
        assert not comparison.note.isVisible()
    else:
        assert comparison.note.text().startswith("No exact solution") and "dt/1." in comparison.note.text()


def test_a_burst_of_cases_draws_only_the_newest_state(qtbot, comparison):
    run = dataclasses.replace(LONG, t_end=200.0, dt=0.01)
    delivered = []
    comparison.product.ready.connect(lambda result: delivered.append((result.version, result.value.case)))
    for b in (0.1, 0.2, 0.3, 0.4):
        set_case(comparison.state, dataclasses.replace(DRIVEN, b=b), run)
        qtbot.wait(1)  # each on a turn of its own: each request supersedes the one in the pool
    qtbot.waitUntil(lambda: not comparison.pending, timeout=30000)
    qtbot.wait(50)
    assert [version for version, _ in delivered] == [comparison.state.version]  # no older state drawn
    assert delivered[-1][1].oscillator.b == 0.4 and comparison.shown.oscillator.b == 0.4
    expected = simulate(dataclasses.replace(DRIVEN, b=0.4), run.x0, run.v0, run.t_end, 0.001, "rk4")
    np.testing.assert_array_equal(comparison.solutions["rk4"].x, expected.x)


def test_a_change_the_comparison_does_not_read_is_not_recomputed(qtbot, comparison, threads):
    set_case(comparison.state, DRIVEN, RunSettings(x0=1.0, v0=0.0, t_end=2.0))
    qtbot.waitUntil(lambda: not comparison.pending, timeout=5000)
    threads["wrap"](comparison_runs, "simulate")
    comparison.state.update(dt=0.5)  # the window's dt: not the panel's
    qtbot.waitUntil(lambda: not comparison.pending, timeout=5000)
    assert "simulate" not in threads
    assert comparison.state.session.panels.comparison.dt == 0.001  # the panel's own dt, in the state


# -- Poincaré -----------------------------------------------------------------------------------
@pytest.fixture
def state():
    preset = find_preset("Duffing, period 1")
    return SimulationState(preset)


@pytest.fixture
def poincare(qtbot, state):
    panel = shown(qtbot, PoincarePanel(engine_over(state), LIGHT), 500, 400)
    qtbot.waitExposed(panel)
    qtbot.waitUntil(lambda: bool(panel.sections) and not panel.pending, timeout=30000)
    yield panel
    panel.shutdown()


def test_the_poincare_section_is_computed_in_the_worker_orbit_by_orbit(qtbot, state, poincare, threads):
    threads["wrap"](maps, "poincare_section")
    for start in ((0.5, 0.5), (-1.0, 0.2)):
        poincare.add_orbit(*start)
    state.set_value("b", 0.25)
    qtbot.waitUntil(lambda: poincare.pending, timeout=5000)
    qtbot.waitUntil(lambda: not poincare.pending, timeout=30000)
    assert threads["poincare_section"] == [True, True, True]  # one call per orbit, in the worker
    osc, run = state.oscillator, state.run
    for (x0, v0), (xs, vs) in zip([(run.x0, run.v0), (0.5, 0.5), (-1.0, 0.2)], poincare.sections, strict=True):
        (want_x, want_v), = poincare_section(osc, [x0], [v0], periods=poincare.periods.value(),
                                             transient=TRANSIENT_PERIODS)
        np.testing.assert_array_equal(xs, want_x)
        np.testing.assert_array_equal(vs, want_v)
    assert all(item.opacity() == 1.0 for item in poincare.scatters)


def test_a_change_the_section_does_not_depend_on_leaves_it_alone(qtbot, state, poincare, threads):
    threads["wrap"](maps, "poincare_section")
    state.update(t_end=1400.0)
    qtbot.wait(20)
    assert not poincare.pending and "poincare_section" not in threads


def test_a_section_for_an_old_state_version_is_never_shown(qtbot, state, poincare):
    state.set_panel("poincare", periods=3000)  # long enough to be superseded while it runs
    qtbot.waitUntil(lambda: not poincare.pending, timeout=60000)
    drawn = []
    poincare.product.ready.connect(lambda result: drawn.append(result.version))
    state.set_value("b", 0.21)
    qtbot.waitUntil(lambda: poincare.pending, timeout=5000)  # the request for b = 0.21 is in the pool
    assert all(item.opacity() == PENDING_OPACITY for item in poincare.scatters)
    assert "faded" in poincare.status.text()
    state.set_value("b", 0.22)  # supersedes it before the event loop could deliver its result
    qtbot.waitUntil(lambda: not poincare.pending, timeout=60000)
    qtbot.wait(50)
    assert drawn == [state.version] and state.oscillator.b == 0.22
    (want_x, _), = poincare_section(state.oscillator, [state.run.x0], [state.run.v0],
                                    periods=poincare.periods.value(), transient=TRANSIENT_PERIODS)
    np.testing.assert_array_equal(poincare.sections[0][0], want_x)


def test_the_periods_are_the_states_and_recompute_the_section(qtbot, state, poincare):
    poincare.periods.setValue(40)
    assert state.session.panels.poincare.periods == 40
    qtbot.waitUntil(lambda: not poincare.pending and len(poincare.sections[0][0]) == 41, timeout=30000)


def test_sections_stop_between_orbits_when_cancelled():
    def cancelled(fraction: float) -> None:
        raise CancelledError("a newer request")

    with pytest.raises(CancelledError):
        sections_of(DUFFING, [(1.0, 0.0), (0.5, 0.0)], 20, cancelled)


# -- resonance ----------------------------------------------------------------------------------
def test_nonlinear_sweeps_fade_the_old_ones_and_run_in_the_worker(qtbot, threads):
    threads["wrap"](compute_resonance, "frequency_response")
    state = SimulationState(find_preset("Duffing, period 1"))
    panel = shown(qtbot, ResonancePanel(engine_over(state), LIGHT), 500, 400)
    qtbot.waitUntil(lambda: panel.up.xData is not None and not panel.pending, timeout=60000)
    state.set_value("b", 0.35)
    qtbot.wait(1)
    assert panel.pending and panel.up.opacity() == PENDING_OPACITY and "faded" in panel.status.text()
    qtbot.waitUntil(lambda: not panel.pending, timeout=60000)
    assert threads["frequency_response"] and all(threads["frequency_response"])
    up, down = sweep_both_ways(state.oscillator, sweep_omegas(state.oscillator))
    np.testing.assert_array_equal(panel.up.getData()[1], up[np.isfinite(up)])
    np.testing.assert_array_equal(panel.down.getData()[1], down[np.isfinite(down)])
    assert panel.up.opacity() == 1.0
    panel.shutdown()


def test_dragging_omega_leaves_the_sweeps_alone(qtbot, threads):
    state = SimulationState(find_preset("Duffing, period 1"))
    panel = shown(qtbot, ResonancePanel(engine_over(state), LIGHT), 500, 400)
    qtbot.waitUntil(lambda: panel.up.xData is not None and not panel.pending, timeout=60000)
    threads["wrap"](compute_resonance, "frequency_response")
    state.set_value("omega", 1.5)
    qtbot.wait(20)
    assert not panel.pending and "frequency_response" not in threads and panel.marker.value() == 1.5
    panel.shutdown()


# -- everything open in the window ----------------------------------------------------------
def test_with_every_panel_open_a_change_at_the_step_cap_leaves_the_long_work_pending(qtbot):
    window = MainWindow()
    qtbot.addWidget(window)
    window.show()
    qtbot.waitExposed(window)
    show_every_dock(window)
    demo = window.demo
    qtbot.waitUntil(lambda: all(demo.showing.values()), timeout=5000)
    demo.comparison.set_dt(0.001)
    window.state.update(A=0.5, omega=3.0, t_end=LONG.t_end, dt=LONG.dt)
    qtbot.waitUntil(lambda: not (window.engine.busy or demo.energy.pending or demo.comparison.pending),
                    timeout=30000)
    window.state.set_value("b", 0.25)
    assert window.state.steps == MAX_INTERACTIVE_STEPS and len(window.solution) == MAX_INTERACTIVE_STEPS + 1
    assert demo.energy.pending and demo.comparison.pending  # the change returned; the work goes on
    qtbot.waitUntil(lambda: not (demo.energy.pending or demo.comparison.pending or window.panel("poincare").pending),
                    timeout=60000)
    osc, run = window.state.oscillator, window.state.run
    np.testing.assert_array_equal(demo.energy.curves["total"].samples[1], energy_budget(osc, window.solution).total)
    expected = simulate(osc, run.x0, run.v0, run.t_end, 0.001, "euler")
    np.testing.assert_array_equal(demo.comparison.solutions["euler"].x, expected.x)
    assert window.engine.is_current("poincare") and window.engine.result("poincare").version == window.state.version
    window.close()


def test_a_newer_state_cancels_the_older_sweep_inside_the_model(qtbot, monkeypatch):
    """The newest request wins, and the one it replaces stops at the model's next slice, not at its end."""
    from springlab.app.compute import resonance

    state = SimulationState(find_preset("Duffing, period 1"))
    engine = engine_over(state)
    started, ended = threading.Event(), []
    original = resonance.frequency_response

    def long_response(osc, omegas, *args, **kwargs):
        if osc.b == 0.2:  # the first state's sweep: made long, so the newer one must stop it
            started.set()
            try:
                result = original(osc, np.linspace(0.5, 2.5, 4000), "up", steps_per_period=256,
                                  transient_periods=1000)
            except BaseException as error:
                ended.append(type(error))
                raise
            ended.append(None)
            return result
        return original(osc, omegas, *args, **kwargs)

    monkeypatch.setattr(resonance, "frequency_response", long_response)
    state.set_value("b", 0.2)
    delivered = []
    engine.ready.connect(lambda name, result: delivered.append(result))
    engine.want("resonance")
    assert started.wait(10) and engine.is_pending("resonance")
    state.set_value("b", 0.3)
    qtbot.waitUntil(lambda: bool(delivered), timeout=60000)
    assert ended == [CancelledError]  # stopped by the model's cancel check, not run to its end
    assert [result.version for result in delivered] == [state.version]
    engine.shutdown()
