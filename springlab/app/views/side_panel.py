"""What every side panel is: a plot, a status line, controls bound to ``panels.*`` and products it shows.

A side panel (resonance, Poincaré, basins, orbit diagram, spectrum, and the
classroom's energy and scheme comparison) draws
engine products and nothing else: it never calls the model. Products it
``follow``s are wanted while the panel is on screen and let go of (their
result too) when it is hidden or tabbed behind another dock, so a hidden
panel computes nothing and holds nothing. Products it computes on request
(a Compute button) keep their result until the next request.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import pyqtgraph as pg
from PySide6.QtWidgets import QDockWidget, QVBoxLayout, QWidget

from springlab.app.compute.engine import Engine
from springlab.app.compute.products import Result
from springlab.app.drawing.plot_style import apply_theme, configure_plot
from springlab.app.drawing.theme import Theme
from springlab.app.views.compute_row import ComputeRow
from springlab.app.views.status_label import StatusLabel
from springlab.app.views.subscription import Subscription

__all__ = ["SidePanel", "PENDING_OPACITY"]

#: Opacity of what a panel keeps on screen while its replacement is computed: visibly not current.
PENDING_OPACITY = 0.3


class SidePanel(QWidget):
    """The skeleton: ``plot`` over the subclass's controls, an optional Compute row, then ``status``.

    ``status=False``: the panel says what it computes in a note over its plot (the short bottom docks)
    and has no status line. ``by_visibility=False``: whoever holds the panel says when it is on screen
    (``set_active``), as the classroom feature does for the tabs it tracks itself.
    """

    def __init__(self, engine: Engine, theme: Theme, prefix: str, labels: tuple[str, str], tip: str,
                 parent: QWidget | None = None, *, status: bool = True, by_visibility: bool = True) -> None:
        super().__init__(parent)
        self.setObjectName(f"{prefix}_panel")
        self.engine = engine
        self._state = engine.state
        self.theme = theme
        self.prefix = prefix
        self.active = False
        self._by_visibility = by_visibility
        self._followed: dict[str, Subscription] = {}
        self._products: list[Subscription] = []
        self._dock: QDockWidget | None = None
        self._closed = False  # closed down since it was last on screen
        self.plot = pg.PlotWidget(self)
        configure_plot(self.plot, f"{prefix}_plot", *labels)
        self.plot.setToolTip(tip)
        if status:
            self.status = StatusLabel(self)
            self.status.setObjectName(f"{prefix}_status")
        self.row: ComputeRow | None = None
        self.body = QVBoxLayout(self)
        self.body.setContentsMargins(0, 0, 0, 0)
        self.body.addWidget(self.plot, 1)

    @property
    def state(self):
        return self._state

    # -- products -----------------------------------------------------------------
    def subscribe(self, name: str, ready: Callable[[Result], object], failed: Callable[[str], object],
                  *, follow: bool = False) -> Subscription:
        """Draw ``name``'s results with ``ready``; a followed product is wanted while the panel is shown."""
        product = Subscription(self.engine, name, self)
        self._products.append(product)
        product.ready.connect(ready)
        product.failed.connect(failed)
        if follow:
            self._followed[name] = product
        return product

    @property
    def pending(self) -> bool:
        """True while a product of the panel computes in the pool: what is on screen is not yet the current state's."""
        return any(product.pending for product in self._products)

    def compute_row(self, product: Subscription, text: str, tip: str, start: Callable[[], object],
                    cancelled: Callable[[], object]) -> ComputeRow:
        """A Compute / progress / Cancel row for ``product``, computed on request by ``start``."""
        row = ComputeRow(self.prefix if self.prefix != "spectrum" else "spectrum_lyapunov", text, tip, self)
        row.compute.clicked.connect(start)
        row.cancel.clicked.connect(lambda: (product.cancel(), row.set_busy(False), cancelled()))
        product.pending_changed.connect(row.set_busy)
        product.progressed.connect(row.set_progress)
        self.row = row
        return row

    def view_of(self, name: str) -> Any:
        """The panel's own input to the followed product ``name`` (None unless a subclass has one)."""
        return None

    def want(self, name: str) -> None:
        """Ask again for the followed product ``name`` (its view input changed), if the panel is shown."""
        if self.active:
            self._followed[name].want(self.view_of(name))

    def set_active(self, shown: bool) -> None:
        """On screen the panel shows its products for the current state; hidden it computes and holds nothing.

        Its dock closed, also what it computed on request goes; that dock may have been behind another's
        tab (the panel already inactive) when it was closed.
        """
        if shown != self.active:
            self.active = shown
            for name, product in self._followed.items():
                if shown:
                    product.want(self.view_of(name))
                else:
                    self.engine.drop(name, forget=True)
            if not shown:
                self.release()
        if shown:
            self._closed = False
        elif not self._closed and self._dock is not None and self._dock.isHidden():
            self._closed = True
            self.close_down()

    def release(self) -> None:
        """Drop what the followed products drew (a subclass clears its items)."""

    def close_down(self) -> None:
        """The dock was closed (not tabbed behind): a subclass lets go of what it computed on request too."""

    # -- look and visibility -----------------------------------------------------------
    def set_theme(self, theme: Theme) -> None:
        self.theme = theme
        apply_theme(self.plot, theme)
        self.restyle()

    def restyle(self) -> None:
        """Pens and brushes of the subclass's items in ``self.theme``."""

    def showEvent(self, event) -> None:
        super().showEvent(event)
        if not self._by_visibility:
            return
        dock = self.parentWidget()
        if isinstance(dock, QDockWidget) and dock is not self._dock:
            self._dock = dock  # a dock tabbed behind another stays visible: its visibilityChanged says so
            dock.visibilityChanged.connect(self.set_active)
        self.set_active(True)

    def hideEvent(self, event) -> None:
        super().hideEvent(event)
        if self._by_visibility:
            self.set_active(False)

    def shutdown(self) -> None:
        """The window closes: nothing more is wanted."""
        for name in self._followed:
            self.engine.drop(name, forget=True)
