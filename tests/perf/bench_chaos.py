"""Benchmark springlab.model.chaos.  Run: python tests/perf/bench_chaos.py [--runs N]

Prints the median wall time and CPU time (time.process_time, summed over
threads) of an orbit diagram of 400 values × 200 periods, of basins on a
200 × 200 grid (the undriven double well, and driven at A = 0.3, ω = 1.2,
where both attractors are chaotic and every start runs to t_end), and of
a Lyapunov exponent, after one warm-up call that compiles or loads the
kernels. CPU/wall near the thread count means the threads kept busy.
Not collected by pytest (the name does not start with ``test_``).
"""

from __future__ import annotations

import argparse
import math
import statistics
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))  # measure the checkout this file lives in

from springlab.model import Oscillator  # noqa: E402
from springlab.model.chaos import WORKERS, basins, lyapunov_exponent, orbit_diagram  # noqa: E402

DUFFING = Oscillator(k=1, b=0.3, A=0.3, omega=1.2, spring="-k*x + x**3")
DOUBLE_WELL = Oscillator(k=1, b=0.3, spring="-k*x + x**3")
PENDULUM = Oscillator(k=1, b=0.5, A=1.07, omega=2 / 3, spring="k*sin(x)", forcing="A*cos(omega*t)")
UEDA = Oscillator(k=1, b=0.05, A=7.5, omega=1, spring="k*x**3", forcing="A*cos(omega*t)")

CASES = {
    "orbit diagram, Duffing A, 400 values × (200 + 200) periods × 128 steps":
        lambda: orbit_diagram(DUFFING, "A", np.linspace(0.2, 0.5, 400), transient=200, periods=200),
    "orbit diagram, pendulum g, same size, restart=True (threads)":
        lambda: orbit_diagram(PENDULUM, "A", np.linspace(1.0, 1.5, 400), transient=200, periods=200,
                              restart=True, wrap=2 * math.pi),
    "basins 200 × 200, undriven double well (t_end = 100 × 2π)":
        lambda: basins(DOUBLE_WELL, (-2, 2), (-2, 2), 200),
    "basins 200 × 200, double well A = 0.3, ω = 1.2 (chaotic)":
        lambda: basins(DUFFING, (-2, 2), (-2, 2), 200),
    "Lyapunov exponent, Ueda, 100 + 2000 periods × 128 steps":
        lambda: lyapunov_exponent(UEDA, 2.5, 0.0),
}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=5, help="timed runs per case (default 5)")
    runs = parser.parse_args().runs
    print(f"python {sys.version.split()[0]}, numpy {np.__version__}, {WORKERS} worker threads, {runs} runs")
    print(f"{'case':72} {'wall':>9} {'cpu':>9} {'cpu/wall':>8}")
    for label, call in CASES.items():
        call()  # compile or load from the disk cache
        walls, cpus = [], []
        for _ in range(runs):
            wall, cpu = time.perf_counter(), time.process_time()
            call()
            walls.append(time.perf_counter() - wall)
            cpus.append(time.process_time() - cpu)
        wall, cpu = statistics.median(walls), statistics.median(cpus)
        print(f"{label:72} {wall * 1e3:7.0f}ms {cpu * 1e3:7.0f}ms {cpu / wall:8.2f}")


if __name__ == "__main__":
    main()
