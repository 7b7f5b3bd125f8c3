"""What the window's start costs when the command first starts itself again with malloc serving Python's objects.

    python tests/perf/bench_window_start.py [--runs 7]

Each case is ``springlab --preset resonance`` in fresh processes, offscreen,
on a filled kernel cache, from the launch to the window shown with its first
curves drawn (the process then quits). Cases:

* the command as users start it: on glibc it starts itself again with
  ``PYTHONMALLOC=malloc`` (``process_policy.object_allocator``);
* ``PYTHONMALLOC=malloc`` already set: the same allocator, no second start;
* ``PYTHONMALLOC=pymalloc``: Python's own allocator, no second start.

Printed: median wall and CPU time (user + system of the children) of each,
and the differences to the last case. Not collected by pytest.
"""

from __future__ import annotations

import argparse
import os
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]

#: The command's entry point; the window quits once its first curves are drawn.
ENTRY = """
import sys
import springlab.cli

start_window = springlab.cli.start_window

def start_and_quit(window, *args, **kwargs):
    from PySide6.QtWidgets import QApplication

    window.redrawn.connect(lambda *_: QApplication.instance().exit(0))
    start_window(window, *args, **kwargs)

springlab.cli.start_window = start_and_quit
from springlab.__main__ import main
sys.exit(main())
"""

CASES = {
    "springlab (restarts with malloc)": {},
    "PYTHONMALLOC=malloc set": {"PYTHONMALLOC": "malloc"},
    "PYTHONMALLOC=pymalloc set": {"PYTHONMALLOC": "pymalloc"},
}


def _children_cpu() -> float:
    usage = resource.getrusage(resource.RUSAGE_CHILDREN)
    return usage.ru_utime + usage.ru_stime


def time_start(environment: dict[str, str], home: Path) -> tuple[float, float]:
    env = {key: value for key, value in os.environ.items() if key not in ("PYTHONMALLOC", "PYTHONDONTWRITEBYTECODE")}
    env.update(QT_QPA_PLATFORM="offscreen", HOME=str(home), XDG_CONFIG_HOME=str(home / "config"),
               XDG_DATA_HOME=str(home / "data"), PYTHONPATH=str(ROOT), **environment)
    cpu_before = _children_cpu()
    started = time.perf_counter()
    subprocess.run([sys.executable, "-c", ENTRY, "--preset", "resonance"], env=env, check=True, timeout=300,
                   stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    return time.perf_counter() - started, _children_cpu() - cpu_before


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=7)
    args = parser.parse_args()
    print(f"Python {sys.version.split()[0]}, {args.runs} runs of each case, interleaved, medians; "
          f"load {os.getloadavg()[0]:.1f}")
    times: dict[str, list[tuple[float, float]]] = {name: [] for name in CASES}
    with tempfile.TemporaryDirectory(prefix="springlab-start-") as folder:
        home = Path(folder)
        for environment in CASES.values():  # warm-up: file cache, bytecode, compiled kernels
            time_start(environment, home)
        for _ in range(args.runs):
            for name, environment in CASES.items():
                times[name].append(time_start(environment, home))
    medians = {name: (statistics.median(w for w, _ in runs), statistics.median(c for _, c in runs))
               for name, runs in times.items()}
    base_wall, base_cpu = medians["PYTHONMALLOC=pymalloc set"]
    print(f"{'case':34} {'wall':>9} {'CPU':>9} {'wall - pymalloc':>16} {'CPU - pymalloc':>15}")
    for name, (wall, cpu) in medians.items():
        print(f"{name:34} {wall * 1e3:6.0f} ms {cpu * 1e3:6.0f} ms {(wall - base_wall) * 1e3:+13.0f} ms "
              f"{(cpu - base_cpu) * 1e3:+12.0f} ms")
    return 0


if __name__ == "__main__":
    sys.exit(main())
