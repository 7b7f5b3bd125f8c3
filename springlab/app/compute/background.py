"""Run slow work (sweeping frequencies, long sections) off the GUI thread.

A ``BackgroundRunner`` runs one job at a time in a worker thread. Each job
gets a generation number; submitting a new job cancels the previous one, and
results of any job but the newest are dropped, so stale parameters never
reach the screen. A cancelled job also stops inside the model: the job runs
under the model's ``cancellable`` scope, so a long sweep or section ends at
its next slice (a fraction of a second) instead of running to the end.
Results, progress and errors
come back as Qt signals, delivered in the GUI thread.
"""

from __future__ import annotations

import logging
import threading
from collections.abc import Callable
from concurrent.futures import ThreadPoolExecutor

from PySide6.QtCore import QObject, Signal

from springlab.model.work import CancelledError, CancelToken, cancellable

__all__ = ["BackgroundRunner", "Cancelled", "JobContext"]

log = logging.getLogger(__name__)


class Cancelled(Exception):  # noqa: N818 - a signal to stop, not an error
    """Raised inside a job by ``JobContext.check`` once a newer job was submitted."""


class _JobToken(CancelToken):
    """The model's cancel token of one job: cancelled once a newer job is submitted or ``cancel()`` runs."""

    def __init__(self, context: JobContext) -> None:
        super().__init__()
        self._context = context

    @property
    def cancelled(self) -> bool:
        return super().cancelled or self._context.cancelled


class JobContext:
    """Handed to a job: report progress and check for cancellation between chunks."""

    def __init__(self, runner: BackgroundRunner, generation: int) -> None:
        self._runner = runner
        self.generation = generation
        #: The model's cancel token of this job, for a ``cancellable`` scope opened inside the job.
        self.token: CancelToken = _JobToken(self)

    @property
    def cancelled(self) -> bool:
        return self._runner._cancelled(self.generation)

    def check(self) -> None:
        if self.cancelled:
            raise Cancelled

    def progress(self, fraction: float) -> None:
        self.check()
        self._runner.progressed.emit(self.generation, float(fraction))


class BackgroundRunner(QObject):
    """One worker thread; the newest job wins."""

    finished = Signal(int, object)
    failed = Signal(int, str)
    progressed = Signal(int, float)

    def __init__(self, name: str, parent: QObject | None = None) -> None:
        super().__init__(parent)
        self._executor = ThreadPoolExecutor(max_workers=1, thread_name_prefix=f"springlab-{name}")
        self._lock = threading.Lock()
        self._generation = 0
        self._cancel_below = 0
        self._closed = False
        self.busy = False

    @property
    def generation(self) -> int:
        return self._generation

    def _cancelled(self, generation: int) -> bool:
        with self._lock:
            return generation < self._cancel_below or generation != self._generation

    def submit(self, job: Callable[[JobContext], object]) -> int:
        """Run ``job(context)`` in the worker; returns its generation number (-1 once shut down)."""
        if self._closed:
            return -1
        with self._lock:
            self._generation += 1
            generation = self._generation
        self.busy = True
        context = JobContext(self, generation)

        def run() -> None:
            if context.cancelled:
                return
            try:
                with cancellable(context.token):
                    result = job(context)
            except (Cancelled, CancelledError):
                return
            except Exception as error:  # reported to the GUI, never raised in the worker
                log.exception("background job failed")
                if not context.cancelled:
                    self.failed.emit(generation, f"{type(error).__name__}: {error}")
                return
            if not context.cancelled:
                self.finished.emit(generation, result)

        self._executor.submit(run)
        return generation

    def cancel(self) -> None:
        """Drop the running and queued jobs."""
        with self._lock:
            self._cancel_below = self._generation + 1
        self.busy = False

    def is_current(self, generation: int) -> bool:
        return not self._cancelled(generation)

    def shutdown(self) -> None:
        self._closed = True
        self.cancel()
        self._executor.shutdown(wait=False, cancel_futures=True)
