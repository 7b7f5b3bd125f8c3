"""Seeded trajectories: initial conditions the user placed, edited as part of the one state.

A ``SeedList`` validates seed edits and hands each one to the
``SimulationState`` as one undo step, on the same history as the
parameters. It knows nothing about plots: views listen to ``changed`` and
``selected``. The selection is the list's own: it is no part of the session.
"""

from __future__ import annotations

import dataclasses
import itertools

from psygnal import Signal

from springlab.app.state.history import History
from springlab.app.state.simulation import SimulationState
from springlab.app.state.value import Seed
from springlab.model.oscillator import check_finite

__all__ = ["Seed", "SeedList", "DIRECTIONS", "MAX_SEEDS"]

#: Most seeds at once; more would make every slider move slow.
MAX_SEEDS = 200
#: Which way from its start a seed is integrated.
DIRECTIONS = ("forward", "backward", "both")


class SeedList:
    """The ordered seeds of the phase plane: the state's ``seeds``, edited with undo."""

    changed = Signal()
    selected = Signal(object)  # a seed id, or None
    rejected = Signal(str)

    def __init__(self, state: SimulationState) -> None:
        self._state = state
        self.selected_id: int | None = None
        state.edited.connect(self._state_edited)

    # -- reading ----------------------------------------------------------
    @property
    def history(self) -> History:
        """The window's one history (parameters and seeds)."""
        return self._state.history

    @property
    def seeds(self) -> tuple[Seed, ...]:
        return self._state.seeds

    @property
    def _seeds(self) -> tuple[Seed, ...]:
        return self._state.seeds

    def __len__(self) -> int:
        return len(self._seeds)

    def __iter__(self):
        return iter(self._seeds)

    def get(self, seed_id: int) -> Seed:
        for seed in self._seeds:
            if seed.id == seed_id:
                return seed
        raise KeyError(f"no seed with id {seed_id}")

    # -- editing (each one undoable) ---------------------------------------
    def add(self, x0: float, v0: float, direction: str = "forward") -> Seed | None:
        """Add a seed at (x0, v0) in the first style no other seed uses; ``None`` if refused."""
        try:
            x0 = check_finite("x0", x0)
            v0 = check_finite("v0", v0)
            direction = self._check_direction(direction)
        except ValueError as error:
            self.rejected.emit(str(error))
            return None
        if len(self._seeds) >= MAX_SEEDS:
            self.rejected.emit(f"at most {MAX_SEEDS} seeds at once: delete or clear some first")
            return None
        used = {seed.style for seed in self._seeds}
        style = next(i for i in itertools.count() if i not in used)
        seed = Seed(x0, v0, direction, style, id=self._state.new_seed_id())
        self._push(f"Add seed at ({x0:.3g}, {v0:.3g})", (*self._seeds, seed))
        return seed

    def remove(self, seed_id: int) -> None:
        seed = self.get(seed_id)
        self._push(f"Delete seed at ({seed.x0:.3g}, {seed.v0:.3g})",
                   tuple(s for s in self._seeds if s.id != seed_id))

    def remove_selected(self) -> None:
        """Remove the selected seed (one undo step); nothing when none is selected."""
        if self.selected_id is not None:
            self.remove(self.selected_id)

    def clear(self) -> None:
        if self._seeds:
            self._push("Clear seeds", ())

    def edit(self, seed_id: int, **changes) -> bool:
        """Change x0, v0, direction or visible of one seed; returns whether it was accepted."""
        seed = self.get(seed_id)
        try:
            for name in ("x0", "v0"):
                if name in changes:
                    changes[name] = check_finite(name, changes[name])
            if "direction" in changes:
                changes["direction"] = self._check_direction(changes["direction"])
            updated = dataclasses.replace(seed, **changes)
        except (ValueError, TypeError) as error:
            self.rejected.emit(str(error))
            return False
        if updated != seed:
            what = "Show/hide seed" if set(changes) == {"visible"} else "Edit seed"
            self._push(what, tuple(updated if s.id == seed_id else s for s in self._seeds))
        return True

    def replace_all(self, seeds: list[tuple]) -> None:
        """Replace every seed at once (one undo step), e.g. when a session is opened.

        Each entry is (x0, v0, direction), styled in order, or
        (x0, v0, direction, style, visible) to keep saved colours and visibility.
        """
        new = []
        for order, entry in enumerate(seeds):
            x0, v0, direction, *rest = entry
            style, visible = (rest + [order, True][len(rest):])[:2] if rest else (order, True)
            new.append(Seed(check_finite("x0", x0), check_finite("v0", v0), self._check_direction(direction),
                            int(style), bool(visible), id=self._state.new_seed_id()))
        self._push("Replace seeds", tuple(new))

    def select(self, seed_id: int | None) -> None:
        if seed_id is not None and all(s.id != seed_id for s in self._seeds):
            seed_id = None
        if seed_id != self.selected_id:
            self.selected_id = seed_id
            self.selected.emit(seed_id)

    # -- internals ----------------------------------------------------------
    @staticmethod
    def _check_direction(direction: str) -> str:
        if direction not in DIRECTIONS:
            raise ValueError(f"direction must be one of {', '.join(DIRECTIONS)}; got {direction!r}")
        return direction

    def _push(self, text: str, after: tuple[Seed, ...]) -> None:
        self._state.set_seeds(after, text)

    def _state_edited(self, fields: frozenset[str]) -> None:
        if "seeds" not in fields:
            return
        seeds = self._state.seeds
        if self.selected_id is not None and all(s.id != self.selected_id for s in seeds):
            self.selected_id = None
            self.selected.emit(None)
        self.changed.emit()
