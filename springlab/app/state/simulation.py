"""The window's single source of truth: one ``Session`` value, edited through one Qt-free object.

Views never hold settings of their own. They call the setters here with
plain values (or ``set`` with a field's dotted path, as widgets bound by
name do); the state validates through the model and the document's own
checks, stores a new immutable value, counts a new ``version`` and says
which fields changed (``edited``). Invalid input is refused with a message
on ``rejected`` and leaves the state exactly as it was. Edits of what the
user made (parameters, laws, run settings, seeds, presets) are undo steps
on one plain-Python ``history``; how the window looks at them (phase-plane
options, views, theme, zoom, workspace, panel settings, slider ranges) is
not. A slider dragged, or a number typed key by key, is one step.
"""

from __future__ import annotations

import dataclasses
import itertools
from collections.abc import Mapping

from psygnal import Signal

from springlab.app.state.history import UNDO_LIMIT, History, Step
from springlab.app.state.presets import DEFAULT_PRESET, Preset
from springlab.app.state.value import UNDOABLE_FIELDS, Seed, Session, changed_fields
from springlab.document import ConstantRange, Display, OrbitSettings, PhaseOptions, ViewRecord
from springlab.model import Oscillator, RunSettings, parse_formula

__all__ = ["SimulationState", "MAX_INTERACTIVE_STEPS", "UNDO_LIMIT", "DrawWriteError"]

#: Most time steps the window runs per trajectory, so a redraw stays instant.
MAX_INTERACTIVE_STEPS = 200_000

OSCILLATOR_FIELDS = ("m", "k", "b", "A", "omega", "spring", "damping", "forcing", "constants")
RUN_FIELDS = ("x0", "v0", "t_end", "dt", "scheme")
LAW_FIELDS = ("spring", "damping", "forcing")
#: The value a constant gets when a formula first names it.
DEFAULT_CONSTANT = 1.0


#: What an orbit diagram may sweep besides the laws' named constants.
_SWEEPABLE = ("A", "omega", "b", "k", "m")


def _orbit_follows_laws(session: Session) -> Session:
    """An orbit diagram over a constant the laws no longer name sweeps the default parameter instead."""
    orbit = session.panels.orbit
    if orbit.parameter in _SWEEPABLE or orbit.parameter in session.oscillator.constants:
        return session
    orbit = dataclasses.replace(orbit, parameter=OrbitSettings().parameter, value_range=None)
    return session.replace(panels=dataclasses.replace(session.panels, orbit=orbit))


class DrawWriteError(RuntimeError):
    """A view wrote the state while drawing it: a draw only reads."""


class SimulationState:
    """Holds the window's ``Session`` value; every accepted edit goes through here."""

    #: The oscillator or the run changed: the motion must be computed again.
    changed = Signal()
    #: After every change of the value, with the frozenset of the ``Session`` fields that changed.
    edited = Signal(object)
    rejected = Signal(str)
    #: Everything replaced at once (a preset, an opened session): editors drop their drafts.
    replaced = Signal()
    #: With the ``Session`` of an opened session, before ``changed``: the window shows its look and views.
    restored = Signal(object)

    def __init__(self, preset: Preset = DEFAULT_PRESET) -> None:
        self._session = Session(preset.oscillator, preset.run, preset=preset.name)
        self._dropped: dict[str, float] = {}
        self._ids = itertools.count(1)
        self._drawing = 0
        #: Counts every stored change: a result computed for an older version is stale.
        self.version = 0
        #: The one undo history of parameters, laws, run settings, seeds and presets.
        self.history = History(self._restore_fields, UNDO_LIMIT)

    # -- reading ----------------------------------------------------------
    @property
    def session(self) -> Session:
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
        """The current value, which is the session document Save writes."""
        return self._session

    def get(self, path: str) -> object:
        """The value at a dotted field path: ``oscillator.k``, ``panels.basins.grid``, ``display.zoom``."""
        value: object = self._session
        for part in path.split("."):
            value = getattr(value, part)
        return value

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
        phase = session.phase
        if phase.field_time > run.t_end:  # the driven field is drawn within the run
            phase = dataclasses.replace(phase, field_time=run.t_end)
        self._edit(session.replace(oscillator=oscillator, run=run, phase=phase, preset=None),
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

    def set_panel(self, panel: str, **settings: object) -> bool:
        """Change a side panel's settings (``panels.<panel>``); refused in words when out of range."""
        panels = self._session.panels
        try:
            updated = dataclasses.replace(getattr(panels, panel), **settings)
        except (TypeError, ValueError) as error:
            self.rejected.emit(str(error))
            return False
        self._store(self._session.replace(panels=dataclasses.replace(panels, **{panel: updated})))
        return True

    def set_constant_range(self, name: str, low: float, high: float) -> bool:
        """Let constant ``name``'s slider cover low … high; refused in words when the range is not usable."""
        try:
            entry = ConstantRange(name, float(low), float(high))
        except (TypeError, ValueError) as error:
            self.rejected.emit(str(error))
            return False
        kept = tuple(r for r in self._session.constant_ranges if r.name != name)
        self._store(self._session.replace(constant_ranges=(*kept, entry)))
        return True

    def set_measurement(self, measurement: object) -> bool:
        """Show a recorded motion beside the model (``None``: none), lined up afresh; not an undo step.

        Refused in words (a session keeps at most ``MAX_SESSION_SAMPLES``), the state as it was.
        """
        panels = self._session.panels
        fit = dataclasses.replace(panels.fit, x_eq=None, t0=0.0)
        try:
            after = self._session.replace(measurement=measurement, panels=dataclasses.replace(panels, fit=fit))
        except (TypeError, ValueError) as error:
            self.rejected.emit(str(error))
            return False
        self._store(after)
        return True

    def set(self, path: str, value: object) -> bool:
        """Set the field at a dotted path (what a widget bound by name writes); returns whether accepted."""
        section, _, name = path.rpartition(".")
        if section in ("oscillator", "run"):
            return self.set_value(name, value)
        if section == "oscillator.constants":
            return self.set_value(name, value)
        if section == "phase":
            self.set_phase(**{name: value})
            return True
        if section == "display":
            self.set_display(**{name: value})
            return True
        if section.startswith("panels."):
            return self.set_panel(section.removeprefix("panels."), **{name: value})
        raise KeyError(f"no settable field {path!r}")

    @property
    def is_drawing(self) -> bool:
        """Whether a view is drawing the state now, when nothing may write it."""
        return self._drawing > 0

    def drawing(self) -> _Drawing:
        """A context in which the views draw: any write of the state inside it is a bug and raises."""
        return _Drawing(self)

    # -- whole values -----------------------------------------------------------
    def restore(self, session: Session) -> None:
        """Show an opened (fully validated) session: everything replaced, a fresh history."""
        self._validated_run(session.run)
        self._dropped.clear()
        self.history.clear()
        seeds = tuple(dataclasses.replace(seed, id=self.new_seed_id()) for seed in session.seeds)
        value = _orbit_follows_laws(session.replace(seeds=seeds))
        before, self._session = self._session, value
        self.version += 1
        self.restored.emit(value)  # the look and the views first, so the new motion is drawn into them
        self.changed.emit()
        self.edited.emit(changed_fields(before, value) | {"oscillator", "run"})
        self.replaced.emit()

    # -- internals ----------------------------------------------------------
    def _edit(self, after: Session, text: str, merge_key: str | None, *, always_changed: bool = False) -> None:
        before = self._session
        self._store(after, always_changed=always_changed)
        if after == before and [s.id for s in after.seeds] == [s.id for s in before.seeds]:
            return
        self.history.push(Step(text, {name: getattr(before, name) for name in UNDOABLE_FIELDS},
                               {name: getattr(after, name) for name in UNDOABLE_FIELDS}, merge_key))

    def _restore_fields(self, fields: Mapping[str, object]) -> None:
        self._store(self._session.replace(**fields))

    def _store(self, after: Session, *, always_changed: bool = False) -> None:
        """Make ``after`` the value; ``changed`` if the motion must be computed again, ``edited`` with the fields."""
        if self._drawing:
            raise DrawWriteError("the state was written while a view was drawing it")
        after = _orbit_follows_laws(after)
        fields = changed_fields(self._session, after)
        self._session = after
        if fields or always_changed:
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


class _Drawing:
    """While entered, the state refuses writes (``DrawWriteError``); nests."""

    def __init__(self, state: SimulationState) -> None:
        self._state = state

    def __enter__(self) -> SimulationState:
        self._state._drawing += 1
        return self._state

    def __exit__(self, *exc: object) -> None:
        self._state._drawing -= 1
