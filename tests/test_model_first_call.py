"""The model is the same from its first call: compiled kernels from then on, and nothing patched or recompiled."""

from __future__ import annotations

import gc
import json
import os
import subprocess
import sys
import textwrap
from pathlib import Path

import numpy as np
import pytest

from springlab.model import Oscillator, native, simulate, simulate_many
from springlab.model import program as program_module

ROOT = Path(__file__).resolve().parent.parent


def run_fresh(script: str, **env: str) -> dict:
    environment = dict(os.environ, **env)
    environment["PYTHONPATH"] = str(ROOT) + os.pathsep + environment.get("PYTHONPATH", "")
    result = subprocess.run([sys.executable, "-c", textwrap.dedent(script)], env=environment, capture_output=True,
                            text=True, timeout=600)
    assert result.returncode == 0, result.stderr
    return json.loads(result.stdout.strip().splitlines()[-1])


def test_after_the_first_call_every_call_runs_the_one_compiled_kernel():
    """In a fresh process: the first simulate leaves the compiled kernel holding its signature, and 100 more
    calls (other states, steps and schemes) add none and find no plain-Python path to take."""
    report = run_fresh("""
        import importlib.util, json
        import numba
        from numba.core.registry import CPUDispatcher
        from springlab.model import Oscillator, kernels, simulate
        from springlab.model.trajectory_kernel import integrate_one
        osc = Oscillator(k=1.0, b=0.3, A=0.5, omega=3.0)
        simulate(osc, 1.0, 0.0, 37.7, 37.7 / 5000)
        after_first = [str(s) for s in integrate_one.signatures]
        for i in range(100):
            simulate(osc, 1.0 + i, 0.5, 10.0, 0.002 * (1 + i % 3), ("rk4", "euler", "euler-cromer", "rk2")[i % 4])
        print(json.dumps({
            "dispatcher": isinstance(integrate_one, CPUDispatcher),
            "after_first": after_first, "after_100": [str(s) for s in integrate_one.signatures],
            "batch_loop": [str(s) for s in kernels.integrate.signatures],
            "plain_python_module": importlib.util.find_spec("springlab.model.warm_start") is not None,
        }))
    """)
    assert report["dispatcher"] and not report["plain_python_module"]
    assert len(report["after_first"]) == 1 and report["after_100"] == report["after_first"], report
    assert report["batch_loop"] == [], report  # a run of one trajectory never takes the batch path


def test_importing_the_model_changes_neither_numba_nor_the_environment():
    report = run_fresh("""
        import json, os
        from numba.core import config, dispatcher
        before = (dispatcher.Dispatcher.enable_caching, config.CACHE_DIR, os.environ.get("NUMBA_CACHE_DIR"))
        import springlab.model
        from springlab.model import Oscillator, simulate
        simulate(Oscillator(), 1.0, 0.0, 1.0, 0.01)
        after = (dispatcher.Dispatcher.enable_caching, config.CACHE_DIR, os.environ.get("NUMBA_CACHE_DIR"))
        print(json.dumps({"same": before == after}))
    """)
    assert report["same"]


LAWS = [f"k*x + {c}*x**3" for c in (0.1, 0.2, 0.3, 0.4, 0.5, 0.6)] + \
       [f"k*x*(1 + {c}*abs(x))" for c in (0.1, 0.2, 0.3)] + ["k*sin(x)", "k*tanh(x)", "k*x - x**3"]


def test_laws_used_in_turn_compile_once_each():
    """A sweep over a dozen laws, three rounds: native code is made in the first round only."""
    for law in LAWS:
        simulate(Oscillator(spring=law), 1.0, 0.0, 0.1, 0.01)
    compiled = native.compiled_count()
    for _ in range(2):
        for law in LAWS:
            simulate(Oscillator(spring=law, b=0.1), 1.0, 0.0, 0.1, 0.01)
    assert native.compiled_count() == compiled
    assert len(LAWS) < native.CACHED_LAWS


def test_an_oscillator_lays_out_its_laws_once(monkeypatch):
    osc = Oscillator(spring="k*x + eps*x**3", constants={"eps": 0.2})
    simulate(osc, 1.0, 0.0, 0.1, 0.01)
    calls = []
    real = program_module._code
    monkeypatch.setattr(program_module, "_code", lambda *args: calls.append(args) or real(*args))
    for _ in range(5):
        simulate(osc, 1.0, 0.0, 0.1, 0.01)
    assert calls == [] and osc._layout is osc._layout


@pytest.mark.parametrize("kind", [
    {"spring": "k*x + eps*x**3 - sqrt(abs(x))", "constants": {"eps": 0.3}},
    {"damping": "b*v*abs(v) + 0.1*x*sign(v)"},
    {"forcing": "A*cos(omega*t) + min(t, 2)*exp(-t)"},
])
def test_the_law_methods_read_the_kernels_own_code(kind):
    """spring_force, damping_force and driving_force give what the formula says (the tree walk as the
    reference), through the native code the kernels step with."""
    osc = Oscillator(k=2.0, b=0.4, A=0.7, omega=1.3, **kind)
    points = np.linspace(-3.0, 3.0, 61)
    values = {**osc.constants, "m": osc.m, "k": osc.k, "b": osc.b, "A": osc.A, "omega": osc.omega,
              "x": points[::-1], "v": points, "t": points + 3.0}
    for name, got in (("spring", osc.spring_force(points[::-1])), ("damping", osc.damping_force(points, points[::-1])),
                      ("forcing", osc.driving_force(points + 3.0))):
        expected = np.broadcast_to(osc.law(name).evaluate(values), points.shape)
        np.testing.assert_allclose(got, expected, rtol=1e-14, atol=1e-15)
    assert np.shape(osc.spring_force(0.5)) == () and osc.spring_force(np.ones((2, 3))).shape == (2, 3)
    assert osc.program.native is not None


def test_an_empty_batch_is_an_empty_result():
    assert simulate_many(Oscillator(), [], [], t_end=10, dt=0.5) == []
    assert simulate_many(Oscillator(), np.array([]), np.array([]), t_end=10, dt=0.5, box=(-1, 1, -1, 1)) == []


def test_a_law_let_go_by_the_cache_is_compiled_again_when_used():
    """An oscillator finds its law's code through a weak reference; once the cache of recent laws has let
    it go, the next call compiles it again and steps the same."""
    osc = Oscillator(spring="k*x + 0.37*x**3 - 0.01*x**5")
    first = simulate(osc, 1.0, 0.0, 1.0, 0.01)
    native._RECENT.pop(osc._layout.key)  # as if newer laws had pushed it out (the second call puts it back)
    gc.collect()
    compiled = native.compiled_count()
    again = simulate(osc, 1.0, 0.0, 1.0, 0.01)
    assert native.compiled_count() == compiled + 1
    np.testing.assert_array_equal(first.x, again.x)
    np.testing.assert_array_equal(first.v, again.v)


def test_every_use_of_a_formula_law_runs_the_one_evaluate_specialisation():
    """The field on a grid, one point, equilibria, energy and the forces with scalars or broadcast arrays all
    call ``kernels.evaluate`` with the argument types ``springlab --prepare`` compiles it for: none compiles
    another specialisation (a read-only view would, on the GUI thread, on the first Ueda preset)."""
    from springlab.model import find_equilibria, kernels

    osc = Oscillator(spring="k*x**3", forcing="A*cos(omega*t)", damping="b*v + 0.01*x", A=7.5, omega=1.0)
    osc.rhs(np.array([[0.5, 1.0], [0.0, 0.2]]), 0.5)  # what the first-curves stage of --prepare runs
    osc.rhs(np.zeros((2, 4, 5)), 0.3)
    osc.rhs(np.array([0.5, 0.1]), 0.0)
    find_equilibria(osc, (-3.0, 3.0))
    osc.potential_energy(np.linspace(0.0, 1.0, 5))
    osc.damping_force(np.ones(3), 1.0)
    osc.driving_force(np.ones(4))
    osc.spring_force(np.broadcast_to(np.arange(3.0), (2, 3)))
    assert len(kernels.evaluate.signatures) == 1, kernels.evaluate.signatures
