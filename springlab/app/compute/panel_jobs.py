"""A panel's computing: small jobs at once, big ones off the GUI thread, only the newest drawn.

A panel that redoes model work on every state change (the energy budget,
the scheme comparison) would freeze the window for a long run. ``PanelJobs``
takes the job and an estimate of its cost: a cheap job runs at once, so the
lesson's short runs draw in the same event-loop turn as before with no
"computing…" flicker; a costly one goes to the panel's own
``BackgroundRunner`` (one worker, newest job wins) and the panel shows a
pending state until ``done`` delivers the result in the GUI thread. A result
of any job but the newest is dropped, so stale parameters never reach the
screen.
"""

from __future__ import annotations

from collections.abc import Callable

from PySide6.QtCore import QObject, Signal

from springlab.app.compute.background import BackgroundRunner, JobContext

__all__ = ["PanelJobs", "INLINE_COST", "PENDING_OPACITY"]

#: Most work (in samples touched, weighted by the panel) a job may do on the GUI thread:
#: about 5 ms, so a change stays far inside the 250 ms redraw budget even with every panel open.
INLINE_COST = 50_000
#: Opacity of what a panel keeps on screen while its replacement is computed: visibly not current.
PENDING_OPACITY = 0.3


class _InlineContext:
    """What a job gets when it runs at once: it is never cancelled and reports no progress."""

    generation = 0
    cancelled = False

    def check(self) -> None:
        pass

    def progress(self, fraction: float) -> None:
        pass


class PanelJobs(QObject):
    """Runs a panel's jobs; ``done`` carries the newest job's result, ``pending_changed`` the waiting state."""

    done = Signal(object)
    failed = Signal(str)
    pending_changed = Signal(bool)

    def __init__(self, name: str, parent: QObject | None = None, inline_cost: float = INLINE_COST) -> None:
        super().__init__(parent)
        self.inline_cost = inline_cost
        self.pending = False
        self._runner = BackgroundRunner(name, self)
        self._runner.finished.connect(self._finished)
        self._runner.failed.connect(self._failed)

    def submit(self, job: Callable[[JobContext | _InlineContext], object], cost: float) -> bool:
        """Run ``job(context)``; True when it went to the worker (its result comes later by ``done``).

        A job at most ``inline_cost`` runs now and its result is delivered
        before this returns; any job still running in the worker is dropped.
        """
        if cost <= self.inline_cost:
            self._runner.cancel()  # an older background job must not land after this one
            self._set_pending(False)
            self.done.emit(job(_InlineContext()))
            return False
        self._runner.submit(job)
        self._set_pending(True)
        return True

    def cancel(self) -> None:
        """Drop the running job: nothing more is delivered until the next ``submit``."""
        self._runner.cancel()
        self._set_pending(False)

    def shutdown(self) -> None:
        self._runner.shutdown()
        self._set_pending(False)

    def _finished(self, generation: int, result: object) -> None:
        if not self._runner.is_current(generation):
            return  # a newer job was submitted (or this one cancelled): stale
        self._set_pending(False)
        self.done.emit(result)

    def _failed(self, generation: int, message: str) -> None:
        if not self._runner.is_current(generation):
            return
        self._set_pending(False)
        self.failed.emit(message)

    def _set_pending(self, pending: bool) -> None:
        if pending != self.pending:
            self.pending = pending
            self.pending_changed.emit(pending)
