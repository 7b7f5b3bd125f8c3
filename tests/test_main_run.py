"""The main run's memo (``springlab.app.compute.runs``): shared while used, freed once nothing uses it."""

from __future__ import annotations

import gc
import weakref

import pytest

from springlab.app.compute import runs
from springlab.app.state.value import Session
from springlab.model import Oscillator, RunSettings


def doc(k: float = 1.0, t_end: float = 20.0) -> Session:
    return Session(oscillator=Oscillator(k=k), run=RunSettings(1.0, 0.0, t_end, 0.01, "rk4"))


@pytest.fixture
def counted(monkeypatch):
    calls: list[float] = []
    original = runs.simulate
    monkeypatch.setattr(runs, "simulate", lambda osc, *a, **kw: calls.append(osc.k) or original(osc, *a, **kw))
    monkeypatch.setattr(runs, "_remembered", [], raising=False)  # a fresh memo for each test
    return calls


def test_products_of_one_state_share_its_run_while_one_of_them_holds_it(counted):
    first = runs.main_run(doc())
    assert runs.main_run(doc()) is first  # an equal state, built again
    assert counted == [1.0]


def test_a_run_left_behind_is_freed_once_nothing_holds_it_however_few_runs_came_after(counted):
    long_run = runs.main_run(doc(k=2.0, t_end=2000.0))  # 200,000 samples: 4.8 MB
    freed = weakref.ref(long_run)
    current = runs.main_run(doc(k=3.0))
    del long_run
    gc.collect()
    assert freed() is None
    assert runs.main_run(doc(k=3.0)) is current


def test_a_state_shown_again_after_its_run_was_freed_is_simulated_again(counted):
    runs.main_run(doc(k=2.0))
    gc.collect()
    assert runs.main_run(doc(k=2.0)).x.size == 2001
    assert counted == [2.0, 2.0]


def test_it_remembers_a_few_runs_in_use_and_forgets_the_oldest(counted):
    held = [runs.main_run(doc(k=float(k))) for k in range(1, runs.KEPT_RUNS + 2)]
    assert runs.main_run(doc(k=float(runs.KEPT_RUNS + 1))) is held[-1]
    assert runs.main_run(doc(k=2.0)) is held[1]
    counted.clear()
    runs.main_run(doc(k=1.0))  # the oldest, pushed out although still held
    assert counted == [1.0]


def test_in_the_window_the_plots_and_the_energy_share_one_run_and_drop_the_last_states(qtbot, counted):
    from gui import settle, shown_window

    window = shown_window(qtbot)
    energy = window.demo.energy_dock
    energy.show()
    energy.raise_()
    qtbot.waitUntil(lambda: not energy.visibleRegion().isEmpty(), timeout=3000)
    window.state.update(t_end=1000.0, dt=0.01)  # a long run: 100,000 samples, 2.4 MB
    settle(qtbot, window)
    long_run = weakref.ref(window.solution)
    assert window.solution.t.size > 100_000
    counted.clear()
    window.state.update(t_end=20.0)
    settle(qtbot, window)
    assert window.engine.computed["energy"] and len(counted) == 1  # the frame's run, read by the energy too
    gc.collect()
    assert long_run() is None
