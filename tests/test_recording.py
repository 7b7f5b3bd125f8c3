"""Recording the animation: settings, the encoder read back with PyAV, the window's command, Cancel, the CLI."""

from __future__ import annotations

import math
import os
import subprocess
import sys
from fractions import Fraction
from pathlib import Path

import av
import numpy as np
import pytest
from gui import settle
from PySide6.QtCore import QRect
from PySide6.QtGui import QColor, QImage, QPainter
from PySide6.QtWidgets import QPushButton

from springlab.app.files.recording import RecordingJob, image_pixels
from springlab.app.files.video_file import VideoSettings, gif_palette, video_settings
from springlab.app.state.presets import find_preset
from springlab.app.views.record_dialog import RecordDialog, RecordRequest
from springlab.app.views.recording_frames import frame_layout

ROOT = Path(__file__).resolve().parent.parent


def read_film(path: Path) -> tuple[list[np.ndarray], tuple[int, int], float, Fraction | None]:
    """The frames (RGB arrays), (width, height), the length in seconds and the stream's stated rate."""
    with av.open(str(path)) as container:
        stream = container.streams.video[0]
        frames = list(container.decode(stream))
        rate = stream.average_rate
        times = [float(f.pts * f.time_base) for f in frames]
    step = times[1] - times[0] if len(times) > 1 else 0.0
    length = times[-1] + (step if path.suffix == ".mp4" else _last_delay(path))
    return [f.to_ndarray(format="rgb24") for f in frames], (frames[0].width, frames[0].height), length, rate


def _last_delay(path: Path) -> float:
    """A GIF's last frame's delay [s], read from its graphic control extension."""
    data = path.read_bytes()
    at = data.rfind(b"\x21\xf9\x04")
    return int.from_bytes(data[at + 4:at + 6], "little") / 100


def solid_frames(size: tuple[int, int]):
    """A render function: frame at time t is a colour that changes with t, with a bar that moves."""
    width, height = size

    def render(t: float) -> QImage:
        image = QImage(width, height, QImage.Format.Format_RGB32)
        image.fill(QColor(int(40 * t) % 256, 120, 200))
        bar = QImage(8, height, QImage.Format.Format_RGB32)
        bar.fill(QColor("white"))
        painter = QPainter(image)
        painter.drawImage(int(t * 30) % width, 0, bar)
        painter.end()
        return image

    return render


def record(settings: VideoSettings, render) -> RecordingJob:
    job = RecordingJob(settings, render)
    job.start()
    assert job.wait() == "finished", job.message
    return job


# -- settings ---------------------------------------------------------------------------------
@pytest.mark.parametrize("path, size, fps, duration, words", [
    ("film.avi", (1280, 720), 30, 5.0, "must end in .mp4 or .gif; got 'film.avi'"),
    ("film", (1280, 720), 30, 5.0, "must end in .mp4 or .gif"),
    ("film.mp4", (1280, 720), 0, 5.0, "frame rate must be a whole number of frames per second from 1 to 60; got 0"),
    ("film.mp4", (1280, 720), 61, 5.0, "from 1 to 60; got 61"),
    ("film.gif", (1280, 720), 2.5, 5.0, "whole number"),
    ("film.mp4", (10000, 720), 30, 5.0, "64 to 3840 pixels a side and at most 3840×2160 in all; got 10000×720"),
    ("film.gif", (3840, 3840), 30, 5.0, "at most 3840×2160 in all; got 3840×3840"),
    ("film.gif", (32, 720), 30, 5.0, "64 to 3840"),
    ("film.mp4", (1281, 720), 30, 5.0, "an MP4 needs an even width and height"),
    ("film.mp4", (1280, 720), 30, 0.0, "more than 0 s and at most the run's T = 12 s; got 0 s"),
    ("film.mp4", (1280, 720), 30, 12.5, "at most the run's T = 12 s; got 12.5 s"),
    ("film.mp4", (1280, 720), 30, math.nan, "more than 0 s"),
])
def test_bad_settings_are_refused_in_one_line(path, size, fps, duration, words):
    with pytest.raises(ValueError) as caught:
        video_settings(path, size, fps, duration, longest=12.0)
    message = str(caught.value)
    assert words in message and "\n" not in message


def test_good_settings():
    settings = video_settings("Film.GIF", (1281, 721), 24, 2.5)  # a GIF may have odd sides
    assert settings.kind == "gif" and settings.frame_count == 60 and settings.frame_time(12) == 0.5
    assert video_settings("a.mp4", (1280, 720), 30, 10.0, longest=10.0).frame_count == 300
    with pytest.raises(ValueError, match="at most 600 s"):
        video_settings("a.mp4", (1280, 720), 30, 601.0)


# -- the encoder --------------------------------------------------------------------------------
@pytest.mark.parametrize("suffix", [".mp4", ".gif"])
@pytest.mark.parametrize("fps", [30, 24, 15])
def test_a_film_has_its_frames_size_and_rate(qapp, tmp_path, suffix, fps):
    settings = video_settings(tmp_path / f"film{suffix}", (320, 240), fps, 1.0)
    job = record(settings, solid_frames(settings.size))
    assert job.encoded == fps
    frames, size, length, rate = read_film(settings.path)
    assert len(frames) == fps and size == (320, 240)
    assert length == pytest.approx(1.0, abs=0.011)  # GIF delays are whole hundredths, the total is kept
    if suffix == ".mp4":
        assert rate == fps
    assert not np.array_equal(frames[0], frames[-1])
    assert sorted(p.name for p in tmp_path.iterdir()) == [settings.path.name]  # no temporary file left


def test_frames_keep_their_colours(qapp, tmp_path):
    """A GIF keeps flat colours exactly; an MP4 within a few levels (H.264 is lossy)."""
    for suffix, tolerance in ((".gif", 0), (".mp4", 6)):
        settings = video_settings(tmp_path / f"c{suffix}", (160, 120), 10, 0.5)
        record(settings, lambda _t: _filled((160, 120), QColor(200, 30, 90)))
        frames, *_ = read_film(settings.path)
        middle = frames[2][60, 80].astype(int)
        assert np.max(np.abs(middle - [200, 30, 90])) <= tolerance, (suffix, middle)


def test_a_gif_keeps_a_colour_that_appears_only_later(qapp, tmp_path):
    """The palette comes from frames spread over the film, not the first alone."""
    settings = video_settings(tmp_path / "late.gif", (160, 120), 10, 2.0)
    record(settings, lambda t: _filled((160, 120), QColor("white") if t < 1.0 else QColor(200, 30, 90)))
    frames, *_ = read_film(settings.path)
    assert tuple(frames[0][60, 80]) == (255, 255, 255)
    assert tuple(frames[-1][60, 80]) == (200, 30, 90)


def _filled(size, colour) -> QImage:
    image = QImage(*size, QImage.Format.Format_RGB32)
    image.fill(colour)
    return image


def test_the_gif_palette_keeps_the_commonest_colours_exactly(qapp):
    image = _filled((64, 64), QColor(250, 250, 250))
    image.setPixelColor(3, 3, QColor(0, 114, 178))
    palette, table = gif_palette(image_pixels(image))
    assert palette.shape == (256, 4) and table.shape == (32768,)
    assert tuple(palette[0, 1:]) == (250, 250, 250) and tuple(palette[1, 1:]) == (0, 114, 178)
    assert table[((250 >> 3) << 10) | ((250 >> 3) << 5) | (250 >> 3)] == 0
    assert table[((0 >> 3) << 10) | ((114 >> 3) << 5) | (178 >> 3)] == 1


def test_cancel_stops_and_leaves_no_file(qapp, qtbot, tmp_path):
    target = tmp_path / "film.mp4"
    settings = video_settings(target, (320, 240), 30, 20.0)
    job = RecordingJob(settings, solid_frames(settings.size))
    job.start()
    qtbot.waitUntil(lambda: job.encoded >= 5, timeout=10000)
    job.cancel()
    assert job.wait() == "cancelled"
    assert job.encoded < settings.frame_count
    assert list(tmp_path.iterdir()) == []


def test_cancel_keeps_the_file_that_was_there(qapp, qtbot, tmp_path):
    target = tmp_path / "film.gif"
    target.write_bytes(b"the film of yesterday")
    job = RecordingJob(video_settings(target, (320, 240), 30, 20.0), solid_frames((320, 240)))
    job.start()
    qtbot.waitUntil(lambda: job.drawn >= 3, timeout=10000)
    job.cancel()
    assert job.wait() == "cancelled"
    assert target.read_bytes() == b"the film of yesterday"
    assert list(tmp_path.iterdir()) == [target]


def test_a_frame_that_cannot_be_drawn_fails_the_job_with_its_reason(qapp, tmp_path):
    def render(t: float) -> QImage:
        if t > 0.2:
            raise ValueError("the trajectory stopped")
        return _filled((320, 240), QColor("white"))

    job = RecordingJob(video_settings(tmp_path / "film.mp4", (320, 240), 30, 1.0), render)
    job.start()
    assert job.wait() == "failed"
    assert job.message == "film.mp4: the trajectory stopped"
    assert list(tmp_path.iterdir()) == []


def test_a_folder_that_does_not_exist_is_refused_at_start(qapp, tmp_path):
    job = RecordingJob(video_settings(tmp_path / "nowhere" / "film.mp4", (320, 240), 30, 1.0),
                       solid_frames((320, 240)))
    with pytest.raises(OSError):
        job.start()
    assert not job.done


# -- frames of the window ------------------------------------------------------------------------
def test_frame_layouts_share_the_frame():
    for size in ((1280, 720), (1024, 768), (1921, 1081)):
        for tall in (False, True):
            rects = frame_layout(size, True, tall)
            area = sum(r.width() * r.height() for r in rects.values())
            assert area == size[0] * size[1]
            assert all(QRect(0, 0, *size).contains(r) for r in rects.values())
            names = list(rects)
            for i, a in enumerate(names):
                for b in names[i + 1:]:
                    assert not rects[a].intersects(rects[b])
        assert frame_layout(size, False, False) == {"animation": QRect(0, 0, *size)}


@pytest.mark.parametrize("preset, with_plots", [("driven", True), ("pendulum", True), ("pendulum", False)])
def test_the_window_records_its_animation(qtbot, window, tmp_path, preset, with_plots):
    window.state.apply_preset(find_preset(preset))
    settle(qtbot, window)
    window.seeds.add(0.5, 0.5)
    settle(qtbot, window)
    cursors = window.demo.cursors
    line_before = cursors.line.value()
    request = RecordRequest("mp4", (320, 180), 10, 2.0, with_plots)
    job = window.exports.start_recording(request, tmp_path / "film.mp4")
    assert job.wait() == "finished"
    frames, size, length, rate = read_film(tmp_path / "film.mp4")
    assert len(frames) == 20 and size == (320, 180) and rate == 10 and length == pytest.approx(2.0)
    assert not np.array_equal(frames[0], frames[10])  # it moves
    assert cursors.line.value() == line_before and cursors.line.isVisible()  # the window's cursors are untouched
    assert window.time_plot.size().width() > 0


def test_the_window_refuses_a_film_longer_than_the_run(window, tmp_path):
    request = RecordRequest("gif", (320, 180), 10, window.state.run.t_end + 1, False)
    with pytest.raises(ValueError, match="at most the run's T"):
        window.exports.start_recording(request, tmp_path / "film.gif")
    assert list(tmp_path.iterdir()) == []


def test_the_menu_command_records_behind_a_progress_dialog(qtbot, window, tmp_path):
    exports = window.exports
    action = window.findChild(type(window.menus["file"].actions()[0]), "action_record_animation")
    assert action is not None and action in window.menus["file"].actions()
    exports.ask_record_options = lambda run_duration: RecordRequest("gif", (320, 240), 15, 1.0, True)
    exports.ask_path = lambda kind, suggested: str(tmp_path / "film")  # the suffix is added
    action.trigger()
    progress = exports.progress
    assert progress is not None and progress.isVisible() and progress.maximum() == 15
    job = exports.recording
    assert job.wait() == "finished"
    qtbot.waitUntil(lambda: exports.progress is None, timeout=5000)
    frames, size, _length, _rate = read_film(tmp_path / "film.gif")
    assert len(frames) == 15 and size == (320, 240)
    assert window.statusBar().currentMessage() == "Recorded film.gif (15 frames)"


def test_cancel_in_the_progress_dialog(qtbot, window, tmp_path):
    exports = window.exports
    errors = []
    exports.show_error = lambda title, text: errors.append(text)
    job = exports.record_animation(RecordRequest("mp4", (320, 240), 30, window.state.run.t_end, True),
                                   tmp_path / "film.mp4")
    qtbot.waitUntil(lambda: job.encoded >= 3, timeout=10000)
    exports.progress.findChild(QPushButton).click()  # its Cancel button
    assert job.wait() == "cancelled"
    qtbot.waitUntil(lambda: exports.progress is None, timeout=5000)
    assert list(tmp_path.iterdir()) == [] and errors == []
    assert window.statusBar().currentMessage() == "Recording cancelled"


def test_a_refused_recording_says_why(window, tmp_path):
    errors = []
    window.exports.show_error = lambda title, text: errors.append((title, text))
    request = RecordRequest("mp4", (1281, 720), 30, 1.0, False)
    assert window.exports.record_animation(request, tmp_path / "film.mp4") is None
    assert errors == [("Cannot record the animation", f"{tmp_path / 'film.mp4'}: an MP4 needs an even width and "
                       "height (H.264 keeps colour at half resolution); got 1281×720")]


def test_the_dialog_defaults_and_choices(qtbot):
    dialog = RecordDialog(37.7)
    qtbot.addWidget(dialog)
    assert dialog.request() == RecordRequest("mp4", (1280, 720), 30, 37.7, True)
    assert dialog.frames_label.text().startswith("1,131 frames")
    assert not dialog.duration_box.isEnabled()
    dialog.whole_run.setChecked(False)
    assert dialog.duration_box.isEnabled()
    dialog.duration_box.setValue(10.0)
    dialog.format_box.setCurrentIndex(dialog.format_box.findData("gif"))
    dialog.size_box.setCurrentIndex(1)
    dialog.fps_box.setCurrentIndex(dialog.fps_box.findData(15))
    dialog.plots_box.setChecked(False)
    assert dialog.request() == RecordRequest("gif", (1024, 768), 15, 10.0, False)
    assert dialog.frames_label.text().startswith("150 frames")
    assert dialog.duration_box.maximum() == pytest.approx(37.7)


def test_the_dialog_never_asks_for_more_than_the_run(qtbot):
    run = 37.69911184307752  # the lesson's 12π: the spin box shows it as 37.7
    dialog = RecordDialog(run)
    qtbot.addWidget(dialog)
    dialog.whole_run.setChecked(False)
    dialog.duration_box.setValue(dialog.duration_box.maximum())
    assert dialog.request().duration == run
    video_settings("film.mp4", (1280, 720), 30, dialog.request().duration, longest=run)  # accepted


# -- the command line ------------------------------------------------------------------------------
def run(*args: str) -> subprocess.CompletedProcess:
    env = dict(os.environ)
    env["PYTHONPATH"] = str(ROOT) + os.pathsep + env.get("PYTHONPATH", "")
    return subprocess.run([sys.executable, "-m", "springlab", "export", *args], cwd=ROOT, env=env,
                          capture_output=True, text=True, timeout=180)


def test_the_command_line_records_headless(tmp_path):
    film = tmp_path / "pendulum.gif"
    result = run("--preset", "pendulum", "--animation", str(film), "--size", "320x240", "--fps", "10",
                 "--duration", "1.5", "--with-plots")
    assert result.returncode == 0, result.stderr
    assert result.stdout.strip() == f"springlab: wrote {film}"
    frames, size, length, _rate = read_film(film)
    assert len(frames) == 15 and size == (320, 240) and length == pytest.approx(1.5, abs=0.011)


@pytest.mark.parametrize("args, words", [
    (("--animation", "film.avi"), "a recording must end in .mp4 or .gif; got 'film.avi'"),
    (("--animation", "film.mp4", "--fps", "0"), "argument --fps: the frame rate must be 1 to 60"),
    (("--animation", "film.mp4", "--size", "641x360"), "an MP4 needs an even width and height"),
    (("--animation", "film.mp4", "--duration", "-1"), "argument --duration: the duration must be more than 0"),
    (("--png", "x.png", "--fps", "10"), "--fps is for a recording"),
])
def test_bad_recording_arguments_exit_2_with_the_usage(tmp_path, args, words):
    result = run("--preset", "damped", *(str(tmp_path / a) if a.startswith(("film", "x.")) else a for a in args))
    assert result.returncode == 2
    assert result.stderr.startswith("usage: springlab export") and words in result.stderr
    assert list(tmp_path.iterdir()) == []


def test_a_film_longer_than_the_run_is_one_line(tmp_path):
    result = run("--preset", "pendulum", "--animation", str(tmp_path / "film.mp4"), "--duration", "100")
    assert result.returncode == 2
    assert result.stderr.strip().splitlines() == [
        f"springlab: cannot record {tmp_path / 'film.mp4'}: the duration must be more than 0 s and at most "
        "the run's T = 60 s; got 100 s"]
    assert list(tmp_path.iterdir()) == []
