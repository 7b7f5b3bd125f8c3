"""Every product the window computes, in the order a flush computes them.

The main plots' frame comes first: drawing it may move the phase plane's
view, which the plane's layers after it are computed for.
"""

from __future__ import annotations

from springlab.app.compute.energy import energy
from springlab.app.compute.frame import frame
from springlab.app.compute.plane import equilibria, field, manifolds, nullclines
from springlab.app.compute.products import Product

__all__ = ["PRODUCTS"]

PRODUCTS: tuple[Product, ...] = (frame, field, nullclines, equilibria, manifolds, energy)
