"""An imported measurement in the session file (version 3): embedded as read, each array on one line.

The recording's times [s] and values (x [m] or a [m/s²]) are written
exactly (shortest round-trip floats), with where it came from and what was
assumed reading it, so a session opens elsewhere without the CSV file.
Reading checks every sample (a finite number within ``MAX_MAGNITUDE``, at
most ``MAX_SESSION_SAMPLES``) and names the first one refused by its index.
"""

from __future__ import annotations

import json
import math
import uuid
from typing import Any

import numpy as np

from springlab.document import MAX_SESSION_SAMPLES
from springlab.model import Measurement, RecordingError
from springlab.session.checks import MAX_MAGNITUDE, _integer, _object, _power, _shown, _text
from springlab.session.format import SessionError

__all__ = ["measurement_dict", "measurement_of", "with_arrays_on_one_line"]


def measurement_dict(measurement: Measurement) -> dict[str, Any]:
    """The recording as it was read: its times and values (SI) as arrays, where it came from, what was assumed."""
    return {"quantity": measurement.quantity, "t": measurement.t.tolist(), "values": measurement.values.tolist(),
            "source": measurement.source, "notes": list(measurement.notes), "skipped": measurement.skipped}


def with_arrays_on_one_line(document: dict[str, Any]) -> str:
    """``document`` as indented JSON, a measurement's arrays one line each (indented: a line per sample)."""
    arrays = {}
    if "measurement" in document:
        for key in ("t", "values"):
            mark = f"springlab-array-{uuid.uuid4().hex}"
            arrays[json.dumps(mark)] = json.dumps(document["measurement"][key], separators=(",", ":"),
                                                  allow_nan=False)
            document["measurement"][key] = mark
    text = json.dumps(document, indent=2, ensure_ascii=False, allow_nan=False) + "\n"
    for mark, array in arrays.items():
        text = text.replace(mark, array, 1)
    return text


def _samples(value: object, path: str) -> np.ndarray:
    """A list of finite numbers, at most ``MAX_SESSION_SAMPLES``, as a float array."""
    if not isinstance(value, list):
        raise SessionError(path, f"must be a list of numbers, got {_shown(value)}")
    if len(value) > MAX_SESSION_SAMPLES:
        raise SessionError(path, f"may hold at most {MAX_SESSION_SAMPLES:,} samples, got {len(value):,}")
    for index, item in enumerate(value):
        if isinstance(item, bool) or not isinstance(item, int | float) or (
                isinstance(item, float) and not math.isfinite(item)):
            raise SessionError(f"{path}[{index}]", f"must be a finite number, got {_shown(item)}")
    try:
        array = np.array(value, dtype=float)
    except OverflowError:  # an integer past the float range
        index = next(i for i, item in enumerate(value) if isinstance(item, int) and abs(item) > 1e308)
        raise SessionError(f"{path}[{index}]", f"must be a finite number, got {_shown(value[index])}") from None
    too_large = np.flatnonzero(np.abs(array) > MAX_MAGNITUDE)
    if too_large.size:
        limit = _power(MAX_MAGNITUDE)
        raise SessionError(f"{path}[{too_large[0]}]", f"must be from -{limit} to {limit}, got "
                                                      f"{_shown(value[too_large[0]])}")
    return array


def measurement_of(value: object, path: str) -> Measurement:
    """The ``Measurement`` a file's ``measurement`` object describes; ``SessionError`` naming the field."""
    obj = _object(value, path, ("quantity", "t", "values"), ("source", "notes", "skipped"))
    quantity = _text(obj["quantity"], f"{path}.quantity", ("x", "a"))
    t = _samples(obj["t"], f"{path}.t")
    values = _samples(obj["values"], f"{path}.values")
    notes = obj.get("notes", [])
    if not isinstance(notes, list) or len(notes) > 64:
        raise SessionError(f"{path}.notes", f"must be a short list of texts, got {_shown(notes)}")
    try:
        return Measurement(t, **{quantity: values}, source=_text(obj.get("source", ""), f"{path}.source"),
                           notes=tuple(_text(note, f"{path}.notes[{i}]") for i, note in enumerate(notes)),
                           skipped=_integer(obj.get("skipped", 0), f"{path}.skipped", 0, 10**9))
    except RecordingError as error:
        raise SessionError(path, str(error)) from None
