"""Failure paths a classroom meets: no writable JIT cache, no display, a bug inside a slot.

* A read-only install on a machine whose cache folders are not writable:
  numba alone raises at import; the app's entry point (``springlab.__main__``)
  points numba at a private temporary folder and says why in one log line, or,
  with nothing writable at all, says what to set and exits.
  Tested in subprocesses on a copy of the package whose ``__pycache__``
  folders are regular files and whose cache variables point below a regular
  file — that fails for root too, who ignores permission bits.
* No display: ``python -m springlab`` prints one line about QT_QPA_PLATFORM
  and exits with 2 instead of Qt's abort.
* An exception inside a slot is logged, shown once per distinct error in a
  non-modal box, and the session goes on (``springlab.app.shell.error_guard``).
"""

from __future__ import annotations

import logging
import os
import shutil
import subprocess
import sys
import textwrap
import threading
from pathlib import Path

import numpy as np
import pytest
from PySide6.QtCore import Qt
from PySide6.QtWidgets import QApplication, QMessageBox

import springlab
import springlab.__main__ as springlab_main
from springlab.app.shell.error_guard import MAX_OPEN_BOXES, ErrorGuard, error_key
from springlab.model import simulate
from springlab.pg_setup import configure_pyqtgraph

configure_pyqtgraph()

PACKAGE = Path(springlab.__file__).resolve().parent
REPOSITORY = PACKAGE.parent


def run_python(code: str, cwd: Path, env: dict[str, str], *args: str,
               timeout: float = 180) -> subprocess.CompletedProcess:
    """Run ``code`` (or ``-m ...`` args) in a fresh interpreter with warnings as errors."""
    command = [sys.executable, "-W", "error", *(args or ("-c", textwrap.dedent(code)))]
    return subprocess.run(command, cwd=cwd, env=env, capture_output=True, text=True, timeout=timeout, check=False)


def clean_env(**changes: str | None) -> dict[str, str]:
    env = {k: v for k, v in os.environ.items() if not k.startswith(("NUMBA_", "PYTEST_", "SPRINGLAB_"))}
    env["PYTHONDONTWRITEBYTECODE"] = "1"
    for name, value in changes.items():
        if value is None:
            env.pop(name, None)
        else:
            env[name] = value
    return env


@pytest.fixture
def blocker(tmp_path) -> Path:
    """A regular file: any folder "inside" it cannot be created, whoever asks."""
    path = tmp_path / "a-regular-file"
    path.write_text("not a folder")
    return path


@pytest.fixture
def read_only_install(tmp_path) -> Path:
    """A copy of the package in which numba cannot write next to the modules."""
    site = tmp_path / "site"
    shutil.copytree(PACKAGE, site / "springlab", ignore=shutil.ignore_patterns("__pycache__", "*.nb?"))
    for folder in ("model", "app"):
        (site / "springlab" / folder / "__pycache__").write_text("a file where the cache folder would go")
    return site


def unwritable_caches(blocker: Path, tmp_path: Path) -> dict[str, str]:
    """Environment where NUMBA_CACHE_DIR, the XDG cache and the home folder all lie below a regular file."""
    return {"NUMBA_CACHE_DIR": str(blocker / "numba"), "XDG_CACHE_HOME": str(blocker / "cache"),
            "HOME": str(blocker / "home"), "TMPDIR": str(tmp_path / "tmp")}


SIMULATE = """
    import os, sys
    import springlab.__main__ as entry
    if not entry.use_writable_numba_cache():  # what the app's entry point does before numba is imported
        sys.exit(2)
    import springlab.model as model
    from springlab import jit_cache
    solution = model.simulate(model.Oscillator(m=1.0, k=1.0, b=0.3), 1.0, 0.0, 10.0, 0.0001, "rk4")
    print(solution.status, len(solution))
    print("cache", jit_cache.choose().kind, os.environ.get("NUMBA_CACHE_DIR"))
    print("qt loaded", any(name.startswith("PySide6") for name in sys.modules))
"""


# -- (a) a JIT cache that cannot be written ----------------------------------
def test_numba_alone_cannot_start_without_a_writable_cache(tmp_path, blocker):
    """Why the entry point chooses a cache: this numba raises at import when no cache location is writable."""
    module_dir = tmp_path / "plain"
    module_dir.mkdir()
    (module_dir / "__pycache__").write_text("a file")
    (module_dir / "kernel.py").write_text("from numba import njit\n\n@njit(cache=True)\ndef one():\n    return 1\n")
    result = run_python("import kernel\nprint(kernel.one())", module_dir,
                        clean_env(**unwritable_caches(blocker, tmp_path)), timeout=120)
    assert result.returncode != 0 and "cannot cache function" in result.stderr


def test_a_read_only_install_caches_in_a_private_temporary_folder(tmp_path, blocker, read_only_install):
    (tmp_path / "tmp").mkdir()
    env = clean_env(PYTHONPATH=str(read_only_install), **unwritable_caches(blocker, tmp_path))
    result = run_python(SIMULATE, read_only_install, env)
    assert result.returncode == 0, result.stderr
    lines = result.stdout.splitlines()
    assert lines[0] == "complete 100001"
    folder = tmp_path / "tmp" / f"springlab-numba-{os.getuid()}"
    assert lines[1] == f"cache NUMBA_CACHE_DIR {folder}"
    assert lines[2] == "qt loaded False"
    messages = result.stderr.strip().splitlines()
    assert len(messages) == 1, result.stderr  # one line, and it says why
    assert "no writable cache for compiled kernels" in messages[0] and "Not a directory" in messages[0]
    assert any(folder.rglob("*.nbi")), "the fallback folder holds numba's cache"
    assert folder.stat().st_mode & 0o077 == 0, "the fallback folder is private"
    again = run_python(SIMULATE, read_only_install, env)  # the next start loads what the first one cached
    assert again.returncode == 0 and again.stdout == result.stdout


def test_a_fallback_folder_another_user_could_write_is_not_used(tmp_path, blocker, read_only_install):
    (tmp_path / "tmp").mkdir()
    planted = tmp_path / "tmp" / f"springlab-numba-{os.getuid()}"
    planted.mkdir(mode=0o777)
    planted.chmod(0o777)
    env = clean_env(PYTHONPATH=str(read_only_install), **unwritable_caches(blocker, tmp_path))
    result = run_python(SIMULATE, read_only_install, env)
    assert result.returncode == 2 and result.stdout == "", result.stderr
    assert "writable by others" in result.stderr and "set NUMBA_CACHE_DIR" in result.stderr


def test_with_nothing_writable_the_app_says_so_and_what_to_do(tmp_path, blocker, read_only_install):
    env = clean_env(PYTHONPATH=str(read_only_install), **unwritable_caches(blocker, tmp_path))
    code = f"import tempfile\ntempfile.tempdir = {str(blocker / 'tmp')!r}\n" + textwrap.dedent(SIMULATE)
    result = run_python(code, read_only_install, env)
    assert result.returncode == 2 and result.stdout == "", result.stderr
    messages = result.stderr.strip().splitlines()
    assert len(messages) == 1, result.stderr
    assert "no folder can hold the compiled kernels" in messages[0] and "set NUMBA_CACHE_DIR" in messages[0]


def test_an_unusable_numba_cache_dir_is_named_and_the_default_used(tmp_path, read_only_install):
    """NUMBA_CACHE_DIR=/dev/null/x: numba would skip it silently; the entry point says so."""
    for folder in ("model", "app"):
        (read_only_install / "springlab" / folder / "__pycache__").unlink()
    env = clean_env(PYTHONPATH=str(read_only_install), NUMBA_CACHE_DIR="/dev/null/x")
    code = ("import springlab.__main__ as entry\nassert entry.use_writable_numba_cache()\n"
            "import springlab.model\nfrom springlab import jit_cache\nprint(jit_cache.choose().kind)")
    result = run_python(code, read_only_install, env)
    assert result.returncode == 0, result.stderr
    assert result.stdout.strip() == "in-tree"
    assert "NUMBA_CACHE_DIR /dev/null/x" in result.stderr and result.stderr.count("\n") == 1


def test_a_writable_default_is_used_quietly(tmp_path, read_only_install):
    for folder in ("model", "app"):
        (read_only_install / "springlab" / folder / "__pycache__").unlink()
    env = clean_env(PYTHONPATH=str(read_only_install))
    code = ("import springlab.__main__ as entry\nassert entry.use_writable_numba_cache()\n"
            "import springlab.model\nfrom springlab import jit_cache\nprint(jit_cache.describe())")
    result = run_python(code, read_only_install, env)
    assert result.returncode == 0, result.stderr
    assert result.stdout.startswith("in-tree: ") and result.stderr == ""


# -- (b) no display ------------------------------------------------------------
@pytest.mark.skipif(sys.platform != "linux", reason="the display check is for Linux (X11 or Wayland)")
@pytest.mark.parametrize("args", [(), ("--preset", "resonance")])
def test_no_display_prints_one_helpful_line_instead_of_aborting(tmp_path, args):
    env = clean_env(DISPLAY=None, WAYLAND_DISPLAY=None, QT_QPA_PLATFORM=None, PYTHONPATH=str(REPOSITORY),
                    HOME=str(tmp_path), XDG_CONFIG_HOME=str(tmp_path / "config"))
    result = run_python("", tmp_path, env, "-m", "springlab", *args, timeout=120)
    assert result.returncode == 2, (result.returncode, result.stderr)  # not -6 / 134: Qt's abort
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1, result.stderr
    assert "QT_QPA_PLATFORM" in lines[0] and "offscreen" in lines[0]
    assert result.stdout == ""


# -- (c) an exception inside a slot ------------------------------------------------
# ``window``: the shared shown window (conftest.py).

@pytest.fixture
def guard(window):
    """An ErrorGuard in place of pytest-qt's hook for one test (pytest-qt's comes back afterwards)."""
    error_guard = ErrorGuard(window).install()
    yield error_guard
    error_guard.uninstall()
    for box in visible_boxes():
        box.close()


def visible_boxes() -> list[QMessageBox]:
    return [w for w in QApplication.topLevelWidgets() if isinstance(w, QMessageBox) and w.isVisible()]


def settle(qtbot, window) -> None:
    qtbot.wait(10)
    qtbot.waitUntil(lambda: not window.engine.busy, timeout=3000)


def snapshot(window):
    return window.state.oscillator, window.state.run, window.seeds.seeds, window.seeds.history.count()


def test_an_error_in_a_slot_is_logged_shown_once_and_the_session_survives(qtbot, window, guard, caplog):
    def broken() -> None:
        raise RuntimeError("the broken feature broke")

    action = window.make_action("Broken", broken, name="action_broken")
    window.seeds.add(0.5, 0.5)
    settle(qtbot, window)
    before = snapshot(window)
    with caplog.at_level(logging.ERROR, logger="springlab"):
        for _ in range(3):
            action.trigger()
        qtbot.wait(20)
    errors = [r for r in caplog.records if r.name == "springlab" and r.levelno == logging.ERROR]
    assert len(errors) == 3
    assert errors[0].exc_info is not None and "the broken feature broke" in errors[0].getMessage()
    boxes = visible_boxes()
    assert len(boxes) == 1 and boxes == guard.boxes
    box = boxes[0]
    assert "RuntimeError: the broken feature broke" in box.text()
    assert not box.isModal() and box.windowModality() == Qt.WindowModality.NonModal
    assert "broken" in box.detailedText()
    assert "(×3)" in window.statusBar().currentMessage()
    assert snapshot(window) == before
    # Still answering: an edit goes through and both plots show the model's run.
    window.state.set_value("b", 0.55)
    settle(qtbot, window)
    run = window.state.run
    expected = simulate(window.state.oscillator, run.x0, run.v0, run.t_end, run.dt, run.scheme)
    np.testing.assert_array_equal(window.time_plot.curve.samples[1], expected.x)
    assert len(window.seed_runs) == 1


def test_distinct_errors_get_their_own_box_up_to_a_few(qtbot, window, guard, caplog):
    def fail(kind: type[Exception]):
        def slot() -> None:
            raise kind("failed")
        return slot

    kinds = [ValueError, KeyError, TypeError, ZeroDivisionError, LookupError]
    with caplog.at_level(logging.ERROR, logger="springlab"):
        for kind in kinds:
            window.redrawn.connect(fail(kind))
        window.state.set_value("k", 2.0)
        settle(qtbot, window)
        qtbot.wait(20)
    assert len(guard.counts) == len(kinds)
    assert len(visible_boxes()) == MAX_OPEN_BOXES
    assert len([r for r in caplog.records if r.levelno == logging.ERROR]) == len(kinds)
    assert window.state.oscillator.k == 2.0 and window.solution is not None


def test_an_error_in_a_worker_thread_reaches_the_gui_thread_once(qtbot, window, guard, caplog):
    def work() -> None:
        raise ArithmeticError("in a worker")

    with caplog.at_level(logging.ERROR, logger="springlab"):
        for _ in range(2):
            thread = threading.Thread(target=work)
            thread.start()
            thread.join()
        qtbot.waitUntil(lambda: len(guard.boxes) == 1, timeout=2000)
        qtbot.wait(20)
    assert sum(guard.counts.values()) == 2 and len(visible_boxes()) == 1
    assert "in a worker" in guard.boxes[0].text()


def test_errors_are_the_same_by_type_and_place_not_message():
    def raise_at_one_place(n: int):
        try:
            raise ValueError(f"{n} trajectories is too many")
        except ValueError as error:
            return error_key(ValueError, error.__traceback__)

    assert raise_at_one_place(1) == raise_at_one_place(2)


def test_main_routes_errors_to_the_guard_while_the_app_runs(monkeypatch):
    seen = {}

    def fake_cli(argv, display_available):
        seen["hook"] = sys.excepthook
        return 0

    import springlab.cli

    monkeypatch.setattr(springlab.cli, "main", fake_cli)
    before = sys.excepthook
    assert springlab_main.main([]) == 0
    assert seen["hook"] is springlab_main._guard_once_qt_runs
    assert sys.excepthook is before


def test_the_real_app_survives_an_error_in_a_slot(tmp_path):
    """End to end: ``main()`` with a slot that raises; the error is logged once the app runs, and it goes on."""
    code = """
        import os, sys, threading
        from PySide6.QtCore import QTimer
        from PySide6.QtWidgets import QApplication
        threading.Timer(60, lambda: os._exit(3)).start()  # never hang the test run
        app = QApplication([])
        def broken():
            raise RuntimeError("boom in a slot")
        def alive():
            print("still running", flush=True)
        def quit():
            for widget in app.topLevelWidgets():  # no unsaved-changes prompt on the way out
                if hasattr(widget, "sessions"):
                    widget.sessions.ask_unsaved = lambda: "discard"
            app.quit()
        QTimer.singleShot(300, broken)
        QTimer.singleShot(600, broken)
        QTimer.singleShot(900, alive)
        QTimer.singleShot(1200, quit)
        from springlab.__main__ import main
        status = main(["--preset", "damped"])
        print("exit", status, flush=True)
        os._exit(status)
    """
    env = clean_env(QT_QPA_PLATFORM="offscreen", PYTHONPATH=str(REPOSITORY), HOME=str(tmp_path),
                    XDG_CONFIG_HOME=str(tmp_path / "config"), XDG_DATA_HOME=str(tmp_path / "data"))
    result = subprocess.run([sys.executable, "-c", textwrap.dedent(code)], cwd=tmp_path, env=env,
                            capture_output=True, text=True, timeout=180, check=False)
    assert result.returncode == 0, result.stderr
    assert result.stdout.split() == ["still", "running", "exit", "0"]
    assert result.stderr.count("Unhandled error (the session continues): RuntimeError: boom in a slot") == 2
