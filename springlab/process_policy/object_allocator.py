"""Python's objects in malloc's heap, not in Python's own arenas: the ``springlab`` command's policy (glibc only).

CPython serves objects of up to 512 bytes from 1 MiB arenas of its own and
unmaps an arena only when every object in it is freed. A lesson-long session
leaves a few long-lived objects (a parsed formula, a pen, a cached label)
scattered over many arenas, and ``malloc_trim`` cannot return an arena's
free pools, so the resident size creeps up although nothing leaks. With
``PYTHONMALLOC=malloc`` the objects come from glibc's heap, whose free pages
the idle release (``idle_memory``) gives back. In the 20,000-action soak
(``tests/perf/bench_soak_memory.py``) seeds 11, 23 and 1 grew +13.9, +13.1 and
+14.4 MB with it, against +20.7, +25.9 and +12.1 MB without.

It costs time: a start to the first curves took 0.24 s longer with malloc
and 0.40 s with the second start too (``tests/perf/bench_window_start.py``,
1.83 against 2.23 s), a full collection of the cycle collector 120 to 130 ms
against 80 to 95, and a step of a dragged slider 0.2 ms more of 6.5 to 7
(``bench_slider_drag``); a parameter change's repaint (``bench_gui``) and
the panels' stalls (``bench_panels``) stayed within their noise.

The allocator is chosen when the interpreter starts, before any Python code
runs, so the command starts itself again with the variable set
(``os.execve``: the same process id, arguments and environment otherwise),
first thing, before it imports anything heavy. Only a start of the window
does this; the commands that end by themselves (``export``, ``fit``,
``--help``) run as started, and so do the programs the window starts: the new
image takes the variable out of its environment again (``springlab --prepare``
compiles the kernels in 40 to 43 s with Python's allocator, 46 to 52 s with
malloc). A ``PYTHONMALLOC`` the user set is kept, and so is
an interpreter that ignores the environment (``python -E`` or ``-I``, a
frozen build).
"""

from __future__ import annotations

import os
import sys
from collections.abc import Mapping, Sequence

__all__ = ["ENVIRONMENT", "CHOICE", "MARKER", "wanted", "opens_a_window", "restart_with_malloc"]

#: Python's switch of its object allocator, read once when the interpreter starts.
ENVIRONMENT = "PYTHONMALLOC"
#: Objects from the C library's malloc.
CHOICE = "malloc"
#: Set beside ``ENVIRONMENT`` by the restart, so that the new image knows the choice was the command's own.
MARKER = "SPRINGLAB_OBJECT_ALLOCATOR"
#: First arguments of the commands that end by themselves; any other start opens the window.
_ENDING_COMMANDS = ("export", "fit", "--prepare")
_INFORMATION_FLAGS = ("-h", "--help", "--version", "--list-presets")


def _glibc() -> bool:
    try:
        return os.confstr("CS_GNU_LIBC_VERSION") is not None
    except (AttributeError, ValueError, OSError):  # no confstr, or a C library that does not know the name
        return False


def wanted(environ: Mapping[str, str] | None = None) -> bool:
    """Whether a start of the window here would restart itself with malloc as Python's object allocator.

    Not where the C library is not glibc, nor where the user chose an allocator, nor where the
    interpreter would not read the variable (``-E``, ``-I``, a frozen build), nor without an
    interpreter to start again.
    """
    environ = os.environ if environ is None else environ
    return (sys.platform.startswith("linux") and _glibc() and not environ.get(ENVIRONMENT)
            and not sys.flags.ignore_environment and not getattr(sys, "frozen", False)
            and bool(sys.executable) and bool(getattr(sys, "orig_argv", None)))


def opens_a_window(arguments: Sequence[str]) -> bool:
    """Whether ``springlab ARGUMENTS`` starts the window (a long session), judged before parsing them."""
    if arguments[:1] and arguments[0] in _ENDING_COMMANDS:
        return False
    return not any(argument in _INFORMATION_FLAGS for argument in arguments)


def restart_with_malloc() -> bool:
    """Replace this process by the same command with ``PYTHONMALLOC=malloc``, if ``wanted()``.

    Returns only when it did not restart: False when not wanted, or when the interpreter could
    not be started again (then the command goes on with Python's allocator). Call it before any
    thread or open file that the new image should not inherit. In the image it started, it takes
    the variable out of the environment again, so the programs the window starts (the kernels'
    compilation, ``springlab --prepare``, a fifth faster with Python's allocator) get the user's.
    """
    if os.environ.get(MARKER) == CHOICE:  # this is the image the restart started
        del os.environ[MARKER]
        os.environ.pop(ENVIRONMENT, None)
        return False
    if not wanted():
        return False
    environment = {**os.environ, ENVIRONMENT: CHOICE, MARKER: CHOICE}
    for stream in (sys.stdout, sys.stderr):
        if stream is not None:
            stream.flush()
    try:
        os.execve(sys.executable, sys.orig_argv, environment)
    except OSError:
        return False
    return False  # pragma: no cover  (execve does not return when it succeeds)
