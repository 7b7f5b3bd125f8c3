"""The window's single source of truth: one ``SessionState`` value, edited through one object.

Views never hold parameters of their own. They call the setters here with
plain values; the state validates through the model, stores a new immutable
value and says which fields changed (``edited``). Invalid input is refused
with a message on ``rejected`` and leaves the state exactly as it was. Edits
of what the user made (parameters, laws, run settings, seeds, presets) are
undo steps on one ``undo_stack``; how the window looks at them (phase-plane
options, views, theme, zoom) is not. A slider dragged, or a number typed key
by key, is one step.
"""

from __future__ import annotations

import dataclasses
import itertools
import time

from PySide6.QtCore import QObject, Signal
from PySide6.QtGui import QUndoCommand, QUndoStack

from springlab.app.state.presets import DEFAULT_PRESET, Preset
from springlab.app.state.value import UNDOABLE_FIELDS, Seed, SessionState, changed_fields, from_session, to_session
from springlab.model import Oscillator, RunSettings, parse_formula
from springlab.session import Display, PhaseOptions, Session, ViewRecord

__all__ = ["SimulationState", "MAX_INTERACTIVE_STEPS", "UNDO_LIMIT"]

#: Most time steps the window runs per trajectory, so a redraw stays instant.
MAX_INTERACTIVE_STEPS = 200_000
#: Undo steps kept; older ones are forgotten, so a lesson-long session does not grow.
UNDO_LIMIT = 500
#: Edits of the same fields closer together than this [s] are one undo step (a slider drag).
MERGE_WINDOW = 1.5

OSCILLATOR_FIELDS = ("m", "k", "b", "A", "omega", "spring", "damping", "forcing", "constants")
RUN_FIELDS = ("x0", "v0", "t_end", "dt", "scheme")
LAW_FIELDS = ("spring", "damping", "forcing")
#: The value a constant gets when a formula first names it.
DEFAULT_CONSTANT = 1.0


class _Edit(QUndoCommand):
    """One undo step: the undoable fields before and after; undo restores them, leaving the look alone."""

    def __init__(self, owner: SimulationState, text: str, before: SessionState, after: SessionState,
                 merge_key: str | None) -> None:
        super().__init__(text)
        self._owner = owner
        self._before = {name: getattr(before, name) for name in UNDOABLE_FIELDS}
        self._after = {name: getattr(after, name) for name in UNDOABLE_FIELDS}
        self._merge_key = merge_key
        self._time = time.monotonic()
        self._pushed = False

    def absorb(self, after: SessionState, merge_key: str | None) -> bool:
        """Take ``after`` into this step if it edits the same field within ``MERGE_WINDOW``; True if it did.

        Merged here rather than by ``QUndoStack``'s ``mergeWith``: there each merged
        command is a new Python object that Qt deletes but PySide keeps alive, with
        the two values it holds, so a slider drag leaked one per step.
        """
        now = time.monotonic()
        if merge_key is None or merge_key != self._merge_key or now - self._time > MERGE_WINDOW:
            return False
        self._after = {name: getattr(after, name) for name in UNDOABLE_FIELDS}
        self._time = now
        return True

    def redo(self) -> None:
        if not self._pushed:  # the state is already ``after`` when the edit is pushed
            self._pushed = True
            return
        self._owner._store(self._owner.session.replace(**self._after))

    def undo(self) -> None:
        self._owner._store(self._owner.session.replace(**self._before))


class SimulationState(QObject):
    """Holds the window's ``SessionState``; every accepted edit goes through here."""

    #: The oscillator or the run changed: the motion must be computed again.
    changed = Signal()
    #: After every change of the value, with the frozenset of the ``SessionState`` fields that changed.
    edited = Signal(object)
    rejected = Signal(str)
    #: Everything replaced at once (a preset, an opened session): editors drop their drafts.
    replaced = Signal()
    #: With the ``SessionState`` of an opened session, before ``changed``: the window shows its look and views.
    restored = Signal(object)

    def __init__(self, preset: Preset = DEFAULT_PRESET, parent: QObject | None = None) -> None:
        super().__init__(parent)
        self._session = SessionState(preset.oscillator, preset.run, preset=preset.name)
        self._dropped: dict[str, float] = {}
        self._ids = itertools.count(1)
        #: Incremented on every stored change: results say which state they were computed for.
        self.version = 0
        self.undo_stack = QUndoStack(self)
        self.undo_stack.setUndoLimit(UNDO_LIMIT)

    # -- reading ----------------------------------------------------------
    @property
    def session(self) -> SessionState:
        """The whole current value."""
        return self._session

    @property
    def oscillator(self) -> Oscillator:
        return self._session.oscillator

    @property
    def run(self) -> RunSettings:
        return self._session.run

    @property
    def seeds(self) -> tuple[Seed, ...]:
        return self._session.seeds

    @property
    def phase(self) -> PhaseOptions:
        return self._session.phase

    @property
    def display(self) -> Display:
        return self._session.display

    @property
    def preset_name(self) -> str | None:
        """The preset the state still equals, or ``None`` once edited."""
        return self._session.preset

    @property
    def steps(self) -> int:
        return self._session.run.steps

    def value(self, name: str) -> float | str:
        """The current value of any oscillator or run field, or of a law's own constant, by name."""
        osc = self._session.oscillator
        if name in OSCILLATOR_FIELDS:
            return getattr(osc, name)
        if name in osc.constants:
            return osc.constants[name]
        return getattr(self._session.run, name)

    def to_session(self) -> Session:
        """The current value as a session document (what Save writes)."""
        return to_session(self._session)

    # -- the oscillator and the run (undoable) --------------------------------
    def set_value(self, name: str, value: float | str) -> bool:
        """Set one field, or one of the laws' constants; returns whether it was accepted."""
        if name in self._session.oscillator.constants:
            return self._update({"constants": {**self._session.oscillator.constants, name: value}}, name)
        return self._update({name: value}, name)

    def set_laws(self, **laws: str) -> bool:
        """Set force laws, declaring the constants they name and dropping those no law uses any more.

        A new name starts at the value it had when last dropped in this
        session, else at ``DEFAULT_CONSTANT``; the user then moves its slider.
        """
        osc = self._session.oscillator
        try:
            texts = {name: laws.get(name, getattr(osc, name)) for name in LAW_FIELDS}
            names = {constant for law, text in texts.items() for constant in parse_formula(law, text).constant_names()}
        except ValueError as error:
            self.rejected.emit(str(error))
            return False
        current = osc.constants
        constants = {name: current.get(name, self._dropped.get(name, DEFAULT_CONSTANT)) for name in sorted(names)}
        accepted = self._update({**laws, "constants": constants}, None, text="Change the force laws")
        if accepted:
            self._dropped.update({name: value for name, value in current.items() if name not in names})
        return accepted

    def update(self, **values: object) -> bool:
        """Set several fields at once (one ``changed``, one undo step), or refuse them all."""
        return self._update(values, None)

    def _update(self, values: dict[str, object], merge_key: str | None, text: str = "") -> bool:
        unknown = set(values) - set(OSCILLATOR_FIELDS) - set(RUN_FIELDS)
        if unknown:
            raise KeyError(f"unknown field(s) {sorted(unknown)}; known: {OSCILLATOR_FIELDS + RUN_FIELDS}")
        osc_values = {k: v for k, v in values.items() if k in OSCILLATOR_FIELDS}
        run_values = {k: v for k, v in values.items() if k in RUN_FIELDS}
        session = self._session
        try:
            oscillator = dataclasses.replace(session.oscillator, **osc_values) if osc_values else session.oscillator
            run = self._validated_run(dataclasses.replace(session.run, **run_values)) if run_values else session.run
        except ValueError as error:
            self.rejected.emit(str(error))
            return False
        if oscillator == session.oscillator and run == session.run:
            return True
        self._edit(session.replace(oscillator=oscillator, run=run, preset=None),
                   text or f"Change {', '.join(sorted(values))}", merge_key)
        return True

    def apply_preset(self, preset: Preset) -> None:
        """Replace the oscillator and run with a preset's values (one undo step); the seeds stay."""
        after = self._session.replace(oscillator=preset.oscillator, run=preset.run, preset=preset.name)
        # ``changed`` even when its values are the ones shown: a preset's view is fitted afresh.
        self._edit(after, f"Preset {preset.name}", None, always_changed=True)
        self.replaced.emit()

    # -- seeds (undoable) -------------------------------------------------
    def new_seed_id(self) -> int:
        return next(self._ids)

    def set_seeds(self, seeds: tuple[Seed, ...], text: str) -> None:
        """Replace the seeds (validated by ``SeedList``) as one undo step."""
        self._edit(self._session.replace(seeds=tuple(seeds)), text, None)

    # -- how the window looks (not undoable) ---------------------------------
    def set_phase(self, **options: object) -> None:
        """Change phase-plane options (field, density, scaled, nullclines, equilibria, manifolds, field_time)."""
        self._store(self._session.replace(phase=dataclasses.replace(self._session.phase, **options)))

    def set_display(self, **options: object) -> None:
        """Change the theme name or the presentation zoom."""
        self._store(self._session.replace(display=dataclasses.replace(self._session.display, **options)))

    def set_view(self, which: str, view: ViewRecord | None) -> None:
        """Record a plot's visible ranges (``which``: "time" or "phase")."""
        if which not in ("time", "phase"):
            raise KeyError(f"no plot {which!r}: the views are 'time' and 'phase'")
        self._store(self._session.replace(**{f"{which}_view": view}))

    # -- whole values -----------------------------------------------------------
    def restore(self, session: Session) -> None:
        """Show an opened (fully validated) session: everything replaced, a fresh history."""
        self._dropped.clear()
        self.undo_stack.clear()
        value = from_session(session, self.new_seed_id)
        self._validated_run(value.run)
        before, self._session = self._session, value
        self.version += 1
        self.restored.emit(value)  # the look and the views first, so the new motion is drawn into them
        self.changed.emit()
        self.edited.emit(changed_fields(before, value) | {"oscillator", "run"})
        self.replaced.emit()

    # -- internals ----------------------------------------------------------
    def _edit(self, after: SessionState, text: str, merge_key: str | None, *, always_changed: bool = False) -> None:
        before = self._session
        self._store(after, always_changed=always_changed)
        if after == before:
            return
        stack = self.undo_stack
        top = stack.command(stack.index() - 1) if stack.index() == stack.count() > 0 else None
        if isinstance(top, _Edit) and stack.cleanIndex() != stack.index() and top.absorb(after, merge_key):
            return  # the same field again within the window: one step (never past the saved point)
        stack.push(_Edit(self, text, before, after, merge_key))

    def _store(self, after: SessionState, *, always_changed: bool = False) -> None:
        """Make ``after`` the value; ``changed`` if the motion must be computed again, ``edited`` with the fields."""
        fields = changed_fields(self._session, after)
        self._session = after
        if fields:
            self.version += 1
        if always_changed or "oscillator" in fields or "run" in fields:
            self.changed.emit()
        if fields:
            self.edited.emit(fields)

    @staticmethod
    def _validated_run(run: RunSettings) -> RunSettings:
        """A run the window can draw live: valid (``RunSettings`` checks itself) and within the step limit."""
        run = RunSettings(run.x0, run.v0, run.t_end, run.dt, run.scheme)
        try:
            run.steps_within(MAX_INTERACTIVE_STEPS)
        except ValueError as error:
            raise ValueError(f"{error} (the most the window draws live)") from None
        return run
