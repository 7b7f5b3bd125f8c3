"""Commands that draw nothing load neither the numerical model nor Qt, so they start as fast as numpy imports.

The timing itself is ``tests/perf/bench_cli_start.py``; here, what decides it: the modules
each command imports (numba alone is most of a model import).
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent

PROBE = """
import contextlib, io, json, sys
import springlab.__main__ as entry
with contextlib.redirect_stdout(io.StringIO()) as out:
    try:
        entry.main(sys.argv[1:])
    except SystemExit:
        pass
heavy = sorted({name.split(".")[0] for name in sys.modules} & {"numba", "numpy", "PySide6", "llvmlite", "pyqtgraph"})
print(json.dumps({"heavy": heavy, "model": "springlab.model" in sys.modules, "lines": out.getvalue().count(chr(10))}))
"""


@pytest.mark.parametrize("args", [["--list-presets"], ["--version"], ["--help"]])
def test_commands_that_draw_nothing_import_no_model_and_no_qt(args):
    env = dict(os.environ)
    env["PYTHONPATH"] = str(ROOT) + os.pathsep + env.get("PYTHONPATH", "")
    result = subprocess.run([sys.executable, "-c", PROBE, *args], env=env, capture_output=True, text=True,
                            timeout=60, check=True)
    report = json.loads(result.stdout.strip().splitlines()[-1])
    assert report["heavy"] == [] and not report["model"], report
    assert report["lines"] >= 1


def test_a_preset_builds_its_oscillator_once_when_asked():
    from springlab.app.state.presets import PRESETS, find_preset
    from springlab.model import Oscillator

    duffing = find_preset("duffing, hardening")
    assert duffing.oscillator == Oscillator(m=1.0, k=1.0, b=0.1, A=0.3, omega=1.4, spring="k*x + 0.5*x**3")
    assert duffing.oscillator is duffing.oscillator
    assert all(isinstance(p.oscillator, Oscillator) for p in PRESETS)
