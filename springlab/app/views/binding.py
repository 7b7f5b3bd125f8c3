"""Widgets bound to state fields by name, so no panel writes its own two-way sync.

``autoconnect(root, state, {"poincare_periods": "panels.poincare.periods"})``
finds each named child of ``root`` and ties it to the field at that dotted
path (the shape of glue's ``autoconnect``): a user edit calls
``state.set(path, value)``; a refused value puts the state's value back in
the widget; a state change writes the widget with its signals blocked, so
nothing feeds back. Spin boxes, check boxes, combo boxes (by item data) and
pairs of line edits (a range) are understood.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping

from PySide6.QtCore import QSignalBlocker
from PySide6.QtWidgets import QAbstractSpinBox, QCheckBox, QComboBox, QDoubleSpinBox, QLineEdit, QSpinBox, QWidget

from springlab.app.state.simulation import SimulationState

__all__ = ["Binding", "bind", "bind_range", "autoconnect"]


class Binding:
    """One editor tied to one state field: ``read``/``write`` convert, ``signal`` reports user edits."""

    def __init__(self, widget: QWidget, state: SimulationState, path: str, read: Callable[[], object],
                 write: Callable[[object], None], signals: tuple) -> None:
        self.widget, self.state, self.path = widget, state, path
        self._read, self._write = read, write
        self._field = path.split(".")[0]
        for signal in signals:
            signal.connect(self._edited)
        state.edited.connect(self._state_edited)
        widget.destroyed.connect(self._disconnect)
        widget._state_binding = self  # lives as long as its widget: the state holds only a weak reference
        self.show()

    def show(self) -> None:
        """Write the state's value into the widget, silently, if it shows another."""
        value = self.state.get(self.path)
        if self._read() != value:
            with QSignalBlocker(self.widget):
                self._write(value)

    def _edited(self, *_: object) -> None:
        try:
            value = self._read()
        except ValueError as error:  # text that is no value: said in words, the state keeps its own
            self.state.rejected.emit(str(error))
            self.show()
            return
        if value != self.state.get(self.path) and not self.state.set(self.path, value):
            self.show()

    def _state_edited(self, fields: frozenset[str]) -> None:
        if self._field in fields:
            self.show()

    def _disconnect(self, *_: object) -> None:
        self.state.edited.disconnect(self._state_edited)


def bind(widget: QWidget, state: SimulationState, path: str) -> Binding:
    """Tie ``widget`` to the state field at ``path`` (the widget's kind chooses how it reads and writes)."""
    if isinstance(widget, QCheckBox):
        return Binding(widget, state, path, widget.isChecked, lambda v: widget.setChecked(bool(v)),
                       (widget.toggled,))
    if isinstance(widget, QComboBox):
        def write(value: object) -> None:
            index = widget.findData(value)
            if index >= 0:
                widget.setCurrentIndex(index)
        return Binding(widget, state, path, lambda: widget.itemData(widget.currentIndex()), write,
                       (widget.currentIndexChanged,))
    if isinstance(widget, QSpinBox | QDoubleSpinBox):
        return Binding(widget, state, path, widget.value, widget.setValue, (widget.valueChanged,))
    if isinstance(widget, QAbstractSpinBox):
        raise TypeError(f"{widget.objectName()}: spin boxes other than QSpinBox and QDoubleSpinBox are not bound")
    raise TypeError(f"{widget.objectName()}: no binding for a {type(widget).__name__}")


def bind_range(low: QLineEdit, high: QLineEdit, state: SimulationState, path: str, what: str) -> Binding:
    """Tie two line edits to a ``(from, to)`` field that may be ``None`` (both empty: the app chooses)."""

    def read() -> tuple[float, float] | None:
        texts = (low.text().strip(), high.text().strip())
        if not any(texts):
            return None
        try:
            values = tuple(float(text) for text in texts)
        except ValueError:
            raise ValueError(f"{what} needs two numbers, from and to; got {texts[0]!r} and {texts[1]!r}") from None
        if not all(math.isfinite(v) for v in values):
            raise ValueError(f"{what} needs finite numbers; got {texts[0]!r} and {texts[1]!r}")
        return values

    def write(value: object) -> None:
        pair = value if isinstance(value, tuple) else ("", "")
        for edit, item in zip((low, high), pair, strict=True):
            with QSignalBlocker(edit):
                edit.setText(item if isinstance(item, str) else f"{item:.6g}")

    binding = Binding(low, state, path, read, write, (low.editingFinished, high.editingFinished))
    high.destroyed.connect(binding._disconnect)
    return binding


def autoconnect(root: QWidget, state: SimulationState, bindings: Mapping[str, str]) -> dict[str, Binding]:
    """Bind each child of ``root`` named in ``bindings`` (objectName → dotted path); a missing name is a bug."""
    bound = {}
    for name, path in bindings.items():
        widget = root.findChild(QWidget, name)
        if widget is None:
            raise LookupError(f"{type(root).__name__} has no widget named {name!r} to bind to {path}")
        bound[name] = bind(widget, state, path)
    return bound
