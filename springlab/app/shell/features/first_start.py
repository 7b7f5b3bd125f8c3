"""On a cold first start, a note over the plots says the numerical kernels are being prepared.

The first simulation is the first call into numba; with its disk cache empty
(a new install, a new Python, changed sources) that call compiles the kernels
for a few seconds, and the freshly painted window would show empty plots with
no word about why. ``install`` checks the cache index of the kernel the first
draw runs (``springlab.jit_cache.will_compile``: one small file read) and, only
when it is empty, shows a note centred over both plots. The first curves are
drawn at once in plain Python (``springlab.model.warm_start``) without numba;
once they are painted the window checks the cache, shows the note if the
kernels must compile, and starts preparing them in the background (on every
start: with a filled cache that is a load of a few tenths of a second). The
note stays until the compiled kernels are ready.
"""

from __future__ import annotations

from PySide6.QtCore import QEvent, QObject, Qt, QTimer
from PySide6.QtWidgets import QLabel

from springlab import jit_cache
from springlab.model import warm_start

__all__ = ["install", "COLD_START_S", "NOTE_TEXT", "kernels_will_compile"]

#: Roughly how long the first draw takes with an empty cache on a 2-core machine [s].
COLD_START_S = 5
NOTE_TEXT = f"Preparing the numerical kernels (first start only, about {COLD_START_S} s)…"
#: How often the note checks whether the kernels are ready [ms].
POLL_MS = 250


def kernels_will_compile() -> bool:
    """True when loading the model's kernels will compile them (their disk cache is empty); imports numba."""
    from springlab.model import kernels
    from springlab.model.jit import compiled

    return jit_cache.will_compile(compiled(kernels).integrate)


class FirstStartNote(QLabel):
    """A label centred over ``area`` (the plots), hidden once the compiled kernels are ready."""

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
        self._poll = QTimer(self)
        self._poll.setInterval(POLL_MS)
        self._poll.timeout.connect(self._check)
        self._poll.start()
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

    def _check(self) -> None:
        if warm_start.kernels_loaded():
            self.done()

    def done(self) -> None:
        """The compiled kernels are ready: the note goes for good."""
        self._poll.stop()
        self._area.removeEventFilter(self)
        self.hide()
        self.deleteLater()


class FirstStart(QObject):
    """Once the first curves are painted: prepare the compiled kernels, with the note if that means compiling."""

    def __init__(self, window) -> None:
        super().__init__(window)
        self._window = window
        self.note: FirstStartNote | None = None
        # On the next turn of the event loop: the slot that says the curves are painted returns at once.
        window.first_drawn.connect(lambda: QTimer.singleShot(0, self._after_first_curves))

    def _after_first_curves(self) -> None:
        if kernels_will_compile():
            self.note = FirstStartNote(self._window, NOTE_TEXT)
            self.note.destroyed.connect(self._note_gone)
        warm_start.start_loading()

    def _note_gone(self, *_args) -> None:
        self.note = None


def install(window) -> FirstStart:
    return FirstStart(window)
