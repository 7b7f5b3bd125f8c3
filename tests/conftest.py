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
