"""Work that splits into independent starts, on up to ``WORKERS`` threads (the kernels release the GIL).

The calling thread waits for the workers, checking for Ctrl-C and Cancel
(:func:`~springlab.model.work.checkpoint`) and reporting progress, and
stops them on either.
"""

from __future__ import annotations

import os
import threading
from collections.abc import Callable
from concurrent.futures import ThreadPoolExecutor, wait

from .work import checkpoint

__all__ = ["WORKERS", "run_jobs", "StoppedError"]

#: Threads for work that splits into independent starts (the kernels release the GIL).
WORKERS = max(1, min(8, len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else os.cpu_count() or 1))


class StoppedError(Exception):
    """A worker saw the stop flag: the caller was interrupted or cancelled."""


def run_jobs(jobs: list[Callable[[Callable[[float], None]], object]], total: float) -> list[object]:
    """Run ``jobs`` on up to ``WORKERS`` threads; each calls ``tick(steps)`` between its slices.

    The calling thread waits, calling ``checkpoint`` with the fraction done
    every 50 ms, so Ctrl-C (delivered to the main thread) and Cancel reach
    it; it then sets a flag that makes every ``tick`` raise, and waits for
    the workers, which stop at their next slice. Results are in job order.
    """
    done = [0.0] * len(jobs)
    total = max(total, 1.0)
    if WORKERS == 1 or len(jobs) == 1:
        results = []
        for number, job in enumerate(jobs):
            def tick(steps: float, number: int = number) -> None:
                done[number] += steps
                checkpoint(sum(done) / total)
            results.append(job(tick))
        return results
    stop = threading.Event()

    def ticker(number: int) -> Callable[[float], None]:
        def tick(steps: float) -> None:
            done[number] += steps
            if stop.is_set():
                raise StoppedError
        return tick

    with ThreadPoolExecutor(max_workers=min(WORKERS, len(jobs)), thread_name_prefix="springlab-chaos") as pool:
        futures = [pool.submit(job, ticker(number)) for number, job in enumerate(jobs)]
        try:
            pending = set(futures)
            while pending:
                _, pending = wait(pending, timeout=0.05)
                checkpoint(sum(done) / total)
                for future in futures:  # a worker's error surfaces at once, not after the others finish
                    if future.done() and future.exception() is not None:
                        raise future.exception()
        except BaseException:
            stop.set()
            for future in futures:
                future.cancel()
            raise
        return [future.result() for future in futures]
