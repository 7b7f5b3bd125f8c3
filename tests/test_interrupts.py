"""Ctrl-C stops every command and leaves no temporary file (``springlab.interrupt``).

Each case runs the real command in a fresh home, sends SIGINT at a moment
when it is busy (a recording's temporary file exists, a large image is half
painted, the app holds unsaved work) and checks what it left: the exit status
of an interrupt (130), no temporary file anywhere, no half-written output, the
app's work in a recovery file. How fast each stops is measured by
``tests/perf/bench_interrupt.py``; here a command that ignored the signal would
finish its output (or hang until the run's limit) and fail.
"""

from __future__ import annotations

import os
import subprocess
import sys
import textwrap
from pathlib import Path

import interrupt_support
import pytest

REPOSITORY = Path(__file__).resolve().parents[1]
LIMIT_S = 300.0  # a command still running this long after its start is killed: the test then fails


def _stopped_cleanly(outcome: interrupt_support.Outcome) -> None:
    assert outcome.triggered, f"the command ended before it was busy: {outcome.stderr}"
    assert outcome.status == 130, outcome.stderr
    assert outcome.left == [], f"temporary files left: {outcome.left}"
    assert "Traceback" not in outcome.stderr, outcome.stderr


@pytest.mark.parametrize("arguments", [
    ["--animation", "a.mp4", "--with-plots"],
    ["--animation", "a.gif", "--size", "480x270"],
], ids=["mp4-with-plots", "gif"])
def test_ctrl_c_stops_a_recording_and_removes_its_temporary_file(arguments):
    name = arguments[1]
    outcome = interrupt_support.run(["export", "--preset", "pendulum", *arguments],
                                  ("file", rf"^\.{name.replace('.', '[.]')}\..*\.tmp$"), delay=0.5, limit=LIMIT_S)
    _stopped_cleanly(outcome)
    assert outcome.outputs == [], "a recording stopped by Ctrl-C must leave no file"
    assert "interrupted; no file was half-written" in outcome.stderr or "stopped by signal" in outcome.stderr


def test_ctrl_c_stops_the_largest_png_while_it_is_painted():
    """16384 × 16384 (the largest size, 1 GiB of pixels) is painted in tiles; SIGINT half-way leaves no file."""
    outcome = interrupt_support.run(["export", "--preset", "pendulum", "--png", "big.png", "--size", "16384x16384"],
                                  ("rss", 900), limit=LIMIT_S)
    _stopped_cleanly(outcome)
    assert outcome.outputs == []


def test_ctrl_c_stops_a_long_csv_while_its_rows_are_written(tmp_path):
    session = interrupt_support.long_csv_session(tmp_path)
    outcome = interrupt_support.run(["export", "--session", str(session), "--csv", "long.csv"],
                                    ("file", r"^\.long[.]csv\..*\.tmp$"), delay=0.5, limit=LIMIT_S)
    _stopped_cleanly(outcome)
    assert outcome.outputs == [], "a CSV stopped by Ctrl-C must leave no file"
    assert "interrupted; no file was half-written" in outcome.stderr


@pytest.mark.parametrize("arguments", [["--prepare"], ["fit", "--sample", "--fix", "m=0.2"]],
                         ids=["prepare", "fit"])
def test_ctrl_c_while_a_command_without_a_window_starts_ends_it_in_words(arguments):
    """SIGINT while the command imports and compiles: one line, status 130, no traceback."""
    outcome = interrupt_support.run(arguments, ("rss", 120), limit=LIMIT_S)  # numba imported: main runs
    _stopped_cleanly(outcome)
    assert "springlab: interrupted" in outcome.stderr


def test_kill_int_quits_the_app_and_keeps_its_unsaved_work_for_the_next_start():
    outcome = interrupt_support.run(["--preset", "damped"], ("line", "ready"), app=True, limit=LIMIT_S)
    _stopped_cleanly(outcome)
    assert len(outcome.recovery) == 1, f"the edit must be kept in one recovery file; found {outcome.recovery}"


def test_ctrl_c_raised_in_a_slot_quits_the_app_even_after_the_error_guard_took_over(tmp_path):
    """A KeyboardInterrupt in a slot ends ``exec`` with 130; an earlier error installed the guard as the hook."""
    code = """
        import os, sys, threading
        from PySide6.QtCore import QTimer
        from PySide6.QtWidgets import QApplication
        threading.Timer(120, lambda: os._exit(3)).start()  # never hang the test run
        app = QApplication([])
        # Each step schedules the next when it runs: timers set at once would all be overdue after a
        # slow start and fire in one pass, the last quit overriding the interrupt's status.
        def broken():
            QTimer.singleShot(600, interrupted)
            raise RuntimeError("boom in a slot")
        def interrupted():
            QTimer.singleShot(2000, alive)
            raise KeyboardInterrupt
        def alive():
            print("still running", flush=True)
            QTimer.singleShot(1000, app.quit)
        QTimer.singleShot(300, broken)
        from springlab.__main__ import main
        status = main(["--preset", "damped"])
        print("exit", status, flush=True)
        os._exit(0)
    """
    env = {k: v for k, v in os.environ.items() if not k.startswith(("NUMBA_", "PYTEST_", "SPRINGLAB_"))}
    env.update(QT_QPA_PLATFORM="offscreen", PYTHONPATH=str(REPOSITORY), HOME=str(tmp_path),
               XDG_CONFIG_HOME=str(tmp_path / "config"), XDG_DATA_HOME=str(tmp_path / "data"))
    result = subprocess.run([sys.executable, "-c", textwrap.dedent(code)], cwd=tmp_path, env=env,
                            capture_output=True, text=True, timeout=180, check=False)
    assert result.returncode == 0, result.stderr
    assert result.stdout.split() == ["exit", "130"], result.stderr
    assert "RecursionError" not in result.stderr and "maximum recursion" not in result.stderr
    assert result.stderr.count("Unhandled error (the session continues): RuntimeError: boom in a slot") == 1


def test_ctrl_c_in_a_slot_before_the_event_loop_runs_still_quits(tmp_path):
    """A slot run by ``processEvents`` while the window is built: the exit waits for the loop to start.

    In a process of its own: ``QCoreApplication.exit`` leaves every later event loop of its process ended.
    """
    code = """
        from PySide6.QtCore import QTimer
        from PySide6.QtWidgets import QApplication
        from springlab.app.shell.error_guard import stop_application
        app = QApplication([])
        stop_application(KeyboardInterrupt, KeyboardInterrupt(), None)
        QTimer.singleShot(5000, lambda: app.exit(7))  # what exec returns if the interrupt was lost
        print("exit", app.exec(), flush=True)
    """
    env = {k: v for k, v in os.environ.items() if not k.startswith(("PYTEST_", "SPRINGLAB_"))}
    env.update(QT_QPA_PLATFORM="offscreen", PYTHONPATH=str(REPOSITORY), HOME=str(tmp_path))
    result = subprocess.run([sys.executable, "-c", textwrap.dedent(code)], cwd=tmp_path, env=env,
                            capture_output=True, text=True, timeout=120, check=False)
    assert result.stdout.split() == ["exit", "130"], result.stderr


def test_ctrl_c_that_lands_in_a_c_callback_still_stops_a_command():
    """numba's loader calls Python back from C (ctypes), where an exception cannot pass: the interrupt comes back."""
    script = textwrap.dedent("""
        import ctypes, os, signal, sys, time
        from springlab import interrupt

        interrupt.install_for_commands()
        seen_in_callback = []

        @ctypes.CFUNCTYPE(None)
        def callback():
            os.kill(os.getpid(), signal.SIGINT)
            for _ in range(1000):  # the handler runs here, inside the callback, and its exception is lost
                pass
            seen_in_callback.append(True)

        try:
            callback()
            time.sleep(2.0)  # numba goes on loading; the interrupt must reach it within a second
        except KeyboardInterrupt:
            print("stopped" if not seen_in_callback else "stopped after the callback")
            sys.exit(0)
        print("carried on")
    """)
    done = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=60,
                          cwd=REPOSITORY)
    assert done.stdout.strip() == "stopped", done.stdout + done.stderr
    assert "Traceback" not in done.stderr and "Exception ignored" not in done.stderr, done.stderr
