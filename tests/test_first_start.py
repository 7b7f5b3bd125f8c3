"""A cold first start says in the window that the numerical kernels are being prepared, and only then.

Each start is a fresh process with its own numba cache folder: empty for the first
(the curves are drawn at once in plain Python while the kernels compile in the
background, and the note shows until they are ready), filled by then for the second
(no note).
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent

START = """
import json
from PySide6.QtWidgets import QApplication
app = QApplication([])
from springlab.app import MainWindow
window = MainWindow(paint_first=True)
window.show()
import time
from springlab.model import warm_start
drawn = []
window.first_drawn.connect(lambda: drawn.append(window.solution is not None))
deadline = time.monotonic() + 120
while not drawn and time.monotonic() < deadline:
    app.processEvents()
app.processEvents()
note = window.features["first_start"].note
splitter = window.splitter
over = note is not None and splitter.geometry().contains(note.geometry().center())
report = {"shown": note is not None and note.isVisible(), "text": note.text() if note is not None else "",
          "over_plots": over and note.parentWidget() is window.centralWidget(),
          "not_a_pane": note is None or splitter.indexOf(note) == -1}
report["drawn"] = drawn == [True]
report["shown_after_drawing"] = report["shown"]
while not warm_start.kernels_loaded() and time.monotonic() < deadline:
    app.processEvents()
for _ in range(20):
    app.processEvents()
    time.sleep(0.05)
report["gone_when_ready"] = warm_start.kernels_loaded() and window.features["first_start"].note is None
print(json.dumps(report))
"""


def start(cache: Path) -> dict:
    env = dict(os.environ, QT_QPA_PLATFORM="offscreen", NUMBA_CACHE_DIR=str(cache))
    env["PYTHONPATH"] = str(ROOT) + os.pathsep + env.get("PYTHONPATH", "")
    result = subprocess.run([sys.executable, "-c", START], env=env, capture_output=True, text=True, timeout=240)
    assert result.returncode == 0, result.stderr
    return json.loads(result.stdout.strip().splitlines()[-1])


def test_the_note_shows_on_a_cold_start_only(tmp_path):
    cold = start(tmp_path / "numba")
    assert cold["shown"] and cold["over_plots"] and cold["not_a_pane"], cold
    assert cold["text"].startswith("Preparing the numerical kernels (first start only")
    assert cold["drawn"] and cold["shown_after_drawing"] and cold["gone_when_ready"], cold
    warm = start(tmp_path / "numba")
    assert not warm["shown"] and warm["drawn"] and warm["gone_when_ready"], warm


def test_the_check_reads_the_cache_index(tmp_path):
    env = dict(os.environ, NUMBA_CACHE_DIR=str(tmp_path / "numba"))
    env["PYTHONPATH"] = str(ROOT) + os.pathsep + env.get("PYTHONPATH", "")
    probe = ("from springlab.app.shell.features.first_start import kernels_will_compile\n"
             "from springlab.model import Oscillator, simulate\n"
             "before = kernels_will_compile()\n"
             "simulate(Oscillator(), 1.0, 0.0, 1000.0, 0.01, 'rk4')\n"  # past the plain-Python first runs
             "print(before, kernels_will_compile())\n")
    first = subprocess.run([sys.executable, "-c", probe], env=env, capture_output=True, text=True, timeout=240)
    second = subprocess.run([sys.executable, "-c", probe], env=env, capture_output=True, text=True, timeout=240)
    assert first.stdout.split() == ["True", "False"], first.stderr
    assert second.stdout.split() == ["False", "False"], second.stderr
