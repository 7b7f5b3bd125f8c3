"""Playback of a computed trajectory in real time: the clock.

The clock reads simulated time from the wall clock, t = t_anchor + (now −
wall_anchor)·speed, re-anchored on every play, pause, seek and speed change:
frames only sample it, so a late or dropped frame never slows playback down
and nothing accumulates into drift. Frames never simulate; they look up the
sample i = round(t/dt) of the trajectories already computed (``sample_index``).
Its controls are in ``playback_controls``, its cursors in the plots in
``playback_cursors``.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable

from PySide6.QtCore import QObject, Qt, QTimer, Signal

__all__ = ["PlaybackClock", "sample_index", "SPEED_RANGE", "FRAME_MS"]

#: Slowest and fastest playback, in simulated seconds per real second.
SPEED_RANGE = (0.1, 4.0)
#: Frame interval of the playback timer [ms] (about 60 Hz).
FRAME_MS = 16


def sample_index(t: float, dt: float, count: int) -> int:
    """The sample nearest to time ``t`` on the grid t_i = i·dt, clamped to 0..count−1."""
    if count <= 0:
        return 0
    if not (dt > 0 and math.isfinite(t)):
        return 0
    return int(min(max(round(t / dt), 0), count - 1))



class PlaybackClock(QObject):
    """Simulated time that advances with real time × ``speed`` while playing.

    At the end it stops (or, with ``loop``, starts again from 0). ``elapsed_real``
    and ``advanced`` count the real and simulated seconds played (not seeks),
    and ``ticks``/``max_gap`` the frames since the last ``play``, so tests and
    the frame-rate measurement can use the clock's own account.
    """

    timeChanged = Signal(float)
    playingChanged = Signal(bool)
    speedChanged = Signal(float)

    def __init__(self, parent: QObject | None = None, now: Callable[[], float] = time.perf_counter) -> None:
        super().__init__(parent)
        self._now = now
        self._t = 0.0
        self._end = 0.0
        self._speed = 1.0
        self.loop = False
        self._anchor_t = 0.0
        self._anchor_wall = 0.0
        self.elapsed_real = 0.0
        self.advanced = 0.0
        self.ticks = 0
        self.max_gap = 0.0
        self._last_tick: float | None = None
        self._timer = QTimer(self)
        self._timer.setTimerType(Qt.TimerType.PreciseTimer)
        self._timer.setInterval(FRAME_MS)
        self._timer.timeout.connect(self._tick)

    # -- reading ----------------------------------------------------------
    @property
    def t(self) -> float:
        """Current simulated time [s]."""
        return self._t

    @property
    def end(self) -> float:
        return self._end

    @property
    def speed(self) -> float:
        return self._speed

    @property
    def playing(self) -> bool:
        return self._timer.isActive()

    # -- commands ---------------------------------------------------------
    def play(self) -> None:
        if self.playing or self._end <= 0:
            return
        if self._t >= self._end:
            self._t = 0.0
            self.timeChanged.emit(self._t)
        self._anchor(self._now())
        self.ticks = 0
        self.max_gap = 0.0
        self._last_tick = None
        self._timer.start()
        self.playingChanged.emit(True)

    def pause(self) -> None:
        if not self.playing:
            return
        self._advance(self._now())
        self._timer.stop()
        self.playingChanged.emit(False)
        self.timeChanged.emit(self._t)

    def toggle(self) -> None:
        if self.playing:
            self.pause()
        else:
            self.play()

    def restart(self) -> None:
        """Back to t = 0; keeps playing if it was."""
        self.seek(0.0)

    def seek(self, t: float) -> None:
        """Jump to time ``t`` (clamped to 0..end); playback goes on from there."""
        now = self._now()
        if self.playing:
            self._advance(now)
        self._t = min(max(float(t), 0.0), self._end)
        self._anchor(now)
        self.timeChanged.emit(self._t)

    def set_speed(self, speed: float) -> None:
        speed = min(max(float(speed), SPEED_RANGE[0]), SPEED_RANGE[1])
        if speed == self._speed:
            return
        now = self._now()
        if self.playing:
            self._advance(now)
            self._anchor(now)
        self._speed = speed
        self.speedChanged.emit(speed)

    def set_end(self, end: float) -> None:
        """A new duration (a new trajectory): the time stays where it is unless past the end."""
        self._end = max(float(end), 0.0)
        if self._t > self._end:
            self.seek(self._end)
            if self.playing and not self.loop:
                self.pause()

    # -- internals ----------------------------------------------------------
    def _anchor(self, now: float) -> None:
        self._anchor_t = self._t
        self._anchor_wall = now

    def _advance(self, now: float) -> bool:
        """Move t to ``now`` and book the segment since the anchor; re-anchors. True at the end."""
        real = now - self._anchor_wall
        t = self._anchor_t + real * self._speed
        reached_end = t >= self._end
        if reached_end and self.loop and self._end > 0:
            t = math.fmod(t, self._end)
        elif reached_end:
            t = self._end
        self.elapsed_real += real
        self.advanced += (self._end - self._anchor_t if reached_end and not self.loop else real * self._speed)
        self._t = t
        self._anchor(now)
        return reached_end

    def _tick(self) -> None:
        now = self._now()
        if self._last_tick is not None:
            self.max_gap = max(self.max_gap, now - self._last_tick)
        self._last_tick = now
        self.ticks += 1
        reached_end = self._advance(now)
        self.timeChanged.emit(self._t)
        if reached_end and not self.loop:
            self._timer.stop()
            self.playingChanged.emit(False)
