"""Reading a recorded motion from the CSV or text table a sensor's software exports.

Vernier (Logger Pro, Graphical Analysis), PASCO Capstone, phyphox and
Tracker write a header naming each column and its unit (``Time (s)``,
``Position (m)``, ``Acceleration x (m/s^2)``, ``t (s)``, ``x (cm)``), then
rows of numbers separated by commas, semicolons or tabs, with decimal
commas where the separator is not a comma. ``read_table`` finds the header,
picks the time column and the one that records the motion, converts units to
s, m and m/s², and skips blank rows and rows without a number there (NaN,
empty cells of a shorter run). Everything it refuses is a ``RecordingError``
whose sentence names the line and what was expected.
"""

from __future__ import annotations

import csv
import io
import math
import os
import re
from dataclasses import dataclass

import numpy as np

from ..regular_files import open_regular

__all__ = ["RecordingError", "HeaderError", "Table", "read_table", "parse_table", "MAX_CSV_BYTES", "TIME_UNITS",
           "POSITION_UNITS", "ACCELERATION_UNITS"]

#: Largest file read: a phone's accelerometer at 500 Hz for half an hour, with a few columns.
MAX_CSV_BYTES = 50_000_000
#: Header lines (titles, run names, units) that may come before the first row of numbers.
MAX_HEADER_LINES = 50

#: Units, as written in headers, to their factor into SI.
TIME_UNITS = {"s": 1.0, "sec": 1.0, "ms": 1e-3, "min": 60.0}
POSITION_UNITS = {"m": 1.0, "cm": 1e-2, "mm": 1e-3}
ACCELERATION_UNITS = {"m/s^2": 1.0, "m/s²": 1.0, "m/s2": 1.0, "m/s/s": 1.0, "ms^-2": 1.0, "m s^-2": 1.0,
                      "cm/s^2": 1e-2, "cm/s²": 1e-2, "cm/s2": 1e-2, "mm/s^2": 1e-3, "mm/s²": 1e-3}

_TIME_NAMES = ("t", "time", "zeit", "temps", "tiempo")
_POSITION_NAMES = ("x", "y", "z", "position", "distance", "displacement", "height", "pos")
_ACCELERATION_NAMES = ("a", "ax", "ay", "az", "acceleration", "accel", "linear acceleration")
_VELOCITY_NAMES = ("v", "vx", "vy", "velocity", "speed")
#: "Run 1: Position (m)" (Graphical Analysis), "Latest: Time (s)" (Logger Pro).
_RUN_PREFIX = re.compile(r"^\s*(?:run\s*#?\s*\d+|latest|data\s*set\s*\d*)\s*:\s*", re.IGNORECASE)
#: "Time (s) Run #1" (Capstone), "x (cm)", "Position [m]".
_NAME_AND_UNIT = re.compile(r"^(?P<name>.*?)\s*[(\[]\s*(?P<unit>[^)\]]*?)\s*[)\]]\s*(?P<rest>.*)$")
_NUMBER = re.compile(r"^[+-]?(\d+([.,]\d*)?|[.,]\d+)([eE][+-]?\d+)?$")
_MISSING = {"", "nan", "-nan", "+nan", "na", "n/a", "-", "none", "null"}
_MISSING_PATTERN = r"(?i:[+-]?nan|na|n/a|-|none|null)?"
#: A line (one cell) that is neither a number nor a missing value: points only, or points and commas.
_NOT_A_NUMBER = re.compile(rf"^(?!(?:[+-]?(?:\d+(?:\.\d*)?|\.\d+)(?:[eE][+-]?\d+)?|{_MISSING_PATTERN})$).*$",
                           re.MULTILINE)
_NOT_A_NUMBER_COMMA = re.compile(rf"^(?!(?:[+-]?(?:\d+(?:[.,]\d*)?|[.,]\d+)(?:[eE][+-]?\d+)?|{_MISSING_PATTERN})$)"
                                 r".*$", re.MULTILINE)
_MISSING_LINE = re.compile(rf"^{_MISSING_PATTERN}$", re.MULTILINE)


class RecordingError(ValueError):
    """A recording that cannot be read; ``str()`` is the whole sentence for the user."""


class HeaderError(RecordingError):
    """The header does not say which columns or units to read; naming them (``time``, ``value``, units) may.

    ``columns`` are the header's labels, in order, for a choice by index.
    """

    def __init__(self, message: str, columns: tuple[str, ...] = ()) -> None:
        super().__init__(message)
        self.columns = columns


@dataclass(frozen=True)
class Column:
    """One header cell: its position, the name and unit it declares, and what it is taken to record."""

    index: int
    label: str
    name: str
    unit: str | None
    kind: str | None  # "t", "x", "a", "v" or None when the name says nothing we know


@dataclass(frozen=True)
class Table:
    """What a file holds, in SI: times ``t`` [s] and ``values`` of ``quantity`` ("x" [m] or "a" [m/s²]).

    ``time_label`` and ``value_label`` are the header cells read; ``skipped``
    counts rows without a number in either column; ``notes`` says what was
    assumed (a unit not given, which of several columns was taken).
    ``columns`` are all the header's labels, ``time_index`` and
    ``value_index`` the two read, ``units`` theirs as read (``None``: not
    given); ``unclear`` names what the header left to a guess ("time unit",
    "value unit", "time column", "value column").
    """

    t: np.ndarray
    values: np.ndarray
    quantity: str
    time_label: str
    value_label: str
    skipped: int
    notes: tuple[str, ...]
    columns: tuple[str, ...] = ()
    time_index: int = 0
    value_index: int = 1
    unclear: tuple[str, ...] = ()
    units: tuple[str | None, str | None] = (None, None)


def _column(index: int, label: str) -> Column:
    text = _RUN_PREFIX.sub("", label.strip().strip('"').strip())
    match = _NAME_AND_UNIT.match(text)
    name, unit = (match["name"], match["unit"]) if match else (text, None)
    name = " ".join(name.split()).lower()
    if unit is not None:
        unit = unit.replace(" ", "").replace("**", "^").replace("−", "-")
        unit = unit.lower() if unit.lower() in TIME_UNITS or unit.lower() in POSITION_UNITS else unit
    words = name.replace("-", " ").split()
    head = words[0] if words else ""
    kind = None
    if name in _TIME_NAMES or head in ("time", "zeit", "temps", "tiempo"):
        kind = "t"
    elif name in _ACCELERATION_NAMES or head in ("acceleration", "accel", "linear") or name.startswith("a_"):
        kind = "a"
    elif name in _VELOCITY_NAMES or head in ("velocity", "speed"):
        kind = "v"
    elif name in _POSITION_NAMES or head in ("position", "distance", "displacement", "height") \
            or name.startswith(("x_", "y_")):
        kind = "x"
    if kind == "a" and "absolute" in name:
        kind = None  # |a| from phyphox: not signed, so no motion to fit
    return Column(index, label.strip(), name, unit, kind)


def _is_number(cell: str, decimal_comma: bool) -> bool:
    cell = cell.strip().strip('"')
    return bool(_NUMBER.match(cell)) and ("," not in cell or decimal_comma)


def _number(cell: str, decimal_comma: bool) -> float | None:
    """The cell as a float, ``None`` for a missing value; ``ValueError`` for anything else."""
    cell = cell.strip().strip('"').strip()
    if cell.lower() in _MISSING:
        return None
    if decimal_comma:
        cell = cell.replace(",", ".")
    if not _NUMBER.match(cell):
        raise ValueError(cell)
    value = float(cell)
    return value if math.isfinite(value) else None


def _delimiter(lines: list[str]) -> str:
    """Tab, semicolon or comma: the first that the header and the first data lines all hold."""
    sample = [line for line in lines[:MAX_HEADER_LINES + 5] if line.strip()]
    for delimiter in ("\t", ";", ","):
        if sample and sum(delimiter in line for line in sample) >= max(1, len(sample) // 2):
            return delimiter
    return ","


def _decode(data: bytes, name: str) -> str:
    if b"\0" in data[:65536]:
        raise RecordingError(f"{name} is not a text table (it holds binary data): export the measurement as "
                             "CSV or text from the sensor's software")
    for encoding in ("utf-8-sig", "cp1252"):
        try:
            return data.decode(encoding)
        except UnicodeDecodeError:
            continue
    return data.decode("latin-1")


def read_table(path: str | os.PathLike, *, time: str | int | None = None, value: str | int | None = None,
               time_unit: str | None = None, value_unit: str | None = None) -> Table:
    """The table of a CSV or text file, read within ``MAX_CSV_BYTES`` and only from a regular file.

    ``time`` and ``value`` pick columns by header label or 0-based index
    when the header is not clear; ``time_unit`` and ``value_unit`` set units
    the header lacks or gets wrong. Raises ``RecordingError`` in words.
    """
    name = os.path.basename(os.fspath(path)) or os.fspath(path)
    purpose = "SpringLab reads measurements only from regular files (CSV or text)"
    try:
        with open_regular(path, purpose) as handle:
            size = os.fstat(handle.fileno()).st_size
            if size > MAX_CSV_BYTES:
                raise RecordingError(f"{name} is {size:,} bytes; a measurement file may be at most "
                                     f"{MAX_CSV_BYTES:,}: export a shorter stretch or fewer columns")
            data = handle.read(MAX_CSV_BYTES + 1)
    except RecordingError:
        raise
    except FileNotFoundError:
        raise RecordingError(f"{name}: no such file") from None
    except OSError as error:
        raise RecordingError(str(error) if error.strerror is None else f"{name}: {error.strerror}") from None
    if len(data) > MAX_CSV_BYTES:
        raise RecordingError(f"{name} is larger than {MAX_CSV_BYTES:,} bytes, the most a measurement file may be")
    return parse_table(_decode(data, name), name=name, time=time, value=value, time_unit=time_unit,
                       value_unit=value_unit)


def parse_table(text: str, *, name: str = "the table", time: str | int | None = None,
                value: str | int | None = None, time_unit: str | None = None,
                value_unit: str | None = None) -> Table:
    """The table in ``text`` (a whole file's contents); see ``read_table``."""
    lines = text.splitlines()
    delimiter = _delimiter(lines)
    decimal_comma = delimiter != ","
    rows = list(csv.reader(io.StringIO("\n".join(lines)), delimiter=delimiter))
    first_data = next((i for i, row in enumerate(rows[:MAX_HEADER_LINES + 1])
                       if len([c for c in row if c.strip()]) >= 2
                       and all(_is_number(c, decimal_comma) or c.strip().lower() in _MISSING for c in row)), None)
    if first_data is None:
        what = "is empty" if not any(line.strip() for line in lines) else \
            f"has no row of numbers in its first {MAX_HEADER_LINES + 1} lines"
        raise RecordingError(f"{name} {what}: expected a header such as 't (s), x (m)' and then rows of numbers "
                             "separated by commas, semicolons or tabs")
    header_rows = [row for row in rows[:first_data] if any(c.strip() for c in row)]
    columns = _header(header_rows, len(rows[first_data]))
    try:
        time_column, value_column, notes = _choose(columns, rows, first_data, decimal_comma, time, value, name)
        if value_unit is not None:  # a unit given says what the column records
            kind = "a" if value_unit.replace(" ", "").lower() in ACCELERATION_UNITS else "x"
            value_column = Column(value_column.index, value_column.label, value_column.name, value_column.unit, kind)
        t_factor, t_note = _factor(time_column, time_unit, TIME_UNITS, "s", name)
        units = ACCELERATION_UNITS if value_column.kind == "a" else POSITION_UNITS
        v_factor, v_note = _factor(value_column, value_unit, units, "m/s^2" if value_column.kind == "a" else "m",
                                   name)
    except HeaderError as error:
        raise HeaderError(str(error), tuple(c.label for c in columns)) from None
    notes += [note for note in (t_note, v_note) if note]
    guessed = {"time unit": time_unit is None and time_column.unit is None,
               "value unit": value_unit is None and value_column.unit is None,
               "time column": time is None and (not time_column.name or sum(c.kind == "t" for c in columns) > 1),
               "value column": value is None and not value_column.name}
    t, values, skipped = _numbers(rows, first_data, time_column, value_column, decimal_comma, name)
    if len(t) < 2:
        raise RecordingError(f"{name} has {len(t)} row{'s' if len(t) != 1 else ''} with numbers in both "
                             f"'{time_column.label}' and '{value_column.label}'; a motion needs many more")
    return Table(t * t_factor, values * v_factor, value_column.kind or "x", time_column.label, value_column.label,
                 skipped, tuple(notes), tuple(c.label for c in columns), time_column.index, value_column.index,
                 tuple(what for what, unsure in guessed.items() if unsure),
                 (time_unit or time_column.unit, value_unit or value_column.unit))


def _header(header_rows: list[list[str]], width: int) -> list[Column]:
    """The columns named by the header: its last line, or the two last when the last holds only units."""
    if not header_rows:
        return [Column(i, f"column {i + 1}", "", None, None) for i in range(width)]
    last = header_rows[-1]
    every_unit = {**TIME_UNITS, **POSITION_UNITS, **ACCELERATION_UNITS, "m/s": 1.0}
    if len(header_rows) >= 2 and all(c.strip().strip("()[]").lower() in every_unit or not c.strip() for c in last):
        names = header_rows[-2]
        last = [f"{n.strip()} ({u.strip().strip('()[]')})" if u.strip() else n
                for n, u in zip(names, last + [""] * (len(names) - len(last)), strict=False)]
    cells = list(last) + [""] * max(0, width - len(last))
    return [_column(i, cell) if cell.strip() else Column(i, f"column {i + 1}", "", None, None)
            for i, cell in enumerate(cells[:width])]


def _pick(columns: list[Column], wanted: str | int, role: str, name: str) -> Column:
    if isinstance(wanted, int) and not isinstance(wanted, bool):
        if 0 <= wanted < len(columns):
            return columns[wanted]
        raise HeaderError(f"{name} has {len(columns)} columns; the {role} column {wanted} is not one "
                             f"(0 to {len(columns) - 1})")
    for column in columns:
        if column.label == wanted or column.name == str(wanted).strip().lower():
            return column
    labels = ", ".join(repr(c.label) for c in columns)
    raise HeaderError(f"{name} has no column {wanted!r} for {role}; its columns are {labels}")


def _spread(rows: list[list[str]], first: int, column: Column, decimal_comma: bool) -> float:
    """How much a column moves over the first rows: the motion is in the one that moves most."""
    found = []
    for row in rows[first:first + 2000]:
        try:
            number = _number(row[column.index], decimal_comma) if column.index < len(row) else None
        except ValueError:
            number = None
        if number is not None:
            found.append(number)
    return float(np.std(found)) * (POSITION_UNITS.get(column.unit or "m", 1.0)) if found else 0.0


def _choose(columns: list[Column], rows: list[list[str]], first: int, decimal_comma: bool,
            time: str | int | None, value: str | int | None, name: str) -> tuple[Column, Column, list[str]]:
    """The time column and the motion's column, with notes on any choice made among several.

    With several runs side by side (Capstone, Graphical Analysis), the motion
    is the column that moves most, and its time the nearest time column
    before it.
    """
    notes: list[str] = []
    times = [c for c in columns if c.kind == "t"]
    time_column = _pick(columns, time, "time", name) if time is not None else None
    if time_column is None and not times:
        if any(c.name for c in columns):
            labels = ", ".join(repr(c.label) for c in columns)
            raise HeaderError(f"{name}, line {first}: no column of the header is the time; expected one "
                                 f"named like 't (s)' or 'Time (s)', got {labels}")
        time_column = columns[0]
        notes.append(f"the header names no columns: read '{time_column.label}' as the time")
    if value is not None:
        value_column = _pick(columns, value, "the motion", name)
        if value_column.kind not in ("x", "a"):
            value_column = Column(value_column.index, value_column.label, value_column.name, value_column.unit,
                                  "a" if (value_column.unit or "") in ACCELERATION_UNITS else "x")
    else:
        value_column = _motion(columns, rows, first, decimal_comma, time_column, notes, name)
    if time_column is None:
        before = [c for c in times if c.index < value_column.index]
        time_column = before[-1] if before else times[0]
        if len(times) > 1:
            notes.append(f"several time columns: read '{time_column.label}', the nearest before the motion's")
    return time_column, value_column, notes


def _motion(columns: list[Column], rows: list[list[str]], first: int, decimal_comma: bool,
            time_column: Column | None, notes: list[str], name: str) -> Column:
    """The column that records the motion: a position if there is one, else an acceleration."""
    others = [c for c in columns if c.kind != "t" and (time_column is None or c.index != time_column.index)]
    for kind in ("x", "a"):
        candidates = [c for c in others if c.kind == kind]
        if candidates:
            chosen = max(candidates, key=lambda c: _spread(rows, first, c, decimal_comma))
            if len(candidates) > 1:
                names = ", ".join(f"'{c.label}'" for c in candidates)
                notes.append(f"read '{chosen.label}', the one of {names} that moves most")
            return chosen
    unnamed = [c for c in others if not c.name]
    if unnamed and not any(c.name for c in others):
        notes.append(f"the header does not say which column is the motion: read '{unnamed[0].label}' as x")
        return Column(unnamed[0].index, unnamed[0].label, unnamed[0].name, unnamed[0].unit, "x")
    labels = ", ".join(repr(c.label) for c in columns)
    raise HeaderError(f"{name}, line {first}: no column records the motion; expected a position such as "
                         f"'x (m)', 'Position (m)' or 'y (cm)', or an acceleration such as "
                         f"'Acceleration x (m/s^2)'; got {labels}")


def _factor(column: Column, given: str | None, units: dict[str, float], si: str, name: str) -> tuple[float, str]:
    unit = given if given is not None else column.unit
    if unit is None:
        return 1.0, f"'{column.label}' gives no unit: read as {si}"
    key = unit if unit in units else unit.lower()
    if key not in units:
        allowed = ", ".join(units)
        raise HeaderError(f"{name}: the unit {unit!r} of '{column.label}' is not one SpringLab reads; "
                             f"expected one of {allowed}")
    return units[key], ""


def _column_text(cells: list[str], decimal_comma: bool) -> str:
    """The cells one per line, a missing one as "nan", decimal commas as points; refused lines are kept as is."""
    text = "\n".join(cells)
    if decimal_comma:
        text = text.replace(",", ".")
    return _MISSING_LINE.sub("nan", text)


def _numbers(rows: list[list[str]], first: int, time_column: Column, value_column: Column, decimal_comma: bool,
             name: str) -> tuple[np.ndarray, np.ndarray, int]:
    """The two columns as floats, rows without a number in either dropped (and counted), blank rows ignored.

    Each column is checked by one regular-expression scan over all its
    cells and converted by numpy in one call, instead of a call per cell;
    the first line refused is the one named, as a row-by-row reading would.
    """
    kept = [(line, row) for line, row in enumerate(rows[first:], start=first + 1) if "".join(row).strip()]
    pattern = _NOT_A_NUMBER_COMMA if decimal_comma else _NOT_A_NUMBER
    columns, refusals = [], []
    for order, column in enumerate((time_column, value_column)):
        i = column.index
        # A quoted cell may hold a line break: kept on one line, it is refused whole.
        cells = [row[i].strip().strip('"').strip().replace("\n", " ") if i < len(row) else "" for _, row in kept]
        joined = "\n".join(cells)
        bad = pattern.search(joined)
        if bad is not None:
            refusals.append((joined.count("\n", 0, bad.start()), order, column))
        columns.append(cells)
    if refusals:
        k, _, column = min(refusals, key=lambda refusal: refusal[:2])  # the first line refused
        line, row = kept[k]
        example = "0,125" if decimal_comma else "0.125"
        raise RecordingError(f"{name}, line {line}: '{column.label}' holds {row[column.index].strip()[:30]!r}; "
                             f"expected a number such as {example}")
    arrays = []
    for cells in columns:
        values = np.array(_column_text(cells, decimal_comma).split("\n"), dtype=float) if cells else np.empty(0)
        values[np.isinf(values)] = np.nan  # past the float range: no number either
        arrays.append(values)
    t, values = arrays
    missing = np.isnan(t) | np.isnan(values)
    return t[~missing], values[~missing], int(np.count_nonzero(missing))
