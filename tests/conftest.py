"""Shared pytest setup: Qt runs offscreen unless the caller chose a platform.

Set at import time, before any test module imports Qt, so the suite runs on a
machine with no display.
"""

import os

os.environ.setdefault("QT_QPA_PLATFORM", "offscreen")

import pytest


@pytest.fixture(autouse=True, scope="session")
def _gui_thread_collector(qapp):
    """As in the app, cycles are collected in the GUI thread only (``gui_thread_gc``), for every test.

    With CPython's automatic collection, a worker thread of one test (the
    kernels' load, say) could destroy the closed plots of an earlier one, and
    deadlock with the GUI thread.
    """
    from springlab.process_policy.gui_thread_gc import collect_in_gui_thread, release_gui_thread_collection

    collect_in_gui_thread()
    yield
    release_gui_thread_collection()


@pytest.fixture(autouse=True, scope="session")
def _arrays_off_huge_pages():
    """As in the app, numpy advises no huge pages (``huge_pages``) and malloc's thresholds are fixed
    (``malloc_thresholds``), with one arena (``malloc_arenas``): the soak measures the memory a user's
    window keeps."""
    from springlab.process_policy.huge_pages import keep_arrays_off_huge_pages
    from springlab.process_policy.malloc_arenas import one_malloc_arena
    from springlab.process_policy.malloc_thresholds import fix_malloc_thresholds

    keep_arrays_off_huge_pages()
    fix_malloc_thresholds()
    one_malloc_arena()


@pytest.fixture(autouse=True)
def _collection_between_tests(_gui_thread_collector):
    """Run the collection that is due after each test, also one that never ran Qt's event loop.

    The collector is looked up each time: a test may release it and have a window install another.
    """
    from springlab.process_policy.gui_thread_gc import collect_in_gui_thread

    yield
    collect_in_gui_thread().check()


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


@pytest.fixture(autouse=True)
def _delete_closed_main_windows():
    """Delete the main windows a test closed (pytest-qt closes them; it does not delete them).

    A closed window stays alive while its own signals hold callbacks that name it, and
    hundreds of them slow every later window down. Runs after pytest-qt's teardown.
    """
    yield
    import sys

    module = sys.modules.get("springlab.app.shell.main_window")
    if module is None:
        return
    from PySide6.QtCore import QCoreApplication, QEvent
    from PySide6.QtWidgets import QApplication

    closed = [w for w in QApplication.topLevelWidgets() if isinstance(w, module.MainWindow) and not w.isVisible()]
    for window in closed:
        window.deleteLater()
    if closed:
        QCoreApplication.sendPostedEvents(None, QEvent.Type.DeferredDelete)
