"""Python's cyclic garbage collection, run in the GUI thread only: the ``springlab`` command's policy.

CPython collects cycles in whichever thread happens to cross the allocation
threshold. SpringLab runs Python in worker threads (the kernels' load, the
background jobs, the idle memory release), so a cycle that holds Qt objects
(a closed plot with its menus, say) could be destroyed from one of them,
whoever made the cycle: the workers returning plain data does not prevent
it, since the cycles are the GUI thread's own garbage (pyqtgraph's items
and menus hold references to each other). That is not safe: a QObject
destroyed in a worker holds Qt's connection lock while it asks Python for
overrides, and the GUI thread, holding the interpreter while it destroys
another object, waits on that lock: both wait forever. So, as pyqtgraph's
``GarbageCollector`` and calibre do, automatic collection is off and the
same generational rule runs from a timer in the GUI thread.

That is a setting of the whole process, so only the ``springlab`` command
(``cli``) and the test session install it; a window built in a notebook or
another program leaves that program's collector as it was.

Objects without cycles are still freed at once by reference counting; only
cycles wait, until a check (every ``INTERVAL_MS``) finds a generation due.
"""

from __future__ import annotations

import gc

from PySide6.QtCore import QCoreApplication, QObject, QThread, QTimer

__all__ = ["GuiThreadCollector", "collect_in_gui_thread", "release_gui_thread_collection", "INTERVAL_MS"]

#: How often the GUI thread checks whether a generation is due [ms].
INTERVAL_MS = 250

_installed: GuiThreadCollector | None = None


class GuiThreadCollector(QObject):
    """Turns automatic collection off and applies CPython's rule from a GUI-thread timer.

    The rule, as CPython 3.11's ``collect_generations``: collect the oldest
    generation whose count passed its threshold, except that a full
    collection (about 130 ms in a window with numba loaded) waits until the
    objects that reached the oldest generation since the last one are a
    quarter of those it held then.
    """

    def __init__(self, parent: QObject | None = None, interval_ms: int = INTERVAL_MS) -> None:
        super().__init__(parent)
        self._thresholds = gc.get_threshold()
        self._was_enabled = gc.isenabled()
        self._long_lived = len(gc.get_objects(generation=2))
        self._pending = 0  # objects moved to the oldest generation since its last collection
        #: Collections run, per generation (read by tests and the soak).
        self.collections = [0, 0, 0]
        self._timer = QTimer(self)
        self._timer.setInterval(interval_ms)
        self._timer.timeout.connect(self.check)
        gc.disable()
        self._timer.start()

    def check(self) -> None:
        """Run the collection that is due, if one is."""
        counts = gc.get_count()
        if counts[2] > self._thresholds[2] and self._pending > self._long_lived / 4:
            gc.collect(2)
            self._long_lived, self._pending = len(gc.get_objects(generation=2)), 0
            self.collections[2] += 1
        elif counts[1] > self._thresholds[1]:
            young = len(gc.get_objects(generation=0)) + len(gc.get_objects(generation=1))
            self._pending += max(0, young - gc.collect(1))  # the survivors move to the oldest generation
            self.collections[1] += 1
        elif counts[0] > self._thresholds[0]:
            gc.collect(0)
            self.collections[0] += 1

    def release(self) -> None:
        """Give collection back to CPython as it was."""
        self._timer.stop()
        if self._was_enabled:
            gc.enable()


def collect_in_gui_thread() -> GuiThreadCollector:
    """Install the process's collector (once; later calls return it). Call from the GUI thread."""
    global _installed
    app = QCoreApplication.instance()
    if app is None or QThread.currentThread() is not app.thread():
        raise RuntimeError("collect_in_gui_thread() must be called from the GUI thread of a running QApplication")
    if _installed is None:
        _installed = GuiThreadCollector(app)
    return _installed


def release_gui_thread_collection() -> None:
    """Undo ``collect_in_gui_thread`` (tests that end their windows; a no-op if it was not installed)."""
    global _installed
    if _installed is not None:
        _installed.release()
        _installed.deleteLater()
        _installed = None
