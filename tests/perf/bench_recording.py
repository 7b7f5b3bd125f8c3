"""Benchmark recording the animation.  Run: QT_QPA_PLATFORM=offscreen python tests/perf/bench_recording.py

A 10-s recording at 1280 × 720, 30 fps (300 frames) of the Driven preset with
one seed, to MP4 and to GIF, with x(t) and the phase plane in the film and
without. Prints the median over a few runs of the wall time and of the
process's CPU time (``time.process_time``: the GUI thread and the encoder's
threads together), beside two baselines: the film's own length (10 s: a
recording faster than that keeps up with real time) and drawing the 300
frames alone without encoding them. Also how long starting takes (the plots
are painted for the film then, holding the event loop), the longest the event
loop went without turning after that (a 5-ms timer's largest gap; idle, the
same timer's largest gap is printed as its baseline), which is what the
window's responsiveness depends on, and the file's size.
Not collected by pytest (the name does not start with ``test_``).
"""

from __future__ import annotations

import os
import statistics
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))  # measure the checkout this file lives in
os.environ.setdefault("QT_QPA_PLATFORM", "offscreen")

from PySide6.QtCore import QTimer  # noqa: E402
from PySide6.QtWidgets import QApplication  # noqa: E402

from springlab.pg_setup import configure_pyqtgraph  # noqa: E402

SIZE = (1280, 720)
FPS = 30
DURATION = 10.0
REPEATS = 3


def window():
    from springlab.app import MainWindow
    from springlab.app.state.presets import find_preset

    win = MainWindow()
    win.resize(1280, 800)
    win.show()
    win.state.apply_preset(find_preset("driven"))
    win.seeds.add(0.5, 0.5)
    for _ in range(10):
        QApplication.processEvents()
    win.flush_redraw()
    QApplication.processEvents()
    return win


class Gaps:
    """The largest gap between ticks of a 5-ms timer: how long the event loop was held."""

    def __init__(self) -> None:
        self.timer = QTimer()
        self.timer.setInterval(5)
        self.timer.timeout.connect(self._tick)
        self.last = 0.0
        self.largest = 0.0

    def _tick(self) -> None:
        now = time.perf_counter()
        self.largest = max(self.largest, now - self.last)
        self.last = now

    def start(self) -> None:
        self.last = time.perf_counter()
        self.largest = 0.0
        self.timer.start()

    def stop(self) -> float:
        self.timer.stop()
        return self.largest


def idle_gap(gaps: Gaps, seconds: float = 2.0) -> float:
    gaps.start()
    end = time.perf_counter() + seconds
    while time.perf_counter() < end:
        QApplication.processEvents()
        time.sleep(0.001)
    return gaps.stop()


def timed(call) -> tuple[float, float]:
    wall, cpu = time.perf_counter(), time.process_time()
    call()
    return time.perf_counter() - wall, time.process_time() - cpu


def frames_only(win, with_plots: bool) -> None:
    from springlab.app.files.recording import image_pixels
    from springlab.app.views.recording_frames import FrameComposer

    run = win.state.run
    composer = FrameComposer(SIZE, win.theme, win.font(), win.state.oscillator, win.solution, run.dt,
                             plots=(win.time_plot, win.phase_plot) if with_plots else None,
                             hidden=win.demo.cursors.items, seed_runs=win.seed_runs, seeds=win.seeds.seeds)
    for n in range(round(DURATION * FPS)):
        image_pixels(composer.frame(n / FPS))
    composer.close()


def main() -> None:
    configure_pyqtgraph()
    app = QApplication.instance() or QApplication([])
    from springlab.app.views.record_dialog import RecordRequest

    win = window()
    gaps = Gaps()
    frames = round(DURATION * FPS)
    print(f"{DURATION:g}-s recording, {SIZE[0]}×{SIZE[1]} at {FPS} fps ({frames} frames); "
          f"median of {REPEATS} runs; {os.cpu_count()} CPUs")
    print(f"{'what':44} {'wall':>9} {'CPU':>9} {'per frame':>10} {'start':>8} {'loop held':>10} {'file':>9}")
    print(f"{'baseline: the film plays for':44} {DURATION:8.2f}s")
    print(f"{'baseline: the event loop idle':44} {'':>9} {'':>9} {'':>10} {'':>8} "
          f"{idle_gap(gaps) * 1e3:8.0f}ms")
    for with_plots in (True, False):
        walls, cpus = zip(*(timed(lambda wp=with_plots: frames_only(win, wp)) for _ in range(REPEATS)), strict=True)
        label = f"baseline: draw the frames only{' (+ plots)' if with_plots else ''}"
        wall = statistics.median(walls)
        print(f"{label:44} {wall:8.2f}s {statistics.median(cpus):8.2f}s {wall / frames * 1e3:8.1f}ms")
    with tempfile.TemporaryDirectory() as folder:
        for kind, with_plots in (("mp4", True), ("gif", True), ("mp4", False), ("gif", False)):
            path = Path(folder) / f"film.{kind}"
            request = RecordRequest(kind, SIZE, FPS, DURATION, with_plots)
            walls, cpus, starts, held = [], [], [], []
            for _ in range(REPEATS):
                wall, cpu = time.perf_counter(), time.process_time()
                job = win.exports.start_recording(request, path)
                starts.append(time.perf_counter() - wall)
                gaps.start()
                job.wait()
                held.append(gaps.stop())
                walls.append(time.perf_counter() - wall)
                cpus.append(time.process_time() - cpu)
            label = f"record {kind.upper()}{' with the plots' if with_plots else ', animation alone'}"
            wall = statistics.median(walls)
            print(f"{label:44} {wall:8.2f}s {statistics.median(cpus):8.2f}s {wall / frames * 1e3:8.1f}ms "
                  f"{statistics.median(starts) * 1e3:6.0f}ms {statistics.median(held) * 1e3:8.0f}ms "
                  f"{path.stat().st_size / 2**20:7.1f}MB")
    win.close()
    app.processEvents()


if __name__ == "__main__":
    main()
