"""The session document (``*.springlab.json``): a plain value, its JSON form, and strict loading.

Pure Python over ``springlab.model``: no Qt, so the whole format is unit-testable
and a command line can check a file before any window exists. Loading never
trusts the file: every field is checked for type, range and finiteness, sizes
are capped, and the first problem raises one ``SessionError`` naming the field
path (``seeds[3].x0``) and what is allowed. Nothing is ever unpickled or
evaluated. The window side (``springlab.app.files.session_file``) turns a window into
a ``Session`` and back, and supplies the app's limits as ``SessionLimits``.

Its parts: ``format`` (the format's name and version, its error, the app's
limits), ``checks`` (one field), ``sections`` (the whole document) and
``text`` (JSON text in and out).
"""

from __future__ import annotations

from springlab.document import Display, PhaseOptions, RunRecord, SeedRecord, Session, ViewRecord
from springlab.session.checks import MAX_INTEGER_DIGITS, MAX_MAGNITUDE, MAX_STYLE, MAX_TEXT, MAX_VIEW
from springlab.session.format import (
    FORMAT,
    KNOWN_VERSIONS,
    MAX_FILE_BYTES,
    SUFFIX,
    VERSION,
    SessionError,
    SessionLimits,
)
from springlab.session.sections import from_dict
from springlab.session.text import dumps, loads, read_session, to_dict

__all__ = [
    "FORMAT",
    "VERSION",
    "KNOWN_VERSIONS",
    "SUFFIX",
    "MAX_FILE_BYTES",
    "MAX_TEXT",
    "MAX_VIEW",
    "MAX_MAGNITUDE",
    "MAX_STYLE",
    "MAX_INTEGER_DIGITS",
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
