"""What a session file is: its format name and version, the errors it gives, the app's limits.

Shared by the checks (``checks``), the sections (``sections``) and the text
(``text``) of ``springlab.session``; pure Python, no Qt.
"""

from __future__ import annotations

from dataclasses import dataclass

from springlab.document import MAX_SESSION_SAMPLES

__all__ = ["FORMAT", "VERSION", "KNOWN_VERSIONS", "SUFFIX", "MAX_FILE_BYTES", "SessionError", "SessionLimits"]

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
