"""Helpers for the session tests: a window's process "dying", and a dead pid to put in a lock."""

from __future__ import annotations

import subprocess
import sys


def dead_pid() -> int:
    """The pid of a process that has just exited (and been reaped), so nothing runs under it."""
    child = subprocess.Popen([sys.executable, "-c", "pass"])
    child.wait()
    return child.pid


def abandon_recovery(controller) -> None:
    """Leave ``controller``'s recovery file as a crash would: its lock file names a pid that is gone.

    ``QLockFile`` removes its file on unlock, so the content is kept, the lock let go, and the
    file written back with the dead pid in place of ours.
    """
    recovery = controller.recovery
    lock_path = recovery.directory / f"{recovery.instance}.lock"
    lines = lock_path.read_bytes().split(b"\n")
    recovery._lock.unlock()
    recovery._lock = None
    lines[0] = str(dead_pid()).encode()
    lock_path.write_bytes(b"\n".join(lines))
    # A later start of the same window object would be a new instance: a fresh id.
    controller._recovery = None
