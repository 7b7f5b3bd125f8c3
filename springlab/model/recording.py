"""A recorded motion of a real spring: times with positions (a motion sensor, video) or accelerations (a phone).

``Measurement`` is the data a fit compares the model with. It is built from
arrays or read from the CSV a sensor's software exports
(``Measurement.from_csv``, see :mod:`springlab.model.recording_csv`); either
way its samples are finite, in time order, in SI units.
"""

from __future__ import annotations

import os
from dataclasses import dataclass

import numpy as np

from .recording_csv import RecordingError, Table, read_table

__all__ = ["Measurement", "RecordingError", "MAX_RECORDING_SAMPLES", "MIN_RECORDING_SAMPLES"]

#: Most samples one recording may hold: hours of a 100 Hz sensor.
MAX_RECORDING_SAMPLES = 2_000_000
#: Fewest samples a recording needs to say anything about an oscillation.
MIN_RECORDING_SAMPLES = 8


def _array(name: str, values: object) -> np.ndarray:
    try:
        array = np.array(values, dtype=float)
    except (TypeError, ValueError):
        raise RecordingError(f"{name} must be a sequence of real numbers") from None
    if array.ndim != 1:
        raise RecordingError(f"{name} must be a 1-D sequence of numbers; got shape {array.shape}")
    if array.size > MAX_RECORDING_SAMPLES:
        raise RecordingError(f"{name} may hold at most {MAX_RECORDING_SAMPLES:,} samples; got {array.size:,}")
    return array


@dataclass(frozen=True, eq=False)
class Measurement:
    """A recorded motion: times ``t`` [s] and either positions ``x`` [m] or accelerations ``a`` [m/s²].

    Give exactly one of ``x`` and ``a``. On construction, rows whose time or
    value is NaN are dropped (counted in ``skipped``), the rest put in time
    order (a recording's times may come unsorted and unevenly spaced);
    infinite values, too few samples (``MIN_RECORDING_SAMPLES``) or no time
    span are refused with ``RecordingError`` (a ``ValueError``). ``source``
    says where the data came from and ``notes`` what was assumed reading it.
    """

    t: np.ndarray
    x: np.ndarray | None = None
    a: np.ndarray | None = None
    source: str = ""
    notes: tuple[str, ...] = ()
    skipped: int = 0

    def __post_init__(self) -> None:
        if (self.x is None) == (self.a is None):
            raise RecordingError("a Measurement holds positions x or accelerations a: give exactly one of them")
        quantity = "x" if self.x is not None else "a"
        t = _array("t", self.t)
        values = _array(quantity, getattr(self, quantity))
        if t.shape != values.shape:
            raise RecordingError(f"t and {quantity} must be of equal length; got {t.size} and {values.size}")
        if np.isinf(t).any() or np.isinf(values).any():
            which = "t" if np.isinf(t).any() else quantity
            raise RecordingError(f"{which} must hold finite numbers (NaN marks a missing sample); got infinity")
        keep = ~(np.isnan(t) | np.isnan(values))
        dropped = int(t.size - np.count_nonzero(keep))
        t, values = t[keep], values[keep]
        if t.size < MIN_RECORDING_SAMPLES:
            raise RecordingError(f"a measurement needs at least {MIN_RECORDING_SAMPLES} samples; got {t.size}")
        order = np.argsort(t, kind="stable")
        t, values = t[order], values[order]
        if not t[-1] > t[0]:
            raise RecordingError(f"all {t.size} samples are at the same time t = {t[0]:g} s: a motion needs a span")
        for array in (t, values):
            array.flags.writeable = False
        object.__setattr__(self, "t", t)
        object.__setattr__(self, quantity, values)
        object.__setattr__(self, "notes", tuple(self.notes))
        object.__setattr__(self, "skipped", int(self.skipped) + dropped)

    @property
    def quantity(self) -> str:
        """"x" for a position recording, "a" for an accelerometer's."""
        return "x" if self.x is not None else "a"

    @property
    def values(self) -> np.ndarray:
        """The recorded quantity, x [m] or a [m/s²], one per time."""
        return self.x if self.x is not None else self.a

    @property
    def duration(self) -> float:
        """Time from the first sample to the last [s]."""
        return float(self.t[-1] - self.t[0])

    def __len__(self) -> int:
        return len(self.t)

    @classmethod
    def from_csv(cls, path: str | os.PathLike, *, time: str | int | None = None, value: str | int | None = None,
                 time_unit: str | None = None, value_unit: str | None = None) -> Measurement:
        """Read a CSV or text export of Vernier, PASCO, phyphox, Tracker or a spreadsheet.

        The header picks the columns and units (``t (s)``, ``Time (s)``,
        ``x (cm)``, ``Position (m)``, ``Acceleration x (m/s^2)``; s, ms;
        m, cm, mm); ``time``, ``value`` (a label or 0-based index),
        ``time_unit`` and ``value_unit`` override it where it is unclear.
        A position column is preferred to an acceleration column. Raises
        ``RecordingError`` naming the line and what was expected.
        """
        table = read_table(path, time=time, value=value, time_unit=time_unit, value_unit=value_unit)
        return cls.from_table(table, os.path.basename(os.fspath(path)))

    @classmethod
    def from_table(cls, table: Table, name: str) -> Measurement:
        """The measurement of a table ``read_table`` read from the file ``name``; ``RecordingError`` names it."""
        source = f"{name}: '{table.time_label}' and '{table.value_label}'"
        try:
            return cls(table.t, **{table.quantity: table.values}, source=source, notes=table.notes,
                       skipped=table.skipped)
        except RecordingError as error:
            raise RecordingError(f"{name}: {error}") from None
