"""A quick first run: the kernels' own source as plain Python while numba loads them in the background.

Loading the compiled kernels from numba's disk cache costs about half a
second of a fresh process (numba initialises its whole compiler first), and
a window's first curves would wait for it. ``simulate`` avoids that wait:
while the compiled kernels are not loaded yet, a small run of the lesson's
linear laws runs the very same functions of :mod:`springlab.model.kernels`
as plain Python (they stay plain until ``springlab.model.jit`` compiles
them; numba is not even imported), which gives bit-for-bit the compiled result
in tens of milliseconds. The compiled kernels then load in a background
thread: ``start_loading()`` (a window calls it once its first curves are
painted), or a second after the first plain-Python run. Every call after
that uses them.
"""

from __future__ import annotations

import functools
import threading
import types
from collections.abc import Callable
from types import ModuleType

import numpy as np

from . import kernels
from .jit import compiled, is_compiled, originals
from .registers import INV_M, A, B, K

__all__ = ["kernels_loaded", "python_integrate", "start_loading", "wait_for_kernels", "also_load",
           "compiled_or_python", "PURE_PYTHON_STEPS", "LOAD_DELAY_S"]

#: Most steps (trajectories × steps) a run may take in plain Python before it waits for the compiled kernels.
PURE_PYTHON_STEPS = 20_000

#: Seconds after its first plain-Python run that ``simulate`` starts loading the compiled kernels.
LOAD_DELAY_S = 1.0

_LOADED = threading.Event()
_LOCK = threading.Lock()
_started = False
_python: dict[str, Callable] = {}


def kernels_loaded() -> bool:
    """True once the compiled kernels for the lesson's laws are loaded (then plain Python is never used)."""
    if not _LOADED.is_set() and is_compiled(kernels) and kernels.integrate.overloads:
        _LOADED.set()
    return _LOADED.is_set()


def _acceleration(x, v, f, law):
    """The lesson's k·x + b·v, as the compiled ``acceleration`` evaluates it."""
    reg = law[0]
    return reg[INV_M] * (f - reg[K] * x - reg[B] * v)


def _forcing(t, s, c, law):
    """The lesson's A·sin(ω·t), as the compiled ``forcing`` evaluates it."""
    return law[0][A] * s


def python_integrate() -> Callable:
    """``kernels.integrate`` as plain Python, for the lesson's laws only (both law entries ``None``)."""
    with _LOCK:
        if not _python:
            namespace = dict(vars(kernels))
            for name, function in originals(kernels.__name__).items():
                namespace[name] = types.FunctionType(function.__code__, namespace, name, function.__defaults__,
                                                     function.__closure__)
            namespace["acceleration"] = _acceleration
            namespace["forcing"] = _forcing
            _python.update(namespace)
            _python["quiet integrate"] = _as_compiled_arithmetic(namespace["integrate"])
    return _python["quiet integrate"]


def _as_compiled_arithmetic(function: Callable) -> Callable:
    """``function`` with numpy's floating-point warnings off, as the compiled kernels (``error_model="numpy"``)
    overflow to inf silently and let the divergence check say so."""

    @functools.wraps(function)
    def quiet(*args: object) -> object:
        with np.errstate(all="ignore"):
            return function(*args)

    return quiet


_WARMERS: list[Callable[[], object]] = []


def also_load(warm: Callable[[], object]) -> None:
    """Have the background load also call ``warm()``: a tiny call of other compiled functions (curve thinning).

    A module imported after the load started (a script that simulated before it opened a window) is
    warmed on its own thread once the load is done; otherwise its functions would stay plain Python.
    """
    with _LOCK:
        _WARMERS.append(warm)
        late = _started or _LOADED.is_set()
    if late:
        thread = threading.Thread(target=_warm_after_load, args=(warm,), name="springlab-kernels-late", daemon=True)
        thread.start()


def _warm_after_load(warm: Callable[[], object]) -> None:
    _LOADED.wait()
    warm()  # a second call, if the load itself reached this warmer too, only runs compiled code


def compiled_or_python(module: ModuleType, name: str, size: int) -> Callable:
    """Function ``name`` of ``module`` (marked ``@jit``) compiled, or as plain Python for a small input while
    numba has not loaded it yet.

    The background load should warm it (``also_load``).
    """
    function = getattr(module, name)
    if size <= PURE_PYTHON_STEPS and not (is_compiled(module) and function.overloads):
        start_loading(LOAD_DELAY_S)
        return _as_compiled_arithmetic(originals(module.__name__)[name])
    return getattr(compiled(module), name)


def _load() -> None:
    """Load the compiled kernels of the lesson's laws (a run of two steps) and the registered extras."""
    from .oscillator import Oscillator

    try:
        law = Oscillator().kernel_parameters
        xs, vs, ts = np.empty((1, 3)), np.empty((1, 3)), np.empty(3)
        counts, status = np.zeros(1, dtype=np.int64), np.full(1, kernels.STATUS_RUNNING, dtype=np.int64)
        box = np.array([-np.inf, np.inf, -np.inf, np.inf])
        compiled(kernels).integrate(1, law, np.zeros(1), np.zeros(1), 0.0, 0.01, 2, box, 0, 2, ts, xs, vs, counts,
                                    status)
        for warm in list(_WARMERS):
            warm()
    finally:
        _LOADED.set()


def wait_for_kernels(timeout: float | None = None) -> bool:
    """Start the background load if it has not started, and wait for it (at most ``timeout`` seconds).

    For benchmarks and scripts that must time the compiled kernels, not their first plain-Python runs.
    True once loaded.
    """
    start_loading()
    return _LOADED.wait(timeout)


def start_loading(delay: float = 0.0) -> None:
    """Load the compiled kernels in a background thread, after ``delay`` seconds (once per process).

    The load holds the interpreter for about half a second, so a window
    starts it once its first curves are painted; ``simulate`` starts it a
    second after its first plain-Python run, for scripts and notebooks.
    """
    global _started
    with _LOCK:
        if _started or _LOADED.is_set():
            return
        _started = True
    loader = threading.Timer(delay, _load)
    loader.name = "springlab-kernels"
    loader.daemon = True
    loader.start()
