"""Benchmark springlab.model.measurement.  Run: python tests/perf/bench_measure.py

Prints the median time and the peak memory numpy allocates (tracemalloc, over
the input) of ``spectrum``, ``peaks`` and ``measure`` on a lightly damped
motion of 200,000 samples (the app's step cap) and of ``MAX_MEASURE_SAMPLES``
(the refusal limit), and of ``transient_and_steady`` at 200,000 times; then
``spectrum`` at awkward lengths (a prime, 10⁷ + 1) beside numpy's FFT at that
very length, which is what ``spectrum`` once took. Wall and CPU medians.
Not collected by pytest (the name does not start with ``test_``).
"""

from __future__ import annotations

import statistics
import sys
import time
import tracemalloc
from dataclasses import dataclass
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))  # measure the checkout this file lives in

from springlab.model import Oscillator  # noqa: E402
from springlab.model.measurement import MAX_MEASURE_SAMPLES, measure, peaks, spectrum, transient_and_steady  # noqa: E402


@dataclass(frozen=True)
class Record:
    """A Solution-like record of t and x."""

    t: np.ndarray
    x: np.ndarray


def record(n: int) -> Record:
    t = np.linspace(0.0, 1400.0, n)
    return Record(t, np.exp(-0.002 * t) * np.cos(1.3 * t))


def run(label: str, call, repeats: int) -> None:
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        call()
        times.append(time.perf_counter() - start)
    cpu = []
    for _ in range(repeats):
        start = time.process_time()
        call()
        cpu.append(time.process_time() - start)
    tracemalloc.start()
    call()
    _, peak = tracemalloc.get_traced_memory()
    tracemalloc.stop()
    print(f"{label:52} {statistics.median(times) * 1e3:10.1f} ms {peak / 2**20:9.1f} MiB "
          f"{statistics.median(cpu) * 1e3:9.1f} ms CPU")


def awkward_lengths() -> None:
    """``spectrum`` at lengths whose FFT is slow (a prime, 10⁷ + 1), beside numpy's FFT at that very length."""
    print("-- awkward lengths: spectrum (trims to a 7-smooth length) beside np.fft.rfft of the whole record")
    for n in (19_999_999, 10_000_001):
        rec = record(n)
        run(f"spectrum, {n:,} samples", lambda rec=rec: spectrum(rec), 1)
        run(f"baseline: np.fft.rfft of all {n:,}", lambda rec=rec: np.fft.rfft(rec.x), 1)
        del rec


def main() -> None:
    print(f"{'call':52} {'median':>13} {'peak mem':>13}  {'CPU':>9}")
    for n, repeats in ((200_000, 7), (MAX_MEASURE_SAMPLES, 3)):
        rec = record(n)
        input_mib = 2 * rec.t.nbytes / 2**20
        print(f"-- {n:,} samples (input t and x: {input_mib:.0f} MiB)")
        run("spectrum (flattop)", lambda rec=rec: spectrum(rec), repeats)
        run("spectrum(...).peak()", lambda rec=rec: spectrum(rec).peak(), repeats)
        run("peaks", lambda rec=rec: peaks(rec), repeats)
        run("measure", lambda rec=rec: measure(rec), repeats)
        del rec
    osc = Oscillator(m=1.0, k=1.0, b=0.3, A=0.5, omega=3.0)
    t = np.linspace(0.0, 1400.0, 200_000)
    print("-- 200,000 times")
    run("transient_and_steady", lambda: transient_and_steady(osc, 3.0, 3.0, t), 7)
    awkward_lengths()


if __name__ == "__main__":
    main()
