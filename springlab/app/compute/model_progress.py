"""A model call inside a background job, reporting the model's own progress and stopping on Cancel.

The model's long functions (orbit diagrams, basins, Lyapunov exponents) call
``checkpoint(fraction)`` between slices. ``BackgroundRunner`` already stops
them when a newer job comes or Cancel is pressed; this scope also passes
their fraction done to the job's ``progress``, so a panel's progress bar
moves while one long call runs.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import TypeVar

from springlab.app.compute.background import JobContext
from springlab.model.work import cancellable

__all__ = ["with_model_progress"]

T = TypeVar("T")


def with_model_progress(context: JobContext, call: Callable[[], T]) -> T:
    """``call()`` with the model's checkpoints reporting to ``context.progress`` and cancelled with the job."""
    with cancellable(context.token, progress=context.progress):
        return call()
