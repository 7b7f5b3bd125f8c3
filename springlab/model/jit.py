"""Compiled on first use: numba functions that stay plain Python until something needs them compiled.

numba's import and its first compile or cache load cost a fresh process
most of a second, and a window's first curves need neither: the kernels'
own functions run them in plain Python (see :mod:`springlab.model.warm_start`).
So a module marks its functions with ``@jit(...)`` (numba's ``njit``
options), which leaves them plain Python and records them; ``compiled(module)``
imports numba once, runs the module's ``on_compile`` hooks (overloads,
intrinsics) and rebinds every recorded function to its numba dispatcher, so
the functions that call each other are compiled together, from numba's disk
cache when it holds them.
"""

from __future__ import annotations

import sys
import threading
from collections.abc import Callable
from types import ModuleType

__all__ = ["jit", "on_compile", "compiled", "is_compiled", "originals", "import_numba"]

_LOCK = threading.RLock()
_RECORDED: dict[str, dict[str, tuple[Callable, dict]]] = {}
_HOOKS: dict[str, list[Callable[[], None]]] = {}
_COMPILED: set[str] = set()


def jit(**options: object) -> Callable[[Callable], Callable]:
    """Record a function to be compiled by ``numba.njit(**options)`` when its module is first ``compiled``."""
    def record(function: Callable) -> Callable:
        _RECORDED.setdefault(function.__module__, {})[function.__name__] = (function, options)
        return function

    return record


def on_compile(module_name: str, hook: Callable[[], None]) -> None:
    """Run ``hook()`` (registering numba overloads or intrinsics) just before the module is compiled."""
    _HOOKS.setdefault(module_name, []).append(hook)


def is_compiled(module: ModuleType) -> bool:
    return module.__name__ in _COMPILED


def originals(module_name: str) -> dict[str, Callable]:
    """The plain-Python functions recorded in a module, by name."""
    return {name: function for name, (function, _) in _RECORDED.get(module_name, {}).items()}


def import_numba() -> ModuleType:
    """numba, imported under this module's lock: two threads importing it at once deadlock in its imports."""
    with _LOCK:
        import numba

        return numba


def compiled(module: ModuleType | str) -> ModuleType:
    """The module with its recorded functions bound to numba dispatchers (imports numba the first time)."""
    module = sys.modules[module] if isinstance(module, str) else module
    name = module.__name__
    if name in _COMPILED:
        return module
    with _LOCK:
        if name not in _COMPILED:
            njit = import_numba().njit

            for hook in _HOOKS.get(name, []):
                hook()
            for function_name, (function, options) in _RECORDED.get(name, {}).items():
                setattr(module, function_name, njit(**options)(function))
            _COMPILED.add(name)
    return module
