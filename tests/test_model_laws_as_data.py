"""Laws as data: named constants, native code per law, flat memory, bounded and interruptible work."""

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

from springlab.model import Oscillator, frequency_response, native, poincare_section, simulate, simulate_many
from springlab.model.work import CancelledError, CancelToken, cancellable

T = 12 * math.pi
DT = T / 5000

#: (law with a named constant, the same law with the number written in, the constants)
PAIRS = [
    ({"spring": "k*x + eps*x**3"}, {"spring": "k*x + 0.3*x**3"}, {"eps": 0.3}),
    ({"damping": "b*v + c2*v*abs(v)"}, {"damping": "b*v + 0.05*v*abs(v)"}, {"c2": 0.05}),
    ({"forcing": "A*sin(omega*t) + A2*sin(2*omega*t)"}, {"forcing": "A*sin(omega*t) + 0.25*sin(2*omega*t)"},
     {"A2": 0.25}),
    ({"spring": "k*x**p"}, {"spring": "k*x**3"}, {"p": 3.0}),
    ({"spring": "k*sin(x) + q*tanh(x) - r*min(x, 1)"}, {"spring": "k*sin(x) + 0.1*tanh(x) - 0.2*min(x, 1)"},
     {"q": 0.1, "r": 0.2}),
]


@pytest.mark.parametrize("scheme", ["euler", "euler-cromer", "rk2", "rk4"])
@pytest.mark.parametrize("named, literal, constants", PAIRS)
def test_a_named_constant_runs_exactly_as_the_literal_law(scheme, named, literal, constants):
    base = Oscillator(m=1.3, k=2.0, b=0.3, A=0.5, omega=1.7)
    with_names = dataclasses.replace(base, **named, constants=constants)
    written_in = dataclasses.replace(base, **literal)
    got = simulate(with_names, 1.0, 0.5, T, DT, scheme)
    expected = simulate(written_in, 1.0, 0.5, T, DT, scheme)
    np.testing.assert_array_equal(got.x, expected.x)
    np.testing.assert_array_equal(got.v, expected.v)


def test_sweeps_and_sections_of_a_named_constant_equal_the_literal_law():
    named = Oscillator(k=1, b=0.1, A=0.3, omega=1.2, spring="k*x + eps*x**3", constants={"eps": 0.5})
    literal = Oscillator(k=1, b=0.1, A=0.3, omega=1.2, spring="k*x + 0.5*x**3")
    omegas = np.linspace(0.6, 2.0, 12)
    np.testing.assert_array_equal(frequency_response(named, omegas, "down").amplitude,
                                  frequency_response(literal, omegas, "down").amplitude)
    (xs, vs), = poincare_section(named, [0.5], [0.0], periods=20, transient=10)
    (xl, vl), = poincare_section(literal, [0.5], [0.0], periods=20, transient=10)
    np.testing.assert_array_equal(xs, xl)
    np.testing.assert_array_equal(vs, vl)


def test_a_formula_law_matches_the_built_in_kernels_bit_for_bit():
    built_in = Oscillator(m=1.3, k=2.0, b=0.3, A=0.5, omega=3.0)
    written = dataclasses.replace(built_in, spring="k*x", damping="b*v", forcing="A*sin(omega*t)")
    rewritten = dataclasses.replace(built_in, spring="x*k", damping="v*b", forcing="sin(omega*t)*A")
    assert written.program.native is None and rewritten.program.native is not None
    for scheme in ("euler-cromer", "rk4"):
        np.testing.assert_array_equal(simulate(rewritten, 3, 3, T, DT, scheme).x,
                                      simulate(built_in, 3, 3, T, DT, scheme).x)


def test_two_laws_that_are_the_same_parameter_compile():
    """Spring "k" and damping "k" load register k once per function (LLVM refuses a second definition)."""
    osc = Oscillator(m=2.0, k=3.0, spring="k", damping="k")
    assert osc.program.native is not None
    run = simulate(osc, 1.0, 0.0, 1.0, 0.001, "rk4")
    assert run.ok
    assert run.x[-1] == pytest.approx(1.0 - 0.5 * (2 * 3.0 / 2.0) * 1.0**2)  # a = -(k + k)/m, constant


def test_an_undeclared_name_says_how_to_declare_it():
    with pytest.raises(ValueError, match=r"^spring: the name 'eps' is not defined; declare it as a constant of the "
                                         r"law, e.g. Oscillator\(\.\.\., constants=\{'eps': 1\.0\}\)"):
        Oscillator(spring="k*x + eps*x**3")


@pytest.mark.parametrize("name", ["x", "v", "t", "m", "k", "b", "A", "omega", "pi", "e", "sin", "max", "x0", "dt",
                                  "lambda", "_hidden", "2a", "é", "a" * 25])
def test_a_constant_may_not_shadow_or_be_an_odd_name(name):
    with pytest.raises(ValueError, match=r"^constants: "):
        Oscillator(constants={name: 1.0})


def test_constants_are_validated_and_keep_the_oscillator_a_value():
    with pytest.raises(ValueError, match=r"constants\['eps'\] must be a finite real number; got nan"):
        Oscillator(spring="k*x + eps*x", constants={"eps": float("nan")})
    with pytest.raises(ValueError, match="constants must be a mapping"):
        Oscillator(constants=[("eps", 1.0)])
    with pytest.raises(ValueError, match="at most 16"):
        Oscillator(constants={f"c{i}": 1.0 for i in range(17)})
    one = Oscillator(spring="k*x + eps*x", constants={"eps": 2})
    other = dataclasses.replace(Oscillator(spring="k*x + eps*x", constants={"eps": 1.0}), constants={"eps": 2.0})
    assert one == other and hash(one) == hash(other) and one.constants == {"eps": 2.0}
    assert one.spring_force(3.0) == 3.0 + 6.0  # the numpy path sees the constant too


def test_a_law_that_is_nowhere_a_number_is_refused_in_words_about_the_law():
    with pytest.raises(ValueError, match=r"^spring: the spring law is infinite at x = 1, and not finite anywhere"):
        Oscillator(spring="1/(x-x)")
    with pytest.raises(ValueError, match=r"^spring: the spring law is not a number at x = 1"):
        Oscillator(spring="log(-1) + x")
    with pytest.raises(ValueError, match=r"^forcing: the forcing law is not a number at t = 1"):
        Oscillator(forcing="sqrt(-1 - t)")


def test_a_law_that_stops_being_a_number_is_named_not_blamed_on_dt():
    solution = simulate(Oscillator(spring="k*x + log(x)"), 2.0, -1.0, 10.0, 0.01)
    assert solution.status == "diverged"
    assert solution.message.startswith("stopped at t = ")
    assert "the spring law k(x) is not a number at x = " in solution.message and "dt" not in solution.message
    unstable = simulate(Oscillator(b=-5.0), 1.0, 0.0, 100.0, 0.5, "euler")
    assert "use a smaller dt" in unstable.message  # a real time-step problem still says so


def test_huge_integers_are_a_value_error_naming_the_field():
    with pytest.raises(ValueError, match=r"^k must be a finite real number; got an integer of 401 digits$"):
        Oscillator(k=10**400)
    with pytest.raises(ValueError, match="got an integer of over 4000 digits"):
        simulate(Oscillator(), 10**5000, 0.0, 1.0, 0.1)


def _compile_a_law_and_move_its_sliders(monkeypatch) -> list:
    """One new law, then 30 slider moves of b and of its constant: the native code compiled meanwhile."""
    compiled = []
    real = native.NativeLaw.__init__
    monkeypatch.setattr(native.NativeLaw, "__init__", lambda self, ir: compiled.append(ir) or real(self, ir))
    base = Oscillator(k=1, b=0.1, A=0.3, omega=1.2, spring="k*x + eps*x**3 + 0.012345*x**5", constants={"eps": 1.0})
    simulate(base, 1.0, 0.0, 10.0, 0.01)
    assert len(compiled) == 1
    for value in np.linspace(0.0, 2.0, 30):
        simulate(dataclasses.replace(base, b=value / 10, constants={"eps": value}), 1.0, 0.0, 10.0, 0.01)
    return compiled


def test_a_new_law_compiles_once_and_slider_moves_never_recompile(monkeypatch):
    assert len(_compile_a_law_and_move_its_sliders(monkeypatch)) == 1


@pytest.mark.perf
def test_a_new_law_and_thirty_slider_moves_take_under_five_cpu_seconds(monkeypatch):
    started = time.process_time()
    _compile_a_law_and_move_its_sliders(monkeypatch)
    assert time.process_time() - started < 5.0  # a generous bound against a regression to numba's pipeline


def _run_new_laws(tmp_path, count: int) -> tuple[float, str, Path]:
    """``count`` new laws simulated in a fresh interpreter: (RSS growth [MB], its child processes, its cache)."""
    script = textwrap.dedent("""
        import os, sys
        from springlab.model import Oscillator, simulate

        def rss():
            with open("/proc/self/statm") as f:
                return int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE") / 2**20

        for i in range(40):  # warm-up: the kernels load, the law cache fills
            simulate(Oscillator(spring=f"k*x + {0.001 * (i + 1)!r}*x**3"), 1.0, 0.0, 2.0, 0.01)
        before = rss()
        for i in range(int(sys.argv[1])):
            simulate(Oscillator(spring=f"k*x + {1 + 0.001 * i!r}*x**3 - x**5/{i + 7}"), 1.0, 0.0, 2.0, 0.01)
        children = open(f"/proc/{os.getpid()}/task/{os.getpid()}/children").read().split()
        print(rss() - before, len(children))
    """)
    cache = tmp_path / "cache"
    env = {**os.environ, "XDG_CACHE_HOME": str(cache), "SPRINGLAB_CACHE_DIR": str(cache / "springlab")}
    before = set(_files_under(os.environ.get("NUMBA_CACHE_DIR") or _numba_cache_of_kernels()))
    result = subprocess.run([sys.executable, "-c", script, str(count)], capture_output=True, text=True, env=env,
                            timeout=300)
    assert result.returncode == 0, result.stderr
    growth, children = result.stdout.split()
    assert set(_files_under(os.environ.get("NUMBA_CACHE_DIR") or _numba_cache_of_kernels())) == before
    return float(growth), children, cache


def test_new_laws_write_no_file_and_start_no_process(tmp_path):
    _, children, cache = _run_new_laws(tmp_path, 200)
    assert children == "0"
    assert not cache.exists() or not any(cache.rglob("*"))


@pytest.mark.perf
def test_a_thousand_new_laws_keep_memory_flat(tmp_path):
    growth, _, _ = _run_new_laws(tmp_path, 1000)
    assert growth < 4.0, f"RSS grew {growth} MB over 1000 new laws"


def _numba_cache_of_kernels() -> str:
    from springlab import jit_cache

    return str(jit_cache.choose().path or "")


def _files_under(folder: str) -> list[str]:
    return [os.path.join(root, name) for root, _, names in os.walk(folder) for name in names] if folder else []


def test_work_past_the_limits_is_refused_naming_the_arguments():
    duffing = Oscillator(k=1, b=0.1, A=0.3, omega=1.2, spring="k*x + eps*x**3", constants={"eps": 0.5})
    with pytest.raises(ValueError, match=r"frequencies × \(transient_periods \+ measure_periods\) × steps per "
                                         r"period = 5e\+13 steps in all; at most 2e\+09"):
        frequency_response(duffing, np.linspace(1.0, 2.0, 5000), "up", steps_per_period=100000,
                           transient_periods=100000, measure_periods=1)
    with pytest.raises(ValueError, match="starts × "):
        poincare_section(duffing, np.zeros(2000), np.zeros(2000), periods=20000, transient=20000,
                         steps_per_period=4096)
    with pytest.raises(ValueError, match="at most 20,000,000 samples"):
        simulate_many(duffing, np.zeros(300), np.zeros(300), 1000.0, 0.01)


def test_a_cancel_token_stops_a_sweep_from_another_thread():
    duffing = Oscillator(k=1, b=0.1, A=0.3, omega=1.2, spring="k*x + 0.5*x**3")
    token = CancelToken()
    progress: list[float] = []
    under_way = threading.Event()
    reported: list[int] = []

    def cancel_once_under_way() -> None:
        under_way.wait(60)
        token.cancel()
        reported.append(len(progress))

    canceller = threading.Thread(target=cancel_once_under_way)
    canceller.start()
    with pytest.raises(CancelledError), cancellable(token, lambda f: (progress.append(f), under_way.set())):
        frequency_response(duffing, np.linspace(0.5, 2.5, 4000), "up", steps_per_period=256, transient_periods=400)
    canceller.join()
    # Work after the cancel is at most the slice under way (counted in slices, not seconds).
    assert len(progress) - reported[0] <= 1
    assert progress and 0.0 < progress[-1] < 1.0 and progress == sorted(progress)


def _interrupt(call: str) -> tuple[str, float]:
    """Run ``call`` in a fresh interpreter, Ctrl-C it a second in: (what it printed, seconds to stop)."""
    script = textwrap.dedent(f"""
        import signal, sys, time
        # Ctrl-C raises KeyboardInterrupt, as in a terminal, even when this test runs in a background job
        # (which ignores SIGINT, and Python keeps an inherited SIG_IGN).
        signal.signal(signal.SIGINT, signal.default_int_handler)
        import numpy as np
        from springlab.model import Oscillator, frequency_response, poincare_section, simulate_many
        osc = Oscillator(k=1, b=0.1, A=0.3, omega=1.2, spring="k*x + 0.5*x**3")
        # Every kernel the call runs is compiled (a fresh install) or loaded before the clock starts.
        simulate_many(osc, [0.0], [0.0], 1.0, 0.01)
        frequency_response(osc, np.linspace(0.5, 2.5, 2), 'up', steps_per_period=16, transient_periods=1)
        poincare_section(osc, np.zeros(2), np.zeros(2), periods=2, transient=0)
        print("ready", flush=True)
        try:
            {call}
        except KeyboardInterrupt:
            print("interrupted", time.perf_counter(), flush=True)
            sys.exit(0)
        print("finished", flush=True)
    """)
    process = subprocess.Popen([sys.executable, "-c", script], stdout=subprocess.PIPE, text=True)
    assert process.stdout.readline().strip() == "ready"
    time.sleep(1.0)
    sent = time.perf_counter()
    process.send_signal(signal.SIGINT)
    try:
        out, _ = process.communicate(timeout=60)  # a hang guard: the whole call takes minutes
    finally:
        process.kill()
    word, *when = out.split()
    return word, (float(when[0]) - sent if when else math.inf)


CTRL_C_CALLS = [
    "frequency_response(osc, np.linspace(0.5, 2.5, 4000), 'up', steps_per_period=256, transient_periods=1500)",
    "poincare_section(osc, np.zeros(200), np.zeros(200), periods=20000, transient=0)",
]


@pytest.mark.parametrize("call", CTRL_C_CALLS)
def test_ctrl_c_stops_a_long_computation(call):
    word, _ = _interrupt(call)
    assert word == "interrupted"  # not "finished"


@pytest.mark.perf
@pytest.mark.parametrize("call", CTRL_C_CALLS)
def test_ctrl_c_stops_a_long_computation_within_a_second(call):
    word, seconds = _interrupt(call)
    assert word == "interrupted" and seconds < 1.0
