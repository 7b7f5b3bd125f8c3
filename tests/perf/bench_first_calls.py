"""The model's first calls in fresh processes with a warm cache: compiled speed from the first call on.

Run: python tests/perf/bench_first_calls.py [--runs 5]

One process fills a private numba cache (``NUMBA_CACHE_DIR`` in a temporary
folder); then each run is a fresh interpreter on that cache that times, wall
and CPU (``time.process_time``):

* call 1 of ``simulate`` (5,000 RK4 steps of the lesson's driven case), which
  loads the kernels from the cache;
* calls 1-100 one by one, the way a notebook loop makes them;
* a ``%timeit``-like figure started right after call 1 (the median of 7
  loops of 20 calls);
* three formula laws used in turn, 10-step calls;
* a 10-step ``simulate`` beside a numba call doing the same 10 steps.

Printed: medians over the runs beside the figures the issue measured before
the kernels were compiled from the first call (calls 1-100 at 16-36 ms for
3.1-4.7 s in all, ``%timeit`` at 21-35 ms; laws in turn 4.4-6.1 ms a call; a
10-step call 33 µs against 2.6 µs). Not collected by pytest.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]

CHILD = r"""
import json, math, statistics, time
wall0, cpu0 = time.perf_counter(), time.process_time()
import numpy as np
from numba import njit
from springlab.model import Oscillator, simulate
imported = (time.perf_counter() - wall0, time.process_time() - cpu0)

T = 12 * math.pi
osc = Oscillator(m=1.0, k=1.0, b=0.3, A=0.5, omega=3.0)

def timed(call):
    wall, cpu = time.perf_counter(), time.process_time()
    call()
    return time.perf_counter() - wall, time.process_time() - cpu

calls = [timed(lambda: simulate(osc, 3.0, 3.0, T, T / 5000)) for _ in range(100)]
loops, loops_cpu = [], []
for _ in range(7):  # %timeit's way: loops of calls, the median loop's mean
    wall, cpu = time.perf_counter(), time.process_time()
    for _ in range(20):
        simulate(osc, 3.0, 3.0, T, T / 5000)
    loops.append((time.perf_counter() - wall) / 20)
    loops_cpu.append((time.process_time() - cpu) / 20)

laws = [Oscillator(k=1.0, b=0.3, A=0.5, omega=1.2, spring=text) for text in
        ("k*x + 0.2*x**3", "k*sin(x)", "k*x - 0.1*x**5")]
for law in laws:
    simulate(law, 1.0, 0.0, 0.1, 0.01)
in_turn = [timed(lambda law=law: simulate(law, 1.0, 0.0, 0.1, 0.01)) for _ in range(300) for law in laws]

@njit(error_model="numpy")
def same_steps(x, v, dt, n, k, b, m):
    out = np.empty((2, n + 1))
    out[0, 0], out[1, 0] = x, v
    for i in range(n):
        a1 = (-k * x - b * v) / m
        x2, v2 = x + 0.5 * dt * v, v + 0.5 * dt * a1
        a2 = (-k * x2 - b * v2) / m
        x3, v3 = x + 0.5 * dt * v2, v + 0.5 * dt * a2
        a3 = (-k * x3 - b * v3) / m
        x4, v4 = x + dt * v3, v + dt * a3
        a4 = (-k * x4 - b * v4) / m
        x, v = x + dt / 6 * (v + 2 * v2 + 2 * v3 + v4), v + dt / 6 * (a1 + 2 * a2 + 2 * a3 + a4)
        out[0, i + 1], out[1, i + 1] = x, v
    return out

same_steps(1.0, 0.0, 0.01, 10, 1.0, 0.3, 1.0)
short, floor = [], []
for _ in range(31):  # interleaved blocks of 200 calls, CPU time
    for sink, call in ((short, lambda: simulate(osc, 1.0, 0.0, 0.1, 0.01)),
                       (floor, lambda: same_steps(1.0, 0.0, 0.01, 10, 1.0, 0.3, 1.0))):
        cpu = time.process_time()
        for _ in range(200):
            call()
        sink.append((time.process_time() - cpu) / 200)
print(json.dumps({"import": imported, "calls": calls, "timeit": statistics.median(loops),
                  "timeit_cpu": statistics.median(loops_cpu),
                  "in_turn": statistics.median(w for w, _ in in_turn),
                  "in_turn_cpu": statistics.median(c for _, c in in_turn),
                  "short": statistics.median(short), "floor": statistics.median(floor)}))
"""


def run(cache: Path) -> dict:
    env = {**os.environ, "NUMBA_CACHE_DIR": str(cache),
           "PYTHONPATH": os.pathsep.join(filter(None, [str(ROOT), os.environ.get("PYTHONPATH")]))}
    result = subprocess.run([sys.executable, "-c", CHILD], env=env, capture_output=True, text=True, check=True,
                            timeout=1800)
    return json.loads(result.stdout.strip().splitlines()[-1])


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=5)
    args = parser.parse_args()
    with tempfile.TemporaryDirectory(prefix="springlab-first-calls-") as folder:
        cache = Path(folder) / "numba"
        run(cache)  # fills the cache: every kernel these calls use is compiled once
        runs = [run(cache) for _ in range(args.runs)]

    def median(values) -> float:
        return statistics.median(values)

    def ms(seconds: float) -> str:
        return f"{seconds * 1e3:.3f} ms"

    first = [r["calls"][0] for r in runs]
    later = [[wall for wall, _ in r["calls"][1:]] for r in runs]
    later_cpu = [[cpu for _, cpu in r["calls"][1:]] for r in runs]
    print(f"fresh interpreters on a warm numba cache, medians of {args.runs} runs (wall; CPU):")
    print(f"  import numpy, numba and springlab.model   {ms(median(r['import'][0] for r in runs))}; "
          f"{ms(median(r['import'][1] for r in runs))}")
    print(f"  call 1, 5,000 rk4 steps (loads kernels)   {ms(median(w for w, _ in first))}; "
          f"{ms(median(c for _, c in first))}")
    print(f"  calls 2-100, each: median                 {ms(median(median(x) for x in later))}; "
          f"{ms(median(median(x) for x in later_cpu))}   baseline 16-36 ms (130-270× compiled)")
    print(f"  calls 2-100, each: slowest of a run       {ms(median(max(x) for x in later))}; "
          f"{ms(median(max(x) for x in later_cpu))}")
    print(f"  calls 1-100 in all                        {ms(median(sum(w for w, _ in r['calls']) for r in runs))}"
          f"   baseline 3.1-4.7 s")
    print(f"  %timeit-like, started after call 1        {ms(median(r['timeit'] for r in runs))}; "
          f"{ms(median(r['timeit_cpu'] for r in runs))}   baseline 21-35 ms; compiled 0.125 ms")
    print(f"  3 formula laws in turn, 10 steps, a call  {median(r['in_turn'] for r in runs) * 1e6:.2f} µs; "
          f"{median(r['in_turn_cpu'] for r in runs) * 1e6:.2f} µs   baseline 4.4-6.1 ms")
    short, floor = median(r["short"] for r in runs), median(r["floor"] for r in runs)
    print(f"  10-step simulate, CPU                     {short * 1e6:.2f} µs against {floor * 1e6:.2f} µs for a "
          f"numba call doing the same steps ({short / floor:.1f}×; target ≤ 3×)   baseline 33 µs against 2.6 µs")


if __name__ == "__main__":
    main()
