"""File ▸ Record animation…: the film's format, size, frame rate, length and whether the plots are in it."""

from __future__ import annotations

from dataclasses import dataclass

from PySide6.QtWidgets import (
    QCheckBox,
    QComboBox,
    QDialog,
    QDialogButtonBox,
    QDoubleSpinBox,
    QFormLayout,
    QHBoxLayout,
    QLabel,
    QWidget,
)

from springlab.app.state.limits import LONGEST_RECORDING

__all__ = ["RecordRequest", "RecordDialog", "RECORD_SIZES", "RECORD_RATES", "LONGEST_RECORDING"]

RECORD_SIZES = (
    ("HD, 1280 × 720", (1280, 720)),
    ("Projector, 1024 × 768", (1024, 768)),
    ("Full HD, 1920 × 1080", (1920, 1080)),
    ("Small, 640 × 360", (640, 360)),
)
RECORD_RATES = (30, 24, 15)
FORMATS = (("MP4 video (H.264)", "mp4"), ("Animated GIF", "gif"))


@dataclass(frozen=True)
class RecordRequest:
    """What to record: ``kind`` "mp4" or "gif", ``size`` in pixels, ``fps``, ``duration`` [s], and the plots or not."""

    kind: str
    size: tuple[int, int]
    fps: int
    duration: float
    with_plots: bool


class RecordDialog(QDialog):
    """Asks for a ``RecordRequest``; the length starts at the whole run, ``run_duration`` seconds."""

    def __init__(self, run_duration: float, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.setWindowTitle("Record animation")
        self.setObjectName("record_dialog")
        self.run_duration = run_duration
        self.format_box = QComboBox(self)
        self.format_box.setObjectName("record_format")
        for text, kind in FORMATS:
            self.format_box.addItem(text, kind)
        self.format_box.setToolTip("MP4 plays everywhere and stays small; a GIF plays in any web page or slide")
        self.size_box = QComboBox(self)
        self.size_box.setObjectName("record_size")
        for text, size in RECORD_SIZES:
            self.size_box.addItem(text, size)
        self.fps_box = QComboBox(self)
        self.fps_box.setObjectName("record_fps")
        for rate in RECORD_RATES:
            self.fps_box.addItem(f"{rate} frames per second", rate)
        longest = min(run_duration, LONGEST_RECORDING)
        self.whole_run = QCheckBox(f"The whole run, T = {run_duration:.4g} s", self)
        self.whole_run.setObjectName("record_whole_run")
        self.whole_run.setChecked(run_duration <= LONGEST_RECORDING)
        self.whole_run.setEnabled(run_duration <= LONGEST_RECORDING)
        self.duration_box = QDoubleSpinBox(self)
        self.duration_box.setObjectName("record_duration")
        self.duration_box.setRange(min(0.1, longest), longest)
        self.duration_box.setDecimals(1)
        self.duration_box.setSuffix(" s")
        self.duration_box.setValue(longest)
        self.duration_box.setToolTip(f"The film shows the motion from t = 0 in real time (at most {longest:.4g} s)")
        self.plots_box = QCheckBox("Include x(t) and the phase plane, with the time cursor", self)
        self.plots_box.setObjectName("record_plots")
        self.plots_box.setChecked(True)
        self.frames_label = QLabel(self)
        self.frames_label.setObjectName("record_frames")
        self.whole_run.toggled.connect(self._update)
        self.duration_box.valueChanged.connect(self._update)
        self.fps_box.currentIndexChanged.connect(self._update)
        length = QHBoxLayout()
        length.addWidget(self.whole_run)
        length.addWidget(self.duration_box)
        form = QFormLayout(self)
        form.addRow("Format", self.format_box)
        form.addRow("Size", self.size_box)
        form.addRow("Frame rate", self.fps_box)
        form.addRow("Length", length)
        form.addRow("", self.plots_box)
        form.addRow("", self.frames_label)
        buttons = QDialogButtonBox(QDialogButtonBox.StandardButton.Ok | QDialogButtonBox.StandardButton.Cancel, self)
        buttons.button(QDialogButtonBox.StandardButton.Ok).setText("Record…")
        buttons.accepted.connect(self.accept)
        buttons.rejected.connect(self.reject)
        form.addRow(buttons)
        self._update()

    @property
    def duration(self) -> float:
        """The chosen length [s]; the spin box rounds to 0.1 s, so it is held to the run's T."""
        return self.run_duration if self.whole_run.isChecked() else min(self.duration_box.value(), self.run_duration)

    def _update(self) -> None:
        self.duration_box.setEnabled(not self.whole_run.isChecked())
        frames = max(1, round(self.duration * self.fps_box.currentData()))
        self.frames_label.setText(f"{frames:,} frames, {self.duration:.4g} s of motion in real time")

    def request(self) -> RecordRequest:
        return RecordRequest(self.format_box.currentData(), self.size_box.currentData(), self.fps_box.currentData(),
                             self.duration, self.plots_box.isChecked())
