"""Per-call cost of a short ``simulate`` beside a minimal numba call, and laws used in turn.

Run: python tests/perf/bench_call_overhead.py [--rounds 61] [--block-ms 0.5]

In one process, in interleaved blocks of about ``--block-ms`` each (so a
machine whose speed moves moves every case alike, and a block is seldom cut
by the scheduler, which would count other processes' time as this one's):
an empty numba call (one array in, an int out); the minimal numba call that
does the work, a hand-written RK4 loop of 10 steps that allocates its
result; the compiled kernel ``simulate`` runs (``integrate_one``) called
directly; and ``simulate`` of 10 RK4 steps for the lesson's laws and a
Duffing law. Medians over the rounds of the time per call, wall and CPU
(``time.process_time``); target: ``simulate`` within 3× the minimal numba
call that does the work (the baseline measured: 33 µs against 2.6 µs).

Then a dozen formula laws used in turn, 10-step calls, round after round:
the time per call (baseline 4.4-6.1 ms when laws recompiled), the laws
compiled to native code after the first round (target 0) and the resident
memory every 12,000 calls (target: flat). Not collected by pytest.
"""

from __future__ import annotations

import argparse
import gc
import statistics
import sys
import time
from pathlib import Path

import numpy as np
from numba import njit

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))  # measure the checkout this file lives in

from springlab.model import Oscillator, native, simulate  # noqa: E402
from springlab.model.trajectory_kernel import integrate_one  # noqa: E402

T_END, DT = 0.1, 0.01  # 10 steps
EMPTY = "empty numba call (one array in)"
SAME_WORK = "numba call of the same 10 rk4 steps"

#: A dozen laws a sweep might try in turn.
LAWS = [{"spring": f"k*x + {0.1 * (i + 1)!r}*x**3"} for i in range(6)] + [
    {"spring": "k*sin(x)"}, {"spring": "k*x + eps*x**3", "constants": {"eps": 0.3}},
    {"damping": "b*v*abs(v)"}, {"damping": "b*(x**2 - 1)*v"}, {"forcing": "A*cos(omega*t)"},
    {"spring": "k*tanh(x)", "forcing": "A*sin(omega*t) + 0.1*sin(3*omega*t)"}]


@njit
def minimal(values):
    """The least a numba call can do: one array in, an int out."""
    return values.shape[0]


@njit(error_model="numpy")
def user_rk4(x, v, dt, n, k, b, m):
    """The 10-step RK4 run a numba user would write by hand for the linear oscillator."""
    out = np.empty((2, n + 1))
    out[0, 0], out[1, 0] = x, v
    for i in range(n):
        a1 = (-k * x - b * v) / m
        x2, v2 = x + 0.5 * dt * v, v + 0.5 * dt * a1
        a2 = (-k * x2 - b * v2) / m
        x3, v3 = x + 0.5 * dt * v2, v + 0.5 * dt * a2
        a3 = (-k * x3 - b * v3) / m
        x4, v4 = x + dt * v3, v + dt * a3
        a4 = (-k * x4 - b * v4) / m
        x, v = x + dt / 6 * (v + 2 * v2 + 2 * v3 + v4), v + dt / 6 * (a1 + 2 * a2 + 2 * a3 + a4)
        out[0, i + 1], out[1, i + 1] = x, v
    return out


def rss_mb() -> float:
    with open("/proc/self/statm") as statm:
        return int(statm.read().split()[1]) * 4096 / 2**20


def per_call(function, block: int) -> tuple[float, float]:
    wall, cpu = time.perf_counter(), time.process_time()
    for _ in range(block):
        function()
    return (time.perf_counter() - wall) / block, (time.process_time() - cpu) / block


def calls_per_block(function, seconds: float) -> int:
    """How many calls of ``function`` take about ``seconds`` of CPU time."""
    trial = 200
    cpu = time.process_time()
    for _ in range(trial):
        function()
    return max(20, round(seconds * trial / max(time.process_time() - cpu, 1e-9)))


def overhead(rounds: int, block_seconds: float) -> None:
    lesson = Oscillator(k=1.0, b=0.3, A=0.5, omega=3.0)
    duffing = Oscillator(k=1.0, b=0.3, A=0.5, omega=3.0, spring="k*x + eps*x**3", constants={"eps": 0.2})
    held = lesson.program
    registers, restoring, driving = held.kernel_data
    samples = np.empty((3, 11))
    values = np.empty(3)
    cases = {
        EMPTY: lambda: minimal(values),
        SAME_WORK: lambda: user_rk4(1.0, 0.0, DT, 10, 1.0, 0.3, 1.0),
        "simulate's kernel called directly": lambda: integrate_one(3, registers, restoring, driving, 1.0, 0.0, DT,
                                                                   10, samples),
        "simulate, lesson's laws, 10 rk4 steps": lambda: simulate(lesson, 1.0, 0.0, T_END, DT),
        "simulate, Duffing law, 10 rk4 steps": lambda: simulate(duffing, 1.0, 0.0, T_END, DT),
    }
    blocks = {name: calls_per_block(function, block_seconds) for name, function in cases.items()}
    walls: dict[str, list[float]] = {name: [] for name in cases}
    cpus: dict[str, list[float]] = {name: [] for name in cases}
    gc.disable()  # the benchmark's own choice: a collection inside one block would count for one case only
    try:
        for _ in range(rounds):
            for name, function in cases.items():
                wall, cpu = per_call(function, blocks[name])
                walls[name].append(wall)
                cpus[name].append(cpu)
    finally:
        gc.enable()
    empty = statistics.median(cpus[EMPTY])
    same_work = statistics.median(cpus[SAME_WORK])
    print(f"per call, medians of {rounds} interleaved blocks of about {block_seconds * 1e3:g} ms each:")
    print(f"{'':<40}{'wall':>10}{'CPU':>10}{'CPU × empty call':>18}{'CPU × same work':>17}")
    for name in cases:
        wall, cpu = statistics.median(walls[name]), statistics.median(cpus[name])
        print(f"{name:<40}{wall * 1e6:>7.2f} µs{cpu * 1e6:>7.2f} µs{cpu / empty:>17.1f}×{cpu / same_work:>16.1f}×")
    print("target: simulate within 3× a minimal numba call doing the same 10 steps (the issue's baseline: 33 µs\n"
          "against 2.6 µs, 12.7×, where this tree's parent measured 18.5 µs CPU against 1.4 µs here)")


def laws_in_turn(rounds: int) -> None:
    oscillators = [Oscillator(k=1.0, b=0.3, A=0.5, omega=1.2, **law) for law in LAWS]
    for osc in oscillators:  # first round: each law compiles once
        simulate(osc, 1.0, 0.0, T_END, DT)
    compiled = native.compiled_count()
    memory = [rss_mb()]
    walls, cpus = [], []
    for r in range(rounds):
        wall, cpu = time.perf_counter(), time.process_time()
        for osc in oscillators:
            simulate(osc, 1.0, 0.0, T_END, DT)
        walls.append((time.perf_counter() - wall) / len(oscillators))
        cpus.append((time.process_time() - cpu) / len(oscillators))
        if (r + 1) * len(oscillators) % 12_000 == 0:
            memory.append(rss_mb())
    print(f"\n{len(LAWS)} formula laws used in turn, 10 rk4 steps each, {rounds} rounds:")
    print(f"  per call: {statistics.median(walls) * 1e6:.2f} µs wall, {statistics.median(cpus) * 1e6:.2f} µs CPU"
          f" (median of the rounds; baseline 4.4-6.1 ms when laws recompiled)")
    print(f"  laws compiled after the first round: {native.compiled_count() - compiled} (target 0)")
    print("  resident memory every 12,000 calls [MB]: " + " ".join(f"{value:.1f}" for value in memory)
          + " (target: flat)")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rounds", type=int, default=61)
    parser.add_argument("--block-ms", type=float, default=0.5)
    parser.add_argument("--law-rounds", type=int, default=6000)
    args = parser.parse_args()
    overhead(args.rounds, args.block_ms / 1e3)
    laws_in_turn(args.law_rounds)


if __name__ == "__main__":
    main()
