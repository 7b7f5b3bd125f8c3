"""The main run of a state, simulated once however many products read it.

The main plots' frame, the energy budget and the recording all start from
the same ``simulate`` call. ``main_run`` remembers the newest few runs by
their inputs (oscillator and run settings), so a product computed after the
frame for the same state reuses its solution instead of integrating again;
it is safe to call from the engine's worker threads.

It remembers a run without keeping it: a run lives as long as a product or
a view holds it (the frame the plots show holds the current one). A long
run of a state left behind (hundreds of thousands of samples, megabytes) is
freed as soon as the plots show another, not when later runs push it out.
"""

from __future__ import annotations

import threading
import weakref

from springlab.app.state.value import Session
from springlab.model import Solution, simulate

__all__ = ["main_run", "KEPT_RUNS"]

#: Runs remembered by their inputs, newest first (each only while something else holds it).
KEPT_RUNS = 4

_lock = threading.Lock()
_remembered: list[tuple[tuple, weakref.ReferenceType[Solution]]] = []


def main_run(doc: Session) -> Solution:
    """``simulate`` of ``doc``'s oscillator and run settings, reused while its solution is in use."""
    key = (doc.oscillator, doc.run)
    with _lock:
        for inputs, reference in _remembered:
            solution = reference()
            if inputs == key and solution is not None:
                return solution
    run = doc.run
    solution = simulate(doc.oscillator, run.x0, run.v0, run.t_end, run.dt, run.scheme)
    with _lock:
        alive = [(inputs, reference) for inputs, reference in _remembered
                 if inputs != key and reference() is not None]
        _remembered[:] = [(key, weakref.ref(solution)), *alive[:KEPT_RUNS - 1]]
    return solution
