"""Seconds from SIGINT to the end of each command, and the temporary files it left (the issue's budget: 1 s, none).

    python tests/perf/bench_interrupt.py            # each case 3 times
    python tests/perf/bench_interrupt.py --runs 5

The cases are those of tests/test_interrupts.py (a CSV of 4 million rows, a
recording with plots, a GIF, the largest PNG half painted, the app with unsaved work), run by
``tests/interrupt_support.py``; it prints the median and the worst per case.
"""

from __future__ import annotations

import argparse
import os
import shutil
import statistics
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "tests"))

import interrupt_support  # noqa: E402

BUDGET_S = 1.0
SESSIONS = Path(tempfile.mkdtemp(prefix="springlab-bench-"))
CASES = {
    "export --session long --csv": (["export", "--session", str(interrupt_support.long_csv_session(SESSIONS)),
                                     "--csv", "long.csv"], ("file", r"^\.long[.]csv\..*\.tmp$"), False),
    "export --animation a.mp4 --with-plots": (["export", "--preset", "pendulum", "--animation", "a.mp4",
                                               "--with-plots"], ("file", r"^\.a[.]mp4\..*\.tmp$"), False),
    "export --animation a.gif": (["export", "--preset", "pendulum", "--animation", "a.gif"],
                                 ("file", r"^\.a[.]gif\..*\.tmp$"), False),
    "export --png --size 16384x16384": (["export", "--preset", "pendulum", "--png", "big.png", "--size",
                                         "16384x16384"], ("rss", 900), False),
    "the app, kill -INT": (["--preset", "damped"], ("line", "ready"), True),
}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=3)
    args = parser.parse_args()
    print(f"{os.cpu_count()} cores, load {os.getloadavg()[0]:.1f}; budget {BUDGET_S:g} s after SIGINT", flush=True)
    for name, (arguments, trigger, app) in CASES.items():
        seconds, left, statuses = [], [], []
        for _ in range(args.runs):
            outcome = interrupt_support.run(arguments, trigger, app=app, delay=0.5)
            if outcome.seconds_to_stop is not None:
                seconds.append(outcome.seconds_to_stop)
            left += outcome.left
            statuses.append(outcome.status)
        figures = (f"median {statistics.median(seconds):.2f} s, worst {max(seconds):.2f} s" if seconds
                   else "never busy when signalled")
        print(f"{name:<40} {figures}; status {sorted(set(statuses))}; temporary files left: {len(left)}", flush=True)


if __name__ == "__main__":
    try:
        main()
    finally:
        shutil.rmtree(SESSIONS, ignore_errors=True)
