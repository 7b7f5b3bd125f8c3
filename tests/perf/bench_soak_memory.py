"""RSS growth of the long GUI soak (tests/test_app_soak.py) for several seeds, beside its 15 MB budget.

Each seed runs in its own process (``pytest -m soak``), so one seed's memory
does not carry into the next::

    python tests/perf/bench_soak_memory.py                 # 20,000 actions, seeds 1 2 3
    python tests/perf/bench_soak_memory.py --actions 5000 --seeds 7 11

The soak runs with the allocator the ``springlab`` command gives Python's
objects (``PYTHONMALLOC=malloc`` on glibc, unless set already). Prints one
line per seed: actions, minutes, RSS growth after the warm-up and the test's
verdict, then the worst growth. It takes long (about an hour per
seed of 20,000 actions on a loaded 2-core machine): run it niced, in the background.
"""

from __future__ import annotations

import argparse
import os
import re
import subprocess
import sys
import time
from pathlib import Path

from springlab.process_policy import object_allocator

REPOSITORY = Path(__file__).resolve().parents[2]
BUDGET_MB = 15.0
SUMMARY = re.compile(r"soak seed (\d+): (\d+) actions in ([\d.]+) s.*?"
                     r"RSS ([+-][\d.]+) MB \(from (\d+) MB, peak (\d+) MB", re.S)


def run_seed(seed: int, actions: int) -> tuple[str, float | None]:
    env = {**os.environ, "QT_QPA_PLATFORM": "offscreen", "SPRINGLAB_SOAK_SEED": str(seed),
           "SPRINGLAB_SOAK_ACTIONS": str(actions), "PYTHONPATH": str(REPOSITORY)}
    if object_allocator.wanted(env):  # as the springlab command starts the window
        env[object_allocator.ENVIRONMENT] = object_allocator.CHOICE
    started = time.monotonic()
    result = subprocess.run([sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider", "-m", "soak", "-s",
                             "tests/test_app_soak.py::test_long_soak"], cwd=REPOSITORY, env=env,
                            capture_output=True, text=True, check=False)
    minutes = (time.monotonic() - started) / 60
    verdict = "passed" if result.returncode == 0 else f"FAILED (rc {result.returncode})"
    match = SUMMARY.search(result.stdout)
    if match is None:
        lines = (result.stdout + result.stderr).strip().splitlines()
        failed = next((i for i, line in enumerate(lines) if line.startswith("E ") and "Failed:" in line), None)
        shown = lines[failed:failed + 30] if failed is not None else lines[-12:]  # the failure's own message
        tail = "\n    ".join(shown)
        return f"seed {seed}: no summary, {verdict} after {minutes:.1f} min\n    {tail}", None
    growth = float(match[4])
    return (f"seed {seed}: {match[2]} actions in {float(match[3]) / 60:.1f} min ({minutes:.1f} min with start-up), "
            f"RSS {growth:+.1f} MB after warm-up (from {match[5]} MB, peak {match[6]} MB; budget {BUDGET_MB:g} MB), "
            f"{verdict}"), growth


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--actions", type=int, default=20_000)
    parser.add_argument("--seeds", type=int, nargs="+", default=[1, 2, 3])
    args = parser.parse_args()
    allocator = object_allocator.CHOICE if object_allocator.wanted() else os.environ.get(
        object_allocator.ENVIRONMENT) or "Python's default"
    print(f"long soak, {args.actions:,} actions per seed, {os.cpu_count()} cores, load {os.getloadavg()[0]:.1f}, "
          f"Python's objects from {allocator}", flush=True)
    growths = []
    for seed in args.seeds:
        line, growth = run_seed(seed, args.actions)
        print(line, flush=True)
        if growth is not None:
            growths.append(growth)
    if growths:
        print(f"worst RSS growth {max(growths):+.1f} MB over {len(growths)} seeds (budget {BUDGET_MB:g} MB)")


if __name__ == "__main__":
    main()
