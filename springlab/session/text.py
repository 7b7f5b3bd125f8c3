"""A session as JSON text: writing it exactly, and reading bytes or a file strictly.

Writing puts every field (floats as their shortest round-trip ``repr``);
reading caps the size, names a wrong encoding, refuses NaN, duplicate keys
and huge integers in words, then validates with ``sections.from_dict``.
"""

from __future__ import annotations

import dataclasses
import json
import math
import os
from collections.abc import Mapping
from typing import Any

import springlab
from springlab.document import PanelSettings, Session, ViewRecord
from springlab.model import Oscillator
from springlab.regular_files import open_regular
from springlab.session.checks import MAX_INTEGER_DIGITS, _HugeInteger, _NonFinite, _shown
from springlab.session.format import FORMAT, MAX_FILE_BYTES, VERSION, SessionError, SessionLimits
from springlab.session.measurement import measurement_dict, with_arrays_on_one_line
from springlab.session.sections import from_dict

__all__ = ["to_dict", "dumps", "loads", "read_session"]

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
        # Which docks are open is the window's layout, kept with its geometry in the app's settings.
        "display": {key: value for key, value in dataclasses.asdict(session.display).items() if key != "docks"},
        "panels": {f.name: _plain_panel(getattr(session.panels, f.name)) for f in dataclasses.fields(PanelSettings)},
        "constant_ranges": {entry.name: [entry.low, entry.high] for entry in session.constant_ranges},
        **({"measurement": measurement_dict(session.measurement)} if session.measurement is not None else {}),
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
    return with_arrays_on_one_line(to_dict(session))


# -- reading ------------------------------------------------------------------------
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
