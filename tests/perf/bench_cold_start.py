"""The first start on an empty compiled-code cache, end to end, and the GUI thread's stalls meanwhile.

Run: python tests/perf/bench_cold_start.py [--runs 3] [--prepare-only | --start-only | --after-prepare]

Each run is a fresh process of the app (``MainWindow(paint_first=True)``, as
``springlab`` starts it, offscreen) with its own empty ``NUMBA_CACHE_DIR``,
as after a fresh install that skipped ``springlab --prepare``, with the
allocator the command gives Python's objects (``object_allocator``). It times,
wall from the first line of the process:

* the window's first paint, and whether the "preparing" note is on it;
* the first curves (``first_drawn``);
* then, as a user would go on while the kernels are still compiling: the
  Ueda preset, the Chaos workspace, the Duffing preset with the Resonance
  workspace (its sweep) and a typed formula law committed with Enter, each
  given up to 60 s to finish; then the wait for every kernel.

A 10-ms timer on the GUI thread records, from the window's ``show()`` on
(its construction before that is in "window painted"), every gap between
its ticks: a gap over 200 ms is a stall, printed with the CPU time this
process used in it and the part of it the GUI thread used (process CPU
beside little GUI-thread CPU: another thread held the GIL or the machine ran
others; GUI-thread CPU near the gap: our own work on the GUI thread). The
longest GUI-thread CPU in one gap of each phase is printed beside the 200 ms
target. Every progress bar's values are sampled at each tick, to see that
each one moves. Also times ``springlab --prepare`` alone on an empty cache
(the install's step) and starts once on the cache it filled, as after the
README's install; each run also starts again on the cache its first start
filled. ``--after-prepare``: one ``--prepare`` and ``--runs`` starts on its
cache, the quick check of the stalls of a start after the install. Medians
over the runs, CPU beside wall. Targets: window with the note within 1.5 s,
curves within 3 s, no stall over 200 ms. Not collected by pytest.
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from springlab.process_policy import object_allocator

ROOT = Path(__file__).resolve().parents[2]

CHILD = r"""
import time
start = time.perf_counter()
import json, os
os.environ.setdefault("QT_QPA_PLATFORM", "offscreen")
from springlab.cli import _application
app = _application()
from PySide6.QtCore import QEvent, QObject, QTimer
from PySide6.QtWidgets import QLineEdit, QProgressBar
from springlab.app import MainWindow
from springlab.app.shell.features import first_start

marks = {}
phase = ["start"]
stalls = []
bars = {}
last = [time.perf_counter(), time.process_time(), time.thread_time()]

def tick():
    now, cpu, gui = time.perf_counter(), time.process_time(), time.thread_time()
    gap = now - last[0]
    if gap > 0.1:
        stalls.append((phase[0], round(gap, 3), round(cpu - last[1], 3), round(gui - last[2], 3)))
    last[0], last[1], last[2] = now, cpu, gui
    for bar in window.findChildren(QProgressBar):
        if bar.isVisible():
            bars.setdefault(bar.objectName() or "progress", set()).add(bar.value())

class FirstPaint(QObject):
    def eventFilter(self, obj, event):
        if obj is window and event.type() == QEvent.Type.Paint and "painted" not in marks:
            marks["painted"] = time.perf_counter() - start
            marks["painted_cpu"] = time.process_time()
            note = window.features["first_start"].note
            marks["note_on_first_paint"] = note is not None and note.isVisible()
        return False

window = MainWindow(paint_first=True)
painter = FirstPaint()
window.installEventFilter(painter)
window.first_drawn.connect(lambda: (marks.setdefault("curves", time.perf_counter() - start),
                                    marks.setdefault("curves_cpu", time.process_time())))
timer = QTimer()
timer.setInterval(10)
timer.timeout.connect(tick)
timer.start()
last[0], last[1], last[2] = time.perf_counter(), time.process_time(), time.thread_time()
window.show()

def run_until(done, limit):
    deadline = time.perf_counter() + limit
    while not done() and time.perf_counter() < deadline:
        app.processEvents()
        time.sleep(0.002)
    return done()

def idle():
    return not window.engine.busy and not any(bar.isVisible() for bar in window.findChildren(QProgressBar))

def settle(name, limit=60.0):
    phase[0] = name
    begun = time.perf_counter()
    run_until(lambda: False, 0.5)  # let the work start
    quiet = [None]
    def calm():
        if idle():
            quiet[0] = quiet[0] or time.perf_counter()
            return time.perf_counter() - quiet[0] > 1.0
        quiet[0] = None
        return False
    run_until(calm, limit)
    marks[name] = round(time.perf_counter() - begun, 3)

def action(name):
    from PySide6.QtGui import QAction
    found = [a for a in window.findChildren(QAction) if a.objectName() == name]
    found[0].trigger()

phase[0] = "to first curves"
run_until(lambda: "curves" in marks, 600)
action("preset_8"); settle("Ueda preset")
action("workspace_chaos"); settle("Chaos workspace")
action("preset_6"); action("workspace_resonance"); settle("Duffing sweep")
field = [f for f in window.findChildren(QLineEdit) if f.objectName() == "law_spring"][0]
field.setFocus(); field.setText("k*x + 0.3*x**3 - 0.01*x**5"); field.returnPressed.emit(); settle("typed law")
phase[0] = "rest of the kernels"
loader = first_start.loader()
begun = time.perf_counter()
run_until(lambda: loader.is_finished, 900)
marks["rest of the kernels"] = round(time.perf_counter() - begun, 3)
marks["all"] = time.perf_counter() - start
print(json.dumps({"marks": marks, "stalls": stalls, "error": loader.error, "compiling": loader.compiling,
                  "bars": {name: sorted(values) for name, values in bars.items()}}))
"""


def _child_env(cache: Path) -> dict:
    env = {**os.environ, "NUMBA_CACHE_DIR": str(cache), "QT_QPA_PLATFORM": "offscreen",
           "PYTHONPATH": os.pathsep.join(filter(None, [str(ROOT), os.environ.get("PYTHONPATH")]))}
    env.pop("PYTHONDONTWRITEBYTECODE", None)
    if object_allocator.wanted(env):  # the allocator the springlab command starts the window with
        env[object_allocator.ENVIRONMENT] = object_allocator.CHOICE
    return env


def _run(command: list[str], env: dict) -> tuple[str, float, float]:
    """The process's last line, its wall and its CPU seconds (its threads and children included)."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    began = time.perf_counter()
    result = subprocess.run(command, env=env, capture_output=True, text=True, timeout=3600, cwd=ROOT)
    wall = time.perf_counter() - began
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    if result.returncode != 0:
        raise RuntimeError(result.stderr[-2000:])
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return result.stdout.strip().splitlines()[-1], wall, cpu


def cold_then_warm() -> tuple[tuple[dict, float], tuple[dict, float]]:
    """A start on an empty cache, then one on the cache it filled."""
    with tempfile.TemporaryDirectory(prefix="springlab-cold-") as folder:
        starts = []
        for _ in range(2):
            starts.append(_start(Path(folder) / "numba"))
    return starts[0], starts[1]


def _start(cache: Path) -> tuple[dict, float]:
    line, _wall, cpu = _run([sys.executable, "-c", CHILD], _child_env(cache))
    return json.loads(line), cpu


def prepare_then_start(starts: int = 1) -> tuple[float, float, list[tuple[dict, float]]]:
    """``springlab --prepare`` on an empty cache (wall, CPU), then ``starts`` app starts on the cache it filled."""
    with tempfile.TemporaryDirectory(prefix="springlab-prepare-") as folder:
        cache = Path(folder) / "numba"
        _line, wall, cpu = _run([sys.executable, "-m", "springlab", "--prepare"], _child_env(cache))
        return wall, cpu, [_start(cache) for _ in range(starts)]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=3)
    parser.add_argument("--prepare-only", action="store_true")
    parser.add_argument("--start-only", action="store_true")
    parser.add_argument("--after-prepare", action="store_true",
                        help="one --prepare, then --runs starts on its cache (the stalls after the install)")
    args = parser.parse_args()
    if args.after_prepare:
        wall, cpu, starts = prepare_then_start(args.runs)
        print(f"springlab --prepare on an empty cache: {wall:.1f} s wall, {cpu:.1f} s CPU")
        report("the cache springlab --prepare filled (as after the README's install)", starts)
        return
    prepared = []
    if not args.start_only:
        prepares = [prepare_then_start(0 if args.prepare_only else 1) for _ in range(args.runs)]
        wall, cpu = statistics.median(w for w, _, _ in prepares), statistics.median(c for _, c, _ in prepares)
        print(f"springlab --prepare on an empty cache, median of {args.runs}: {wall:.1f} s wall, {cpu:.1f} s CPU")
        prepared = [start for _, _, starts in prepares for start in starts]
    if args.prepare_only:
        return
    pairs = [cold_then_warm() for _ in range(args.runs)]
    for title, runs in (("an empty cache", [cold for cold, _ in pairs]),
                        ("the cache the first start filled", [warm for _, warm in pairs]),
                        ("the cache springlab --prepare filled (as after the README's install)", prepared)):
        if runs:
            report(title, runs)


PHASES = ("to first curves", "Ueda preset", "Chaos workspace", "Duffing sweep", "typed law", "rest of the kernels")


def report(title: str, runs: list[tuple[dict, float]]) -> None:
    def median(key: str) -> float:
        return statistics.median(run["marks"][key] for run, _ in runs)

    print(f"first start on {title}, medians of {len(runs)} fresh processes (wall):")
    print(f"  window painted         {median('painted'):6.2f} s ({median('painted_cpu'):.2f} s CPU)   note on it in "
          f"{sum(run['marks']['note_on_first_paint'] for run, _ in runs)} of {len(runs)} runs   target ≤ 1.5 s")
    print(f"  first curves           {median('curves'):6.2f} s ({median('curves_cpu'):.2f} s CPU in the app)"
          f"   target ≤ 3 s")
    for name in PHASES[1:]:
        print(f"  {name:<22} {median(name):6.2f} s to finish")
    print(f"  everything             {median('all'):6.2f} s, {statistics.median(cpu for _, cpu in runs):.1f} s CPU "
          f"(the app and its --prepare child)")
    print("  longest GUI-thread CPU in one gap, median over the runs (target < 0.20 s):")
    for name in PHASES:
        longest = [max((gap[3] for gap in run["stalls"] if gap[0] == name), default=0.0) for run, _ in runs]
        print(f"      {name:<22} {statistics.median(longest):.3f} s (runs: {', '.join(f'{v:.3f}' for v in longest)})")
    for number, (run, _) in enumerate(runs, start=1):
        stalls = [gap for gap in run["stalls"] if gap[1] > 0.2]
        own = [stall for stall in stalls if stall[3] >= 0.1]
        print(f"  run {number}: {len(stalls)} gaps over 200 ms, {len(own)} with ≥ 0.1 s of GUI-thread CPU in them; "
              f"longest {max((s[1] for s in stalls), default=0.0):.2f} s"
              + (f"; error: {run['error']}" if run["error"] else ""))
        for stall in sorted(stalls, key=lambda s: -s[1])[:5]:
            print(f"      {stall[1]:.2f} s during {stall[0]} ({stall[2]:.2f} s CPU, "
                  f"{stall[3]:.2f} s of it the GUI thread's)")
        print("      progress bars seen: " + ", ".join(f"{name} {len(values)} values" for name, values
                                                       in run["bars"].items()))


if __name__ == "__main__":
    main()
