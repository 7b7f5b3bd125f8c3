"""The one immutable value the window shows: oscillator, run, seeds, phase-plane options, views and look.

Every view draws from a ``SessionState``; edits make a new one (through
``SimulationState``, which validates and says which fields changed). Saving a
session is turning it into the file's ``Session`` (``to_session``); opening
one is the reverse (``from_session``), seeds numbered afresh.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable, Iterable
from dataclasses import dataclass, field

from springlab.model import Oscillator, RunSettings
from springlab.session import Display, PhaseOptions, SeedRecord, Session, ViewRecord

__all__ = ["Seed", "SessionState", "UNDOABLE_FIELDS", "to_session", "from_session", "changed_fields"]

#: The fields an undo step restores: what the user made, not how the window looks at it.
UNDOABLE_FIELDS = ("oscillator", "run", "seeds", "preset")


@dataclass(frozen=True)
class Seed:
    """One initial condition (x0, v0) and how to draw it; ``id`` names it for as long as it lives."""

    id: int
    x0: float
    v0: float
    direction: str = "forward"
    style: int = 0
    visible: bool = True


@dataclass(frozen=True)
class SessionState:
    """Everything the window shows, as one value; the session file is this without the seeds' ids."""

    oscillator: Oscillator
    run: RunSettings
    seeds: tuple[Seed, ...] = ()
    phase: PhaseOptions = field(default_factory=PhaseOptions)
    display: Display = field(default_factory=Display)
    time_view: ViewRecord | None = None
    phase_view: ViewRecord | None = None
    #: The preset the state still equals, or ``None`` once edited.
    preset: str | None = None

    def replace(self, **fields: object) -> SessionState:
        return dataclasses.replace(self, **fields)


def changed_fields(before: SessionState, after: SessionState) -> frozenset[str]:
    """The names of the fields whose values differ."""
    return frozenset(f.name for f in dataclasses.fields(SessionState)
                     if getattr(before, f.name) != getattr(after, f.name))


def to_session(state: SessionState) -> Session:
    """The session document of ``state``: the same values, seeds without their ids."""
    return Session(
        oscillator=state.oscillator,
        run=state.run,
        seeds=tuple(SeedRecord(s.x0, s.v0, s.direction, s.style, s.visible) for s in state.seeds),
        time_view=state.time_view,
        phase_view=state.phase_view,
        # A field time past a run shortened since is drawn at the run's end, and saved so.
        phase=dataclasses.replace(state.phase, field_time=min(state.phase.field_time, state.run.t_end)),
        display=state.display,
        preset=state.preset,
    )


def from_session(session: Session, new_id: Callable[[], int]) -> SessionState:
    """The state of a (validated) session, each seed given a fresh id by ``new_id``."""
    return SessionState(
        oscillator=session.oscillator,
        run=RunSettings(session.run.x0, session.run.v0, session.run.t_end, session.run.dt, session.run.scheme),
        seeds=_numbered(session.seeds, new_id),
        phase=session.phase,
        display=session.display,
        time_view=session.time_view,
        phase_view=session.phase_view,
        preset=session.preset,
    )


def _numbered(records: Iterable[SeedRecord], new_id: Callable[[], int]) -> tuple[Seed, ...]:
    return tuple(Seed(new_id(), r.x0, r.v0, r.direction, r.style, r.visible) for r in records)
