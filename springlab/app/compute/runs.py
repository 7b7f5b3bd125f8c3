"""The main run of a state, simulated once however many products read it.

The main plots' frame, the energy budget and the recording all start from
the same ``simulate`` call. ``main_run`` keeps the newest few runs by their
inputs (oscillator and run settings), so a product computed after the frame
for the same state reuses its solution instead of integrating again; it is
safe to call from the engine's worker threads.
"""

from __future__ import annotations

import threading

from springlab.app.state.value import Session
from springlab.model import Solution, simulate

__all__ = ["main_run", "KEPT_RUNS"]

#: Runs kept: the current state's and the one before (a product still computing for it).
KEPT_RUNS = 2

_lock = threading.Lock()
_kept: list[tuple[tuple, Solution]] = []


def main_run(doc: Session) -> Solution:
    """``simulate`` of ``doc``'s oscillator and run settings, reused while they stay the same."""
    key = (doc.oscillator, doc.run)
    with _lock:
        for inputs, solution in _kept:
            if inputs == key:
                return solution
    run = doc.run
    solution = simulate(doc.oscillator, run.x0, run.v0, run.t_end, run.dt, run.scheme)
    with _lock:
        _kept.insert(0, (key, solution))
        del _kept[KEPT_RUNS:]
    return solution
