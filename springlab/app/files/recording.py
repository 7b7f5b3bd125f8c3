"""A recording in progress: frames drawn on the GUI thread in short batches, encoded in a worker thread.

Qt paints only on the GUI thread, so each turn of the event loop draws a few
frames (for at most ``BATCH_MS``) and hands their pixels to the encoder's
queue; the window keeps repainting and answering between batches. The
queue holds at most ``QUEUED_FRAMES``: when the encoder falls behind, a turn
draws nothing and the memory stays bounded (a 1920 × 1080 frame is 8 MB).
Cancel stops both sides and removes the partial file.
"""

from __future__ import annotations

import queue
import threading
import time
from collections.abc import Callable

import numpy as np
from PySide6.QtCore import QEventLoop, QObject, QTimer, Signal
from PySide6.QtGui import QImage

from springlab.app.files.video_file import VideoEncoder, VideoSettings

__all__ = ["RecordingJob", "image_pixels", "BATCH_MS", "QUEUED_FRAMES"]

#: Longest a batch of frames may keep the event loop [ms].
BATCH_MS = 25.0
#: Frames waiting for the encoder at most.
QUEUED_FRAMES = 6
#: How often the GUI looks at the encoder once every frame is drawn [ms].
POLL_MS = 20

_FINISH = None


def image_pixels(image: QImage) -> np.ndarray:
    """A copy of ``image``'s pixels as an H × W × 4 array (B, G, R, A bytes: ``Format_RGB32``)."""
    if image.format() != QImage.Format.Format_RGB32:
        image = image.convertToFormat(QImage.Format.Format_RGB32)
    width, height = image.width(), image.height()
    rows = np.frombuffer(image.constBits(), np.uint8, count=image.bytesPerLine() * height)
    return rows.reshape(height, image.bytesPerLine())[:, : width * 4].reshape(height, width, 4).copy()


class RecordingJob(QObject):
    """Records ``settings.frame_count`` frames of ``render(t)`` (a QImage of ``settings.size``) to a video file.

    ``progress(done, total)`` counts encoded frames; exactly one of ``finished(path)``,
    ``failed(message)`` or ``cancelled()`` ends the job, and ``done`` is then True.
    """

    progress = Signal(int, int)
    finished = Signal(str)
    failed = Signal(str)
    cancelled = Signal()

    def __init__(self, settings: VideoSettings, render: Callable[[float], QImage],
                 parent: QObject | None = None) -> None:
        super().__init__(parent)
        self.settings = settings
        self.render = render
        self.drawn = 0
        self.encoded = 0
        self.done = False
        self.outcome = ""  # "finished", "failed" or "cancelled"
        self.message = ""  # why it failed, naming the file; ``reason`` without the name
        self.reason = ""
        self._queue: queue.Queue = queue.Queue()
        self._stop = threading.Event()
        self._error: BaseException | None = None
        self._written = False  # set by the worker once the file is complete and in place
        self._worker: threading.Thread | None = None
        self._encoder: VideoEncoder | None = None
        self._timer = QTimer(self)
        self._timer.setInterval(0)
        self._timer.timeout.connect(self._turn)

    @property
    def total(self) -> int:
        return self.settings.frame_count

    def start(self) -> None:
        """Open the file and begin; ``OSError`` or ``ValueError`` at once if it cannot be opened."""
        samples = None
        if self.settings.kind == "gif":  # its one palette: from frames spread over the film
            count = self.total
            samples = [image_pixels(self.render(self.settings.frame_time(n)))
                       for n in sorted({0, count // 3, 2 * count // 3, count - 1})]
        self._encoder = VideoEncoder(self.settings, samples)
        self._worker = threading.Thread(target=self._encode, name="springlab-recording", daemon=True)
        self._worker.start()
        self._timer.start()

    def cancel(self) -> None:
        """Stop drawing and encoding; the partial file is removed and ``cancelled`` follows."""
        if self.done:
            return
        self._stop.set()
        self._timer.setInterval(POLL_MS)

    def wait(self) -> str:
        """Run the event loop until the job ends (for the command line); returns the outcome."""
        if not self.done:
            loop = QEventLoop()
            for signal in (self.finished, self.failed, self.cancelled):
                signal.connect(loop.quit)
            if not self.done:
                loop.exec()
        return self.outcome

    # -- the GUI side ---------------------------------------------------------
    def _turn(self) -> None:
        started = time.perf_counter()
        try:
            while (not self._stop.is_set() and self.drawn < self.total and self._queue.qsize() < QUEUED_FRAMES
                   and (time.perf_counter() - started) * 1e3 < BATCH_MS):
                image = self.render(self.settings.frame_time(self.drawn))
                self._queue.put(image_pixels(image))
                self.drawn += 1
                if self.drawn == self.total:
                    self._queue.put(_FINISH)
                    self._timer.setInterval(POLL_MS)
        except Exception as error:  # a frame that cannot be drawn ends the job with its reason
            self._error = error
            self._stop.set()
        if self.encoded or self.drawn:
            self.progress.emit(self.encoded, self.total)
        if self._worker is not None and not self._worker.is_alive():
            self._end()
        elif self._stop.is_set():
            self._queue.put(_FINISH)  # wakes a worker waiting for a frame

    def _end(self) -> None:
        self._timer.stop()
        self.done = True
        if self._error is not None:
            self.outcome = "failed"
            error = self._error
            self.reason = getattr(error, "strerror", None) or str(error) or type(error).__name__
            self.message = f"{self.settings.path.name}: {self.reason}"
            self.failed.emit(self.message)
        elif not self._written:
            self.outcome = "cancelled"
            self.cancelled.emit()
        else:
            self.outcome = "finished"
            self.progress.emit(self.total, self.total)
            self.finished.emit(str(self.settings.path))

    # -- the worker ---------------------------------------------------------------
    def _encode(self) -> None:
        encoder = self._encoder
        try:
            while not self._stop.is_set():
                pixels = self._queue.get()
                if pixels is _FINISH:
                    break
                encoder.encode(pixels)
                self.encoded += 1
            if self._stop.is_set():
                encoder.abort()
            else:
                encoder.finish()
                self._written = True
        except BaseException as error:
            self._error = error
            self._stop.set()
            encoder.abort()
