"""Benchmark the model against the lesson's own loop.  Run: python tests/perf/bench_model.py

Prints medians over repeats for the lesson's Python loop (euler_cromer with
drivenspring, one numpy array per step), ``simulate`` on the same case with
Euler-Cromer and RK4, a batch of 20 RK4 trajectories through
``simulate_many``, and the first call after import in a fresh interpreter with
an empty numba cache (cold: compile) and with that cache filled (warm: load).
Not collected by pytest (the name does not start with ``test_``).
"""

from __future__ import annotations

import math
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))  # measure the checkout this file lives in

from springlab.model import Oscillator, frequency_response, simulate, simulate_many  # noqa: E402

# The lesson's driven case (section 4.3.10 of its Ref. [1]) with the phase-plane start.
m, k, b, A, ω = 1.0, 1.0, 0.3, 0.5, 3.0
x0, v0 = 3.0, 3.0
T = 12 * numpy.pi
N = 5000
dt = T / N

EC_TARGET, EC_AIM = 200.0, 500.0
BATCH_TARGET_MS = 5.0
WARM_TARGET_S = 0.5


def F(time):
    return A * math.sin(ω * time)


def drivenspring(state, time):
    derivs = numpy.array([state[1], 1 / m * (F(time) - k * state[0] - b * state[1])])
    return derivs


def euler_cromer(state, rhs, time, dt):
    mid_state = state + rhs(state, time) * dt  # Euler step
    mid_derivs = rhs(mid_state, time)  # update derivatives
    next_state = numpy.array([mid_state[0], state[1] + mid_derivs[1] * dt])
    return next_state


def lesson_loop():
    t = numpy.linspace(0, T, N)
    num_sol = numpy.zeros([N, 2])
    num_sol[0, 0] = x0
    num_sol[0, 1] = v0
    for i in range(N - 1):
        num_sol[i + 1] = euler_cromer(num_sol[i], drivenspring, t[i], dt)
    return num_sol


def median_seconds(function, repeats):
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        function()
        times.append(time.perf_counter() - start)
    return statistics.median(times)


FIRST_CALL = """
import time
start = time.perf_counter()
import springlab.model
from springlab.model import Oscillator, simulate
imported = time.perf_counter()
simulate(Oscillator(m=1, k=1, b=0.3, A=0.5, omega=3), 3.0, 3.0, 37.69911184307752, 0.007539822368615503,
         "euler-cromer")
done = time.perf_counter()
print(done - start, imported - start, done - imported)
"""


def first_call(cache_dir):
    """Seconds for ``import springlab.model`` + first ``simulate`` in a fresh interpreter:
    (total, import alone, first call alone, process wall time)."""
    env = {**os.environ, "NUMBA_CACHE_DIR": cache_dir,
           "PYTHONPATH": os.pathsep.join(filter(None, [str(ROOT), os.environ.get("PYTHONPATH")]))}
    start = time.perf_counter()
    result = subprocess.run([sys.executable, "-c", FIRST_CALL], env=env, capture_output=True, text=True,
                            check=True)
    wall = time.perf_counter() - start
    total, imported, call = (float(word) for word in result.stdout.split()[-3:])
    return total, imported, call, wall


FORMULA_COMPILE = """
import sys, time
from springlab.model import Oscillator, simulate
simulate(Oscillator(m=1, k=1, b=0.1, A=0.3, omega=1.2), 0.0, 0.0, 1.0, 0.01, "rk4")  # the built-in kernels
osc = Oscillator(m=1, k=1, b=0.1, A=0.3, omega=1.2, spring="k*x + 0.37*x**3")
start = time.perf_counter()
simulate(osc, 0.0, 0.0, 1.0, 0.01, "rk4")
print(time.perf_counter() - start)
"""
FORMULA_VS_LESSON_TARGET = 50.0
FORMULA_RATIO_AIM = 2.0
NEW_LAW_TARGET_MS = 20.0
SWEEP_TARGET_S = 1.5


def formula_first_call(cache_dir):
    """Seconds for the first simulate with a formula law in a fresh interpreter, kernels already loaded."""
    env = {**os.environ, "NUMBA_CACHE_DIR": cache_dir,
           "PYTHONPATH": os.pathsep.join(filter(None, [str(ROOT), os.environ.get("PYTHONPATH")]))}
    result = subprocess.run([sys.executable, "-c", FORMULA_COMPILE], env=env, capture_output=True, text=True,
                            check=True)
    return float(result.stdout.split()[-1])


def new_law_ms(count: int = 41) -> tuple[float, float]:
    """Median wall and CPU milliseconds of a simulate with a law never seen before, in this process."""
    walls, cpus = [], []
    for i in range(count):
        osc = Oscillator(m=m, k=k, b=b, A=A, omega=ω, spring=f"k*x + {0.1 + i / 997!r}*x**3 - x**5/{i + 11}")
        wall, cpu = time.perf_counter(), time.process_time()
        simulate(osc, x0, v0, T, dt, "rk4")
        walls.append(time.perf_counter() - wall)
        cpus.append(time.process_time() - cpu)
    return statistics.median(walls) * 1e3, statistics.median(cpus) * 1e3


def formula_section(lesson: float):
    """Formula laws against the built-in linear kernels and the lesson's loop, new laws, and a Duffing sweep."""
    linear = Oscillator(m=m, k=k, b=b, A=A, omega=ω)
    laws = [
        ("formula 'x*k' (same arithmetic)", {"spring": "x*k"}),
        ("Duffing 'k*x + 0.2*x**3'", {"spring": "k*x + 0.2*x**3"}),
        ("Duffing 'k*x + eps*x**3', eps = 0.2", {"spring": "k*x + eps*x**3", "constants": {"eps": 0.2}}),
        ("quadratic drag 'b*v*abs(v)'", {"damping": "b*v*abs(v)"}),
        ("square wave 'A*sign(sin(omega*t))'", {"forcing": "A*sign(sin(omega*t))"}),
        ("pendulum, drag, two tones", {"spring": "k*sin(x)", "damping": "b*v*abs(v)",
                                       "forcing": "A*cos(omega*t) + A2*sin(2*omega*t)", "constants": {"A2": 0.1}}),
    ]
    print("\nformula laws vs the built-in linear kernels (5,000 steps, medians):")
    print(f"{'law':<44}{'euler-cromer':>14}{'ratio':>8}{'rk4':>12}{'ratio':>8}{'vs lesson':>11}   "
          f"target ≥ {FORMULA_VS_LESSON_TARGET:.0f}× the lesson (aim: ratio ≤ {FORMULA_RATIO_AIM:.0f})")
    base = {}
    for scheme in ("euler-cromer", "rk4"):
        simulate(linear, x0, v0, T, dt, scheme)
        base[scheme] = median_seconds(lambda s=scheme: simulate(linear, x0, v0, T, dt, s), 301)
    print(f"{'built-in linear':<44}{base['euler-cromer'] * 1e3:>11.3f} ms{'1.00':>8}"
          f"{base['rk4'] * 1e3:>9.3f} ms{'1.00':>8}{lesson / base['rk4']:>10.0f}×")
    worst = 0.0
    slowest = 0.0
    for name, law in laws:
        osc = Oscillator(m=m, k=k, b=b, A=A, omega=ω, **law)
        times = {}
        for scheme in ("euler-cromer", "rk4"):
            simulate(osc, x0, v0, T, dt, scheme)
            times[scheme] = median_seconds(lambda s=scheme, o=osc: simulate(o, x0, v0, T, dt, s), 301)
        ratios = {s: times[s] / base[s] for s in times}
        worst = max(worst, *ratios.values())
        slowest = max(slowest, times["rk4"])
        print(f"{name:<44}{times['euler-cromer'] * 1e3:>11.3f} ms{ratios['euler-cromer']:>8.2f}"
              f"{times['rk4'] * 1e3:>9.3f} ms{ratios['rk4']:>8.2f}{lesson / times['rk4']:>10.0f}×")
    wall, cpu = new_law_ms()
    print(f"a law never seen before, in a running process (native code + 5,000 rk4 steps): "
          f"{wall:.2f} ms wall, {cpu:.2f} ms CPU   target ≤ {NEW_LAW_TARGET_MS:.0f} ms")
    with tempfile.TemporaryDirectory(prefix="springlab-laws-") as cache_dir:
        cold = formula_first_call(cache_dir)
        warm = formula_first_call(cache_dir)
    print(f"first formula law in a fresh interpreter: empty numba cache {cold:.3f} s (the formula kernels compile "
          f"once per machine), cache filled {warm:.3f} s")
    duffing = Oscillator(m=1.0, k=1.0, b=0.1, A=0.3, omega=1.0, spring="k*x + 0.5*x**3")
    omegas = numpy.linspace(0.05, 5.0, 200)
    frequency_response(duffing, omegas[:2])  # load the sweep kernel
    up = median_seconds(lambda: frequency_response(duffing, omegas, "up"), 5)
    down = median_seconds(lambda: frequency_response(duffing, omegas, "down"), 5)
    print(f"Duffing frequency response, 200 frequencies × 70 periods × 64 rk4 steps: up {up:.3f} s + "
          f"down {down:.3f} s = {up + down:.3f} s   target ≤ {SWEEP_TARGET_S} s for both")
    return [("formula vs lesson", lesson / slowest >= FORMULA_VS_LESSON_TARGET),
            ("formula ratio (aim)", worst <= FORMULA_RATIO_AIM), ("new law", wall <= NEW_LAW_TARGET_MS),
            ("Duffing sweeps", up + down <= SWEEP_TARGET_S)]


def main():
    osc = Oscillator(m=m, k=k, b=b, A=A, omega=ω)
    x0s = numpy.linspace(-3, 3, 20)
    v0s = numpy.linspace(3, -3, 20)

    def ec():
        return simulate(osc, x0, v0, T, dt, "euler-cromer")

    def rk4():
        return simulate(osc, x0, v0, T, dt, "rk4")

    def batch():
        return simulate_many(osc, x0s, v0s, T, dt, "rk4")

    for warm_up in (ec, rk4, batch):  # compile (or load the cache) before timing
        warm_up()

    lesson = median_seconds(lesson_loop, 7)
    t_ec = median_seconds(ec, 301)
    t_rk4 = median_seconds(rk4, 301)
    t_batch = median_seconds(batch, 101)

    print(f"SpringLab model benchmark (Python {sys.version.split()[0]}, numpy {numpy.__version__})")
    print(f"case: m={m} k={k} b={b} A={A} ω={ω}, x0=v0={x0}, T=12π, {N} steps; medians over repeats\n")
    header = f"{'run':<44}{'median':>12}{'vs lesson':>12}   target"
    print(header)
    print("-" * (len(header) + 18))
    batch_name = f"simulate_many, {len(x0s)} × {N:,} rk4 steps"
    rows = [
        ("lesson loop (euler_cromer + drivenspring)", lesson, "1×", ""),
        ("simulate, euler-cromer", t_ec, f"{lesson / t_ec:.0f}×", f"≥ {EC_TARGET:.0f}× (aim {EC_AIM:.0f}×)"),
        ("simulate, rk4", t_rk4, f"{lesson / t_rk4:.0f}×", ""),
        (batch_name, t_batch, f"{len(x0s) * lesson / t_batch:.0f}× each", f"≤ {BATCH_TARGET_MS:.0f} ms"),
    ]
    for name, seconds, ratio, target in rows:
        print(f"{name:<44}{seconds * 1e3:>9.3f} ms{ratio:>12}   {target}")

    with tempfile.TemporaryDirectory(prefix="springlab-numba-") as cache_dir:
        cold, cold_import, cold_call, cold_wall = first_call(cache_dir)
        warm, warm_import, warm_call, warm_wall = first_call(cache_dir)
    print("\nimport springlab.model + first simulate, fresh interpreter, NUMBA_CACHE_DIR set to a new folder:")
    print(f"  cold (empty cache, compiles)  {cold:7.3f} s = import {cold_import:.3f} s + first call {cold_call:.3f} s"
          f"   (process wall {cold_wall:.3f} s)")
    print(f"  warm (cache filled, loads)    {warm:7.3f} s = import {warm_import:.3f} s + first call {warm_call:.3f} s"
          f"   (process wall {warm_wall:.3f} s)   target: first call ≤ {WARM_TARGET_S} s")

    verdicts = [
        ("euler-cromer speed-up", lesson / t_ec >= EC_TARGET),
        ("batch time", t_batch * 1e3 <= BATCH_TARGET_MS),
        ("warm first call", warm_call <= WARM_TARGET_S),
        *formula_section(lesson),
    ]
    print("\n" + "  ".join(f"{name}: {'met' if ok else 'MISSED'}" for name, ok in verdicts))


if __name__ == "__main__":
    main()
