"""Benchmark springlab.model.fit beside one simulate of the same run.  Run: python tests/perf/bench_fit.py

A recording of 1,000 samples (12 s of a damped spring at about 83 Hz,
jittered, 0.5 mm of noise) is fitted with the linear laws and four free
quantities (k, b, x0, v0: the target is under 1 s on the project machine),
then with the equilibrium free as well, then a Duffing spring with its
constant (six free). Beside each: one ``simulate`` over the fit's own grid
(the same run, 100 steps per period), so the fit's cost reads as a number of
runs. Medians over repeats, wall time (perf_counter) and CPU time
(process_time). The first fit in the process (loading scipy and the
compiled kernels) is reported apart. Not collected by pytest.
"""

from __future__ import annotations

import statistics
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))  # measure the checkout this file lives in

from springlab.model import Measurement, Oscillator, exact_solution, fit, simulate  # noqa: E402
from springlab.model.fit_model import grid_steps  # noqa: E402

SAMPLES = 1000
DURATION = 12.0
REPEATS = 7
TARGET_S = 1.0


def recording(osc: Oscillator, x_eq: float, seed: int = 0) -> Measurement:
    rng = np.random.default_rng(seed)
    t = np.sort(np.linspace(0.0, DURATION, SAMPLES) + rng.uniform(-2e-3, 2e-3, SAMPLES))
    t -= t[0]
    if osc.is_linear:
        x, _ = exact_solution(osc, 0.04, 0.0, t)
    else:
        x = simulate(osc, 0.3, 0.0, DURATION + 0.01, 1e-4).x[np.rint(t / 1e-4).astype(int)]
    return Measurement(t, x + x_eq + rng.normal(0.0, 5e-4, SAMPLES))


def timed(function, repeats: int = REPEATS) -> tuple[float, float, object]:
    walls, cpus, result = [], [], None
    for _ in range(repeats):
        wall, cpu = time.perf_counter(), time.process_time()
        result = function()
        walls.append(time.perf_counter() - wall)
        cpus.append(time.process_time() - cpu)
    return statistics.median(walls), statistics.median(cpus), result


def row(label: str, osc: Oscillator, start: Oscillator, measurement: Measurement, free: tuple[str, ...],
        **fixed: float) -> float:
    wall, cpu, result = timed(lambda: fit(start, measurement, free, **fixed))
    period = 2 * np.pi / result.oscillator.natural_frequency
    steps = grid_steps(measurement.duration, min(period, 2 * np.pi / (osc.damped_frequency or 1e9)))
    sim_wall, sim_cpu, _ = timed(lambda: simulate(result.oscillator, result.x0, result.v0, measurement.duration,
                                                  measurement.duration / steps), 51)
    print(f"{label:<44} {wall * 1e3:8.1f} ms wall {cpu * 1e3:8.1f} ms CPU  {result.evaluations:4d} runs  "
          f"{wall / result.evaluations * 1e3:6.2f} ms/run | simulate ({steps} steps) {sim_wall * 1e3:6.3f} ms wall "
          f"{sim_cpu * 1e3:6.3f} ms CPU  fit = {wall / sim_wall:,.0f} simulates")
    return wall


def main() -> None:
    linear = Oscillator(m=0.2, k=8.0, b=0.05)
    measurement = recording(linear, 0.0)
    wall, cpu = time.perf_counter(), time.process_time()
    fit(Oscillator(m=0.2, k=6.0), measurement, x_eq=0.0)
    first_wall, first_cpu = time.perf_counter() - wall, time.process_time() - cpu
    print(f"{SAMPLES} samples over {DURATION:g} s; medians of {REPEATS} fits, 51 simulates\n")
    print(f"{'first fit in the process (scipy, kernels)':<44} {first_wall * 1e3:8.1f} ms wall "
          f"{first_cpu * 1e3:8.1f} ms CPU")
    four = row("linear, 4 free (k, b, x0, v0)", linear, Oscillator(m=0.2, k=6.0), measurement,
               ("k", "b", "x0", "v0"), x_eq=0.0)
    offset = recording(linear, 0.35, seed=1)
    row("linear, 5 free (+ x_eq)", linear, Oscillator(m=0.2, k=6.0), offset, ("k", "b", "x0", "v0", "x_eq"))
    law = "k*x + eps*x**3"
    duffing = Oscillator(m=0.5, k=4.0, b=0.08, spring=law, constants={"eps": 30.0})
    row("Duffing, 6 free (k, b, eps, x0, v0, x_eq)", duffing,
        Oscillator(m=0.5, k=3.0, spring=law, constants={"eps": 10.0}), recording(duffing, 0.1, seed=2),
        ("k", "b", "eps", "x0", "v0", "x_eq"))
    verdict = "meets" if four < TARGET_S else "MISSES"
    print(f"\nlinear, 4 free: {four * 1e3:.1f} ms, {verdict} the target of {TARGET_S * 1e3:.0f} ms")


if __name__ == "__main__":
    main()
