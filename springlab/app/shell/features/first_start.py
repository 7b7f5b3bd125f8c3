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
prepared; each stage the child reports is loaded here as soon as it is
cached. Until every stage is loaded (on a filled cache as well) nothing
that needs a kernel of a later stage runs on the GUI thread or compiles in
this process: the engine's workers wait for the stage (``stage_of``), their
progress bars moving as they wait. The window draws its first curves
through ``when_ready``, once the first stage is loaded (the main run and its
drawing); the field and the seeds follow with the second.
"""

from __future__ import annotations

import math
import subprocess
import sys
import threading
import time
from collections.abc import Callable

from PySide6.QtCore import QEvent, QObject, Qt, QTimer, Signal
from PySide6.QtWidgets import QLabel

from springlab import jit_cache, prepare
from springlab.model.work import SLICE_STEPS

__all__ = ["install", "NOTE_TEXT", "kernels_will_compile", "KernelLoader", "stage_of", "stop_loading"]

NOTE_TEXT = "Preparing the numerical kernels (first start only, a few seconds)…"


def kernels_will_compile() -> bool:
    """True when loading the model's kernels will compile them (their disk cache is empty).

    Both trajectory loops are asked: each module's kernels are cached, and
    made stale by a change of their source, on their own.
    """
    from springlab.model import kernels, trajectory_kernel

    return any(jit_cache.will_compile(loop) for loop in (kernels.integrate, trajectory_kernel.integrate_one))


#: The products that run the main trajectory's kernels (and the laws' evaluation): ready with the first stages
#: for the lesson's laws, with the formula laws' stage for formula laws; every other product waits for all stages.
_RUN_PRODUCTS = frozenset({"frame", "field", "nullclines", "equilibria", "manifolds", "energy", "spectrum",
                           "comparison"})
_STAGE = {name: number for number, (name, _stage) in enumerate(prepare.STAGES)}


def stage_of(product: str, session) -> int:
    """The number of the preparation stage (``prepare.STAGES``) whose kernels ``product`` needs for ``session``.

    The main run of the lesson's laws without seeds (the first curves) needs the first stage only; the field,
    the seeds and the rest of the plane need the second.
    """
    if product not in _RUN_PRODUCTS:
        return len(prepare.STAGES) - 1
    if not session.oscillator.has_default_laws:
        return _STAGE[prepare.FORMULA_LAWS]
    if product == "frame" and not session.seeds and session.run.steps <= SLICE_STEPS:
        return _STAGE[prepare.FIRST_CURVES]  # one short run: ``simulate``'s own loop, never the batch loop
    return _STAGE[prepare.FIELD_AND_SEEDS]


#: Seconds over which a wait's progress covers about two thirds of what is left: a bar that moves, slowing down.
_WAIT_SCALE = 20.0
#: Longest wait at exit for a stage being loaded (a stage loads in about a second from a filled cache).
STOP_SECONDS = 10.0


class KernelLoader(QObject):
    """Loads the kernels once per process in a background thread; ``curves_ready`` when the first curves can draw.

    ``compiling`` says whether the cache was empty (the child process
    compiles them, stage by stage, and each stage is loaded here as soon as
    the child has cached it); ``error`` holds the words of a failed
    preparation, after which the kernels compile on first use, as numba
    does by itself.
    """

    curves_ready = Signal()
    finished = Signal()

    def __init__(self) -> None:
        super().__init__()
        self.compiling = kernels_will_compile()
        self.error = ""
        self.is_ready = False
        self.is_finished = False
        self._stages = [threading.Event() for _ in prepare.STAGES]
        self._stopping = False
        self._loading = threading.Lock()  # held while a stage loads
        self._thread = threading.Thread(target=self._run, name="springlab-kernels", daemon=True)
        self._thread.start()

    def stage_ready(self, number: int) -> bool:
        """True once stage ``number``'s kernels are loaded in this process (or the preparation gave up)."""
        return self._stages[number].is_set()

    def wait_for(self, number: int, progress: Callable[[float], None]) -> None:
        """Block (in a worker) until stage ``number`` is loaded, calling ``progress`` every 0.1 s with a
        fraction that keeps moving (``progress`` raises to cancel the wait)."""
        started = time.monotonic()
        while not self._stages[number].wait(0.1):
            progress(0.95 * (1.0 - math.exp(-(time.monotonic() - started) / _WAIT_SCALE)))

    def stop(self, timeout: float = STOP_SECONDS) -> None:
        """Load no more stages (the process is about to exit), waiting up to ``timeout`` for one being loaded.

        A process that exits while this thread is inside numba's loading of compiled code can crash as it
        tears down; waiting for a child's next stage is harmless, and the child goes on filling the cache.
        """
        self._stopping = True
        if self._loading.acquire(timeout=timeout):
            self._loading.release()

    def _load(self, number: int) -> bool:
        """Load stage ``number`` here; False once ``stop`` was called."""
        with self._loading:
            if self._stopping:
                return False
            prepare.STAGES[number][1]()
            self._stage_done(number)
        return True

    def _run(self) -> None:
        try:
            if self.compiling:
                self._load_as_the_child_caches()
            else:
                for number in range(len(prepare.STAGES)):
                    if not self._load(number):
                        break
        except Exception as error:  # the window still draws: the kernels then load on first use
            self.error = f"the kernels could not be prepared in advance: {error}"
        with self._loading:  # no signal once ``stop`` has returned: Qt may be tearing down
            if self._stopping:
                for stage in self._stages:
                    stage.set()  # a worker still waiting goes on
                self.is_finished = True
                return
            for number in range(len(self._stages)):
                self._stage_done(number)
            self.is_finished = True
            self.finished.emit()

    def _stage_done(self, number: int) -> None:
        self._stages[number].set()
        if number == 0 and not self.is_ready:
            self.is_ready = True
            self.curves_ready.emit()

    def _load_as_the_child_caches(self) -> None:
        """``springlab --prepare`` in a child process (its compiling never holds this process's interpreter);
        each stage it reports is loaded here from the cache it has just written."""
        child = subprocess.Popen([sys.executable, "-m", "springlab", "--prepare"], stdout=subprocess.PIPE,
                                 stderr=subprocess.PIPE, text=True)
        names = [name for name, _stage in prepare.STAGES]
        for line in child.stdout:
            words = line.strip()
            for number, name in enumerate(names):
                if words.startswith(name) and not self._stages[number].is_set():
                    self._load(number)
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


def stop_loading() -> None:
    """Before the process exits: the loader (if one started) loads nothing more and ends the stage it loads."""
    with _LOCK:
        started = list(_LOADER)
    for kernels in started:
        kernels.stop()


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
        if not kernels.is_finished:
            # Nothing that needs a kernel not loaded yet runs on the GUI thread (there it would load, or compile,
            # in one event): the engine's workers wait for its stage, showing progress as they wait.
            engine = self._window.engine
            engine.inline_allowed = lambda name, session: kernels.stage_ready(stage_of(name, session))
            engine.gate = lambda name, session, progress: kernels.wait_for(stage_of(name, session), progress)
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
