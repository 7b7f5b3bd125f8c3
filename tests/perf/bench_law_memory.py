"""Time and memory per new formula law, this tree against a baseline checkout, in one run.

Run: python tests/perf/bench_law_memory.py [--laws N] [--repeats R] [--baseline DIR [--baseline-laws M]]

Each run is a fresh interpreter with its own empty numba cache folder that
first loads the built-in kernels and one formula law (so the kernels are
compiled or loaded before the clock starts), then simulates N laws never
seen before, one after another (5,000 rk4 steps each). Printed: the median
wall and CPU time per new law (from the formula to the finished
trajectory), and the RSS kept per law (after gc and malloc_trim, so freed
heap does not count), medians over R runs. ``--baseline DIR`` runs the same
script against another source tree (e.g. ``git worktree add ../before
e16f8ec``, the last commit with per-law numba modules), with M laws because
each costs it a compile. Not collected by pytest.
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]

CHILD = r"""
import ctypes, gc, math, statistics, sys, time
from springlab.model import Oscillator, simulate
count = int(sys.argv[1])
libc = ctypes.CDLL("libc.so.6")

def rss_mb():
    gc.collect()
    libc.malloc_trim(0)
    with open("/proc/self/statm") as statm:
        return int(statm.read().split()[1]) * 4096 / 2**20

T = 12 * math.pi
simulate(Oscillator(m=1, k=1, b=0.1, A=0.3, omega=1.2), 1.0, 0.0, T, T / 5000, "rk4")
simulate(Oscillator(m=1, k=1, b=0.1, A=0.3, omega=1.2, spring="k*x + 0.05*x**3"), 1.0, 0.0, T, T / 5000, "rk4")
start_mb = rss_mb()
walls, cpus = [], []
for i in range(count):
    wall, cpu = time.perf_counter(), time.process_time()
    osc = Oscillator(m=1, k=1, b=0.1, A=0.3, omega=1.2, spring=f"k*x + {0.1 + i / 1000!r}*x**3 - x**5/{i + 7}")
    simulate(osc, 1.0, 0.0, T, T / 5000, "rk4")
    walls.append(time.perf_counter() - wall)
    cpus.append(time.process_time() - cpu)
print((rss_mb() - start_mb) / count, statistics.median(walls), statistics.median(cpus))
"""


def run(tree: Path, count: int) -> tuple[float, float, float]:
    with tempfile.TemporaryDirectory(prefix="springlab-bench-laws-") as folder:
        env = {**os.environ, "SPRINGLAB_CACHE_DIR": str(Path(folder) / "laws"),
               "NUMBA_CACHE_DIR": str(Path(folder) / "numba"),
               "PYTHONPATH": os.pathsep.join(filter(None, [str(tree), os.environ.get("PYTHONPATH")]))}
        result = subprocess.run([sys.executable, "-c", CHILD, str(count)], env=env, capture_output=True,
                                text=True, check=True, cwd=folder, timeout=3600)
    per_law, wall, cpu = (float(word) for word in result.stdout.split()[-3:])
    return per_law, wall, cpu


def measure(tree: Path, count: int, repeats: int) -> tuple[float, float, float]:
    runs = [run(tree, count) for _ in range(repeats)]
    return tuple(statistics.median(values) for values in zip(*runs, strict=True))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--laws", type=int, default=200)
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--baseline", type=Path, help="another source tree to measure the same way")
    parser.add_argument("--baseline-laws", type=int, default=4)
    args = parser.parse_args()
    rows = [(f"this tree ({args.laws} laws)", measure(ROOT, args.laws, args.repeats))]
    if args.baseline:
        rows.append((f"baseline {args.baseline.name} ({args.baseline_laws} laws)",
                     measure(args.baseline.resolve(), args.baseline_laws, args.repeats)))
    print(f"a new formula law, 5,000 rk4 steps, fresh interpreters, medians of {args.repeats} runs:")
    print(f"{'':<40}{'RSS kept per law':>18}{'wall per law':>15}{'CPU per law':>14}")
    for name, (per_law, wall, cpu) in rows:
        print(f"{name:<40}{per_law:>15.3f} MB{wall * 1e3:>12.2f} ms{cpu * 1e3:>11.2f} ms")


if __name__ == "__main__":
    main()
