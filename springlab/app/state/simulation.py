"""The window's single source of truth: the current oscillator and run settings.

Views never hold parameters of their own. They call the setters here with
plain numbers; the state validates through the model, stores an immutable
value and emits ``changed`` once. Invalid input is refused with a message on
``rejected`` and leaves the state exactly as it was.
"""

from __future__ import annotations

import dataclasses

from PySide6.QtCore import QObject, Signal

from springlab.app.state.presets import DEFAULT_PRESET, Preset
from springlab.model import Oscillator, RunSettings, parse_formula

__all__ = ["SimulationState", "MAX_INTERACTIVE_STEPS"]

#: Most time steps the window runs per trajectory, so a redraw stays instant.
MAX_INTERACTIVE_STEPS = 200_000

OSCILLATOR_FIELDS = ("m", "k", "b", "A", "omega", "spring", "damping", "forcing", "constants")
RUN_FIELDS = ("x0", "v0", "t_end", "dt", "scheme")
LAW_FIELDS = ("spring", "damping", "forcing")
#: The value a constant gets when a formula first names it.
DEFAULT_CONSTANT = 1.0


class SimulationState(QObject):
    """Holds an ``Oscillator`` and ``RunSettings``; emits ``changed`` on every accepted edit."""

    changed = Signal()
    rejected = Signal(str)
    replaced = Signal()  # everything replaced at once (a preset, an opened session): editors drop their drafts

    def __init__(self, preset: Preset = DEFAULT_PRESET, parent: QObject | None = None) -> None:
        super().__init__(parent)
        self._oscillator = preset.oscillator
        self._run = preset.run
        self._preset_name: str | None = preset.name
        self._dropped: dict[str, float] = {}

    @property
    def oscillator(self) -> Oscillator:
        return self._oscillator

    @property
    def run(self) -> RunSettings:
        return self._run

    @property
    def preset_name(self) -> str | None:
        """The preset the state still equals, or ``None`` once edited."""
        return self._preset_name

    @property
    def steps(self) -> int:
        return self._run.steps

    def value(self, name: str) -> float | str:
        """The current value of any oscillator or run field, or of a law's own constant, by name."""
        if name in OSCILLATOR_FIELDS:
            return getattr(self._oscillator, name)
        if name in self._oscillator.constants:
            return self._oscillator.constants[name]
        return getattr(self._run, name)

    def set_value(self, name: str, value: float | str) -> bool:
        """Set one field, or one of the laws' constants; returns whether it was accepted."""
        if name in self._oscillator.constants:
            return self.update(constants={**self._oscillator.constants, name: value})
        return self.update(**{name: value})

    def set_laws(self, **laws: str) -> bool:
        """Set force laws, declaring the constants they name and dropping those no law uses any more.

        A new name starts at the value it had when last dropped in this
        session, else at ``DEFAULT_CONSTANT``; the user then moves its slider.
        """
        try:
            texts = {name: laws.get(name, getattr(self._oscillator, name)) for name in LAW_FIELDS}
            names = {constant for law, text in texts.items() for constant in parse_formula(law, text).constant_names()}
        except ValueError as error:
            self.rejected.emit(str(error))
            return False
        current = self._oscillator.constants
        constants = {name: current.get(name, self._dropped.get(name, DEFAULT_CONSTANT)) for name in sorted(names)}
        accepted = self.update(**laws, constants=constants)
        if accepted:
            self._dropped.update({name: value for name, value in current.items() if name not in names})
        return accepted

    def update(self, **values: object) -> bool:
        """Set several fields at once (one ``changed``), or refuse them all."""
        unknown = set(values) - set(OSCILLATOR_FIELDS) - set(RUN_FIELDS)
        if unknown:
            raise KeyError(f"unknown field(s) {sorted(unknown)}; known: {OSCILLATOR_FIELDS + RUN_FIELDS}")
        osc_values = {k: v for k, v in values.items() if k in OSCILLATOR_FIELDS}
        run_values = {k: v for k, v in values.items() if k in RUN_FIELDS}
        try:
            oscillator = dataclasses.replace(self._oscillator, **osc_values) if osc_values else self._oscillator
            run = self._validated_run(dataclasses.replace(self._run, **run_values)) if run_values else self._run
        except ValueError as error:
            self.rejected.emit(str(error))
            return False
        if oscillator == self._oscillator and run == self._run:
            return True
        self._oscillator, self._run = oscillator, run
        self._preset_name = None
        self.changed.emit()
        return True

    def apply_preset(self, preset: Preset) -> None:
        """Replace everything with a preset's values."""
        self._oscillator, self._run = preset.oscillator, preset.run
        self._preset_name = preset.name
        self.changed.emit()
        self.replaced.emit()

    @staticmethod
    def _validated_run(run: RunSettings) -> RunSettings:
        """A run the window can draw live: valid (``RunSettings`` checks itself) and within the step limit."""
        run = RunSettings(run.x0, run.v0, run.t_end, run.dt, run.scheme)
        try:
            run.steps_within(MAX_INTERACTIVE_STEPS)
        except ValueError as error:
            raise ValueError(f"{error} (the most the window draws live)") from None
        return run
