"""Benchmark: the GUI thread's longest stall per state change with every panel open.

Run:  python tests/perf/bench_panels.py [--changes N]   (offscreen; prints medians and worst)

The window shows every dock at once (the tabbed ones moved side by side, so
each panel is on screen and works), runs at the step cap (200,000 steps)
or at T = 1400 s with the lesson's dt (the soak's "1e400" typed into T),
and changes b repeatedly. For each change it measures

* call: the time of ``state.set_value`` itself (the redraw and every slot it runs);
* stall: the longest the GUI thread was busy in one stretch from the change
  until every panel shows the new case (results drawn, paints included),
  as the largest gap between ticks of a 2 ms timer, plus the call.

"stall" is what a student feels: no input is handled during it. The
promise is that it stays well under 250 ms. Not collected by pytest.

At T = 1400 s most of the stall is painting, mostly the phase plane's
trajectory (the samples its thinning keeps, in three passes).
"""

from __future__ import annotations

import argparse
import os
import statistics
import sys
import time
from pathlib import Path

os.environ.setdefault("QT_QPA_PLATFORM", "offscreen")
ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))  # measure the checkout this file lives in
sys.path.insert(0, str(ROOT / "tests"))  # and share the GUI tests' helpers

from gui import show_every_dock  # noqa: E402
from PySide6.QtCore import Qt, QTimer  # noqa: E402
from PySide6.QtWidgets import QApplication  # noqa: E402

BUDGET_MS = 250.0
TICK_MS = 2
#: Longest wait for the panels to catch up after one change [s].
SETTLE_S = 30.0
#: Quiet time that counts as settled where a panel cannot say whether it is pending [s].
QUIET_S = 0.6


class StallProbe:
    """Largest gap between ticks of a fast timer: the GUI thread's longest busy stretch."""

    def __init__(self) -> None:
        self.timer = QTimer()
        self.timer.setTimerType(Qt.TimerType.PreciseTimer)
        self.timer.setInterval(TICK_MS)
        self.timer.timeout.connect(self._tick)
        self.last = time.perf_counter()
        self.worst = 0.0

    def _tick(self) -> None:
        now = time.perf_counter()
        self.worst = max(self.worst, now - self.last)
        self.last = now

    def reset(self) -> None:
        self.last = time.perf_counter()
        self.worst = 0.0

    def start(self) -> None:
        self.reset()
        self.timer.start()


def panels_pending(window) -> bool | None:
    """Whether any panel is still catching up; None where the panels cannot tell (older checkouts)."""
    demo = window.demo
    panels = (window, demo.energy, demo.comparison, window.panel("poincare"), window.panel("resonance"))
    states = []
    for panel in panels:
        if panel is window:
            if not hasattr(window, "engine"):
                return None
            states.append(window.engine.busy)
            continue
        if not hasattr(panel, "pending"):
            return None
        states.append(panel.pending)
    return any(states)


def settle(app: QApplication, window) -> None:
    began = time.perf_counter()
    quiet_from = time.perf_counter()
    while time.perf_counter() - began < SETTLE_S:
        app.processEvents()
        pending = panels_pending(window)
        if pending:
            quiet_from = time.perf_counter()
        elif time.perf_counter() - quiet_from > (QUIET_S if pending is None else 0.3):
            return  # the settling delays of the Poincaré and resonance panels are 200-250 ms
        time.sleep(0.0005)


def run_case(app: QApplication, window, probe: StallProbe, changes: int, **values) -> tuple[list, list]:
    window.state.update(**values)
    settle(app, window)
    calls, stalls = [], []
    for i in range(changes):
        b = 0.2 + 0.05 * (i % 2) + 1e-3 * i  # every change is real
        probe.reset()
        began = time.perf_counter()
        window.state.set_value("b", b)
        call = time.perf_counter() - began
        probe.reset()  # the call is counted on its own
        settle(app, window)
        calls.append(call * 1e3)
        stalls.append(max(call, probe.worst) * 1e3)
    return calls, stalls


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--changes", type=int, default=15, help="state changes per case (default 15)")
    args = parser.parse_args()
    app = QApplication.instance() or QApplication([])
    from springlab.pg_setup import configure_pyqtgraph

    configure_pyqtgraph()
    from springlab.app import MainWindow
    from springlab.app.state.presets import LESSON_DT

    window = MainWindow()
    window.show()
    app.processEvents()
    show_every_dock(window)
    window.resize(1900, 1100)
    settle(app, window)
    comparison = window.demo.comparison
    for box in comparison.checks.values():
        box.setChecked(True)
    probe = StallProbe()
    probe.start()
    cases = [
        ("linear, 200,000 steps, schemes at dt 0.001", "k*x", dict(t_end=20.0, dt=1e-4), 0.001),
        ("linear, T = 1400 s (185,681 steps), schemes 200k", "k*x", dict(t_end=1400.0, dt=LESSON_DT), 0.007),
        ("Duffing, 200,000 steps, schemes at dt 0.001", "k*x + 0.2*x**3", dict(t_end=20.0, dt=1e-4), 0.001),
        ("Duffing, T = 1400 s, schemes 200k", "k*x + 0.2*x**3", dict(t_end=1400.0, dt=LESSON_DT), 0.007),
    ]
    print(f"checkout {ROOT.name}: every dock open, all four schemes compared, {args.changes} changes of b per case")
    print(f"{'case':<52}{'call median':>12}{'call worst':>12}{'stall median':>14}{'stall worst':>13}")
    for label, spring, run, compare_dt in cases:
        comparison.set_dt(compare_dt)
        if window.state.oscillator.spring != spring:
            window.apply_laws(spring=spring)
            began = time.perf_counter()
            while window.state.oscillator.spring != spring and time.perf_counter() - began < 60:
                app.processEvents()  # the law compiles in the background first
                time.sleep(0.01)
        calls, stalls = run_case(app, window, probe, args.changes, A=0.5, omega=1.2, **run)
        worst = max(stalls)
        flag = "" if worst <= BUDGET_MS else "   over 250 ms"
        print(f"{label:<52}{statistics.median(calls):>12.0f}{max(calls):>12.0f}"
              f"{statistics.median(stalls):>14.0f}{worst:>13.0f}{flag}")
    window.close()


if __name__ == "__main__":
    main()
