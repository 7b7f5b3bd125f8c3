"""Start SpringLab: ``springlab`` or ``python -m springlab`` (arguments: see ``springlab --help``)."""

from __future__ import annotations

import os
import sys


def _display_available() -> bool:
    if sys.platform != "linux" or os.environ.get("QT_QPA_PLATFORM"):
        return True
    return bool(os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY"))


def main(argv: list[str] | None = None) -> int:
    """Run the command line (``springlab.cli``): the app, a preset, a session, or a headless export.

    ``argv`` are the arguments after the program name (default ``sys.argv[1:]``).
    With no display on Linux the app prints one line about QT_QPA_PLATFORM
    instead of letting Qt abort.
    """
    from springlab.cli import main as cli_main

    return cli_main(sys.argv[1:] if argv is None else argv, display_available=_display_available)


if __name__ == "__main__":
    sys.exit(main())
