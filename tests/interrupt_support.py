"""Run a ``springlab`` command, send it SIGINT at a chosen moment, and say what it left.

Shared by ``tests/test_interrupts.py`` (what is left: status, files) and
``tests/perf/bench_interrupt.py`` (how long the command took to stop). Each
run has a fresh home; the moment is when a file appears (a recording's
temporary file), when the process holds more than some memory (a large image
being painted) or when it prints a line (the app, ready and edited).
"""

from __future__ import annotations

import json
import os
import queue
import re
import signal
import subprocess
import sys
import tempfile
import threading
import time
from dataclasses import dataclass, field
from pathlib import Path

REPOSITORY = Path(__file__).resolve().parents[1]

#: The app, started by its entry point, with one edit made so that there is unsaved work to keep.
APP_READY = """
import sys

import springlab.cli

def edit():
    from PySide6.QtCore import QTimer
    from PySide6.QtWidgets import QApplication

    app = QApplication.instance()
    windows = [w for w in app.topLevelWidgets() if hasattr(w, "sessions") and w.isVisible()]
    if not windows:
        QTimer.singleShot(200, edit)
        return
    windows[0].state.set_value("b", 0.123)
    QTimer.singleShot(300, lambda: print("ready", flush=True))

def application():
    # A timer set before the QApplication exists never fires: start it with the application.
    from PySide6.QtCore import QTimer

    app = make_application()
    QTimer.singleShot(500, edit)
    return app

make_application, springlab.cli._application = springlab.cli._application, application
from springlab.__main__ import main
sys.exit(main(sys.argv[1:]))
"""


def long_csv_session(folder: Path) -> Path:
    """A session whose CSV is some 4 million rows: 200,000 steps for the main run and each of 20 seeds."""
    document = json.loads((REPOSITORY / "tests" / "data" / "broken_sessions" / "valid.springlab.json")
                          .read_text("utf-8"))
    document["run"].update(t_end=2000.0, dt=0.01)
    document["view"]["time"]["x"] = [0.0, 2000.0]
    document["seeds"] = [{"x0": 0.1 * n, "v0": -0.5, "direction": "forward", "style": n, "visible": True}
                         for n in range(20)]
    path = folder / "long.springlab.json"
    path.write_text(json.dumps(document), "utf-8")
    return path


@dataclass
class Outcome:
    """What one interrupted run gave."""

    status: int | None
    seconds_to_stop: float | None  # from SIGINT to the process's end; None if it never got the signal
    stderr: str
    left: list[str] = field(default_factory=list)  # temporary files anywhere under the home or the outputs
    outputs: list[str] = field(default_factory=list)  # files in the output folder
    recovery: list[str] = field(default_factory=list)  # recovery files kept for the next start
    triggered: bool = True


def _rss_mb(pid: int) -> float:
    try:
        for line in Path(f"/proc/{pid}/status").read_text().splitlines():
            if line.startswith("VmRSS:"):
                return int(line.split()[1]) / 1024
    except OSError:
        pass
    return 0.0


def run(arguments: list[str], trigger: tuple[str, object], *, app: bool = False, delay: float = 0.0,
        limit: float = 600.0) -> Outcome:
    """Run ``springlab ARGUMENTS`` (or the edited app), interrupt it at ``trigger``, wait for its end.

    ``trigger`` is ("file", regex in the output folder), ("rss", megabytes) or ("line", text on stdout);
    SIGINT goes ``delay`` seconds after it. ``limit`` bounds the whole run (a hang is killed).
    """
    with tempfile.TemporaryDirectory(prefix="springlab-interrupt-") as folder:
        home, out = Path(folder, "home"), Path(folder, "out")
        home.mkdir()
        out.mkdir()
        env = {key: value for key, value in os.environ.items() if not key.startswith(("SPRINGLAB_", "PYTEST"))}
        env.update(HOME=str(home), XDG_CONFIG_HOME=str(home / "config"), XDG_DATA_HOME=str(home / "data"),
                   XDG_CACHE_HOME=str(home / "cache"), QT_QPA_PLATFORM="offscreen", PYTHONPATH=str(REPOSITORY),
                   PYTHONUNBUFFERED="1")
        env.pop("NUMBA_CACHE_DIR", None)
        command = [sys.executable, "-c", APP_READY, *arguments] if app else [sys.executable, "-m", "springlab",
                                                                             *arguments]
        process = subprocess.Popen(command, cwd=out, env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                                   text=True)
        deadline = time.monotonic() + limit
        kind, what = trigger
        triggered = False
        # Both streams are read in threads: a line that never comes must not outlast ``limit``.
        lines: queue.Queue[str] = queue.Queue()
        errors: list[str] = []
        readers = [threading.Thread(target=lambda: [lines.put(line) for line in process.stdout], daemon=True),
                   threading.Thread(target=lambda: errors.extend(process.stderr), daemon=True)]
        for reader in readers:
            reader.start()
        try:
            while time.monotonic() < deadline and process.poll() is None:
                if kind == "file":
                    triggered = any(re.search(str(what), p.name) for p in out.iterdir())
                elif kind == "rss":
                    triggered = _rss_mb(process.pid) > float(what)
                elif kind == "line":
                    try:
                        triggered = lines.get(timeout=0.1).strip() == what
                    except queue.Empty:
                        continue
                if triggered:
                    break
                if kind != "line":
                    time.sleep(0.02)
            if triggered:
                time.sleep(delay)
            sent = time.monotonic()
            if process.poll() is None:
                process.send_signal(signal.SIGINT)
            else:
                triggered = False
            try:
                process.wait(timeout=max(deadline - time.monotonic(), 1.0))
            except subprocess.TimeoutExpired:
                process.kill()
                process.wait()
            stopped = time.monotonic() - sent
            for reader in readers:
                reader.join(timeout=5.0)
            stderr = "".join(errors)
        finally:
            if process.poll() is None:
                process.kill()
                process.wait()
        files = [p for p in [*home.rglob("*"), *out.rglob("*")] if p.is_file()]
        return Outcome(
            status=process.returncode,
            seconds_to_stop=stopped if triggered else None,
            stderr=stderr,
            left=sorted(p.name for p in files if p.name.endswith(".tmp")),
            outputs=sorted(p.name for p in out.iterdir()),
            recovery=sorted(p.name for p in files if "recovery" in p.parts and p.name.endswith(".springlab.json")),
            triggered=triggered,
        )
