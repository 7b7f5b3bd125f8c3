"""How fast the commands that draw nothing start, beside ``python -c "import numpy"``.

    python tests/perf/bench_cli_start.py [--runs 7]

Each command runs in a fresh interpreter ``--runs`` times (after one warm-up run
that fills the OS file cache). Printed: the median wall time, the median CPU
time (user + system of the child, from ``resource.getrusage(RUSAGE_CHILDREN)``)
and the ratio of each to the numpy import. The target is a ratio of at most 1.5.
"""

from __future__ import annotations

import argparse
import os
import resource
import statistics
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]

COMMANDS = {
    'python -c "import numpy"': ["-c", "import numpy"],
    "springlab --list-presets": ["-m", "springlab", "--list-presets"],
    "springlab --version": ["-m", "springlab", "--version"],
    "springlab --help": ["-m", "springlab", "--help"],
}


def _children_cpu() -> float:
    usage = resource.getrusage(resource.RUSAGE_CHILDREN)
    return usage.ru_utime + usage.ru_stime


def time_command(arguments: list[str], runs: int) -> tuple[float, float]:
    """Median wall and CPU seconds of ``python <arguments>`` over ``runs`` fresh processes."""
    env = dict(os.environ, PYTHONPATH=str(ROOT) + os.pathsep + os.environ.get("PYTHONPATH", ""))
    env.pop("PYTHONDONTWRITEBYTECODE", None)
    walls, cpus = [], []
    for index in range(runs + 1):
        cpu_before = _children_cpu()
        started = time.perf_counter()
        subprocess.run([sys.executable, *arguments], env=env, check=True, stdout=subprocess.DEVNULL)
        wall = time.perf_counter() - started
        cpu = _children_cpu() - cpu_before
        if index:  # the first run warms the file cache and writes bytecode
            walls.append(wall)
            cpus.append(cpu)
    return statistics.median(walls), statistics.median(cpus)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=7)
    args = parser.parse_args()
    print(f"{sys.executable} (Python {sys.version.split()[0]}), {args.runs} runs each, medians")
    results = {name: time_command(arguments, args.runs) for name, arguments in COMMANDS.items()}
    base_wall, base_cpu = results['python -c "import numpy"']
    print(f"{'command':28} {'wall':>9} {'CPU':>9} {'wall ratio':>11} {'CPU ratio':>10}")
    worst = 0.0
    for name, (wall, cpu) in results.items():
        ratio_wall, ratio_cpu = wall / base_wall, cpu / base_cpu
        if name != 'python -c "import numpy"':
            worst = max(worst, ratio_wall)
        print(f"{name:28} {wall * 1e3:7.1f} ms {cpu * 1e3:7.1f} ms {ratio_wall:10.2f}× {ratio_cpu:9.2f}×")
    print(f"worst wall ratio {worst:.2f} (target ≤ 1.5)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
