"""The amplitude spectrum of the main run's x(t), as a product.

It reads the run the main plots draw (simulated once for both, see
``runs.main_run``) and the share of it left out as the transient. An FFT
of a short run takes well under a millisecond, so it is drawn in the
change's own event-loop turn; a long one goes to the pool.
"""

from __future__ import annotations

from springlab.app.compute.products import Progress, product
from springlab.app.compute.runs import main_run
from springlab.app.state.value import Session
from springlab.model import Spectrum, spectrum

__all__ = ["spectrum_of", "SPECTRUM_WEIGHT"]

#: Cost per sample of a spectrum in the engine's inline units (an FFT touches each sample a few times).
SPECTRUM_WEIGHT = 0.2


@product(reads=("oscillator", "run", "panels.spectrum.skip_percent"), name="spectrum",
         cost=lambda doc, view: (doc.run.steps + 1) * SPECTRUM_WEIGHT)
def spectrum_of(doc: Session, view, progress: Progress) -> Spectrum | str:
    """The spectrum after the skipped share of the run, or why there is none (in words)."""
    solution = main_run(doc)
    duration = float(solution.t[-1] - solution.t[0]) if len(solution.t) > 1 else 0.0
    try:
        return spectrum(solution, skip=duration * doc.panels.spectrum.skip_percent / 100)
    except ValueError as error:
        return str(error)
