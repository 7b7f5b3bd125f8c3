"""Undo and redo over the one state, in plain Python.

Each step holds the undoable fields of the value before and after one edit.
Edits of the same field within ``MERGE_WINDOW`` seconds join the step on top
(a slider dragged, a number typed key by key, is one step), never across the
point the session was last saved at. ``changed`` tells menus to update.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field

from psygnal import Signal

__all__ = ["History", "Step", "UNDO_LIMIT", "MERGE_WINDOW"]

#: Undo steps kept; older ones are forgotten, so a lesson-long session does not grow.
UNDO_LIMIT = 500
#: Edits of the same fields closer together than this [s] are one undo step (a slider drag).
MERGE_WINDOW = 1.5


@dataclass
class Step:
    """One undo step: what it is called, and the fields before and after it."""

    text: str
    before: Mapping[str, object]
    after: Mapping[str, object]
    merge_key: str | None = None
    time: float = field(default_factory=lambda: time.monotonic())


class History:
    """A list of steps and a cursor; ``restore`` is called with the fields to put back."""

    changed = Signal()

    def __init__(self, restore: Callable[[Mapping[str, object]], None], limit: int = UNDO_LIMIT) -> None:
        self._restore = restore
        self._limit = limit
        self._steps: list[Step] = []
        self._index = 0
        self._clean: int | None = 0

    # -- reading ----------------------------------------------------------
    def count(self) -> int:
        return len(self._steps)

    def index(self) -> int:
        """How many steps are done (the cursor)."""
        return self._index

    def can_undo(self) -> bool:
        return self._index > 0

    def can_redo(self) -> bool:
        return self._index < len(self._steps)

    def undo_text(self) -> str:
        return self._steps[self._index - 1].text if self.can_undo() else ""

    def redo_text(self) -> str:
        return self._steps[self._index].text if self.can_redo() else ""

    def is_clean(self) -> bool:
        """Whether the value is the one last marked clean (saved or opened)."""
        return self._clean == self._index

    # -- editing ----------------------------------------------------------
    def push(self, step: Step) -> None:
        """Record ``step`` (already applied), or fold it into the top step when it edits the same field."""
        top = self._steps[self._index - 1] if self._index == len(self._steps) and self._index else None
        if (top is not None and step.merge_key is not None and step.merge_key == top.merge_key
                and step.time - top.time <= MERGE_WINDOW and self._clean != self._index):
            top.after, top.time = step.after, step.time
            self.changed.emit()
            return
        del self._steps[self._index:]
        if self._clean is not None and self._clean > self._index:
            self._clean = None  # the saved value can no longer be reached
        self._steps.append(step)
        if len(self._steps) > self._limit:
            del self._steps[0]
            self._clean = None if self._clean in (None, 0) else self._clean - 1
        self._index = len(self._steps)
        self.changed.emit()

    def undo(self) -> None:
        if self.can_undo():
            self._index -= 1
            self._restore(self._steps[self._index].before)
            self.changed.emit()

    def redo(self) -> None:
        if self.can_redo():
            self._index += 1
            self._restore(self._steps[self._index - 1].after)
            self.changed.emit()

    def clear(self) -> None:
        self._steps.clear()
        self._index = 0
        self._clean = 0
        self.changed.emit()

    def mark_clean(self) -> None:
        self._clean = self._index
        self.changed.emit()
