"""A cold first start says in the window that the numerical kernels are being prepared, and only then.

Each start is a fresh process with its own numba cache folder: empty for the first (the
note shows over the plots while ``springlab --prepare`` compiles in a child process, and
goes when the first curves are drawn), filled by then for the second (no note).
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent

START = """
import json, time
from PySide6.QtWidgets import QApplication
app = QApplication([])
from springlab.app import MainWindow
from springlab.app.shell.features import first_start
window = MainWindow(paint_first=True)
window.show()
for _ in range(5):
    app.processEvents()
note = window.features["first_start"].note
splitter = window.splitter
over = note is not None and splitter.geometry().contains(note.geometry().center())
report = {"shown": note is not None and note.isVisible(), "text": note.text() if note is not None else "",
          "over_plots": over and note.parentWidget() is window.centralWidget(),
          "not_a_pane": note is None or splitter.indexOf(note) == -1, "drawn_before": window.solution is not None}
drawn = []
window.first_drawn.connect(lambda: drawn.append(window.solution is not None))
deadline = time.monotonic() + 600
while not drawn and time.monotonic() < deadline:
    app.processEvents()
    time.sleep(0.005)
for _ in range(5):
    app.processEvents()
report["drawn"] = drawn == [True]
report["gone_when_drawn"] = window.features["first_start"].note is None
loader = first_start.loader()
while not loader.is_finished and time.monotonic() < deadline:
    app.processEvents()
    time.sleep(0.02)
report["error"] = loader.error
print(json.dumps(report))
"""


def start(cache: Path) -> dict:
    env = dict(os.environ, QT_QPA_PLATFORM="offscreen", NUMBA_CACHE_DIR=str(cache))
    env["PYTHONPATH"] = str(ROOT) + os.pathsep + env.get("PYTHONPATH", "")
    result = subprocess.run([sys.executable, "-c", START], env=env, capture_output=True, text=True, timeout=900)
    assert result.returncode == 0, result.stderr
    return json.loads(result.stdout.strip().splitlines()[-1])


def test_the_note_shows_on_a_cold_start_only(tmp_path):
    cold = start(tmp_path / "numba")
    assert cold["shown"] and cold["over_plots"] and cold["not_a_pane"] and not cold["drawn_before"], cold
    assert cold["text"].startswith("Preparing the numerical kernels (first start only")
    assert cold["drawn"] and cold["gone_when_drawn"] and cold["error"] == "", cold
    warm = start(tmp_path / "numba")
    assert not warm["shown"] and warm["drawn"] and warm["error"] == "", warm


def test_the_check_reads_the_cache_index(tmp_path):
    env = dict(os.environ, NUMBA_CACHE_DIR=str(tmp_path / "numba"))
    env["PYTHONPATH"] = str(ROOT) + os.pathsep + env.get("PYTHONPATH", "")
    probe = ("from springlab.app.shell.features.first_start import kernels_will_compile\n"
             "from springlab.model import Oscillator, simulate, simulate_many\n"
             "before = kernels_will_compile()\n"
             "simulate(Oscillator(), 1.0, 0.0, 1.0, 0.01, 'rk4')\n"
             "simulate_many(Oscillator(), [1.0, 0.5], [0.0, 0.0], 1.0, 0.01, 'rk4')\n"
             "print(before, kernels_will_compile())\n")
    first = subprocess.run([sys.executable, "-c", probe], env=env, capture_output=True, text=True, timeout=600)
    second = subprocess.run([sys.executable, "-c", probe], env=env, capture_output=True, text=True, timeout=600)
    assert first.stdout.split() == ["True", "False"], first.stderr
    assert second.stdout.split() == ["False", "False"], second.stderr


def test_while_kernels_compile_elsewhere_a_product_waits_in_a_worker_with_moving_progress(qtbot):
    """The engine's gate: an inline product goes to the pool while ``inline_allowed`` says no, waits there in
    ``gate`` (its progress moving), and is computed once the gate opens."""
    import dataclasses
    import threading

    from PySide6.QtCore import QObject, Signal

    from springlab.app.compute.engine import Engine
    from springlab.app.compute.products import product
    from springlab.app.shell.features.first_start import KernelLoader

    @dataclasses.dataclass(frozen=True)
    class Doc:
        a: int = 1

    class State(QObject):
        edited = Signal(object)
        session, version = Doc(), 0

    @product(reads=("a",))
    def tripled(doc, view, progress):
        return 3 * doc.a

    engine = Engine(State(), [tripled])
    loader = KernelLoader.__new__(KernelLoader)  # its waiting only: no thread, no child
    loader._stages = [threading.Event()]
    engine.inline_allowed = lambda name, doc: loader.stage_ready(0)
    engine.gate = lambda name, doc, progress: loader.wait_for(0, progress)
    ready, progress = [], []
    engine.ready.connect(lambda name, result: ready.append(result.value))
    engine.progressed.connect(lambda name, fraction: progress.append(fraction))
    engine.want("tripled")
    assert ready == [] and engine.is_pending("tripled")  # not computed on the GUI thread
    qtbot.waitUntil(lambda: len(progress) >= 3, timeout=5000)
    assert ready == [] and progress == sorted(progress) and 0.0 < progress[-1] < 1.0
    loader._stages[0].set()
    qtbot.waitUntil(lambda: ready == [3], timeout=5000)
    engine.shutdown()


def test_each_product_waits_for_the_stage_that_caches_its_kernels():
    from types import SimpleNamespace

    from springlab.app.shell.features.first_start import stage_of
    from springlab.model import Oscillator
    from springlab.model.work import SLICE_STEPS
    from springlab.prepare import FIELD_AND_SEEDS, FIRST_CURVES, FORMULA_LAWS, STAGES

    run, long_run = SimpleNamespace(steps=5000), SimpleNamespace(steps=SLICE_STEPS + 1)
    lesson = SimpleNamespace(oscillator=Oscillator(b=0.1, A=0.5, omega=1.2), seeds=(), run=run)
    seeded = SimpleNamespace(oscillator=lesson.oscillator, seeds=("a seed",), run=run)
    long = SimpleNamespace(oscillator=lesson.oscillator, seeds=(), run=long_run)
    duffing = SimpleNamespace(oscillator=Oscillator(spring="k*x + x**3"), seeds=(), run=run)
    assert [name for name, _stage in STAGES] == [FIRST_CURVES, FIELD_AND_SEEDS, FORMULA_LAWS, "sweeps and chaos"]
    assert stage_of("frame", lesson) == 0  # the first curves: the main run only
    assert stage_of("field", lesson) == stage_of("equilibria", lesson) == 1
    assert stage_of("frame", seeded) == stage_of("frame", long) == 1  # the batch loop
    assert stage_of("frame", duffing) == stage_of("equilibria", duffing) == 2
    assert stage_of("resonance", lesson) == stage_of("basins", duffing) == 3


def test_stop_waits_for_the_stage_being_loaded_then_loads_and_signals_nothing_more(monkeypatch, qtbot):
    """What the command does before it exits: a process never exits inside the loading of a kernel."""
    import threading
    import time

    from springlab import prepare
    from springlab.app.shell.features import first_start

    started, loaded = threading.Event(), []

    def slow() -> None:
        started.set()
        time.sleep(0.3)
        loaded.append("first")

    monkeypatch.setattr(prepare, "STAGES", (("first", slow), ("second", lambda: loaded.append("second"))))
    monkeypatch.setattr(first_start, "kernels_will_compile", lambda: False)
    kernels = first_start.KernelLoader()
    signals = []
    kernels.finished.connect(lambda: signals.append("finished"))
    assert started.wait(10)
    kernels.stop()
    assert loaded == ["first"]  # the stage being loaded ended before stop returned
    kernels._thread.join(10)
    assert loaded == ["first"] and kernels.is_finished and kernels.stage_ready(1)  # a waiting worker goes on
    qtbot.wait(50)
    assert signals == []
