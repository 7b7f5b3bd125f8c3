"""The app's window paints before its first simulation, then draws the model's curves on the next turn."""

from __future__ import annotations

import json
import os
import subprocess
import sys
import textwrap
from pathlib import Path

import numpy as np
import pytest

from springlab.app import MainWindow
from springlab.app.compute.figures import describe
from springlab.app.drawing.polyline import _greedy, thin_indices
from springlab.model import simulate
from springlab.pg_setup import configure_pyqtgraph

configure_pyqtgraph()

ROOT = Path(__file__).resolve().parent.parent


def model_of(win):
    osc, run = win.state.oscillator, win.state.run
    return simulate(osc, run.x0, run.v0, run.t_end, run.dt, run.scheme)


def assert_shows(win, expected) -> None:
    np.testing.assert_array_equal(win.solution.x, expected.x)
    np.testing.assert_array_equal(win.time_plot.curve.samples[1], expected.x)
    np.testing.assert_array_equal(win.phase_plot.trajectory.samples[1], expected.v)


def test_the_window_paints_first_and_draws_the_curves_on_the_next_turn(qtbot):
    win = MainWindow(paint_first=True)
    qtbot.addWidget(win)
    assert win.solution is None and win.engine.held and win.engine.computed["frame"] == 0
    assert len(win.time_plot.curve.samples[0]) == 0
    assert win.readout.labels["omega0"].text() == describe(win.state.oscillator)["omega0"]  # needs no simulation
    with qtbot.waitSignal(win.first_drawn, timeout=300_000):  # after the kernels load (or compile, cold)
        win.show()
    assert win.solution is not None and not win.engine.held and win.engine.computed["frame"] == 1
    assert_shows(win, model_of(win))


def test_changes_before_the_first_paint_are_drawn_once_in_their_newest_state(qtbot):
    win = MainWindow(paint_first=True)
    qtbot.addWidget(win)
    win.state.set_value("b", 0.5)
    win.state.set_value("k", 2.0)
    assert win.solution is None and win.engine.computed["frame"] == 0
    win.show()
    qtbot.waitUntil(lambda: win.solution is not None, timeout=300_000)
    qtbot.wait(20)
    assert win.engine.computed["frame"] == 1
    assert (win.state.oscillator.b, win.state.oscillator.k) == (0.5, 2.0)
    assert_shows(win, model_of(win))


def test_flush_redraw_draws_a_held_window_that_never_painted(qtbot):
    win = MainWindow(paint_first=True)
    qtbot.addWidget(win)
    win.flush_redraw()
    assert win.solution is not None and not win.engine.held
    assert_shows(win, model_of(win))


@pytest.mark.parametrize("n", [0, 1, 2])
def test_short_curves_keep_every_sample(n):
    x = np.linspace(0.0, 1.0, n)
    expected = _greedy(x, x, 100.0, 100.0, 1.5)
    np.testing.assert_array_equal(thin_indices(x, x, (0.01, 0.01)), expected)
    np.testing.assert_array_equal(expected, np.arange(n))


FIRST_PAINT = textwrap.dedent("""
    import json, os, sys, threading, time
    os.environ["QT_QPA_PLATFORM"] = "offscreen"
    from PySide6.QtWidgets import QApplication
    app = QApplication([])
    from springlab.app import MainWindow
    from springlab.app.shell.features import first_start
    from springlab.model import trajectory_kernel
    window = MainWindow(paint_first=True)
    threads = [t.name for t in threading.enumerate()]
    at_first_draw = []
    window.first_drawn.connect(lambda: at_first_draw.append(first_start.loader().is_ready))
    window.show()
    deadline = time.monotonic() + 300
    while not at_first_draw and time.monotonic() < deadline:
        app.processEvents()
        time.sleep(0.005)
    print(json.dumps({"loader": "springlab-kernels" in threads, "ready_at_first_draw": at_first_draw,
                      "compiled": bool(trajectory_kernel.integrate_one.signatures),
                      "drawn": window.solution is not None}))
    first_start.stop_loading()  # as the command does before it exits: never inside the loading of a kernel
""")


def test_the_first_draw_waits_for_the_kernels_loaded_off_the_gui_thread():
    """The window is built while a background thread loads the compiled kernels; the first curves are drawn
    once they are loaded, so the GUI thread never loads or compiles them itself."""
    env = {**os.environ, "PYTHONPATH": str(ROOT) + os.pathsep + os.environ.get("PYTHONPATH", "")}
    result = subprocess.run([sys.executable, "-c", FIRST_PAINT], cwd=ROOT, env=env, capture_output=True, text=True,
                            timeout=600, check=True)
    report = json.loads(result.stdout.strip().splitlines()[-1])
    assert report == {"loader": True, "ready_at_first_draw": [True], "compiled": True, "drawn": True}, report


IMPORT_ORDER = textwrap.dedent("""
    import os, sys
    os.environ["QT_QPA_PLATFORM"] = "offscreen"
    order = []

    class Recorder:
        def find_spec(self, name, path=None, target=None):
            if name in ("numba", "numpy", "PySide6") and name not in order:
                order.append(name)
            return None

    sys.meta_path.insert(0, Recorder())
    from springlab.cli import _application
    _application()
    print(" ".join(order))
""")


def test_the_app_imports_numpy_and_numba_before_qt():
    """PySide6 reads the source of each module imported after it; numpy's and numba's need not be."""
    env = {**os.environ, "PYTHONPATH": str(ROOT) + os.pathsep + os.environ.get("PYTHONPATH", "")}
    result = subprocess.run([sys.executable, "-c", IMPORT_ORDER], cwd=ROOT, env=env, capture_output=True, text=True,
                            timeout=300, check=True)
    order = result.stdout.split()
    assert order.index("numpy") < order.index("PySide6") and order.index("numba") < order.index("PySide6"), order
