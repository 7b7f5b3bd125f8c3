"""A Compute row bound to one background job: progress, busy state, Cancel and the newest-wins rule in one place.

The chaos panels (orbit diagram, basins, Lyapunov exponent) each run one
long model call at a time. This object owns the worker and the row, so a
panel only says what to compute and what to show when the result, an error
or a Cancel comes; results of a job replaced by a newer one never reach it.
"""

from __future__ import annotations

from collections.abc import Callable

from PySide6.QtCore import QObject, Signal

from springlab.app.compute.background import BackgroundRunner, JobContext
from springlab.app.compute.model_progress import with_model_progress
from springlab.app.views.compute_row import ComputeRow

__all__ = ["ComputeJob"]


class ComputeJob(QObject):
    """Runs ``submit``'s model call in the background and reports only the newest job's outcome.

    ``done(key, result)``: the call returned ``result`` for the ``key`` given to ``submit``;
    ``failed(message)``: it raised (the message names the exception's class);
    ``cancelled()``: the row's Cancel button or ``cancel()`` stopped it.
    The constructor connects the row's Compute button to ``start`` and these signals to the callables given.
    """

    done = Signal(object, object)
    failed = Signal(str)
    cancelled = Signal()

    def __init__(self, name: str, row: ComputeRow, parent: QObject | None = None, *, start: Callable[[], object],
                 done: Callable[[object, object], object], failed: Callable[[str], object],
                 cancelled: Callable[[], object]) -> None:
        super().__init__(parent)
        self.row = row
        self.runner = BackgroundRunner(name, self)
        self.runner.finished.connect(self._finished)
        self.runner.failed.connect(self._failed)
        self.runner.progressed.connect(self._progressed)
        row.compute.clicked.connect(start)
        row.cancel.clicked.connect(self.cancel)
        self.done.connect(done)
        self.failed.connect(failed)
        self.cancelled.connect(cancelled)

    @property
    def busy(self) -> bool:
        return self.row.busy

    def submit(self, call: Callable[[], object], key: object = None) -> None:
        """Run ``call()`` in the worker, its model checkpoints moving the progress bar; a running job is dropped."""
        self.row.set_busy(True)

        def job(context: JobContext) -> tuple[object, object]:
            return key, with_model_progress(context, call)

        self.runner.submit(job)

    def cancel(self) -> None:
        """Stop the running job (it ends at the model's next slice) and tell the panel."""
        self.runner.cancel()
        self.row.set_busy(False)
        self.cancelled.emit()

    def shutdown(self) -> None:
        """Stop for good: the window is closing."""
        self.runner.shutdown()
        self.row.set_busy(False)

    def _progressed(self, generation: int, fraction: float) -> None:
        if self.runner.is_current(generation):
            self.row.set_progress(fraction)

    def _finished(self, generation: int, outcome: tuple[object, object]) -> None:
        if self.runner.is_current(generation):
            self.row.set_busy(False)
            self.done.emit(*outcome)

    def _failed(self, generation: int, message: str) -> None:
        if self.runner.is_current(generation):
            self.row.set_busy(False)
            self.failed.emit(message)
