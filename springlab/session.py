"""The session document (``*.springlab.json``): a plain value, its JSON form, and strict loading.

Pure Python over ``springlab.model``: no Qt, so the whole format is unit-testable
and a command line can check a file before any window exists. Loading never
trusts the file: every field is checked for type, range and finiteness, sizes
are capped, and the first problem raises one ``SessionError`` naming the field
path (``seeds[3].x0``) and what is allowed. Nothing is ever unpickled or
evaluated. The window side (``springlab.app.files.session_file``) turns a window into
a ``Session`` and back, and supplies the app's limits as ``SessionLimits``.
"""

from __future__ import annotations

import dataclasses
import json
import math
import os
import uuid
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

import springlab
from springlab.document import (
    MAX_SESSION_SAMPLES,
    BasinsSettings,
    ComparisonSettings,
    ConstantRange,
    Display,
    FitSettings,
    OrbitSettings,
    PanelSettings,
    PhaseOptions,
    PlaybackSettings,
    PoincareSettings,
    RunRecord,
    SeedRecord,
    Session,
    SpectrumSettings,
    ViewRecord,
)
from springlab.model import SCHEMES, Measurement, Oscillator, RecordingError
from springlab.model.formula import check_constant_name
from springlab.model.oscillator import MAX_CONSTANTS
from springlab.model.run import RunSettings
from springlab.regular_files import open_regular

__all__ = [
    "FORMAT",
    "VERSION",
    "SUFFIX",
    "MAX_FILE_BYTES",
    "MAX_TEXT",
    "SessionError",
    "SessionLimits",
    "SeedRecord",
    "RunRecord",
    "ViewRecord",
    "PhaseOptions",
    "Display",
    "Session",
    "to_dict",
    "dumps",
    "from_dict",
    "loads",
    "read_session",
]

#: The value of the document's ``format`` key: says what the file is.
FORMAT = "springlab-session"
#: The format version this code writes; it reads exactly the versions in ``KNOWN_VERSIONS``.
VERSION = 3
#: Version 1 lacks the panels' settings, the constants' slider ranges and the workspace; version 2 the
#: measurement and the Fit panel's settings: they take defaults.
KNOWN_VERSIONS = (1, 2, 3)
#: File name ending of a session.
SUFFIX = ".springlab.json"
#: Largest measurement embedded: its two arrays of up to ``MAX_SESSION_SAMPLES`` numbers, 25 bytes each.
MAX_MEASUREMENT_BYTES = 2 * MAX_SESSION_SAMPLES * 25
#: Largest file loaded. 200 seeds take about 30 kB, so 1 MB is generous for the rest, and a
#: mistaken or hostile file (a data dump, a disk image) is refused before it is read.
MAX_FILE_BYTES = 1_000_000 + MAX_MEASUREMENT_BYTES
#: Longest string field (a preset name, a law formula).
MAX_TEXT = 500
#: Largest magnitude accepted for a view limit: beyond it pyqtgraph's ticks break down.
MAX_VIEW = 1e12
#: Largest magnitude accepted for a parameter, a law's constant, a start or a run's length: far
#: above any spring-mass lesson, and far enough below the float range that what the views and the
#: analysis compute from it (m·ω², k·x over the plot, a slider position) never overflows.
MAX_MAGNITUDE = 1e12
#: Largest seed style index (a palette slot; colours repeat with dashes beyond the palette).
MAX_STYLE = 9999


class SessionError(ValueError):
    """A session file that cannot be used: ``path`` names the field, ``problem`` says what is allowed."""

    def __init__(self, path: str, problem: str) -> None:
        self.path = path
        self.problem = problem
        super().__init__(f"{path}: {problem}" if path else problem)


@dataclass(frozen=True)
class SessionLimits:
    """What the app accepts, passed in so this module needs no Qt: the window's own constants."""

    max_seeds: int
    directions: tuple[str, ...]
    themes: tuple[str, ...]
    density: tuple[int, int]
    zoom: tuple[float, float]
    max_steps: int
    #: The workspace keys a file may name; empty accepts any name.
    workspaces: tuple[str, ...] = ()


# -- writing ------------------------------------------------------------------
def _view_dict(view: ViewRecord | None) -> dict | None:
    if view is None:
        return None
    return {"x": list(view.x), "y": list(view.y), "automatic": view.automatic}


def to_dict(session: Session) -> dict[str, Any]:
    """The JSON object of ``session``: plain dicts, lists, numbers, strings and booleans."""
    views = {}
    for name, view in (("time", session.time_view), ("phase", session.phase_view)):
        if view is not None:
            views[name] = _view_dict(view)
    return {
        "format": FORMAT,
        "version": VERSION,
        "app_version": springlab.__version__,
        "preset": session.preset,
        # Every dataclass field, so law fields added to Oscillator are saved with no edit here.
        "oscillator": {f.name: _plain(getattr(session.oscillator, f.name)) for f in dataclasses.fields(Oscillator)},
        "run": dataclasses.asdict(session.run),
        "seeds": [{name: value for name, value in dataclasses.asdict(seed).items() if name != "id"}
                  for seed in session.seeds],
        "view": views,
        # A field time past a run shortened since is drawn at the run's end, and saved so.
        "phase_plane": dataclasses.asdict(dataclasses.replace(
            session.phase, field_time=min(session.phase.field_time, session.run.t_end))),
        "display": dataclasses.asdict(session.display),
        "panels": {f.name: _plain_panel(getattr(session.panels, f.name)) for f in dataclasses.fields(PanelSettings)},
        "constant_ranges": {entry.name: [entry.low, entry.high] for entry in session.constant_ranges},
        **({"measurement": _measurement_dict(session.measurement)} if session.measurement is not None else {}),
    }


def _plain_panel(settings: object) -> dict[str, Any]:
    """A panel's settings as JSON has them: pairs and tuples become lists."""
    return {name: list(value) if isinstance(value, tuple) else value
            for name, value in dataclasses.asdict(settings).items()}


def _plain(value: object) -> object:
    """A field value as JSON has it: a mapping (a law's constants) becomes an object."""
    return dict(value) if isinstance(value, Mapping) else value


def dumps(session: Session) -> str:
    """Session as indented UTF-8-safe JSON text; floats written exactly (shortest round-trip repr)."""
    return _measurement_arrays_on_one_line(to_dict(session))


# -- reading: value checks ------------------------------------------------------
class _NonFinite:
    """Stands in for a NaN or Infinity literal so the field check can name it."""

    def __init__(self, literal: str) -> None:
        self.literal = literal


#: Longest integer literal read as a number: past 309 digits no float holds it, and Python refuses
#: to convert one of thousands of digits at all.
MAX_INTEGER_DIGITS = 400


class _HugeInteger:
    """Stands in for an integer literal of more than ``MAX_INTEGER_DIGITS`` digits, so a message can say so."""

    def __init__(self, digits: int) -> None:
        self.digits = digits


def _shown(value: object) -> str:
    """A short, safe rendering of a JSON value for an error message."""
    if isinstance(value, _NonFinite):
        return value.literal
    if isinstance(value, _HugeInteger):
        return f"an integer with {value.digits:,} digits, which is too large"
    if value is None:
        return "null"
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, str):
        text = json.dumps(value[:40], ensure_ascii=False)
        return f"{text[:-1]}…\" ({len(value):,} characters)" if len(value) > 40 else text
    if isinstance(value, float):
        return repr(value)
    if isinstance(value, int):
        return str(value) if abs(value) < 10**30 else f"an integer with {len(str(abs(value))):,} digits"
    if isinstance(value, list):
        return f"a list of {len(value):,} item{'' if len(value) == 1 else 's'}"
    if isinstance(value, dict):
        return "an object"
    return type(value).__name__


def _number(value: object, path: str, *, positive: bool = False, low: float | None = None,
            high: float | None = None, bounded: bool = False) -> float:
    """A finite float; ``bounded`` also refuses a magnitude over ``MAX_MAGNITUDE`` (what the app can show)."""
    allowed = "a finite number"
    if positive:
        allowed += " greater than 0"
    if low is not None and high is not None:
        allowed += f" from {low:g} to {high:g}"
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise SessionError(path, f"must be {allowed}, got {_shown(value)}")
    try:
        number = float(value)
    except OverflowError:  # an integer too large for a float
        raise SessionError(path, f"must be {allowed}, got {_shown(value)}") from None
    if not math.isfinite(number) or (positive and number <= 0):
        raise SessionError(path, f"must be {allowed}, got {_shown(value)}")
    if (low is not None and number < low) or (high is not None and number > high):
        raise SessionError(path, f"must be {allowed}, got {_shown(value)}")
    if bounded and abs(number) > MAX_MAGNITUDE:
        span = f"at most {_LIMIT}" if positive else f"from -{_LIMIT} to {_LIMIT}"
        raise SessionError(path, f"must be {span} (larger values overflow the plots and the analysis), "
                                 f"got {_shown(value)}")
    return number


_LIMIT = f"{MAX_MAGNITUDE:.0e}".replace("e+", "e")


def _integer(value: object, path: str, low: int, high: int) -> int:
    if isinstance(value, float) and value.is_integer():
        value = int(value)
    if isinstance(value, bool) or not isinstance(value, int) or not low <= value <= high:
        raise SessionError(path, f"must be a whole number from {low} to {high}, got {_shown(value)}")
    return value


def _boolean(value: object, path: str) -> bool:
    if not isinstance(value, bool):
        raise SessionError(path, f"must be true or false, got {_shown(value)}")
    return value


def _text(value: object, path: str, choices: tuple[str, ...] | None = None) -> str:
    if choices is not None:
        allowed = "one of " + ", ".join(json.dumps(c) for c in choices)
        if not isinstance(value, str) or value not in choices:
            raise SessionError(path, f"must be {allowed}, got {_shown(value)}")
        return value
    if not isinstance(value, str):
        raise SessionError(path, f"must be a string, got {_shown(value)}")
    if len(value) > MAX_TEXT:
        raise SessionError(path, f"must be at most {MAX_TEXT} characters, got {len(value):,}")
    _check_encodable(value, path)
    return value


def _check_encodable(text: str, path: str) -> None:
    """Refuse a lone surrogate (``"\\ud800"`` is valid JSON): no UTF-8 file could ever hold it again."""
    try:
        text.encode("utf-8")
    except UnicodeEncodeError as error:
        code = ord(text[error.start])
        raise SessionError(path, f"holds an invalid character (a lone UTF-16 surrogate, U+{code:04X}, "
                                 f"at position {error.start + 1}); text must be valid Unicode") from None


def _object(value: object, path: str, required: tuple[str, ...], optional: tuple[str, ...] = ()) -> dict:
    where = path or "the document"
    if not isinstance(value, dict):
        raise SessionError(path, f"{'' if path else 'the document '}must be a JSON object {{…}}, got {_shown(value)}")
    for key in value:
        if key not in required and key not in optional:
            known = ", ".join(required + optional)
            raise SessionError(_join(path, key), f"is not a field of {where}; allowed: {known}")
    for key in required:
        if key not in value:
            raise SessionError(_join(path, key), "is missing; it is required")
    return value


def _join(path: str, key: str) -> str:
    return f"{path}.{key}" if path else key


def _pair(value: object, path: str) -> tuple[float, float]:
    if not isinstance(value, list) or len(value) != 2:
        raise SessionError(path, f"must be [low, high], two finite numbers, got {_shown(value)}")
    low = _number(value[0], f"{path}[0]", low=-MAX_VIEW, high=MAX_VIEW)
    high = _number(value[1], f"{path}[1]", low=-MAX_VIEW, high=MAX_VIEW)
    if not low < high or not math.isfinite(high - low) or (high - low) <= 1e-12 * max(abs(low), abs(high)):
        raise SessionError(path, f"must have low < high (a range of non-zero width), "
                                 f"got [{low!r}, {high!r}]")  # every digit: the ends may differ in the last
    return low, high


# -- reading: sections ------------------------------------------------------------
def _field_kind(field: dataclasses.Field) -> str:
    """'text', 'flag' or 'number' from a dataclass field's default (or its annotation)."""
    default = field.default
    if default is dataclasses.MISSING and field.default_factory is not dataclasses.MISSING:
        default = field.default_factory()
    if isinstance(default, bool):
        return "flag"
    if isinstance(default, str):
        return "text"
    if isinstance(default, (int, float)):
        return "number"
    if isinstance(default, Mapping):
        return "mapping"
    annotation = str(field.type)
    if "str" in annotation:
        return "text"
    return "flag" if "bool" in annotation else "number"


def _numbers_by_name(value: object, path: str) -> dict[str, float]:
    """An object of name → finite number (a law's constants); the names are checked by the model."""
    if not isinstance(value, dict):
        raise SessionError(path, f"must be a JSON object of names and numbers, e.g. {{\"eps\": 0.3}}, "
                                 f"got {_shown(value)}")
    if len(value) > MAX_CONSTANTS:
        raise SessionError(path, f"may hold at most {MAX_CONSTANTS} constants, got {len(value)}")
    numbers = {}
    for name, number in value.items():
        where = f"{path}.{name}" if len(name) <= 40 else f"{path}[a name of {len(name)} characters]"
        try:
            check_constant_name(name)
        except ValueError as error:
            raise SessionError(where, str(error).removeprefix("constants: ")) from None
        numbers[name] = _number(number, where, bounded=True)
    return numbers


def _oscillator(value: object, path: str, cls: type = Oscillator) -> Oscillator:
    """Every field of ``cls`` present is type-checked, then ``cls`` validates them together.

    A field the file lacks takes the dataclass default, so a file written before a
    field was added (a law formula, say) still loads; an unknown key is refused.
    """
    fields = dataclasses.fields(cls)
    names = tuple(f.name for f in fields)
    required = tuple(f.name for f in fields
                     if f.default is dataclasses.MISSING and f.default_factory is dataclasses.MISSING)
    obj = _object(value, path, required, tuple(n for n in names if n not in required))
    values: dict[str, object] = {}
    for field in fields:
        if field.name not in obj:
            continue
        where = _join(path, field.name)
        kind = _field_kind(field)
        raw = obj[field.name]
        if kind == "text":
            values[field.name] = _text(raw, where)
        elif kind == "flag":
            values[field.name] = _boolean(raw, where)
        elif kind == "mapping":
            values[field.name] = _numbers_by_name(raw, where)
        else:
            values[field.name] = _number(raw, where, bounded=True)
    try:
        return cls(**values)
    except (ValueError, TypeError) as error:
        message = str(error)
        for name in sorted(names, key=len, reverse=True):
            for lead in (f"{name} ", f"{name}: "):
                if message.startswith(lead):
                    raise SessionError(_join(path, name), message[len(lead):]) from None
        raise SessionError(path, message) from None


def _run(value: object, path: str, limits: SessionLimits) -> RunRecord:
    obj = _object(value, path, ("x0", "v0", "t_end", "dt", "scheme"))
    x0 = _number(obj["x0"], f"{path}.x0", bounded=True)
    v0 = _number(obj["v0"], f"{path}.v0", bounded=True)
    t_end = _number(obj["t_end"], f"{path}.t_end", positive=True, bounded=True)
    dt = _number(obj["dt"], f"{path}.dt", positive=True, bounded=True)
    scheme = _text(obj["scheme"], f"{path}.scheme", tuple(SCHEMES))
    try:
        run = RunSettings(x0, v0, t_end, dt, scheme)
        run.steps_within(limits.max_steps)
    except ValueError as error:  # the steps rule: its words, on the dt field
        raise SessionError(f"{path}.dt", str(error).removeprefix("dt ")) from None
    return run


def _seeds(value: object, path: str, limits: SessionLimits) -> tuple[SeedRecord, ...]:
    if not isinstance(value, list):
        raise SessionError(path, f"must be a list of seeds, got {_shown(value)}")
    if len(value) > limits.max_seeds:
        raise SessionError(path, f"must hold at most {limits.max_seeds} seeds, got {len(value):,}")
    seeds = []
    for index, item in enumerate(value):
        where = f"{path}[{index}]"
        obj = _object(item, where, ("x0", "v0"), ("direction", "style", "visible"))
        seeds.append(SeedRecord(
            x0=_number(obj["x0"], f"{where}.x0", bounded=True),
            v0=_number(obj["v0"], f"{where}.v0", bounded=True),
            direction=_text(obj.get("direction", "forward"), f"{where}.direction", limits.directions),
            style=_integer(obj.get("style", index), f"{where}.style", 0, MAX_STYLE),
            visible=_boolean(obj.get("visible", True), f"{where}.visible"),
        ))
    return tuple(seeds)


def _view(value: object, path: str) -> ViewRecord:
    obj = _object(value, path, ("x", "y"), ("automatic",))
    return ViewRecord(_pair(obj["x"], f"{path}.x"), _pair(obj["y"], f"{path}.y"),
                      _boolean(obj.get("automatic", True), f"{path}.automatic"))


def _phase(value: object, path: str, limits: SessionLimits, t_end: float) -> PhaseOptions:
    defaults = PhaseOptions()
    names = tuple(f.name for f in dataclasses.fields(PhaseOptions))
    obj = _object(value, path, (), names)
    low, high = limits.density
    return PhaseOptions(
        field=_boolean(obj.get("field", defaults.field), f"{path}.field"),
        density=_integer(obj.get("density", defaults.density), f"{path}.density", low, high),
        scaled=_boolean(obj.get("scaled", defaults.scaled), f"{path}.scaled"),
        nullclines=_boolean(obj.get("nullclines", defaults.nullclines), f"{path}.nullclines"),
        equilibria=_boolean(obj.get("equilibria", defaults.equilibria), f"{path}.equilibria"),
        manifolds=_boolean(obj.get("manifolds", defaults.manifolds), f"{path}.manifolds"),
        field_time=_number(obj.get("field_time", defaults.field_time), f"{path}.field_time", low=0.0, high=t_end),
    )


def _display(value: object, path: str, limits: SessionLimits) -> Display:
    obj = _object(value, path, (), ("theme", "zoom", "workspace"))
    low, high = limits.zoom
    workspace = Display().workspace
    if "workspace" in obj:
        workspace = _text(obj["workspace"], f"{path}.workspace", limits.workspaces or None)
    return Display(
        theme=_text(obj.get("theme", limits.themes[0]), f"{path}.theme", limits.themes),
        zoom=_number(obj.get("zoom", 1.0), f"{path}.zoom", low=low, high=high),
        workspace=workspace,
    )


#: The settings class of each panel in the file's ``panels`` object.
_PANEL_TYPES = {"poincare": PoincareSettings, "basins": BasinsSettings, "orbit": OrbitSettings,
                "spectrum": SpectrumSettings, "comparison": ComparisonSettings, "playback": PlaybackSettings,
                "fit": FitSettings}


def _panel_value(value: object, default: object, where: str) -> object:
    """A file's value for a panel setting, shaped like the default: pairs and lists become tuples."""
    if isinstance(value, list):
        if len(value) > 64:
            raise SessionError(where, f"must be a short list, got {len(value):,} items")
        return tuple(_panel_value(item, None, f"{where}[{i}]") for i, item in enumerate(value))
    if isinstance(value, int | float) and not isinstance(value, bool) and isinstance(default, float):
        return float(value)
    if value is not None and not isinstance(value, bool | int | float | str):
        raise SessionError(where, f"must be a number, text, true/false or a list, got {_shown(value)}")
    if isinstance(value, str):
        return _text(value, where)
    if isinstance(value, float) and not math.isfinite(value):
        raise SessionError(where, f"must be a finite number, got {_shown(value)}")
    return value


def _panels(value: object, path: str) -> PanelSettings:
    obj = _object(value, path, (), tuple(_PANEL_TYPES))
    panels = {}
    for name, cls in _PANEL_TYPES.items():
        defaults = cls()
        names = tuple(f.name for f in dataclasses.fields(cls))
        settings = _object(obj.get(name, {}), _join(path, name), (), names)
        values = {key: _panel_value(item, getattr(defaults, key), _join(_join(path, name), key))
                  for key, item in settings.items()}
        try:
            panels[name] = cls(**values)
        except (TypeError, ValueError) as error:
            raise SessionError(_join(path, name), str(error)) from None
    return PanelSettings(**panels)


def _constant_ranges(value: object, path: str, oscillator: Oscillator) -> tuple[ConstantRange, ...]:
    obj = _object(value, path, (), tuple(oscillator.constants))
    ranges = []
    for name, pair in obj.items():
        low, high = _pair(pair, _join(path, name))
        try:
            ranges.append(ConstantRange(name, low, high))
        except ValueError as error:
            raise SessionError(_join(path, name), str(error)) from None
    return tuple(ranges)


# -- the embedded measurement (version 3) -----------------------------------------
def _measurement_dict(measurement: Measurement) -> dict[str, Any]:
    """The recording as it was read: its times and values (SI) as arrays, where it came from, what was assumed."""
    return {"quantity": measurement.quantity, "t": measurement.t.tolist(), "values": measurement.values.tolist(),
            "source": measurement.source, "notes": list(measurement.notes), "skipped": measurement.skipped}


def _measurement_arrays_on_one_line(document: dict[str, Any]) -> str:
    """``document`` as indented JSON, a measurement's arrays one line each (else a line per sample)."""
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
        raise SessionError(f"{path}[{too_large[0]}]", f"must be from -{_LIMIT} to {_LIMIT}, got "
                                                      f"{_shown(value[too_large[0]])}")
    return array


def _measurement(value: object, path: str) -> Measurement:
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


def from_dict(document: object, limits: SessionLimits) -> Session:
    """Validate a parsed JSON value completely and return the ``Session`` it describes."""
    if not isinstance(document, dict):
        raise SessionError("", f"the document must be a JSON object {{…}}, got {_shown(document)}")
    if "format" not in document:
        raise SessionError("format", f"is missing: this is not a SpringLab session "
                                     f"(one starts with \"format\": {json.dumps(FORMAT)})")
    if document["format"] != FORMAT:
        raise SessionError("format", f"must be {json.dumps(FORMAT)} (this is not a SpringLab session), "
                                     f"got {_shown(document['format'])}")
    top = _object(document, "", ("format", "version", "oscillator", "run"),
                  ("app_version", "preset", "seeds", "view", "phase_plane", "display", "panels", "constant_ranges",
                   "measurement"))
    version = top["version"]
    if isinstance(version, bool) or not isinstance(version, int) or version not in KNOWN_VERSIONS:
        *earlier, last = (str(v) for v in KNOWN_VERSIONS)
        known = f"{', '.join(earlier)} or {last}" if earlier else last
        newer = " (written by a newer SpringLab?)" if isinstance(version, int) and version > VERSION else ""
        raise SessionError("version", f"must be {known}{newer}, got {_shown(version)}")
    if "app_version" in top:
        _text(top["app_version"], "app_version")
    preset = top.get("preset")
    if preset is not None:
        preset = _text(preset, "preset")
    oscillator = _oscillator(top["oscillator"], "oscillator")
    run = _run(top["run"], "run", limits)
    seeds = _seeds(top.get("seeds", []), "seeds", limits)
    views_obj = _object(top.get("view", {}), "view", (), ("time", "phase"))
    time_view = _view(views_obj["time"], "view.time") if "time" in views_obj else None
    phase_view = _view(views_obj["phase"], "view.phase") if "phase" in views_obj else None
    phase = _phase(top.get("phase_plane", {}), "phase_plane", limits, run.t_end)
    display = _display(top.get("display", {}), "display", limits)
    panels = _panels(top.get("panels", {}), "panels")
    constant_ranges = _constant_ranges(top.get("constant_ranges", {}), "constant_ranges", oscillator)
    measurement = _measurement(top["measurement"], "measurement") if "measurement" in top else None
    try:
        return Session(oscillator, run, seeds, time_view, phase_view, phase, display, preset, panels,
                       constant_ranges, measurement)
    except ValueError as error:
        raise SessionError("measurement", str(error)) from None


# -- reading: bytes and files ---------------------------------------------------------
def _text_of(data: bytes) -> str:
    """The UTF-8 text of ``data``, or a ``SessionError`` that says which encoding it looks like."""
    if not data.strip():
        raise SessionError("", "the file is empty; a session is a JSON object (File ▸ Save writes one)")
    for bom, name in ((b"\xff\xfe\x00\x00", "UTF-32"), (b"\x00\x00\xfe\xff", "UTF-32"),
                      (b"\xff\xfe", "UTF-16"), (b"\xfe\xff", "UTF-16")):
        if data.startswith(bom):
            raise SessionError("", f"the file is {name} text; a session must be UTF-8: save it as UTF-8")
    if b"\x00" in data:
        raise SessionError("", "the file holds NUL bytes (UTF-16 text or binary data); a session must be UTF-8 text")
    try:
        return data.decode("utf-8-sig")
    except UnicodeDecodeError as error:
        byte = data[error.start]
        raise SessionError("", f"the file is not UTF-8 text (byte 0x{byte:02X} at offset {error.start} is invalid, "
                               "as in Latin-1 or Windows-1252 text); save it as UTF-8") from None


def _float(literal: str) -> float | _NonFinite:
    """A JSON number as a float; one too large for a float (1e999) keeps its literal for the message."""
    number = float(literal)
    return number if math.isfinite(number) else _NonFinite(literal)


def _int(literal: str) -> int | _HugeInteger:
    """A JSON integer; one of more than ``MAX_INTEGER_DIGITS`` digits keeps only its length for the message."""
    digits = len(literal.lstrip("-"))
    return _HugeInteger(digits) if digits > MAX_INTEGER_DIGITS else int(literal)


def _unique_keys(pairs: list[tuple[str, object]]) -> dict:
    """A JSON object as a dict, refusing a key given twice (which one would win is a guess)."""
    result: dict = {}
    for key, value in pairs:
        if key in result:
            raise SessionError("", f"the key {_shown(key)} appears twice in one object; keep one")
        result[key] = value
    return result


def loads(data: bytes | str, limits: SessionLimits) -> Session:
    """Parse and validate a session from its bytes (or text). Raises ``SessionError``."""
    if isinstance(data, str):
        data = data.encode("utf-8")
    if len(data) > MAX_FILE_BYTES:
        raise SessionError("", f"the file is {len(data):,} bytes; a session may be at most {MAX_FILE_BYTES:,}")
    text = _text_of(data)
    try:
        document = json.loads(text, parse_constant=_NonFinite, parse_float=_float, parse_int=_int,
                              object_pairs_hook=_unique_keys)
    except SessionError:
        raise
    except json.JSONDecodeError as error:
        ends_there = "\n" not in text[error.pos:].strip()
        # Some of json's messages end in "at" already ("Unterminated string starting at").
        where = " " if error.msg.endswith(" at") else " at "
        raise SessionError("", f"not valid JSON: {error.msg}{where}line {error.lineno}, column {error.colno}"
                               + (" (where the file ends: is it truncated?)" if ends_there else "")) from None
    except RecursionError:
        raise SessionError("", "not a usable JSON document: nested too deeply") from None
    except ValueError:  # json's own refusals that are no JSONDecodeError
        raise SessionError("", "not a usable JSON document") from None
    return from_dict(document, limits)


def read_session(path: str | os.PathLike, limits: SessionLimits) -> Session:
    """Read and validate the session file at ``path``; size-checked before it is read.

    Raises ``SessionError`` for a bad document and ``OSError`` when the file cannot be read
    (``NotRegularFileError``, before any blocking open, for a named pipe, a folder or a device).
    """
    with open_regular(path) as handle:
        size = os.fstat(handle.fileno()).st_size
        if size > MAX_FILE_BYTES:
            raise SessionError("", f"the file is {size:,} bytes; a session may be at most {MAX_FILE_BYTES:,}")
        data = handle.read(MAX_FILE_BYTES + 1)
    return loads(data, limits)

