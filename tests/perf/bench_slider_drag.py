"""Benchmark: a slider dragged for a few seconds, under each garbage-collection policy, in fresh processes.

Run:  python tests/perf/bench_slider_drag.py [--runs N] [--steps N]

Each run is a fresh interpreter that builds ``MainWindow()`` with every
side panel shown once (so the heap holds what a lesson's window holds),
waits for the compiled kernels, and then drags the b slider: ``STEPS``
values, one every 16 ms as a mouse sends them, each one's wall and CPU time
(``time.process_time``) from the value to the repainted plots. Also the
longest the event loop went without turning during the drag (a 5-ms
timer's largest gap) and the time spent in cyclic collections
(``gc.callbacks``, installed by this benchmark only). Policies:

* ``cpython``: CPython's own automatic collection, nothing set.
* ``gui-timer``: automatic collection off, CPython's generational rule run
  from a 250-ms GUI-thread timer (``process_policy.gui_thread_gc``).

Prints the median over the runs of each figure, the policies side by side.
Not collected by pytest (the name does not start with ``test_``).
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
POLICIES = ("cpython", "gui-timer")


def _child(policy: str, steps: int) -> dict:
    sys.path.insert(0, str(ROOT))
    os.environ.setdefault("QT_QPA_PLATFORM", "offscreen")
    import gc
    import time

    from PySide6.QtCore import QTimer
    from PySide6.QtWidgets import QApplication, QSlider

    from springlab.pg_setup import configure_pyqtgraph

    configure_pyqtgraph()
    app = QApplication.instance() or QApplication([])
    from springlab.app import MainWindow

    window = MainWindow()
    window.resize(1400, 900)
    window.show()
    app.processEvents()
    began = time.perf_counter()  # the first curves load the kernels (compiled once, then from their cache)
    while (window.engine.busy or time.perf_counter() - began < 1.0) and time.perf_counter() - began < 300:
        app.processEvents()
        time.sleep(0.005)
    if policy == "gui-timer":
        from springlab.process_policy.gui_thread_gc import collect_in_gui_thread

        collect_in_gui_thread()
    for dock in window.docks.values():  # every panel built and computed once, as in a lesson
        dock.show()
        for _ in range(20):
            app.processEvents()
            time.sleep(0.01)
    end = time.perf_counter() + 3.0
    while time.perf_counter() < end:
        app.processEvents()
        time.sleep(0.005)

    collecting: dict[str, float] = {"s": 0.0, "n": 0, "start": 0.0, "longest": 0.0}

    def watch(phase: str, _info: dict) -> None:
        if phase == "start":
            collecting["start"] = time.perf_counter()
        else:
            spent = time.perf_counter() - collecting["start"]
            collecting["s"] += spent
            collecting["n"] += 1
            collecting["longest"] = max(collecting["longest"], spent)

    gaps = {"last": time.perf_counter(), "largest": 0.0}

    def tick() -> None:
        now = time.perf_counter()
        gaps["largest"] = max(gaps["largest"], now - gaps["last"])
        gaps["last"] = now

    timer = QTimer()
    timer.setInterval(5)
    timer.timeout.connect(tick)
    slider = window.findChild(QSlider, "slider_b")
    low, high = slider.minimum(), slider.maximum()
    gc.callbacks.append(watch)
    walls, cpus = [], []
    drag_wall, drag_cpu = time.perf_counter(), time.process_time()
    gaps["last"] = time.perf_counter()
    timer.start()
    for i in range(steps):
        due = drag_wall + i * 0.016
        while time.perf_counter() < due:
            app.processEvents()
            time.sleep(0.001)
        wall, cpu = time.perf_counter(), time.process_time()
        slider.setValue(low + (high - low) * (i % 200) // 400 + (i % 3))
        app.processEvents()
        walls.append(time.perf_counter() - wall)
        cpus.append(time.process_time() - cpu)
    timer.stop()
    gc.callbacks.remove(watch)
    total_wall, total_cpu = time.perf_counter() - drag_wall, time.process_time() - drag_cpu
    start = time.perf_counter()
    gc.collect(2)
    full_ms = (time.perf_counter() - start) * 1e3
    start = time.perf_counter()
    oldest = len(gc.get_objects(generation=2))
    count_ms = (time.perf_counter() - start) * 1e3
    walls.sort()
    return {"median_ms": statistics.median(walls) * 1e3, "median_cpu_ms": statistics.median(cpus) * 1e3,
            "p99_ms": walls[int(0.99 * (len(walls) - 1))] * 1e3, "max_ms": walls[-1] * 1e3,
            "loop_held_ms": gaps["largest"] * 1e3, "gc_ms": collecting["s"] * 1e3, "gc_count": collecting["n"],
            "gc_longest_ms": collecting["longest"] * 1e3, "drag_wall_s": total_wall, "drag_cpu_s": total_cpu,
            "objects": oldest, "full_ms": full_ms, "count_ms": count_ms}


ROWS = (("median_ms", "a step, median [ms]"), ("median_cpu_ms", "  its CPU, median [ms]"),
        ("p99_ms", "a step, 99th percentile [ms]"), ("max_ms", "the slowest step [ms]"),
        ("loop_held_ms", "event loop held at most [ms]"), ("gc_ms", "in collections, total [ms]"),
        ("gc_count", "collections"), ("gc_longest_ms", "the longest collection [ms]"),
        ("drag_wall_s", "the drag, wall [s]"), ("drag_cpu_s", "the drag, CPU [s]"),
        ("objects", "objects in the oldest generation"), ("full_ms", "one full collection [ms]"),
        ("count_ms", "counting the oldest generation [ms]"))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=3, help="fresh processes per policy (default 3)")
    parser.add_argument("--steps", type=int, default=400, help="slider values per drag (default 400)")
    parser.add_argument("--policies", default=",".join(POLICIES), help="comma-separated, of " + ", ".join(POLICIES))
    parser.add_argument("--child", help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.child:
        print(json.dumps(_child(args.child, args.steps)))
        return
    policies = args.policies.split(",")
    results: dict[str, list[dict]] = {policy: [] for policy in policies}
    for _ in range(args.runs):
        for policy in policies:  # interleaved, so a busy spell of the machine hits both
            out = subprocess.run([sys.executable, __file__, "--child", policy, "--steps", str(args.steps)],
                                 capture_output=True, text=True, check=True)
            results[policy].append(json.loads(out.stdout.strip().splitlines()[-1]))
    print(f"b slider dragged, {args.steps} values 16 ms apart, MainWindow() with every panel shown; "
          f"median of {args.runs} fresh processes; {os.cpu_count()} CPUs")
    print(f"{'':34}" + "".join(f"{policy:>12}" for policy in policies))
    for key, label in ROWS:
        print(f"{label:34}" + "".join(f"{statistics.median(r[key] for r in results[p]):>12.2f}" for p in policies))


if __name__ == "__main__":
    main()
