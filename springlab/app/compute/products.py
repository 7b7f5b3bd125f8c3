"""What the window computes, declared once: each product is a pure function of the state fields it reads.

A ``Product`` names the ``Session`` fields it reads, dotted down to
the part it uses ("run.t_end"; the engine recomputes it when one of them
changes), how to compute it from the state
value and the view's own input (a plot's visible region, a panel's grid),
and where it runs: on the GUI thread when cheap, else in the engine's
shared background pool. ``compute`` returns plain data (numpy arrays,
frozen dataclasses), never a Qt object, so it may run in any thread.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, Literal

__all__ = ["Product", "product", "Progress", "Result", "INLINE_COST"]

#: Reports the fraction done (0-1); raises the model's ``CancelledError`` once a newer request replaced this one.
Progress = Callable[[float], None]
#: Most work (in samples touched, weighted by the product) a product may do on the GUI thread:
#: about 5 ms, so a change stays far inside the 250 ms redraw budget with every panel open.
INLINE_COST = 50_000


@dataclass(frozen=True, eq=False)
class Product:
    """One thing the window shows, declared as data: what it reads, how it is made, where it runs.

    ``cost`` is "inline" (always on the GUI thread, before the change's
    event-loop turn ends), "background" (always in the pool) or a function
    ``(doc, view) -> float`` of the work in ``INLINE_COST`` units, so a
    short run draws at once and a long one goes to the pool.
    """

    name: str
    reads: tuple[str, ...]
    compute: Callable[[Any, Any, Progress], object]
    cost: Literal["inline", "background"] | Callable[[Any, Any], float] = "inline"
    #: What of the fields read the product depends on, when less than their values (the resonance
    #: curves read the oscillator but not its ω); by default the values at ``reads``.
    key: Callable[[Any], tuple] | None = None

    @property
    def roots(self) -> frozenset[str]:
        """The top-level state fields read: an edit of any other one leaves the product alone."""
        return frozenset(path.split(".", 1)[0] for path in self.reads)

    def inputs(self, doc: Any) -> tuple:
        """The values read from ``doc``: equal inputs, equal product."""
        if self.key is not None:
            return tuple(self.key(doc))
        values = []
        for path in self.reads:
            value = doc
            for part in path.split("."):
                value = getattr(value, part)
            values.append(value)
        return tuple(values)

    def runs_inline(self, doc: Any, view: Any) -> bool:
        if self.cost == "inline":
            return True
        if self.cost == "background":
            return False
        return self.cost(doc, view) <= INLINE_COST


def product(*, reads: tuple[str, ...], cost: Literal["inline", "background"] | Callable[[Any, Any], float]
            = "inline", name: str | None = None, key: Callable[[Any], tuple] | None = None,
            ) -> Callable[[Callable[[Any, Any, Progress], object]], Product]:
    """Declare the decorated ``compute(doc, view, progress)`` as a ``Product`` named after it."""
    def declare(compute: Callable[[Any, Any, Progress], object]) -> Product:
        return Product(name or compute.__name__, tuple(reads), compute, cost, key)

    return declare


@dataclass(frozen=True, eq=False)
class Result:
    """A product's value, the state version (and view input) it was computed for, and what it took [s]."""

    name: str
    version: int
    view: Any
    value: Any
    seconds: float = 0.0
    #: The product's inputs from the state it was computed for (``Product.inputs``).
    inputs: tuple = ()
