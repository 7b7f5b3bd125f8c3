"""Benchmark: where one step of the b slider spends its time, from the widget to the repainted plots.

Run:  python tests/perf/bench_slider_path.py [--steps N]   (offscreen; prints medians, wall and CPU)

Each step moves ``slider_b`` one position further (a value not simulated
before, so the main run is computed afresh) and stamps, in order:

* widget → state: ``QSlider.setValue`` until the state's ``changed`` has
  reached the editors (the parameter panel, the value validated into a new
  ``Session``);
* state → engine: until the engine's ``edited`` handler starts (a probe
  connected first);
* engine → product: the ``frame`` product's own compute time (the main run
  and the readout's figures), and the phase-plane layers recomputed in the
  same flush (field, nullclines, equilibria);
* product → view: the window drawing the frame (``last_redraw_ms`` less the
  frame's compute), to ``redrawn``;
* repaint: from ``setValue``'s return until both plots have painted.
"""

from __future__ import annotations

import argparse
import os
import statistics
import sys
import time
from pathlib import Path

os.environ.setdefault("QT_QPA_PLATFORM", "offscreen")

from PySide6.QtWidgets import QApplication, QSlider

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(Path(__file__).resolve().parent))
from bench_gui import PaintCounter  # noqa: E402  (after the paths above)

LAYERS = ("field", "nullclines", "equilibria")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=200)
    args = parser.parse_args()
    app = QApplication.instance() or QApplication([])
    from springlab.app import MainWindow
    from springlab.pg_setup import configure_pyqtgraph

    configure_pyqtgraph()
    window = MainWindow()
    window.show()
    deadline = time.perf_counter() + 60
    while (window.solution is None or window.engine.held or window.engine.busy) and time.perf_counter() < deadline:
        app.processEvents()
        time.sleep(0.001)
    app.processEvents()
    slider = window.findChild(QSlider, "slider_b")
    engine, state = window.engine, window.state
    stamps: dict[str, float] = {}
    state.changed.connect(lambda: stamps.setdefault("changed", time.perf_counter()))
    state.edited.connect(lambda _fields: stamps.setdefault("edited", time.perf_counter()), priority=100)
    window.redrawn.connect(lambda: stamps.setdefault("redrawn", time.perf_counter()))
    paints = PaintCounter([window.time_plot, window.phase_plot])
    rows: dict[str, list[float]] = {key: [] for key in ("widget_state", "state_engine", "frame", "layers",
                                                         "engine_rest", "view", "repaint", "total", "cpu_total")}
    start_position = slider.value()
    # Every step a value not simulated before (the main run's cache would answer a value seen again).
    span = slider.maximum() - start_position
    positions = [start_position + 1 + (i % span) if span > 0 else slider.minimum() + i for i in range(args.steps)]
    for i in range(args.steps):
        stamps.clear()
        computed = {name: engine.computed[name] for name in LAYERS}
        before_paints = paints.count
        cpu = time.process_time()
        t0 = time.perf_counter()
        slider.setValue(positions[i])
        returned = time.perf_counter()
        while paints.count - before_paints < 2 and time.perf_counter() - t0 < 5:
            app.processEvents()
        painted = time.perf_counter()
        if {"changed", "edited", "redrawn"} - stamps.keys():
            raise RuntimeError(f"step {i}: the change did not go the whole way ({sorted(stamps)})")
        frame_s = engine.result("frame").seconds
        layers_s = sum(engine.result(name).seconds for name in LAYERS if engine.computed[name] > computed[name])
        view_s = window.last_redraw_ms / 1e3 - frame_s
        rows["widget_state"].append(stamps["changed"] - t0)
        rows["state_engine"].append(stamps["edited"] - stamps["changed"])
        rows["frame"].append(frame_s)
        rows["layers"].append(layers_s)
        rows["view"].append(view_s)
        rows["engine_rest"].append((returned - stamps["edited"]) - frame_s - layers_s - view_s)
        rows["repaint"].append(painted - returned)
        rows["total"].append(painted - t0)
        rows["cpu_total"].append(time.process_time() - cpu)
    window.close()
    labels = {
        "widget_state": "widget -> state (slider, panel, validation, changed)",
        "state_engine": "state -> engine (edited reaches the engine)",
        "frame": "engine -> product: frame (main run, figures)",
        "layers": "  product: field, nullclines, equilibria",
        "engine_rest": "  engine bookkeeping and other listeners",
        "view": "product -> view: plots, seed table, readout",
        "repaint": "repaint of both plots (event loop)",
        "total": "slider step -> painted, wall",
        "cpu_total": "slider step -> painted, CPU (process_time)",
    }
    print(f"one step of slider_b, {window.solution.t.size - 1} steps per run, median of {args.steps}; "
          f"{os.cpu_count()} CPUs")
    print(f"{'stage':<56}{'median ms':>10}")
    for key, label in labels.items():
        print(f"{label:<56}{statistics.median(rows[key]) * 1e3:>10.3f}")


if __name__ == "__main__":
    main()
