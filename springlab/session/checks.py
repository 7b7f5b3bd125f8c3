"""One JSON value checked as a field of a session: numbers, whole numbers, flags, text, objects, ranges.

Each check returns the value or raises ``SessionError`` naming the field's
path and what is allowed, with the value shown short and safe (``_shown``).
"""

from __future__ import annotations

import json
import math

from springlab.session.format import SessionError

#: Longest string field (a preset name, a law formula).
MAX_TEXT = 500
#: Largest magnitude accepted for a view limit: beyond it pyqtgraph's ticks break down.
MAX_VIEW = 1e12
#: Largest magnitude accepted for a start or a run's length: far above any spring-mass lesson, and
#: far enough below the float range that what the views compute from it never overflows. A
#: parameter or a law's constant takes the model's own bound (``springlab.model.oscillator``).
MAX_MAGNITUDE = 1e12
#: Largest seed style index (a palette slot; colours repeat with dashes beyond the palette).
MAX_STYLE = 9999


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
            high: float | None = None, bound: float | None = None) -> float:
    """A finite float; ``bound`` also refuses a larger magnitude (what the model and the views can take)."""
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
    if bound is not None and abs(number) > bound:
        limit = _power(bound)
        span = f"at most {limit}" if positive else f"between -{limit} and {limit}"
        raise SessionError(path, f"must be {span} (larger values overflow the plots and the analysis), "
                                 f"got {_shown(value)}")
    return number


def _power(value: float) -> str:
    """A bound as a message shows it: 1e6, 1e12."""
    return f"{value:.0e}".replace("e+0", "e").replace("e+", "e")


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
