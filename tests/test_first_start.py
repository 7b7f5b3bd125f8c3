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
