"""The sections of a session document (oscillator, run, seeds, views, phase plane, look, panels), validated.

``from_dict`` checks a parsed JSON value completely, section by section, and
builds the ``Session``; the first problem raises one ``SessionError``.
"""

from __future__ import annotations

import dataclasses
import json
import math
from collections.abc import Mapping

from springlab.document import (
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
from springlab.model import SCHEMES, Oscillator
from springlab.model.formula import check_constant_name
from springlab.model.oscillator import MAX_CONSTANTS
from springlab.model.oscillator import MAX_MAGNITUDE as PARAMETER_MAGNITUDE
from springlab.model.run import RunSettings
from springlab.session.checks import (
    MAX_MAGNITUDE,
    MAX_STYLE,
    _boolean,
    _integer,
    _join,
    _number,
    _object,
    _pair,
    _shown,
    _text,
)
from springlab.session.format import FORMAT, KNOWN_VERSIONS, VERSION, SessionError, SessionLimits
from springlab.session.measurement import measurement_of

__all__ = ["from_dict"]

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
        numbers[name] = _number(number, where, bound=PARAMETER_MAGNITUDE)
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
        else:  # the mass has its own range, which the model names
            values[field.name] = _number(raw, where, bound=None if field.name == "m" else PARAMETER_MAGNITUDE)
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
    x0 = _number(obj["x0"], f"{path}.x0", bound=MAX_MAGNITUDE)
    v0 = _number(obj["v0"], f"{path}.v0", bound=MAX_MAGNITUDE)
    t_end = _number(obj["t_end"], f"{path}.t_end", positive=True, bound=MAX_MAGNITUDE)
    dt = _number(obj["dt"], f"{path}.dt", positive=True, bound=MAX_MAGNITUDE)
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
            x0=_number(obj["x0"], f"{where}.x0", bound=MAX_MAGNITUDE),
            v0=_number(obj["v0"], f"{where}.v0", bound=MAX_MAGNITUDE),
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
    measurement = measurement_of(top["measurement"], "measurement") if "measurement" in top else None
    try:
        return Session(oscillator, run, seeds, time_view, phase_view, phase, display, preset, panels,
                       constant_ranges, measurement)
    except ValueError as error:  # a measurement longer than a session keeps
        raise SessionError("measurement", str(error)) from None
