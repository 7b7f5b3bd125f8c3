"""Every product the window computes, in the order a flush computes them.

The main plots' frame comes first: drawing it may move the phase plane's
view, which the plane's layers after it are computed for. The products that
read the main run (energy, spectrum) follow it and reuse its solution. The
measured points and the fit come last: they read no run.
"""

from __future__ import annotations

from springlab.app.compute.comparison_runs import comparison
from springlab.app.compute.energy import energy
from springlab.app.compute.fitting import model_fit
from springlab.app.compute.frame import frame
from springlab.app.compute.maps import basins, lyapunov, orbit_diagram, poincare
from springlab.app.compute.measured_motion import measured
from springlab.app.compute.plane import equilibria, field, manifolds, nullclines
from springlab.app.compute.products import Product
from springlab.app.compute.resonance import resonance
from springlab.app.compute.spectrum import spectrum_of

__all__ = ["PRODUCTS"]

PRODUCTS: tuple[Product, ...] = (frame, field, nullclines, equilibria, manifolds, energy, spectrum_of, resonance,
                                 poincare, comparison, orbit_diagram, basins, lyapunov, measured, model_fit)
