"""A view's use of one engine product: wanted while the view is shown, its outcomes for that product only.

Every panel that shows a computed product holds one ``Subscription`` per
product instead of a worker of its own: it says ``want`` (with its own
input, such as a grid or the orbits clicked) while on screen and ``drop``
when hidden, and draws what ``ready`` brings.
"""

from __future__ import annotations

from typing import Any

from PySide6.QtCore import QObject, Signal

from springlab.app.compute.engine import Engine
from springlab.app.compute.products import Result

__all__ = ["Subscription"]


class Subscription(QObject):
    """``engine``'s signals for the product ``name`` alone, and the calls a view makes about it."""

    #: The product's newest result (a ``Result``: version, view input, value).
    ready = Signal(object)
    failed = Signal(str)
    progressed = Signal(float)
    pending_changed = Signal(bool)

    def __init__(self, engine: Engine, name: str, parent: QObject | None = None) -> None:
        super().__init__(parent)
        self.engine = engine
        self.name = name
        engine.ready.connect(self._ready)
        engine.failed.connect(self._failed)
        engine.progressed.connect(self._progressed)
        engine.pending_changed.connect(self._pending)

    def want(self, view: Any = None) -> None:
        self.engine.want(self.name, view)

    def drop(self) -> None:
        self.engine.drop(self.name)

    def cancel(self) -> None:
        self.engine.cancel(self.name)

    @property
    def wanted(self) -> bool:
        return self.engine.is_wanted(self.name)

    @property
    def pending(self) -> bool:
        return self.engine.is_pending(self.name)

    @property
    def result(self) -> Result | None:
        return self.engine.result(self.name)

    def _ready(self, name: str, result: Result) -> None:
        if name == self.name:
            self.ready.emit(result)

    def _failed(self, name: str, message: str) -> None:
        if name == self.name:
            self.failed.emit(message)

    def _progressed(self, name: str, fraction: float) -> None:
        if name == self.name:
            self.progressed.emit(fraction)

    def _pending(self, name: str, waiting: bool) -> None:
        if name == self.name:
            self.pending_changed.emit(waiting)
