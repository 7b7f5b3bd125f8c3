"""Playback of a computed trajectory in real time: a clock, its controls, and the cursors.

The clock reads simulated time from the wall clock, t = t_anchor + (now −
wall_anchor)·speed, re-anchored on every play, pause, seek and speed change:
frames only sample it, so a late or dropped frame never slows playback down
and nothing accumulates into drift. Frames never simulate; they look up the
sample i = round(t/dt) of the trajectories already computed.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable

import pyqtgraph as pg
from PySide6.QtCore import QObject, Qt, QTimer, Signal
from PySide6.QtGui import QBrush, QColor, QPen, QPixmapCache
from PySide6.QtWidgets import (
    QCheckBox,
    QDoubleSpinBox,
    QGraphicsEllipseItem,
    QGraphicsItem,
    QGridLayout,
    QLabel,
    QSlider,
    QStyle,
    QToolButton,
    QWidget,
)

from springlab.app.drawing.theme import Theme
from springlab.app.views.seed_layer import seed_colour

__all__ = ["PlaybackClock", "PlaybackControls", "PlaybackCursors", "sample_index", "cursor_points",
           "cache_plot_items", "SPEED_RANGE", "FRAME_MS", "DOT_SIZE"]

#: Slowest and fastest playback, in simulated seconds per real second.
SPEED_RANGE = (0.1, 4.0)
#: Frame interval of the playback timer [ms] (about 60 Hz).
FRAME_MS = 16
#: Positions of the time slider.
SLIDER_STEPS = 1000


def sample_index(t: float, dt: float, count: int) -> int:
    """The sample nearest to time ``t`` on the grid t_i = i·dt, clamped to 0..count−1."""
    if count <= 0:
        return 0
    if not (dt > 0 and math.isfinite(t)):
        return 0
    return int(min(max(round(t / dt), 0), count - 1))


def cursor_points(t: float, solution, seed_runs: dict, dt: float) -> list[tuple[int | None, float, float]]:
    """Where each trajectory is at time ``t``: (seed id or None for the main one, x, v).

    Sample round(t/dt) of the main trajectory, and of each seed's run from its own start;
    a seed whose run does not reach ``t`` is left out.
    """
    i = sample_index(t, dt, len(solution.t))
    points: list[tuple[int | None, float, float]] = [(None, float(solution.x[i]), float(solution.v[i]))]
    offset = round(t / dt) if dt > 0 else 0
    for seed_id, run in seed_runs.items():
        j = run.start + offset
        if 0 <= j < len(run.t):
            points.append((seed_id, float(run.x[j]), float(run.v[j])))
    return points


#: Most memory the plots' pixmap caches may take while playing [KiB].
CACHE_CEILING_KB = 256 * 1024
_default_cache_limit: int | None = None


def cache_plot_items(plots, on: bool, keep: set) -> None:
    """Cache (or stop caching) the drawn items of ``plots`` as pixmaps, all but ``keep``.

    While playing only the cursors move; with the curves and the field cached
    a frame blits a few pixels of each instead of stroking every segment again
    (about half the frame time with 20 seeds). The cached pixmaps live in
    ``QPixmapCache``, whose default 10 MiB holds far fewer than a plot's items,
    so its limit is raised to what they need while playing and given back
    (and the memory freed) on pause, when a parameter change repaints exactly
    as without the demo.
    """
    global _default_cache_limit
    cached, direct = QGraphicsItem.CacheMode.DeviceCoordinateCache, QGraphicsItem.CacheMode.NoCache
    needed_kb = 0
    for plot in plots:
        viewport = plot.viewport()
        ratio = viewport.devicePixelRatioF()
        area_kb = viewport.width() * viewport.height() * 4 * ratio * ratio / 1024
        transform = plot.viewportTransform()
        for item in plot.getPlotItem().getViewBox().addedItems:
            if item in keep:
                continue
            mode = cached if on and _worth_caching(item, transform, viewport) else direct
            if item.cacheMode() != mode:
                item.setCacheMode(mode)
            if mode == cached:
                needed_kb += area_kb
    if on:
        if _default_cache_limit is None:
            _default_cache_limit = QPixmapCache.cacheLimit()
        QPixmapCache.setCacheLimit(int(min(max(_default_cache_limit, 1.25 * needed_kb), CACHE_CEILING_KB)))
    elif _default_cache_limit is not None:
        QPixmapCache.setCacheLimit(_default_cache_limit)
        _default_cache_limit = None


#: Largest side of an item's pixmap cache, in viewports: past it the item is painted directly.
MAX_CACHE_VIEWPORTS = 4


def _worth_caching(item: QGraphicsItem, transform, viewport: QWidget) -> bool:
    """Whether ``item`` can be cached as a pixmap: it has an area on screen, finite and of sane size.

    Qt makes a pixmap of the item's bounds in device pixels. For an item with no
    area (an empty curve, a lone point) or non-finite bounds that pixmap is
    null, and painting into it prints "QPainter::begin: Paint device returned
    engine == 0, type: 2"; for bounds far beyond the viewport (a curve in a view
    zoomed far in, painted without a viewport, as an export does) the pixmap
    cannot be allocated and is null too.
    """
    if not item.isVisible():
        return False
    bounds = item.boundingRect()
    if not (bounds.width() > 0 and bounds.height() > 0):
        return False
    device = item.deviceTransform(transform).mapRect(bounds)
    values = (device.left(), device.top(), device.width(), device.height())
    if not all(math.isfinite(v) for v in values) or device.width() < 1 or device.height() < 1:
        return False
    limit = MAX_CACHE_VIEWPORTS * max(viewport.width(), viewport.height(), 1)
    return device.width() <= limit and device.height() <= limit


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


class PlaybackControls(QWidget):
    """Play/pause, restart, speed, loop and a time slider for a ``PlaybackClock``.

    The buttons take no keyboard focus, so Space (the window's play/pause
    shortcut) can never also click a focused button.
    """

    def __init__(self, clock: PlaybackClock, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.setObjectName("playback_controls")
        self.clock = clock
        style = self.style()
        self.play_button = QToolButton(self)
        self.play_button.setObjectName("playback_play")
        self.play_button.setToolButtonStyle(Qt.ToolButtonStyle.ToolButtonTextBesideIcon)
        self.play_button.setFocusPolicy(Qt.FocusPolicy.NoFocus)
        self.play_button.setToolTip("Play or pause the animation (Space)")
        self.play_button.clicked.connect(clock.toggle)
        self.restart_button = QToolButton(self)
        self.restart_button.setObjectName("playback_restart")
        self.restart_button.setText("Restart")
        self.restart_button.setIcon(style.standardIcon(QStyle.StandardPixmap.SP_MediaSkipBackward))
        self.restart_button.setToolButtonStyle(Qt.ToolButtonStyle.ToolButtonTextBesideIcon)
        self.restart_button.setFocusPolicy(Qt.FocusPolicy.NoFocus)
        self.restart_button.setToolTip("Back to t = 0 (Home)")
        self.restart_button.clicked.connect(clock.restart)
        self.speed = QDoubleSpinBox(self)
        self.speed.setObjectName("playback_speed")
        self.speed.setRange(*SPEED_RANGE)
        self.speed.setDecimals(2)
        self.speed.setSingleStep(0.1)
        self.speed.setSuffix(" ×")
        self.speed.setValue(clock.speed)
        self.speed.setToolTip("Playback speed: simulated seconds per real second (0.1× to 4×; [ and ] change it)")
        self.speed.valueChanged.connect(clock.set_speed)
        self.loop = QCheckBox("Loop", self)
        self.loop.setObjectName("playback_loop")
        self.loop.setToolTip("Start again from t = 0 at the end instead of stopping")
        self.slider = QSlider(Qt.Orientation.Horizontal, self)
        self.slider.setObjectName("playback_slider")
        self.slider.setRange(0, SLIDER_STEPS)
        self.slider.setToolTip("Simulated time: drag to move the mass, the cursors and the energy bars")
        self.slider.valueChanged.connect(self._slider_moved)
        self.time_label = QLabel(self)
        self.time_label.setObjectName("playback_time")
        self.time_label.setMinimumWidth(self.fontMetrics().horizontalAdvance("t = 000.00 s of 000.00 s"))
        layout = QGridLayout(self)
        layout.setContentsMargins(4, 2, 4, 2)
        layout.addWidget(self.play_button, 0, 0)
        layout.addWidget(self.restart_button, 0, 1)
        speed_label = QLabel("Speed", self)
        speed_label.setBuddy(self.speed)
        layout.addWidget(speed_label, 1, 0)
        layout.addWidget(self.speed, 1, 1)
        layout.addWidget(self.loop, 2, 0, 1, 2)
        layout.addWidget(self.time_label, 3, 0, 1, 2)
        layout.addWidget(self.slider, 4, 0, 1, 2)
        layout.setRowStretch(5, 1)
        self._updating = False
        clock.playingChanged.connect(self._show_playing)
        clock.timeChanged.connect(self.show_time)
        clock.speedChanged.connect(self._show_speed)
        self._show_playing(clock.playing)
        self.show_time(clock.t)

    def _show_playing(self, playing: bool) -> None:
        pixmap = QStyle.StandardPixmap.SP_MediaPause if playing else QStyle.StandardPixmap.SP_MediaPlay
        self.play_button.setIcon(self.style().standardIcon(pixmap))
        self.play_button.setText("Pause" if playing else "Play")

    def _show_speed(self, speed: float) -> None:
        if abs(self.speed.value() - speed) > 1e-9:
            self.speed.blockSignals(True)
            self.speed.setValue(speed)
            self.speed.blockSignals(False)

    def show_time(self, t: float) -> None:
        end = self.clock.end
        self.time_label.setText(f"t = {t:.2f} s of {end:.2f} s")
        position = round(SLIDER_STEPS * t / end) if end > 0 else 0
        if position != self.slider.value():
            self._updating = True
            self.slider.setValue(position)
            self._updating = False

    def _slider_moved(self, position: int) -> None:
        if not self._updating:
            self.clock.seek(position / SLIDER_STEPS * self.clock.end)


#: Diameter of a playback dot on the phase plane [px].
DOT_SIZE = 13.0


class _Dot(QGraphicsEllipseItem):
    """A dot of fixed pixel size at a data point: a plain Qt item, so moving it repaints
    only its own few pixels (one scatter item for all dots would repaint their whole
    bounding box, most of the plot, on every frame)."""

    def __init__(self) -> None:
        super().__init__(-DOT_SIZE / 2, -DOT_SIZE / 2, DOT_SIZE, DOT_SIZE)
        self.setFlag(QGraphicsItem.GraphicsItemFlag.ItemIgnoresTransformations)
        self.setZValue(30)


class PlaybackCursors:
    """The playback time in the plots: a line on x(t) and a dot on every phase trajectory.

    Own items, beside the plots' field-time cursor and dots, so the two times
    never fight. ``points`` holds what the dots show: (seed id or None, x, v),
    and ``dots`` the dot items in the same order (the first is the main trajectory's).
    """

    def __init__(self, time_plot: pg.PlotWidget, phase_plot: pg.PlotWidget, theme: Theme) -> None:
        self.line = pg.InfiniteLine(angle=90, movable=False)
        self.line.setZValue(30)
        time_plot.addItem(self.line)
        self._phase_plot = phase_plot
        self.dots: list[_Dot] = []
        self.theme = theme
        self.points: list[tuple[int | None, float, float]] = []
        self._styles: dict[int, int] = {}  # the seeds' styles the dots were coloured for
        self.visible = True
        self.set_theme(theme)

    @property
    def items(self) -> set:
        """Every item this object puts in the plots."""
        return {self.line, *self.dots}

    def set_theme(self, theme: Theme) -> None:
        self.theme = theme
        colour = pg.mkColor(theme.foreground)
        colour.setAlpha(200)
        self.line.setPen(pg.mkPen(colour, width=2))
        pen = QPen(QColor(theme.foreground), 2.0)
        pen.setCosmetic(True)
        self._pen = pen
        self._colours: list[str | None] = [None] * len(self.dots)  # restyle on the next frame
        for dot in self.dots:
            dot.setPen(pen)

    def set_visible(self, visible: bool) -> None:
        self.visible = visible
        self.line.setVisible(visible)
        for dot in self.dots:
            dot.setVisible(visible and dot.data(0) is not None)

    def _dot(self, k: int) -> _Dot:
        while len(self.dots) <= k:
            dot = _Dot()
            dot.setPen(self._pen)
            self._phase_plot.addItem(dot)
            self.dots.append(dot)
            self._colours.append(None)
        return self.dots[k]

    def show(self, t: float, solution, seed_runs: dict, seeds, dt: float) -> None:
        """Put the cursors at time ``t``: sample round(t/dt) of each trajectory."""
        if solution is None or not self.visible:
            return
        self.line.setValue(t)
        points = cursor_points(t, solution, seed_runs, dt)
        styles = {seed.id: seed.style for seed in seeds}
        if points == self.points and styles == self._styles and all(self._colours[:len(points)]):
            return  # the dots are where they are (a parameter change at the same time and start)
        self.points, self._styles = points, styles
        for k, (seed_id, x, v) in enumerate(points):
            dot = self._dot(k)
            colour = self.theme.main_curve if seed_id is None else seed_colour(self.theme, styles.get(seed_id, 0))
            name = QColor(colour).name()
            if self._colours[k] != name:
                self._colours[k] = name
                dot.setBrush(QBrush(QColor(colour)))
            dot.setData(0, seed_id if seed_id is not None else -1)
            dot.setPos(x, v)
            dot.setVisible(True)
        for dot in self.dots[len(points):]:
            dot.setData(0, None)
            dot.setVisible(False)
