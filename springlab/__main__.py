"""Start SpringLab: ``springlab`` or ``python -m springlab``."""

from __future__ import annotations

import os
import sys


def _display_available() -> bool:
    if sys.platform != "linux" or os.environ.get("QT_QPA_PLATFORM"):
        return True
    return bool(os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY"))


def main(argv: list[str] | None = None) -> int:
    """Open the main window on the default example and run until it closes."""
    argv = sys.argv if argv is None else argv
    if not _display_available():
        print(
            "springlab: no display found (DISPLAY and WAYLAND_DISPLAY are unset). "
            "Run it on a desktop, or set QT_QPA_PLATFORM=offscreen for headless use.",
            file=sys.stderr,
        )
        return 2
    from PySide6.QtWidgets import QApplication

    from springlab.pg_setup import configure_pyqtgraph

    configure_pyqtgraph()
    app = QApplication.instance() or QApplication(argv)
    app.setApplicationName("SpringLab")
    app.setOrganizationName("SpringLab")
    from springlab.app import MainWindow

    window = MainWindow()
    window.show()
    return app.exec()


if __name__ == "__main__":
    sys.exit(main())
