"""Building a window, or importing SpringLab, leaves the process as it found it.

A notebook or another program that builds ``MainWindow()`` keeps its own
pyqtgraph and PySide6 classes, pyqtgraph's options, its garbage collector
and its malloc settings; one that imports ``springlab.model`` keeps numba's
classes. Each check runs in a fresh interpreter, so nothing an earlier test
(or the test session's own collector) did is seen.
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
import textwrap
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

#: Builds the snapshot of every class defined in the loaded modules of some packages.
SNAPSHOT = textwrap.dedent('''
    import sys

    def classes_of(prefixes):
        """{qualified class name: {attribute: id of its value}} for every class the modules of ``prefixes`` hold."""
        found = {}
        for name, module in list(sys.modules.items()):
            if module is None or not name.startswith(prefixes):
                continue
            for value in list(vars(module).values()):
                if isinstance(value, type) and str(getattr(value, "__module__", "")).startswith(prefixes):
                    key = f"{value.__module__}.{value.__qualname__}"
                    found.setdefault(key, (value, {attr: id(item) for attr, item in vars(value).items()}))
        return found

    def changed(before, after):
        """What differs: attributes replaced or removed, and Python-made attributes added."""
        import types
        problems = []
        for key, (cls, attributes) in before.items():
            now = after.get(key, (cls, {}))[1]
            for attr, ident in attributes.items():
                if now.get(attr) != ident:
                    problems.append(f"{key}.{attr} replaced" if attr in now else f"{key}.{attr} removed")
            for attr in now.keys() - attributes.keys():
                value = vars(cls)[attr]
                # Qt's bindings fill their type dictionaries lazily (enums, signals) with their own objects;
                # an attribute a program adds is a Python function, class, property or plain value.
                if isinstance(value, (types.FunctionType, types.MethodType, property, staticmethod, classmethod,
                                      type, int, float, str, dict, list, tuple)) and not attr.startswith("__"):
                    problems.append(f"{key}.{attr} added")
        return sorted(problems)
''')

WINDOW = SNAPSHOT + textwrap.dedent('''
    import ctypes, gc, importlib, json, os, pkgutil, time

    looked_up = []
    sys.addaudithook(lambda event, args: looked_up.append(str(args[1])) if event == "ctypes.dlsym" else None)

    import pyqtgraph as pg
    for info in pkgutil.walk_packages(pg.__path__, "pyqtgraph."):
        if any(part in info.name for part in ("opengl", "examples", "jupyter", "canvas", "flowchart", "multiprocess",
                                               "console", "reload", "exporters.HDF5", "exporters.Matplotlib")):
            continue
        try:
            importlib.import_module(info.name)
        except Exception:  # a module needing an optional dependency: its classes cannot be patched either
            pass
    from PySide6 import QtCore, QtGui, QtSvg, QtWidgets  # noqa: F401  the Qt modules the app uses

    prefixes = ("pyqtgraph", "PySide6")
    before = classes_of(prefixes)
    options = dict(pg.CONFIG_OPTIONS)
    collector = (gc.isenabled(), gc.get_threshold(), [id(c) for c in gc.callbacks], gc.get_freeze_count())
    malloc_env = {k: v for k, v in os.environ.items() if k.startswith("MALLOC_")}

    app = QtWidgets.QApplication.instance() or QtWidgets.QApplication([])
    import springlab  # noqa: F401
    import springlab.app
    window = springlab.app.MainWindow()
    window.show()
    for dock in window.docks.values():  # every panel built
        dock.show()
    window.state.update(b=0.4)
    end = time.perf_counter() + 5.0  # past every idle timer the window may start
    while time.perf_counter() < end:
        app.processEvents()
        time.sleep(0.01)
    window.close()
    app.processEvents()

    print(json.dumps({
        "classes": changed(before, classes_of(prefixes)),
        "options": {k: [repr(v), repr(pg.CONFIG_OPTIONS.get(k))] for k, v in options.items()
                    if pg.CONFIG_OPTIONS.get(k) != v},
        "collector": [list(map(str, collector)),
                      list(map(str, (gc.isenabled(), gc.get_threshold(), [id(c) for c in gc.callbacks],
                                     gc.get_freeze_count())))],
        "malloc": sorted(name for name in looked_up if name.startswith(("mallopt", "malloc_trim", "mallinfo"))),
        "malloc_env": [malloc_env, {k: v for k, v in os.environ.items() if k.startswith("MALLOC_")}],
        "checked": len(before),
    }))
''')

MODEL = SNAPSHOT + textwrap.dedent('''
    import json
    import numba  # noqa: F401
    import numba.core.dispatcher  # noqa: F401

    before = classes_of(("numba",))
    import springlab.model  # noqa: F401
    print(json.dumps({"classes": changed(before, classes_of(("numba",))), "checked": len(before)}))
''')


def _run(script: str, env: dict[str, str], cwd: Path = ROOT) -> dict:
    done = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, env=env, cwd=cwd,
                          timeout=300)
    assert done.returncode == 0, done.stderr[-3000:]
    return json.loads(done.stdout.strip().splitlines()[-1])


def _env(**extra: str) -> dict[str, str]:
    env = {k: v for k, v in os.environ.items() if not k.startswith(("MALLOC_", "NUMBA_CACHE_DIR"))}
    env.update({"QT_QPA_PLATFORM": "offscreen", "PYTHONPATH": str(ROOT), **extra})
    return env


def test_building_a_window_changes_no_class_option_collector_or_allocator():
    seen = _run(WINDOW, _env())
    assert seen["checked"] > 500  # pyqtgraph's and Qt's classes were looked at
    collector_before, collector_after = seen["collector"]  # enabled, thresholds, callbacks, frozen objects
    env_before, env_after = seen["malloc_env"]
    assert {"classes": seen["classes"], "pyqtgraph options": seen["options"],
            "collector": collector_after, "malloc calls": seen["malloc"], "MALLOC_ variables": env_after} == {
        "classes": [], "pyqtgraph options": {},  # the window's items choose their drawing for themselves
        "collector": collector_before, "malloc calls": [], "MALLOC_ variables": env_before}


def test_importing_the_model_changes_no_class_of_numba():
    assert _run(MODEL, _env())["classes"] == []


def test_importing_the_model_changes_no_class_of_numba_where_no_cache_folder_is_writable(tmp_path):
    """Where neither the package's folders, the user's cache nor the temporary folder take numba's cache files."""
    package = tmp_path / "src"
    shutil.copytree(ROOT / "springlab", package / "springlab", ignore=shutil.ignore_patterns("__pycache__", "*.nbi",
                                                                                               "*.nbc"))
    for folder in [path for path in (package / "springlab").rglob("*") if path.is_dir()] + [package / "springlab"]:
        (folder / "__pycache__").write_text("a file where a folder would go: nothing can be written here")
    temporary = tmp_path / "tmp"
    temporary.mkdir()
    uid = os.getuid() if hasattr(os, "getuid") else os.environ.get("USERNAME", "user")
    (temporary / f"springlab-numba-{uid}").write_text("not a folder")
    blocked = tmp_path / "not-a-folder"
    blocked.write_text("")
    env = _env(PYTHONPATH=str(package), TMPDIR=str(temporary), XDG_CACHE_HOME=str(blocked / "cache"),
               HOME=str(blocked), PYTHONDONTWRITEBYTECODE="1")
    assert _run(MODEL, env, cwd=tmp_path)["classes"] == []
