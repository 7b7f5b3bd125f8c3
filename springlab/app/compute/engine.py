"""The one place that turns the state into what the views show.

Views say which products they need while shown (``want``, with their own input such as a plot's
region) and let go of them (``drop``). On every state edit the engine recomputes only the wanted
products whose ``reads`` changed: a cheap one on the GUI thread, a costly one in one shared pool of
worker threads, newest request per product winning (the older one is cancelled at the model's next
checkpoint; ``quiet`` says when the last job has ended). Results come back as ``ready(name, Result)``
on the GUI thread, tagged with the state version they were computed for; a result of any request
but a product's newest is dropped, so a view never shows a stale state.

Bursts (a slider drag) are coalesced: the first request computes at once; requests during a
computation, or before the event loop has caught up, only mark the products owed, and one
zero-delay timer then computes the newest state. ``hold`` defers everything until ``release``
(the window's first paint comes before its first simulation).
"""

from __future__ import annotations

import logging
import time
from collections import Counter
from collections.abc import Callable, Iterable
from concurrent.futures import ThreadPoolExecutor
from typing import Any

from PySide6.QtCore import QObject, QTimer, Signal

from springlab.app.compute.products import Product, Progress, Result
from springlab.model.work import CancelledError, CancelToken, cancellable

__all__ = ["Engine", "POOL_WORKERS"]

log = logging.getLogger(__name__)

#: Worker threads of the shared pool: one long diagram never holds up a short sweep, and the lesson's
#: two-core machines keep a core for the GUI thread's drawing.
POOL_WORKERS = 2


def _no_progress(fraction: float) -> None:
    """An inline computation is never cancelled and shows no progress."""


class _Slot:
    """What the engine knows of one product: whether and how it is wanted, its newest request and result."""

    def __init__(self, product: Product) -> None:
        self.product = product
        self.wanted = False
        self.once = False  # computed on request: no longer wanted once its result is handed out
        self.view: Any = None
        self.owed = False  # to be computed (or its result handed out again) at the next flush
        self.stale = True  # ``result`` is not (or no longer) for the current state and view
        self.request = 0  # number of the newest request; results of any other are dropped
        self.token: CancelToken | None = None  # of the request running in the pool
        self.pending = False
        self.result: Result | None = None
        self.inputs: tuple | None = None  # the values read by the newest request


class Engine(QObject):
    """Computes the wanted products of ``state`` (``session``, ``version``, ``edited``) and hands out results."""

    #: (name, Result): a product's newest result, on the GUI thread.
    ready = Signal(str, object)
    #: (name, fraction done) of a product computing in the pool.
    progressed = Signal(str, float)
    #: (name, message): the product's computation raised; the message names the exception's class.
    failed = Signal(str, str)
    #: (name, waiting): True while a product's result for the current state is being computed in the pool.
    pending_changed = Signal(str, bool)
    #: The pool's last job ended (computed, failed or cancelled at its checkpoint): nothing runs in the background.
    quiet = Signal()
    _finished = Signal(str, int, object, object)  # from a worker: name, request, Result or None, error or None
    _ended = Signal()  # from a worker: one job of the pool ended
    _progress = Signal(str, int, float)

    def __init__(self, state: Any, products: Iterable[Product], parent: QObject | None = None, *,
                 workers: int = POOL_WORKERS) -> None:
        super().__init__(parent)
        self._state = state
        self._slots = {p.name: _Slot(p) for p in products}
        self._pool = ThreadPoolExecutor(max_workers=workers, thread_name_prefix="springlab-engine")
        self._closed = False
        self._running = 0  # jobs submitted to the pool and not ended, cancelled ones included
        self._owed = False
        self._flushing = False
        self._held = False
        #: Results computed so far, by product (a result handed out again is not counted).
        self.computed: Counter[str] = Counter()
        #: While set, ``gate(name, session, progress)`` is called in the worker before a product computes, and
        #: a product runs inline only if ``inline_allowed(name, session)``: the app's start waits there for
        #: kernels that another process is compiling (``shell/features/first_start.py``).
        self.gate: Callable[[str, Any, Progress], None] | None = None
        self.inline_allowed: Callable[[str, Any], bool] | None = None
        self._timer = QTimer(self)
        self._timer.setSingleShot(True)
        self._timer.setInterval(0)
        self._timer.timeout.connect(self._turn)
        self._finished.connect(self._deliver)
        self._ended.connect(self._job_ended)
        self._progress.connect(self._report)
        state.edited.connect(self._edited)

    # -- what the views ask ----------------------------------------------------
    def want(self, name: str, view: Any = None) -> None:
        """Keep ``name`` computed for the current state and ``view`` (a plain value) until ``drop``."""
        slot = self._slot(name)
        if slot.wanted and _same(slot.view, view) and (slot.token is not None or slot.owed or not slot.stale):
            return  # computing for this state and view already, asked for, or its result is current
        slot.wanted = True
        if not _same(slot.view, view):
            slot.view = view
            self._invalidate(slot)
        slot.owed = True
        self._request()

    def compute_once(self, name: str, view: Any = None) -> None:
        """Compute ``name`` for the current state and ``view`` now (a Compute button), not again on later edits."""
        slot = self._slot(name)
        self._stop(slot)
        slot.view = view
        self._invalidate(slot)
        slot.wanted = slot.once = slot.owed = True
        self._set_pending(slot, True)  # from now: the result shown is not this request's
        self._request()

    def is_current(self, name: str) -> bool:
        """True when the newest result of ``name`` was computed from what the state holds now."""
        slot = self._slot(name)
        return slot.result is not None and slot.product.inputs(self._state.session) == slot.result.inputs

    def drop(self, name: str, *, forget: bool = False) -> None:
        """Stop computing ``name``: its running request is cancelled, its last result kept for a later ``want``.

        ``forget``: let go of the last result too (a closed panel holds nothing).
        """
        slot = self._slot(name)
        slot.wanted = slot.once = False
        slot.owed = False
        self._stop(slot)
        if forget:
            slot.result, slot.stale = None, True

    def refresh(self, name: str) -> None:
        """Compute ``name`` afresh even though nothing it reads changed (a view asked for its range again)."""
        slot = self._slot(name)
        self._invalidate(slot)
        if slot.wanted:
            self._request()

    def cancel(self, name: str) -> None:
        """The user's Cancel: stop ``name`` now; it is computed again at the next change of what it reads."""
        slot = self._slot(name)
        slot.owed = False
        slot.stale = True
        if slot.once:
            slot.wanted = slot.once = False
        self._stop(slot)

    @property
    def state(self) -> Any:
        """The state the engine computes for (views read and write it; the engine only reads it)."""
        return self._state

    @property
    def session(self) -> Any:
        """The state value the engine computes for now."""
        return self._state.session

    def result(self, name: str) -> Result | None:
        """The newest result handed out for ``name`` (possibly of an older state while a newer one computes)."""
        return self._slot(name).result

    def last_seconds(self, name: str) -> float:
        """How long the newest result of ``name`` took to compute (0 before the first)."""
        result = self._slot(name).result
        return result.seconds if result is not None else 0.0

    def is_pending(self, name: str) -> bool:
        return self._slot(name).pending

    def is_wanted(self, name: str) -> bool:
        return self._slot(name).wanted

    @property
    def running(self) -> int:
        """Jobs in the pool not yet ended; a cancelled one runs on to its next checkpoint, holding its arrays."""
        return self._running

    @property
    def busy(self) -> bool:
        """True while anything is owed, computing, or the event loop has not caught up with the last flush."""
        return (self._owed or self._timer.isActive() or any(s.pending for s in self._slots.values())
                or any(s.wanted and s.owed for s in self._slots.values()))

    # -- coalescing ----------------------------------------------------------------
    @property
    def held(self) -> bool:
        return self._held

    def hold(self) -> None:
        """Compute nothing until ``release``: requests meanwhile are remembered as one."""
        self._held = True

    def release(self) -> None:
        """End a hold (if any) and compute what is owed now."""
        self._held = False
        if self._owed and not self._flushing:
            self._flush()

    def shutdown(self) -> None:
        """Stop for good (the window closes): running requests are cancelled, nothing more is handed out."""
        self._closed = True
        self._timer.stop()
        for slot in self._slots.values():
            slot.wanted = False
            self._stop(slot)
        self._pool.shutdown(wait=False, cancel_futures=True)

    def _request(self) -> None:
        self._owed = True
        if self._held or self._closed:
            return
        if self._flushing or self._timer.isActive():
            if not self._timer.isActive():
                self._timer.start()
            return
        self._flush()

    def _turn(self) -> None:
        if self._owed and not self._held:
            self._flush()

    def _flush(self) -> None:
        self._owed = False
        self._flushing = True
        try:
            # In declared order, each slot read when its turn comes: a result drawn earlier in this
            # flush may ask for a later product (the main run moves the view the field is drawn in).
            for slot in self._slots.values():
                if slot.wanted and slot.owed:
                    slot.owed = False
                    self._start(slot)
        finally:
            self._flushing = False
            # Hold the next flush until the event loop has delivered what queued up during this one.
            self._timer.start()

    # -- computing ------------------------------------------------------------------
    def _edited(self, fields: frozenset[str]) -> None:
        touched = False
        doc = self._state.session
        for slot in self._slots.values():
            if fields.isdisjoint(slot.product.roots) or slot.product.inputs(doc) == slot.inputs:
                continue  # nothing it reads changed (a field beside the part it reads, say)
            self._invalidate(slot)
            touched = touched or slot.wanted
        if touched:
            self._request()

    def _invalidate(self, slot: _Slot) -> None:
        """What ``slot`` holds or computes is for an older state or view: a newer request replaces it."""
        slot.stale = True
        slot.request += 1
        if slot.token is not None:
            slot.token.cancel()
            slot.token = None  # still pending: the newer request follows at the next flush
        if slot.wanted:
            slot.owed = True
            if not self._closed and not slot.product.runs_inline(self._state.session, slot.view):
                self._set_pending(slot, True)  # from the edit on, what is shown is not the current state's

    def _stop(self, slot: _Slot) -> None:
        slot.request += 1
        if slot.token is not None:
            slot.token.cancel()
            slot.token = None
        self._set_pending(slot, False)

    def _start(self, slot: _Slot) -> None:
        if slot.token is not None:
            return  # already computing for the current state and view
        if not slot.stale and slot.result is not None:
            self.ready.emit(slot.product.name, slot.result)  # wanted again, nothing changed: no recompute
            return
        product, doc, view = slot.product, self._state.session, slot.view
        version, request = self._state.version, slot.request
        slot.inputs = product.inputs(doc)
        allowed = self.inline_allowed
        if product.runs_inline(doc, view) and (allowed is None or allowed(product.name, doc)):
            self._set_pending(slot, False)
            started = time.perf_counter()
            try:
                value = product.compute(doc, view, _no_progress)
            except Exception as error:
                _log_failure(product.name, error)
                self.failed.emit(product.name, _message(error))
                return
            self._hand_out(slot, Result(product.name, version, view, value, time.perf_counter() - started,
                                        slot.inputs))
            return
        token = CancelToken()
        slot.token = token
        self._set_pending(slot, True)
        self._running += 1
        self._pool.submit(self._work, product, request, doc, view, version, slot.inputs, token)

    def _work(self, *job) -> None:
        """In a worker thread: the job, then word to the GUI thread that it ended, whatever its outcome."""
        try:
            self._compute(*job)
        finally:
            self._ended.emit()

    def _job_ended(self) -> None:
        self._running -= 1
        if self._running == 0:
            self.quiet.emit()

    def _compute(self, product: Product, request: int, doc: Any, view: Any, version: int, inputs: tuple,
                 token: CancelToken) -> None:
        """Compute, then post the outcome to the GUI thread (dropped there if superseded)."""
        if token.cancelled:
            return

        def progress(fraction: float) -> None:
            if token.cancelled:
                raise CancelledError("cancelled")
            self._progress.emit(product.name, request, float(fraction))

        started = time.perf_counter()
        try:
            with cancellable(token, progress=progress):
                gate = self.gate
                if gate is not None:
                    gate(product.name, doc, progress)
                value = product.compute(doc, view, progress)
        except CancelledError:
            return
        except Exception as error:  # reported to the GUI, never raised in the worker
            _log_failure(product.name, error)
            if not token.cancelled:
                self._finished.emit(product.name, request, None, _message(error))
            return
        if not token.cancelled:
            result = Result(product.name, version, view, value, time.perf_counter() - started, inputs)
            self._finished.emit(product.name, request, result, None)

    def _deliver(self, name: str, request: int, result: Result | None, error: str | None) -> None:
        slot = self._slots[name]
        if request != slot.request or self._closed:
            return  # a newer request replaced it, or it was dropped or cancelled: never shown
        slot.token = None
        self._set_pending(slot, False)
        if error is not None:
            self.failed.emit(name, error)
        else:
            self._hand_out(slot, result)

    def _hand_out(self, slot: _Slot, result: Result) -> None:
        slot.result = result
        slot.stale = False
        if slot.once:
            slot.wanted = slot.once = False
        self.computed[slot.product.name] += 1
        self.ready.emit(slot.product.name, result)

    def _report(self, name: str, request: int, fraction: float) -> None:
        if request == self._slots[name].request:
            self.progressed.emit(name, fraction)

    def _set_pending(self, slot: _Slot, pending: bool) -> None:
        if slot.pending != pending:
            slot.pending = pending
            self.pending_changed.emit(slot.product.name, pending)

    def _slot(self, name: str) -> _Slot:
        try:
            return self._slots[name]
        except KeyError:
            raise KeyError(f"no product {name!r}; the engine computes {sorted(self._slots)}") from None


def _same(a: Any, b: Any) -> bool:
    """Equal view inputs (plain values: tuples, frozen dataclasses)."""
    return a is b or (type(a) is type(b) and bool(a == b))


def _log_failure(name: str, error: Exception) -> None:
    """A model's refusal in words (``ValueError``) is the panel's to show; anything else is a bug, logged."""
    if isinstance(error, ValueError):
        log.info("%s refused: %s", name, error)
    else:
        log.error("computing %s failed", name, exc_info=error)


def _message(error: Exception) -> str:
    return f"{type(error).__name__}: {error}"
