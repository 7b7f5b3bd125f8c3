"""File ▸ Export image / Export data / Record animation, and Edit ▸ Copy plot images to the clipboard.

The commands live on ``window.exports``; their questions (``ask_image_options``,
``ask_record_options``, ``ask_path``) and ``show_error`` are plain callables
that tests replace. A recording runs while the window stays live behind a
window-modal progress dialog with Cancel (``files.recording``).
"""

from __future__ import annotations

import os
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

from PySide6.QtCore import QObject, Qt
from PySide6.QtWidgets import (
    QApplication,
    QComboBox,
    QDialog,
    QDialogButtonBox,
    QFileDialog,
    QFormLayout,
    QHBoxLayout,
    QLabel,
    QMessageBox,
    QProgressDialog,
    QSpinBox,
    QWidget,
)

from springlab.app.drawing.theme import THEMES
from springlab.app.shell.declared import Action
from springlab.app.views.record_dialog import RecordDialog, RecordRequest

if TYPE_CHECKING:
    from springlab.app.files.recording import RecordingJob
    from springlab.app.state.simulation import SimulationState

__all__ = ["ImageRequest", "ExportCommands", "ExportDialog", "RecordRequest", "install", "SIZE_CHOICES"]


def _export():
    """``springlab.app.files.export``, imported when a command first needs it, not at start-up."""
    from springlab.app.files import export

    return export

SIZE_CHOICES = (
    ("Slides, 1920 × 1080", (1920, 1080)),
    ("HD, 1280 × 720", (1280, 720)),
    ("4K, 3840 × 2160", (3840, 2160)),
    ("Handout, 2400 × 1600", (2400, 1600)),
    ("Custom", None),
)
TARGETS = (("Whole window", "window"), ("x(t) plot", "time"), ("Phase plane", "phase"))


@dataclass(frozen=True)
class ImageRequest:
    """What to export: ``target`` is "window", "time" or "phase"; ``size`` in pixels; ``kind`` "png" or "svg"."""

    target: str
    size: tuple[int, int]
    kind: str = "png"


class ExportDialog(QDialog):
    """Choose what to export, its size and format."""

    def __init__(self, parent: QWidget | None = None, target: str = "window") -> None:
        super().__init__(parent)
        self.setWindowTitle("Export image")
        self.setObjectName("export_dialog")
        self.target_box = QComboBox(self)
        self.target_box.setObjectName("export_target")
        for text, key in TARGETS:
            self.target_box.addItem(text, key)
        self.target_box.setCurrentIndex(max(0, self.target_box.findData(target)))
        self.size_box = QComboBox(self)
        self.size_box.setObjectName("export_size")
        for text, size in SIZE_CHOICES:
            self.size_box.addItem(text, size)
        self.width_box, self.height_box = QSpinBox(self), QSpinBox(self)
        for box, name in ((self.width_box, "export_width"), (self.height_box, "export_height")):
            box.setObjectName(name)
            box.setRange(16, _export().MAX_SIDE)
            box.setSuffix(" px")
        self.width_box.setValue(1920)
        self.height_box.setValue(1080)
        self.format_box = QComboBox(self)
        self.format_box.setObjectName("export_format")
        self.format_box.addItem("PNG image", "png")
        self.format_box.addItem("SVG drawing (vector; size ignored)", "svg")
        self.size_box.currentIndexChanged.connect(self._size_chosen)
        sizes = QHBoxLayout()
        sizes.addWidget(self.width_box)
        sizes.addWidget(QLabel("×", self))
        sizes.addWidget(self.height_box)
        form = QFormLayout(self)
        form.addRow("Export", self.target_box)
        form.addRow("Size", self.size_box)
        form.addRow("", sizes)
        form.addRow("Format", self.format_box)
        buttons = QDialogButtonBox(QDialogButtonBox.StandardButton.Ok | QDialogButtonBox.StandardButton.Cancel, self)
        buttons.accepted.connect(self.accept)
        buttons.rejected.connect(self.reject)
        form.addRow(buttons)

    def _size_chosen(self, index: int) -> None:
        size = self.size_box.itemData(index)
        if size:
            self.width_box.setValue(size[0])
            self.height_box.setValue(size[1])

    def request(self) -> ImageRequest:
        return ImageRequest(self.target_box.currentData(), (self.width_box.value(), self.height_box.value()),
                            self.format_box.currentData())


class ExportCommands(QObject):
    """The export commands of one window."""

    def __init__(self, window, state: SimulationState, frames) -> None:
        super().__init__(window)
        #: The window as a host: the image of it all, its status line, the dialogs' parent.
        self.window = window
        self.state, self.frames = state, frames
        self.last_directory = str(Path.home())
        self.ask_image_options: Callable[[], ImageRequest | None] = self._dialog_options
        self.ask_record_options: Callable[[float], RecordRequest | None] = self._record_options
        self.recording: RecordingJob | None = None
        self.progress: QProgressDialog | None = None
        self.ask_path: Callable[[str, str], str | None] = self._dialog_path
        self.show_error: Callable[[str, str], None] = lambda title, text: QMessageBox.warning(window, title, text)

    def target(self, name: str) -> QWidget:
        time_plot, phase_plot = self.frames.plots
        return {"window": self.window, "time": time_plot, "phase": phase_plot}[name]

    def export_image(self, request: ImageRequest, path: str | os.PathLike) -> bool:
        """Write the requested image to ``path`` (PNG or SVG by ``request.kind``)."""
        path = Path(path)
        if path.suffix.lower() != f".{request.kind}":
            path = path.with_name(path.name + f".{request.kind}")
        try:
            QApplication.setOverrideCursor(Qt.CursorShape.WaitCursor)
            try:
                _export().save_image(self.target(request.target), path, request.size)
            finally:
                QApplication.restoreOverrideCursor()
        except (OSError, ValueError) as error:
            self.show_error("Cannot export image", f"{path}: {getattr(error, 'strerror', None) or error}")
            return False
        self.window.statusBar().showMessage(f"Exported {path.name}", 6000)
        self.last_directory = str(path.parent)
        return True

    def export_data(self, path: str | os.PathLike) -> bool:
        """Write t, x, v of every trajectory as CSV to ``path``."""
        path = Path(path)
        try:
            _export().save_csv(self.window, path)
        except OSError as error:
            self.show_error("Cannot export data", f"{path}: {error.strerror or error}")
            return False
        self.window.statusBar().showMessage(f"Exported {path.name}", 6000)
        self.last_directory = str(path.parent)
        return True

    # -- recording ------------------------------------------------------------
    def start_recording(self, request: RecordRequest, path: str | os.PathLike) -> RecordingJob:
        """Begin recording the window's run to ``path``; ``ValueError`` or ``OSError`` if it cannot start.

        The film shows the main trajectory from t = 0 in real time; with ``request.with_plots``
        also x(t) and the phase plane (with every seed's dot) as the window draws them now.
        """
        from springlab.app.files.recording import RecordingJob
        from springlab.app.files.video_file import video_settings
        from springlab.app.views.recording_frames import FrameComposer

        self.window.flush_redraw()
        state, frame = self.state, self.frames.frame
        run = state.run
        settings = video_settings(path, request.size, request.fps, request.duration, longest=run.t_end)
        if frame is None:
            raise ValueError("there is no trajectory to record")
        demo = self.window.features.get("demo")
        hidden = demo.cursors.items if demo is not None else ()
        plots = self.frames.plots if request.with_plots else None
        composer = FrameComposer(settings.size, THEMES[state.display.theme], self.window.font(), state.oscillator,
                                 frame.solution, run.dt, plots=plots, hidden=hidden, seed_runs=frame.seed_runs,
                                 seeds=state.seeds)
        job = RecordingJob(settings, composer.frame, self)
        for signal in (job.finished, job.failed, job.cancelled):
            signal.connect(lambda *_: composer.close())
        try:
            job.start()
        except BaseException:
            composer.close()
            raise
        return job

    def record_animation(self, request: RecordRequest, path: str | os.PathLike) -> RecordingJob | None:
        """Record to ``path`` (its suffix made to match ``request.kind``) behind a progress dialog with Cancel."""
        path = Path(path)
        if path.suffix.lower() != f".{request.kind}":
            path = path.with_name(path.name + f".{request.kind}")
        try:
            job = self.start_recording(request, path)
        except (OSError, ValueError) as error:
            self.show_error("Cannot record the animation", f"{path}: {getattr(error, 'strerror', None) or error}")
            return None
        self.recording = job
        self.last_directory = str(path.parent)
        progress = QProgressDialog(f"Recording {path.name}…", "Cancel", 0, job.total, self.window)
        progress.setObjectName("record_progress")
        progress.setWindowTitle("Record animation")
        progress.setWindowModality(Qt.WindowModality.WindowModal)
        progress.setAutoClose(False)
        progress.setAutoReset(False)
        progress.setMinimumDuration(0)
        progress.canceled.connect(job.cancel)
        job.progress.connect(lambda done, total: self._show_progress(progress, done, total))
        for signal in (job.finished, job.failed, job.cancelled):
            signal.connect(lambda *_: self._recording_ended(job, progress))
        self.progress = progress
        progress.show()
        return job

    def _show_progress(self, progress: QProgressDialog, done: int, total: int) -> None:
        progress.setValue(done)
        progress.setLabelText(f"Recording {self.recording.settings.path.name if self.recording else ''}: "
                              f"frame {done:,} of {total:,}")

    def _recording_ended(self, job: RecordingJob, progress: QProgressDialog) -> None:
        progress.canceled.disconnect(job.cancel)  # closing the dialog would report a cancel
        progress.close()
        progress.deleteLater()
        self.progress = None
        self.recording = None
        bar = self.window.statusBar()
        if job.outcome == "finished":
            bar.showMessage(f"Recorded {job.settings.path.name} ({job.total:,} frames)", 6000)
        elif job.outcome == "cancelled":
            bar.showMessage("Recording cancelled", 4000)
        else:
            self.show_error("Cannot record the animation", job.message)

    def record_dialog(self) -> bool:
        """File ▸ Record animation…: ask what and where, then record."""
        request = self.ask_record_options(self.state.run.t_end)
        if request is None:
            return False
        suggested = Path(self.last_directory) / f"springlab-animation.{request.kind}"
        path = self.ask_path(request.kind, str(suggested))
        return self.record_animation(request, path) is not None if path else False

    def _record_options(self, run_duration: float) -> RecordRequest | None:
        dialog = RecordDialog(run_duration, self.window)
        return dialog.request() if dialog.exec() == QDialog.DialogCode.Accepted else None

    def copy(self, target: str) -> None:
        _export().copy_image(self.target(target))
        self.window.statusBar().showMessage("Copied the plot image to the clipboard", 4000)

    # -- menu entry points ---------------------------------------------------
    def image_dialog(self) -> bool:
        request = self.ask_image_options()
        if request is None:
            return False
        suggested = Path(self.last_directory) / f"springlab-{request.target}.{request.kind}"
        path = self.ask_path(request.kind, str(suggested))
        return self.export_image(request, path) if path else False

    def data_dialog(self) -> bool:
        path = self.ask_path("csv", str(Path(self.last_directory) / "springlab-trajectories.csv"))
        return self.export_data(path) if path else False

    def _dialog_options(self) -> ImageRequest | None:
        dialog = ExportDialog(self.window)
        return dialog.request() if dialog.exec() == QDialog.DialogCode.Accepted else None

    def _dialog_path(self, kind: str, suggested: str) -> str | None:
        filters = {"png": "PNG images (*.png)", "svg": "SVG drawings (*.svg)", "csv": "CSV files (*.csv)",
                   "mp4": "MP4 videos (*.mp4)", "gif": "Animated GIFs (*.gif)"}
        path, _ = QFileDialog.getSaveFileName(self.window, "Export", suggested, filters[kind])
        return path or None


ACTIONS = (
    Action("export_image", "Export &image…", lambda exports: exports.image_dialog(), "file", "Ctrl+E",
           "Save the window or a plot as PNG (e.g. 1920×1080 for slides) or SVG", before=("quit",)),
    Action("export_csv", "Export &data (CSV)…", lambda exports: exports.data_dialog(), "file", "Ctrl+Shift+E",
           "Save t, x, v of the main and every seeded trajectory, with the parameters", before=("quit",)),
    Action("record_animation", "&Record animation…", lambda exports: exports.record_dialog(), "file", (),
           "Save the animation (and the plots, if chosen) as an MP4 video or an animated GIF", before=("quit",),
           separator_after=True),
    Action("copy_phase", "Copy &phase-plane image", lambda exports: exports.copy("phase"), "edit", "Ctrl+Shift+C",
           "Put the phase plane on the clipboard as an image"),
    Action("copy_time", "Copy &x(t) image", lambda exports: exports.copy("time"), "edit", (),
           "Put the x(t) plot on the clipboard as an image"),
)


def install(parent, state: SimulationState, frames) -> ExportCommands:
    """The export and copy commands behind ``ACTIONS``; the window keeps them as ``window.exports``."""
    parent.menus["edit"].insertSeparator(parent.action("copy_phase"))
    return ExportCommands(parent, state, frames)
