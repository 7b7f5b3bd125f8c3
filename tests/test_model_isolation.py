"""The model is a numerical library: importing it loads no Qt at all."""

import os
import subprocess
import sys
from pathlib import Path

import springlab

FORBIDDEN = ("PySide6", "pyqtgraph", "PyQt", "shiboken6")

PROBE = f"""
import sys
import springlab.model
from springlab.model import Oscillator, simulate
simulate(Oscillator(), 1.0, 0.0, 1.0, 0.1)
print(springlab.model.__file__)
print("loaded:" + ",".join(sorted(m for m in sys.modules if m.startswith({FORBIDDEN!r}))))
"""


def test_importing_the_model_loads_no_qt():
    # Import the same springlab as this test run, in a fresh interpreter.
    source_root = str(Path(springlab.__file__).resolve().parent.parent)
    env = {**os.environ, "PYTHONPATH": os.pathsep.join([source_root, os.environ.get("PYTHONPATH", "")])}
    result = subprocess.run([sys.executable, "-c", PROBE], capture_output=True, text=True, env=env, timeout=120,
                            check=False)
    assert result.returncode == 0, result.stderr
    model_file, loaded = result.stdout.splitlines()[-2:]
    assert loaded.startswith("loaded:")
    loaded = loaded.removeprefix("loaded:")
    assert Path(model_file).resolve().is_relative_to(source_root)
    assert loaded == "", f"springlab.model pulled in Qt modules: {loaded}"
