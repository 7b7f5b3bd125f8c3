"""Shared pytest setup: Qt runs offscreen unless the caller chose a platform.

Set at import time, before any test module imports Qt, so the suite runs on a
machine with no display.
"""

import os

os.environ.setdefault("QT_QPA_PLATFORM", "offscreen")

import pytest


@pytest.fixture
def window(qtbot):
    """A shown main window, its first redraw done (test files with other needs define their own)."""
    from gui import shown_window

    win = shown_window(qtbot)
    yield win
    demo = getattr(win, "demo", None)
    if demo is not None:
        demo.clock.pause()  # a playing animation would keep ticking into the next test


@pytest.fixture
def settings_dir(tmp_path):
    """An empty settings folder for this test only (recent files, last session, geometry, recovery)."""
    from PySide6.QtCore import QSettings

    folder = tmp_path / "settings"
    QSettings.setPath(QSettings.Format.IniFormat, QSettings.Scope.UserScope, str(folder))
    yield folder
    QSettings.setPath(QSettings.Format.IniFormat, QSettings.Scope.UserScope, str(tmp_path / "after"))
