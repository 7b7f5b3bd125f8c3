"""Cycles holding Qt objects are collected in the GUI thread, never in a worker thread."""

from __future__ import annotations

import gc
import threading
import weakref

from PySide6.QtCore import QCoreApplication, QObject

from springlab.process_policy.gui_thread_gc import (
    GuiThreadCollector,
    collect_in_gui_thread,
    release_gui_thread_collection,
)


class _Cyclic(QObject):
    def __init__(self) -> None:
        super().__init__()
        self.me = self  # only the cyclic collector can free it


def _drop_a_cycle(where: list[str]) -> None:
    obj = _Cyclic()
    weakref.finalize(obj, lambda: where.append(threading.current_thread().name))


def test_a_worker_that_allocates_never_collects_a_qt_cycle(qtbot):
    where: list[str] = []
    _drop_a_cycle(where)

    kept: list[list] = []

    def allocate() -> None:  # CPython would collect in this thread: its allocations pass the threshold
        kept.extend([] for _ in range(50 * gc.get_threshold()[0]))

    worker = threading.Thread(target=allocate, name="worker")
    worker.start()
    worker.join()
    assert where == []  # still there: only the GUI thread collects
    qtbot.waitUntil(lambda: where != [], timeout=5000)  # the collector's timer, within its interval
    assert where == [threading.main_thread().name]


def test_garbage_made_in_the_gui_thread_is_collected_while_the_event_loop_runs(qtbot):
    where: list[str] = []
    for _ in range(3):
        _drop_a_cycle(where)
    kept = [[] for _ in range(gc.get_threshold()[0] * 2)]  # live objects count towards the threshold
    qtbot.waitUntil(lambda: len(where) == 3, timeout=5000)
    assert len(kept) and set(where) == {threading.main_thread().name}


def test_there_is_one_collector_and_it_belongs_to_the_gui_thread():
    assert collect_in_gui_thread() is collect_in_gui_thread()
    assert not gc.isenabled()
    errors: list[BaseException] = []

    def install_here() -> None:
        try:
            collect_in_gui_thread()
        except RuntimeError as error:
            errors.append(error)

    worker = threading.Thread(target=install_here)
    worker.start()
    worker.join()
    assert len(errors) == 1 and "GUI thread" in str(errors[0])


def test_release_gives_collection_back_as_it_was(qtbot):
    gc.enable()
    try:
        collector = GuiThreadCollector()
        assert not gc.isenabled()
        collector.release()
        assert gc.isenabled()
    finally:
        gc.disable()  # the session's collector stays in charge


def test_the_command_line_installs_it_and_a_window_alone_does_not(qtbot):
    """Collection in the GUI thread is the springlab command's policy: a window built elsewhere leaves gc alone."""
    from gui import shown_window

    from springlab import cli

    release_gui_thread_collection()
    assert gc.isenabled()
    thresholds = gc.get_threshold()
    window = shown_window(qtbot)
    assert gc.isenabled() and gc.get_threshold() == thresholds
    window.close()
    assert cli._application() is QCoreApplication.instance()
    assert not gc.isenabled()
    assert collect_in_gui_thread().parent() is QCoreApplication.instance()  # not a window: it outlives them
