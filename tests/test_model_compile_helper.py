"""Formula laws compiled in a helper process: this process only loads them from numba's disk cache.

Each test uses its own law text and a fresh law cache folder, so the law is
new to this process and to the disk, whatever ran before.
"""

from __future__ import annotations

import json
import logging
import os
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

import springlab
from springlab.model import Oscillator, compile_helper, frequency_response, simulate

PACKAGE_ROOT = str(Path(springlab.__file__).resolve().parents[1])
BASE = dict(m=1.3, k=2.0, b=0.3, A=0.5, omega=3.0)


@pytest.fixture
def helper(tmp_path, monkeypatch):
    """The helper switched on, with a fresh law cache; afterwards stopped, and its state restored."""
    monkeypatch.setenv("SPRINGLAB_CACHE_DIR", str(tmp_path / "laws"))
    monkeypatch.delenv("SPRINGLAB_COMPILE_IN_PROCESS", raising=False)
    monkeypatch.setattr(compile_helper, "_failures", 0)
    was_enabled = compile_helper._enabled
    compile_helper.shutdown()
    compile_helper.set_enabled(True)
    yield compile_helper
    compile_helper.shutdown()
    compile_helper.set_enabled(was_enabled)


def wait_until(condition, timeout_s: float = 20.0) -> None:
    deadline = time.monotonic() + timeout_s
    while not condition():
        assert time.monotonic() < deadline, "condition not met in time"
        time.sleep(0.02)


def loaded_not_compiled(dispatcher) -> bool:
    """True when this process took ``dispatcher``'s machine code from the disk cache and compiled nothing."""
    stats = dispatcher.stats
    return bool(stats.cache_hits) and not stats.cache_misses


def test_a_new_law_is_compiled_by_the_helper_and_loaded_here(helper):
    osc = Oscillator(**BASE, spring="k*x*(1 + 0*x**3) + 0*0.0101")  # the linear spring, written as a new law
    got = simulate(osc, 3.0, 3.0, 5.0, 0.01, "rk4")
    assert helper.helper_pid() is not None  # a helper did the work
    integrate = osc.kernels.integrate
    assert loaded_not_compiled(integrate)
    expected = simulate(Oscillator(**BASE), 3.0, 3.0, 5.0, 0.01, "rk4")
    np.testing.assert_allclose(got.x, expected.x, rtol=0, atol=1e-12)
    module = Path(osc.kernels.__file__)
    assert list(module.parent.glob(f"{module.stem}.integrate.numba-*.ok"))  # later starts skip the helper


def test_the_sweep_kernel_too(helper):
    osc = Oscillator(**BASE, spring="k*x + 0.0202*x**3")
    response = frequency_response(osc, [1.0, 1.5, 2.0], method="simulate", transient_periods=5, measure_periods=2)
    assert np.isfinite(response.amplitude).all()
    assert loaded_not_compiled(osc.kernels.sweep)


def test_a_law_already_cached_needs_no_helper(helper):
    osc = Oscillator(**BASE, damping="b*v + 0.0303*v**3")
    simulate(osc, 1.0, 0.0, 1.0, 0.01)
    helper.shutdown()
    # A new process with the same cache folder finds the marker and loads without starting a helper.
    script = ("import sys; from springlab.model import Oscillator, simulate, compile_helper as h\n"
              "h.set_enabled(True)\n"
              f"osc = Oscillator(**{BASE!r}, damping='b*v + 0.0303*v**3')\n"
              "simulate(osc, 1.0, 0.0, 1.0, 0.01)\n"
              "assert h.helper_pid() is None, 'a helper was started'\n"
              "print(bool(osc.kernels.integrate.stats.cache_hits))\n")
    result = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, check=True,
                            env={**os.environ, "PYTHONPATH": PACKAGE_ROOT})
    assert result.stdout.split()[-1] == "True"


def test_off_by_default_a_library_compiles_in_process(helper):
    helper.set_enabled(False)
    osc = Oscillator(**BASE, forcing="A*sin(omega*t) + 0*0.0404")
    simulate(osc, 0.0, 0.0, 1.0, 0.01)
    assert helper.helper_pid() is None
    assert osc.kernels.integrate.stats.cache_misses  # compiled here


def test_a_helper_that_cannot_run_falls_back_to_compiling_here(helper, monkeypatch, caplog):
    monkeypatch.setattr(compile_helper, "_command", lambda: [sys.executable, "-c", "import sys; sys.exit(3)"])
    with caplog.at_level(logging.WARNING, logger="springlab.model.compile_helper"):
        osc = Oscillator(**BASE, spring="k*x + 0.0505*x**3")
        solution = simulate(osc, 1.0, 0.0, 1.0, 0.01)
        assert solution.status == "complete"
        assert "compile helper process failed" in caplog.text and "exited with code 3" in caplog.text
        simulate(Oscillator(**BASE, spring="k*x + 0.0506*x**3"), 1.0, 0.0, 1.0, 0.01)
    assert not helper.available()  # two failures: in process for the rest of the session
    assert "compiled in process from now on" in caplog.text


def test_a_law_the_helper_cannot_compile_is_reported_and_the_helper_lives_on(helper):
    assert helper.compile_in_helper(("k*x", "b*v", "no_such_name"), "integrate") is False
    pid = helper.helper_pid()
    assert pid is not None
    assert helper.compile_in_helper(("k*x + 0.0606*x**3", "b*v", "A*sin(omega*t)"), "integrate") is True
    assert helper.helper_pid() == pid


def test_an_unknown_kernel_is_refused_by_name(helper):
    with pytest.raises(ValueError, match="kernel must be one of integrate, sweep; got 'rk5'"):
        helper.compile_in_helper(("k*x", "b*v", "A*sin(omega*t)"), "rk5")


def test_the_helper_stops_when_idle_and_is_recycled(helper, monkeypatch):
    monkeypatch.setattr(compile_helper, "IDLE_SHUTDOWN_S", 0.2)
    helper.start()
    assert helper.helper_pid() is not None
    wait_until(lambda: helper.helper_pid() is None)
    monkeypatch.setattr(compile_helper, "TASKS_PER_HELPER", 1)
    assert helper.compile_in_helper(("k*x + 0.0707*x**3", "b*v", "A*sin(omega*t)"), "integrate")
    assert helper.helper_pid() is None  # one task, then replaced


def test_stopping_the_helper_mid_compile_is_not_a_failure(helper, monkeypatch):
    import threading

    never_answers = "import sys, time; sys.stdin.readline(); time.sleep(120)"
    monkeypatch.setattr(compile_helper, "_command", lambda: [sys.executable, "-c", never_answers])
    outcome = []
    worker = threading.Thread(target=lambda: outcome.append(
        helper.compile_in_helper(("k*x + 0.0808*x**3", "b*v", "A*sin(omega*t)"), "integrate")))
    worker.start()
    wait_until(lambda: helper.helper_pid() is not None)
    helper.shutdown()
    worker.join(30)
    assert outcome == [False]
    assert helper._failures == 0 and helper.available()


def test_the_app_entry_point_serves_as_the_frozen_helper(tmp_path):
    request = json.dumps({"laws": ["k*x + 0.0909*x**3", "b*v", "A*sin(omega*t)"], "kernel": "integrate"})
    bad = json.dumps({"laws": ["k*x", "b*v", "A*sin(omega*t)"], "kernel": "rk5"})
    env = {**os.environ, "SPRINGLAB_CACHE_DIR": str(tmp_path), "PYTHONPATH": PACKAGE_ROOT}
    result = subprocess.run([sys.executable, "-m", "springlab", "--compile-helper"], input=f"{request}\n{bad}\n",
                            capture_output=True, text=True, env=env, timeout=120, check=True)
    answers = [json.loads(line) for line in result.stdout.splitlines()]
    assert answers[0] == {"ok": True}
    assert answers[1]["ok"] is False and "kernel must be one of" in answers[1]["error"]


def test_diagnostics_say_where_laws_compile_and_why(helper, monkeypatch):
    assert helper.describe() == "in a helper process (started when needed)"
    helper.start()
    assert helper.describe() == f"in a helper process (running, pid {helper.helper_pid()})"
    helper.set_enabled(False)
    assert helper.describe() == "in this process (the helper is off)"
    helper.set_enabled(True)
    monkeypatch.setattr(compile_helper, "_failures", compile_helper.MAX_FAILURES)
    assert helper.describe() == "in this process (the helper failed 2 times)"
