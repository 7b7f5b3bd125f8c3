"""Between the window and the session document: capture a ``Session``, apply one atomically.

The window's state is one ``Session`` value, so ``capture`` is that
value as a document and ``apply`` replaces it (``SimulationState.restore``).
Validation happens entirely before ``apply`` (``read_session`` with
``APP_LIMITS``), so a refused file leaves the window exactly as it was.
"""

from __future__ import annotations

import dataclasses
import os

from springlab.app.drawing.theme import THEMES
from springlab.app.state.limits import FIELD_DENSITY_RANGE, ZOOM_LIMITS
from springlab.app.state.seeds import DIRECTIONS, MAX_SEEDS
from springlab.app.state.simulation import MAX_INTERACTIVE_STEPS
from springlab.session import Display, Session, SessionError, SessionLimits, read_session

__all__ = ["APP_LIMITS", "capture", "apply", "load", "content_of"]

#: The window's own limits, which a session file must respect.
APP_LIMITS = SessionLimits(
    max_seeds=MAX_SEEDS,
    directions=tuple(DIRECTIONS),
    themes=tuple(THEMES),
    density=tuple(FIELD_DENSITY_RANGE),
    zoom=tuple(ZOOM_LIMITS),
    max_steps=MAX_INTERACTIVE_STEPS,
)


def capture(window) -> Session:
    """The window's current session as a plain value (no Qt objects inside): its state, as it is."""
    return window.state.to_session()


def content_of(session: Session) -> Session:
    """The part of a session whose change is unsaved work: not the view, the look or the preset label."""
    return dataclasses.replace(session, time_view=None, phase_view=None, display=Display(), preset=None)


def load(path: str | os.PathLike) -> Session:
    """Read and fully validate a session file against the window's limits (``SessionError``/``OSError``)."""
    return read_session(path, APP_LIMITS)


def apply(window, session: Session) -> None:
    """Make the window show ``session`` (already validated against ``APP_LIMITS``).

    The state replaces its value in one step, or refuses it whole with
    ``SessionError`` before anything has changed; the window then shows it.
    """
    try:
        window.state.restore(session)
    except ValueError as error:
        raise SessionError("run", str(error)) from None
    window.redraw()
