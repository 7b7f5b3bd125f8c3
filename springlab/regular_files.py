"""Open and replace only regular files, so a named pipe, a folder or a device never hangs or breaks anything.

Opening a named pipe for reading blocks until some other program writes to
it, and replacing a device node by rename (as an atomic save does) destroys
it for every program on the machine when SpringLab runs with the rights to do
so. Every path the user or the settings hand to SpringLab therefore goes
through here first: ``check_regular`` refuses with a one-line message in the
user's words, and ``open_regular`` opens with ``O_NONBLOCK`` (so even a path
swapped for a pipe after the check cannot block) and confirms with ``fstat``
on the open descriptor. No Qt, so the command line uses it before any window.
"""

from __future__ import annotations

import os
import stat
from typing import BinaryIO

__all__ = ["NotRegularFileError", "BadPathError", "kind_of", "check_regular", "check_target", "open_regular"]

_KINDS = (
    (stat.S_ISDIR, "a folder"),
    (stat.S_ISFIFO, "a named pipe"),
    (stat.S_ISCHR, "a character device"),
    (stat.S_ISBLK, "a block device"),
    (stat.S_ISSOCK, "a socket"),
)


class NotRegularFileError(OSError):
    """``path`` names something other than a regular file; ``str()`` is the whole user-facing sentence."""

    def __init__(self, path: str | os.PathLike, kind: str, purpose: str) -> None:
        self.kind = kind
        name = os.path.basename(os.fspath(path)) or os.fspath(path)
        self.sentence = f"{name} is not a regular file (it is {kind}): {purpose}"
        super().__init__(self.sentence)
        self.filename = os.fspath(path)
        self.strerror = self.sentence

    def __str__(self) -> str:
        return self.sentence


class BadPathError(OSError):
    """``path`` cannot name any file (it holds a NUL character); ``str()`` is the user-facing sentence."""

    def __init__(self, path: str | os.PathLike) -> None:
        shown = os.fspath(path)
        shown = shown.replace("\0", "\\0") if isinstance(shown, str) else repr(shown)
        self.sentence = f"{shown[:200]} is not a usable path: it holds a NUL character, which no file name can"
        super().__init__(self.sentence)
        self.filename = os.fspath(path)
        self.strerror = self.sentence

    def __str__(self) -> str:
        return self.sentence


def _stat(path: str | os.PathLike) -> os.stat_result:
    """``os.stat``, with a path no file can have (a NUL inside) refused as an ``OSError`` like the others."""
    try:
        return os.stat(path)
    except ValueError:  # "embedded null byte"
        raise BadPathError(path) from None


def kind_of(mode: int) -> str:
    """What a ``st_mode`` describes, in words ("a named pipe"); "a regular file" for one."""
    if stat.S_ISREG(mode):
        return "a regular file"
    for test, kind in _KINDS:
        if test(mode):
            return kind
    return "not a file"


def check_regular(path: str | os.PathLike, purpose: str = "SpringLab opens only session files") -> os.stat_result:
    """The ``stat`` of ``path`` if it is a regular file; ``NotRegularFileError`` if it is anything else.

    ``FileNotFoundError`` and other ``OSError`` pass through (``BadPathError`` for a path
    holding a NUL). ``stat`` never opens the file, so a pipe is refused without blocking.
    """
    info = _stat(path)
    if not stat.S_ISREG(info.st_mode):
        raise NotRegularFileError(path, kind_of(info.st_mode), purpose)
    return info


def check_target(path: str | os.PathLike, purpose: str = "SpringLab writes only regular files") -> None:
    """Refuse a write target that exists and is not a regular file (a missing one is fine: it is created)."""
    try:
        check_regular(path, purpose)
    except FileNotFoundError:
        return


def open_regular(path: str | os.PathLike, purpose: str = "SpringLab opens only session files") -> BinaryIO:
    """``path`` opened for binary reading, refused unless it is a regular file, without ever blocking.

    The ``stat`` first refuses the common case with a clear message; the
    ``O_NONBLOCK`` open and the ``fstat`` of the descriptor then close the race
    of a file replaced by a pipe between the two.
    """
    check_regular(path, purpose)
    flags = os.O_RDONLY | getattr(os, "O_NONBLOCK", 0) | getattr(os, "O_NOCTTY", 0) | getattr(os, "O_BINARY", 0)
    fd = os.open(path, flags)
    try:
        info = os.fstat(fd)
        if not stat.S_ISREG(info.st_mode):
            raise NotRegularFileError(path, kind_of(info.st_mode), purpose)
        if hasattr(os, "set_blocking"):
            os.set_blocking(fd, True)  # a regular file: ordinary reads from here on
        return os.fdopen(fd, "rb")
    except BaseException:
        os.close(fd)
        raise
