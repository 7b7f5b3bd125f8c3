"""The value the window shows is the session document itself; this names its parts for the app.

A ``Seed`` is the document's ``SeedRecord``; its ``id`` names it while the
window runs and is no part of its value. ``UNDOABLE_FIELDS`` are what an
undo step restores: what the user made, not how the window looks at it.
"""

from __future__ import annotations

import dataclasses

from springlab.document import SeedRecord as Seed
from springlab.document import Session

__all__ = ["Seed", "Session", "UNDOABLE_FIELDS", "changed_fields"]

#: The fields an undo step restores: what the user made, not how the window looks at it.
UNDOABLE_FIELDS = ("oscillator", "run", "seeds", "preset")

_FIELD_NAMES = tuple(f.name for f in dataclasses.fields(Session))


def changed_fields(before: Session, after: Session) -> frozenset[str]:
    """The names of the fields whose values differ (a seed's id counts: the views key curves by it)."""
    changed = {name for name in _FIELD_NAMES if getattr(before, name) != getattr(after, name)}
    if "seeds" not in changed and [s.id for s in before.seeds] != [s.id for s in after.seeds]:
        changed.add("seeds")
    return frozenset(changed)
