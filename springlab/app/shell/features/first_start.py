"""The app's start: the compiled kernels are made ready off the GUI thread while the window paints.

The model's kernels are ``numba.njit(cache=True)`` functions: a process
loads them from numba's disk cache (a few tenths of a second), or, with the
cache empty (a new install that skipped ``springlab --prepare``, a new
Python, changed sources), compiles them, which takes tens of seconds. The
window's first draw would spend that time on the GUI thread. So the app's
window (``paint_first``) calls ``start()`` as it is built: a background
thread loads the kernels the first curves need (``springlab.prepare``) and
then the others, so that a later first use (a sweep, the Chaos workspace)
loads nothing on the GUI thread. With the cache empty it first runs
``springlab --prepare`` in a child process, whose compiling never holds this
process's interpreter, and a note over the plots says what is being
prepared. The window draws its first curves through ``when_ready``.
"""

from __future__ import annotations

import subprocess
import sys
import threading
from collections.abc import Callable

from PySide6.QtCore import QEvent, QObject, Qt, QTimer, Signal
from PySide6.QtWidgets import QLabel

from springlab import jit_cache, prepare

__all__ = ["install", "NOTE_TEXT", "kernels_will_compile", "KernelLoader"]

NOTE_TEXT = "Preparing the numerical kernels (first start only, a few seconds)…"


def kernels_will_compile() -> bool:
    """True when loading the model's kernels will compile them (their disk cache is empty).

    Both trajectory loops are asked: each module's kernels are cached, and
    made stale by a change of their source, on their own.
    """
    from springlab.model import kernels, trajectory_kernel

    return any(jit_cache.will_compile(loop) for loop in (kernels.integrate, trajectory_kernel.integrate_one))


class KernelLoader(QObject):
    """Loads the kernels once per process in a background thread; ``curves_ready`` when the first curves can draw.

    ``compiling`` says whether the cache was empty (the child process
    compiles them); ``error`` holds the words of a failed preparation, after
    which the kernels compile on first use, as numba does by itself.
    """

    curves_ready = Signal()
    finished = Signal()

    def __init__(self) -> None:
        super().__init__()
        self.compiling = kernels_will_compile()
        self.error = ""
        self.is_ready = False
        self.is_finished = False
        self._thread = threading.Thread(target=self._run, name="springlab-kernels", daemon=True)
        self._thread.start()

    def _run(self) -> None:
        try:
            child = self._start_child() if self.compiling else None
            stages = iter(prepare.STAGES)
            next(stages)[1]()  # the first curves' kernels, from the cache
            self._ready()
            if child is not None:
                self._wait_for(child)
            for _name, stage in stages:
                stage()
        except Exception as error:  # the window still draws: the kernels then load on first use
            self.error = f"the kernels could not be prepared in advance: {error}"
            self._ready()
        self.is_finished = True
        self.finished.emit()

    def _ready(self) -> None:
        if not self.is_ready:
            self.is_ready = True
            self.curves_ready.emit()

    @staticmethod
    def _start_child() -> subprocess.Popen:
        """``springlab --prepare`` in a child process (its compiling never holds this process's interpreter),
        returned once it has cached the first curves' kernels (or ended)."""
        child = subprocess.Popen([sys.executable, "-m", "springlab", "--prepare"], stdout=subprocess.PIPE,
                                 stderr=subprocess.PIPE, text=True)
        for line in child.stdout:
            if line.strip().startswith(prepare.FIRST_CURVES):
                break
        return child

    @staticmethod
    def _wait_for(child: subprocess.Popen) -> None:
        _out, err = child.communicate()
        if child.returncode != 0:
            lines = err.strip().splitlines()
            raise RuntimeError(lines[-1] if lines else f"exit status {child.returncode}")


_LOADER: list[KernelLoader] = []
_LOCK = threading.Lock()


def loader() -> KernelLoader:
    """The process's loader, started on first use."""
    with _LOCK:
        if not _LOADER:
            _LOADER.append(KernelLoader())
        return _LOADER[0]


class FirstStartNote(QLabel):
    """A label centred over ``area`` (the plots), while the kernels compile."""

    def __init__(self, window, text: str) -> None:
        area = window.splitter
        # A child of the splitter would become one of its panes: the label floats on the central widget.
        super().__init__(text, window.centralWidget())
        self.setObjectName("first_start_note")
        self.setAlignment(Qt.AlignmentFlag.AlignCenter)
        self.setWordWrap(True)
        self.setStyleSheet("QLabel { background: rgba(30, 30, 30, 215); color: white; font-weight: bold;"
                           " padding: 14px 20px; border-radius: 6px; }")
        self._area = area
        area.installEventFilter(self)
        self._place()
        self.show()
        self.raise_()

    def _place(self) -> None:
        area = self._area
        width = min(max(area.width() - 40, 200), 640)
        self.setFixedWidth(width)
        self.adjustSize()
        corner = area.mapTo(self.parentWidget(), area.rect().topLeft())
        self.move(corner.x() + (area.width() - self.width()) // 2,
                  corner.y() + max((area.height() - self.height()) // 2, 0))

    def eventFilter(self, watched: QObject, event: QEvent) -> bool:
        if watched is self._area and event.type() in (QEvent.Type.Resize, QEvent.Type.Move):
            self._place()
        return False

    def done(self) -> None:
        """The kernels are ready: the note goes for good."""
        self._area.removeEventFilter(self)
        self.hide()
        self.deleteLater()


class FirstStart(QObject):
    """The window's side of the start: the note on a cold cache, and the first draw once the kernels are ready."""

    def __init__(self, window) -> None:
        super().__init__(window)
        self._window = window
        self.note: FirstStartNote | None = None
        self._waiting: list[Callable[[], None]] = []

    def start(self) -> None:
        """Start loading the kernels (once per process); on a cold cache show the note at once."""
        kernels = loader()
        if kernels.compiling and not kernels.is_ready and self.note is None:
            self.note = FirstStartNote(self._window, NOTE_TEXT)
            self.note.destroyed.connect(self._note_gone)
            self.when_ready(self._curves_drawable)

    def when_ready(self, then: Callable[[], None]) -> None:
        """Call ``then`` (the first draw) now if the first curves' kernels are loaded, else once they are."""
        kernels = loader()
        if kernels.is_ready:
            then()
            return
        self._waiting.append(then)
        kernels.curves_ready.connect(self._curves_ready, Qt.ConnectionType.QueuedConnection)
        if kernels.is_ready:  # ready between the check and the connection
            QTimer.singleShot(0, self._curves_ready)

    def _curves_ready(self) -> None:
        waiting, self._waiting = self._waiting, []
        for then in waiting:
            then()

    def _curves_drawable(self) -> None:
        if self.note is not None:
            self.note.done()

    def _note_gone(self, *_args) -> None:
        self.note = None


def install(parent) -> FirstStart:
    return FirstStart(parent)
