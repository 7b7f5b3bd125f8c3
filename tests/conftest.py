"""Shared pytest setup: Qt runs offscreen unless the caller chose a platform.

Set at import time, before any test module imports Qt, so the suite runs on a
machine with no display.
"""

import os

os.environ.setdefault("QT_QPA_PLATFORM", "offscreen")
