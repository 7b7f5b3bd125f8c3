"""Benchmark: saddle manifolds of a pendulum in a wide view, every saddle traced beside the budgeted layer.

Run:  python tests/perf/bench_manifolds.py   (offscreen; prints medians)

The case: spring k*sin(x), b = 0, the view x in ±50 (16-18
saddles), T/dt at the interactive cap of 200,000 steps. Each figure is a pan
to a slightly different range followed by a full repaint of the window.

* old (the baseline, no budget): every saddle
  in view, four branches of T/dt rk4 steps each, drawn unthinned with a 2-px
  dash-dot pen. Run with a shorter T (``OLD_STEPS``) since the full one takes
  minutes; the figure printed is for that T.
* layer: ``ManifoldLayer``: the saddles nearest the centre within
  ``MANIFOLD_SAMPLE_BUDGET`` samples, thinned, one-pixel passes.
"""

from __future__ import annotations

import os
import statistics
import sys
import time

os.environ.setdefault("QT_QPA_PLATFORM", "offscreen")
sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", ".."))

import numpy as np
import pyqtgraph as pg
from PySide6.QtCore import Qt
from PySide6.QtWidgets import QApplication

REPEATS = 7
OLD_STEPS = 5_000


def _pans(app: QApplication, window, repeats: int) -> list[float]:
    view = window.phase_plot.getPlotItem().getViewBox()
    times = []
    for i in range(repeats):
        began = time.perf_counter()
        view.setRange(xRange=(-50.0 - 0.1 * i, 50.0 + 0.1 * i), yRange=(-4.0, 4.0), padding=0)
        app.processEvents()
        window.repaint()
        times.append(1e3 * (time.perf_counter() - began))
    return times


def _settle(app: QApplication, seconds: float = 1.5) -> None:
    end = time.perf_counter() + seconds
    while time.perf_counter() < end:
        app.processEvents()
        time.sleep(0.01)


def main() -> None:
    app = QApplication.instance() or QApplication([])
    from springlab.app import MainWindow
    from springlab.app.state.simulation import MAX_INTERACTIVE_STEPS
    from springlab.model import saddle_manifolds
    from springlab.pg_setup import configure_pyqtgraph

    configure_pyqtgraph()
    window = MainWindow()
    window.resize(1400, 860)
    window.show()
    dt = window.state.run.dt
    window.state.update(spring="k*sin(x)", k=1.0, b=0.0, t_end=dt * MAX_INTERACTIVE_STEPS)
    _settle(app)
    window.phase_controls.manifold_box.setChecked(True)
    _settle(app, 0.5)
    layer_times = _pans(app, window, REPEATS)
    saddles = [eq for eq in window.phase_plot.equilibria if eq.kind == "saddle"]
    traced = len(window.phase_plot.manifolds.saddles)

    # The old path, on the same plot: every saddle, full branches, a dashed 2-px pen, no thinning.
    window.phase_controls.manifold_box.setChecked(False)
    plot = window.phase_plot
    old = pg.PlotCurveItem(connect="finite", pen=pg.mkPen(plot.theme.foreground, width=2,
                                                         style=Qt.PenStyle.DashDotLine))
    plot.addItem(old)

    def draw_old(*_args) -> None:
        xs, ys = [], []
        for eq in [eq for eq in plot.equilibria if eq.kind == "saddle"]:
            branches = saddle_manifolds(plot._oscillator, eq, t_end=dt * OLD_STEPS, dt=dt, box=plot.escape_box())
            for solution in branches["stable"] + branches["unstable"]:
                xs.extend((solution.x, [np.nan]))
                ys.extend((solution.v, [np.nan]))
        old.setData(np.concatenate(xs), np.concatenate(ys), connect="finite")

    plot.getPlotItem().getViewBox().sigRangeChanged.connect(draw_old)
    old_times = _pans(app, window, 3)
    window.close()

    print(f"pendulum k*sin(x), view x in ±50: {len(saddles)} saddles in view, T/dt = {MAX_INTERACTIVE_STEPS:,} "
          f"steps; window 1400x860; pan + repaint")
    print(f"{'case':<62}{'median ms':>10}{'worst ms':>10}")
    print(f"{f'old: all {len(saddles)} saddles, T/dt = {OLD_STEPS:,} (not 200,000), dashed 2 px':<62}"
          f"{statistics.median(old_times):>10.1f}{max(old_times):>10.1f}")
    print(f"{f'layer: {traced} nearest saddles within the sample budget':<62}"
          f"{statistics.median(layer_times):>10.1f}{max(layer_times):>10.1f}")
    print("target: every redraw <= 250 ms")


if __name__ == "__main__":
    main()
