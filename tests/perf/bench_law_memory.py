"""Memory and time per new formula law: compiled in this process (the old way) or in the helper.

Run: python tests/perf/bench_law_memory.py [--laws N] [--repeats R]

Each mode runs in fresh interpreters with empty law and numba caches, and
compiles N laws never seen before, one after another. Printed side by side,
medians over R runs: RSS this process keeps per law (after malloc_trim, so
freed heap does not count), seconds for the first law (which, with the
helper, includes starting it) and for each later one, and, with the helper
warmed up first (as the app does when a formula is typed), the first law.
Not collected by pytest.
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
import ctypes, gc, sys, time
from springlab.model import Oscillator, compile_helper, simulate
mode, count = sys.argv[1], int(sys.argv[2])
compile_helper.set_enabled(mode != "in-process")
libc = ctypes.CDLL("libc.so.6")

def rss_mb():
    gc.collect()
    libc.malloc_trim(0)
    with open("/proc/self/statm") as statm:
        return int(statm.read().split()[1]) * 4096 / 2**20

simulate(Oscillator(m=1, k=1, b=0.1, A=0.3, omega=1.2), 0, 0, 1, 0.01, "rk4")  # the built-in kernels
if mode == "helper, warmed up":
    compile_helper.start()
    time.sleep(3.0)  # the app starts it while the formula is typed
start_mb = rss_mb()
seconds = []
for i in range(count):
    osc = Oscillator(m=1, k=1, b=0.1, A=0.3, omega=1.2, spring=f"k*x + {0.1 + i / 1000}*x**3")
    began = time.perf_counter()
    simulate(osc, 0.0, 0.0, 1.0, 0.01, "rk4")
    seconds.append(time.perf_counter() - began)
print((rss_mb() - start_mb) / count, seconds[0], sum(seconds[1:]) / max(count - 1, 1))
"""

MODES = ("in-process", "helper", "helper, warmed up")


def run(mode: str, count: int) -> tuple[float, float, float]:
    with tempfile.TemporaryDirectory(prefix="springlab-bench-laws-") as folder:
        env = {**os.environ, "SPRINGLAB_CACHE_DIR": str(Path(folder) / "laws"),
               "NUMBA_CACHE_DIR": str(Path(folder) / "numba"),
               "PYTHONPATH": os.pathsep.join(filter(None, [str(ROOT), os.environ.get("PYTHONPATH")]))}
        env.pop("SPRINGLAB_COMPILE_IN_PROCESS", None)
        result = subprocess.run([sys.executable, "-c", CHILD, mode, str(count)], env=env, capture_output=True,
                                text=True, check=True)
    per_law, first, later = (float(word) for word in result.stdout.split()[-3:])
    return per_law, first, later


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--laws", type=int, default=6, help="new laws per run (default 6)")
    parser.add_argument("--repeats", type=int, default=3, help="runs per mode (default 3)")
    options = parser.parse_args()
    figures = {mode: [] for mode in MODES}
    for _ in range(options.repeats):  # interleaved, so a slow minute of the machine hits every mode
        for mode in MODES:
            figures[mode].append(run(mode, options.laws))
    print(f"{options.laws} new formula laws per run, medians of {options.repeats} runs in fresh interpreters:")
    print(f"{'where the law compiles':<26}{'RSS kept per law':>18}{'first law':>12}{'each later law':>16}")
    for mode in MODES:
        per_law, first, later = (statistics.median(values) for values in zip(*figures[mode], strict=True))
        print(f"{mode:<26}{per_law:>15.2f} MB{first:>10.2f} s{later:>14.2f} s")
    base = statistics.median(values[0] for values in figures["in-process"])
    helper = statistics.median(values[0] for values in figures["helper"])
    print(f"memory kept per law: {helper:.2f} MB with the helper against {base:.2f} MB in process "
          f"({base / max(helper, 1e-9):.0f}× less)")


if __name__ == "__main__":
    main()
