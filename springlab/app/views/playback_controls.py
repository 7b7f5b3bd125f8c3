"""The playback controls: play/pause, restart, speed, loop and a time slider for a ``PlaybackClock``."""

from __future__ import annotations

from PySide6.QtCore import QEvent, Qt
from PySide6.QtWidgets import QCheckBox, QDoubleSpinBox, QGridLayout, QLabel, QSlider, QStyle, QToolButton, QWidget

from springlab.app.views.playback import SPEED_RANGE, PlaybackClock

__all__ = ["PlaybackControls", "SLIDER_STEPS"]

#: Positions of the time slider.
SLIDER_STEPS = 1000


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
        self._size_time_label()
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

    def _size_time_label(self) -> None:
        """The time label as wide as its longest text in the present font (the presentation zoom)."""
        self.time_label.setMinimumWidth(self.fontMetrics().horizontalAdvance("t = 000.00 s of 000.00 s"))

    def changeEvent(self, event) -> None:
        super().changeEvent(event)
        if event.type() == QEvent.Type.FontChange:
            self._size_time_label()

    def _slider_moved(self, position: int) -> None:
        if not self._updating:
            self.clock.seek(position / SLIDER_STEPS * self.clock.end)


