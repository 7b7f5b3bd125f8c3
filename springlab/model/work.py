"""Long computations in slices, so Ctrl-C and a Cancel button stop them within a fraction of a second.

A compiled kernel holds its thread until it returns, and Python delivers
Ctrl-C only between bytecodes, so every long loop runs in slices of about
``SLICE_STEPS`` steps and calls :func:`checkpoint` between them: in a script
or a notebook the KeyboardInterrupt arrives there; in the app a worker runs
under :func:`cancellable` with a :class:`CancelToken` that the Cancel button
sets, and the computation raises :class:`CancelledError`. The same checkpoint
reports progress to whoever asked for it.
"""

from __future__ import annotations

import contextlib
import contextvars
import threading
from collections.abc import Callable, Iterator
from dataclasses import dataclass

__all__ = ["CancelledError", "CancelToken", "cancellable", "checkpoint", "SLICE_STEPS", "MAX_WORK_STEPS"]

#: Scheme steps (summed over trajectories) per kernel call: tens of milliseconds.
SLICE_STEPS = 1_000_000
#: Most scheme steps one call of a model function may take in all (a few minutes at most).
MAX_WORK_STEPS = 2_000_000_000


class CancelledError(Exception):
    """The computation was cancelled through its :class:`CancelToken`."""


class CancelToken:
    """A flag a GUI sets to stop a computation running in a worker thread."""

    def __init__(self) -> None:
        self._event = threading.Event()

    def cancel(self) -> None:
        self._event.set()

    @property
    def cancelled(self) -> bool:
        return self._event.is_set()


@dataclass(frozen=True)
class _Scope:
    token: CancelToken | None
    progress: Callable[[float], None] | None


_SCOPE: contextvars.ContextVar[_Scope | None] = contextvars.ContextVar("springlab_work_scope", default=None)


@contextlib.contextmanager
def cancellable(token: CancelToken | None = None,
                progress: Callable[[float], None] | None = None) -> Iterator[CancelToken]:
    """Run the model calls inside under ``token`` (made if not given), reporting progress in [0, 1]."""
    token = token or CancelToken()
    reset = _SCOPE.set(_Scope(token, progress))
    try:
        yield token
    finally:
        _SCOPE.reset(reset)


def checkpoint(fraction: float | None = None) -> None:
    """Between two slices: raise ``CancelledError`` if asked to stop, else report ``fraction`` done."""
    scope = _SCOPE.get()
    if scope is None:
        return
    if scope.token is not None and scope.token.cancelled:
        raise CancelledError("cancelled")
    if fraction is not None and scope.progress is not None:
        scope.progress(min(max(fraction, 0.0), 1.0))


def check_work(what: str, steps: float, advice: str) -> None:
    """Refuse a call whose total work exceeds ``MAX_WORK_STEPS``, naming its arguments in ``what``."""
    if steps > MAX_WORK_STEPS:
        raise ValueError(f"{what} = {steps:.3g} steps in all; at most {MAX_WORK_STEPS:.3g} are allowed: {advice}")
