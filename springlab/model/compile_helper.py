"""Compile formula-law kernels in a helper process, so their compile memory is not ours.

numba keeps everything a compile builds (LLVM modules, typing results) for
the life of the process: about 3 MB for each new law, never freed. Loading the
same kernel from numba's disk cache costs about 0.4 MB. So a law is compiled
in a helper process, which writes the disk cache, and the caller then loads it
from there. The compile also stops competing for the caller's GIL, so a
window stays responsive while a law compiles.

The helper is a plain child interpreter (``python -m
springlab.model.compile_helper``, or the frozen app with ``--compile-helper``)
reading one JSON request per line on stdin and answering on stdout; unlike
``multiprocessing`` it never re-runs the caller's ``__main__``, which matters
in a student's script. It starts on first need, exits after
``IDLE_SHUTDOWN_S`` without work or when its stdin closes (so it never
outlives us), and is replaced after ``TASKS_PER_HELPER`` laws so its own
memory stays bounded. When there is no disk cache to share, inside the helper
itself, or after the helper failed ``MAX_FAILURES`` times, laws are compiled
in the calling process, as before (``SPRINGLAB_COMPILE_IN_PROCESS=1`` asks
for that too).

It is off by default: a notebook compiles a few laws, and starting a helper
would make the first one about 0.9 s slower. The app, a long session where a
class types law after law, turns it on (``set_enabled``) and starts the
helper (``start``) as soon as a formula is being typed.
"""

from __future__ import annotations

import atexit
import contextlib
import json
import logging
import os
import subprocess
import sys
import threading
from pathlib import Path

__all__ = ["available", "compile_in_helper", "describe", "helper_pid", "serve", "set_enabled", "shutdown", "start",
           "IDLE_SHUTDOWN_S", "TASKS_PER_HELPER"]

logger = logging.getLogger(__name__)

#: Seconds without a compile after which the helper process is stopped.
IDLE_SHUTDOWN_S = 60.0
#: Laws one helper compiles before a fresh one replaces it.
TASKS_PER_HELPER = 16
#: Failed helpers after which laws are compiled in process for the rest of the session.
MAX_FAILURES = 2
#: The kernels the helper can prepare.
KERNELS = ("integrate", "sweep")
#: Set in the helper's environment: it compiles in its own process.
_IN_HELPER = "SPRINGLAB_IN_COMPILE_HELPER"

_talk = threading.Lock()  # one request on the pipe at a time
_state = threading.Lock()  # guards the globals below
_helper: subprocess.Popen | None = None
_tasks = 0
_failures = 0
_idle_timer: threading.Timer | None = None
_enabled = False


def set_enabled(enabled: bool) -> None:
    """Compile laws in the helper (True) or in this process (False, the default)."""
    global _enabled
    _enabled = bool(enabled)


def available() -> bool:
    """Whether laws are compiled in a helper process here (else in this one)."""
    if not _enabled or _failures >= MAX_FAILURES or os.environ.get(_IN_HELPER) == "1" \
            or os.environ.get("SPRINGLAB_COMPILE_IN_PROCESS") == "1":
        return False
    from .. import jit_cache

    return jit_cache.choice().path is not None  # the helper's compile reaches us only through the disk cache


def compile_in_helper(laws: tuple[str, str, str], kernel: str) -> bool:
    """Compile ``kernel`` for the (spring, damping, forcing) ``laws`` in the helper and wait for it.

    True once numba's disk cache holds it (the caller's first call then loads
    it); False when the helper is unavailable or failed, and the caller
    compiles it itself. Safe to call from several threads: requests queue.
    """
    if kernel not in KERNELS:
        raise ValueError(f"kernel must be one of {', '.join(KERNELS)}; got {kernel!r}")
    if not available():
        return False
    request = json.dumps({"laws": list(laws), "kernel": kernel}) + "\n"
    with _talk:
        _cancel_idle_timer()
        helper = None
        try:
            helper = _running_helper()
            helper.stdin.write(request)
            helper.stdin.flush()
            line = helper.stdout.readline()
            if not line:
                raise OSError(f"it exited with code {helper.wait()}")
            answer = json.loads(line)
        except (OSError, ValueError) as error:  # died, could not start, or garbled its answer
            _failed(error, helper)
            return False
        finally:
            _start_idle_timer()
        _count_task()
    if not answer.get("ok"):  # the law itself failed to compile: the caller's own attempt raises the real error
        logger.info("SpringLab: the compile helper could not compile %r: %s", laws, answer.get("error"))
        return False
    return True


def start() -> None:
    """Start the helper now, without waiting, so the next law does not wait for its start (~0.5 s)."""
    if not available() or helper_pid() is not None:
        return
    try:
        _running_helper()
    except OSError as error:
        _failed(error, None)
        return
    if not _talk.locked():
        _start_idle_timer()


def shutdown() -> None:
    """Stop the helper process now, even mid-compile (that request then answers False)."""
    with _state:
        _cancel_idle_timer()
        helper = _take_helper()
    if helper is not None and helper.poll() is None:
        helper.kill()
    _stop(helper)


def _shut_down_if_idle(timer: threading.Timer) -> None:
    with _talk, _state:
        if _idle_timer is timer:  # no request came since this timer was set
            _stop(_take_helper())


def helper_pid() -> int | None:
    """The running helper's process id, or None (for tests and diagnostics)."""
    helper = _helper
    return helper.pid if helper is not None and helper.poll() is None else None


def describe() -> str:
    """One line for Help ▸ Diagnostics: where new laws compile, and why there."""
    if available():
        pid = helper_pid()
        return f"in a helper process ({f'running, pid {pid}' if pid else 'started when needed'})"
    if os.environ.get(_IN_HELPER) == "1":
        why = "this is the helper"
    elif not _enabled:
        why = "the helper is off"
    elif os.environ.get("SPRINGLAB_COMPILE_IN_PROCESS") == "1":
        why = "SPRINGLAB_COMPILE_IN_PROCESS=1"
    elif _failures >= MAX_FAILURES:
        why = f"the helper failed {_failures} times"
    else:
        why = "no disk cache to share with a helper"
    return f"in this process ({why})"


# -- the caller's side -------------------------------------------------------
def _command() -> list[str]:
    if getattr(sys, "frozen", False):  # a PyInstaller app: its entry point knows the flag
        return [sys.executable, "--compile-helper"]
    return [sys.executable, "-m", "springlab.model.compile_helper"]


def _running_helper() -> subprocess.Popen:
    global _helper
    with _state:
        if _helper is not None and _helper.poll() is None:
            return _helper
        package_root = str(Path(__file__).resolve().parents[2])  # import this very springlab
        path = os.pathsep.join(filter(None, [package_root, os.environ.get("PYTHONPATH")]))
        env = {**os.environ, _IN_HELPER: "1", "PYTHONPATH": path}
        no_console = getattr(subprocess, "CREATE_NO_WINDOW", 0)  # Windows: no console flashing up
        _helper = subprocess.Popen(_command(), stdin=subprocess.PIPE, stdout=subprocess.PIPE, env=env,
                                   text=True, encoding="utf-8", bufsize=1, close_fds=True,
                                   creationflags=no_console)
        return _helper


def _count_task() -> None:
    global _tasks
    with _state:
        _tasks += 1
        if _tasks >= TASKS_PER_HELPER:
            _stop(_take_helper())


def _take_helper() -> subprocess.Popen | None:
    """Called with ``_state`` held: detach the helper from the module."""
    global _helper, _tasks
    helper, _helper, _tasks = _helper, None, 0
    return helper


def _stop(helper: subprocess.Popen | None) -> None:
    """Close the helper's stdin (it exits at once) and reap it; kill it if it does not."""
    if helper is None:
        return
    try:
        helper.stdin.close()
        helper.wait(timeout=5)
    except (OSError, subprocess.TimeoutExpired):
        helper.kill()
        helper.wait()
    finally:
        for stream in (helper.stdin, helper.stdout):
            with contextlib.suppress(OSError):
                stream.close()


def _failed(error: BaseException, helper: subprocess.Popen | None) -> None:
    """Count a failure of ``helper`` (None: it could not start), unless ``shutdown`` had stopped it."""
    global _failures
    with _state:
        if helper is not None and helper is not _helper:
            return  # stopped on purpose
        _failures += 1
        _take_helper()
    if helper is not None:
        if helper.poll() is None:
            helper.kill()
        _stop(helper)
    how = "laws are compiled in process from now on" if _failures >= MAX_FAILURES else "the next law starts a new one"
    logger.warning("SpringLab: the compile helper process failed (%s); %s.", error, how)


def _start_idle_timer() -> None:
    global _idle_timer
    with _state:
        _cancel_idle_timer()
        if _helper is None:
            return
        timer = threading.Timer(IDLE_SHUTDOWN_S, lambda: _shut_down_if_idle(timer))
        timer.daemon = True
        _idle_timer = timer
        timer.start()


def _cancel_idle_timer() -> None:
    global _idle_timer
    timer, _idle_timer = _idle_timer, None
    if timer is not None:
        timer.cancel()


atexit.register(shutdown)


# -- the helper's side -------------------------------------------------------
def _compile(laws: list[str], kernel: str) -> None:
    """Run the caller's own entry point once on a tiny problem, so numba compiles and caches
    exactly the signature the caller will use."""
    from .oscillator import Oscillator

    spring, damping, forcing = laws
    osc = Oscillator(m=1.0, k=1.0, b=0.1, A=0.3, omega=1.2, spring=spring, damping=damping, forcing=forcing)
    if kernel == "integrate":
        from .simulate import simulate

        simulate(osc, 0.0, 0.0, 0.02, 0.01, "rk4")
    elif kernel == "sweep":
        from .response import frequency_response

        frequency_response(osc, [1.0], method="simulate", steps_per_period=8, transient_periods=0,
                           measure_periods=1)
    else:
        raise ValueError(f"kernel must be one of {', '.join(KERNELS)}; got {kernel!r}")


def _warm_up_the_compiler() -> None:
    """Pay numba's one-time compiler set-up (about 0.4 s) while no law waits, typically while it is typed."""
    from numba import njit

    njit(lambda x: 2.0 * x)(1.0)
    from . import simulate  # noqa: F401  and the modules a compile request imports


def serve() -> int:
    """The helper's loop: one JSON request per stdin line, one answer per stdout line, until stdin closes."""
    os.environ[_IN_HELPER] = "1"
    channel = sys.stdout
    sys.stdout = sys.stderr  # nothing else may write to the channel
    _warm_up_the_compiler()
    for line in sys.stdin:
        try:
            request = json.loads(line)
            _compile(request["laws"], request["kernel"])
            answer = {"ok": True}
        except Exception as error:  # any failure is the caller's to see: it compiles in process, and raises
            answer = {"ok": False, "error": f"{type(error).__name__}: {error}"}
        channel.write(json.dumps(answer) + "\n")
        channel.flush()
    return 0


if __name__ == "__main__":
    sys.exit(serve())
