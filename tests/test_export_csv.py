"""The CSV export holds every seed for the full duration, however many seeds share the window's budget."""

from __future__ import annotations

import collections
import dataclasses

from springlab.app.compute.seed_runs import SEED_SAMPLE_BUDGET, run_seeds
from springlab.app.files.trajectories_csv import csv_chunks, csv_text
from springlab.app.state.value import Seed
from springlab.model import Oscillator, RunSettings, simulate

BOX = (-1e9, 1e9, -1e9, 1e9)


def test_every_seed_gets_as_many_rows_as_the_main_run_and_the_header_says_so():
    osc = Oscillator(k=1.0, b=0.1, A=0.5, omega=1.0)
    run = RunSettings(1.0, 0.0, 10_000.0, 0.5, "rk4")
    samples = round(run.t_end / run.dt) + 1
    seeds = tuple(Seed(0.01 * n, -0.5, "both" if n == 3 else "forward", n, n % 7 != 0, id=100 + n)
                  for n in range(60))
    # On screen the seeds share the budget and stop early (the hidden ones too, once shown).
    assert 61 * samples > SEED_SAMPLE_BUDGET
    on_screen = run_seeds(osc, [dataclasses.replace(s, visible=True) for s in seeds], run, BOX)
    assert all(len(r.t) < samples for r in on_screen.values())
    assert "ran " in on_screen[101].stop_reason and "of T = 10000 s" in on_screen[101].stop_reason

    solution = simulate(osc, run.x0, run.v0, run.t_end, run.dt, run.scheme)
    rows: collections.Counter[str] = collections.Counter()
    header = []
    for chunk in csv_chunks(osc, run, solution, seeds, BOX):
        for line in chunk.splitlines():
            if line.startswith("#"):
                header.append(line)
            elif line != "trajectory,t,x,v":
                rows[line[:line.index(",")]] += 1
    assert rows["main"] == samples
    for number, seed in enumerate(seeds, start=1):
        if seed.direction == "forward":
            assert rows[f"seed{number}"] == samples, number
    # Backward in time the damping pumps energy in: that part stops at the escape box, and says so.
    assert samples < rows["seed4"] < 2 * samples - 1
    seed_lines = [line for line in header if line.startswith("#   seed")]
    assert len(seed_lines) == len(seeds)
    assert all("ran the full duration T = 10000 s" in line for line in seed_lines), seed_lines[0]
    assert "forward: ran the full duration T = 10000 s; backward: left the region" in seed_lines[3]


def test_a_small_export_is_the_window_run_row_for_row():
    osc = Oscillator()
    run = RunSettings(0.5, 0.0, 20.0, 0.01, "euler-cromer")
    seeds = (Seed(1.0, 0.0, id=1), Seed(-1.0, 0.5, "backward", 1, False, id=2))
    solution = simulate(osc, run.x0, run.v0, run.t_end, run.dt, run.scheme)
    text = csv_text(osc, run, solution, seeds, BOX)
    shown = run_seeds(osc, [Seed(-1.0, 0.5, "backward", 1, True, id=2)], run, BOX)[2]
    rows = [line.split(",") for line in text.splitlines() if line.startswith("seed2,")]
    assert [float(r[1]) for r in rows] == shown.t.tolist()
    assert [float(r[2]) for r in rows] == shown.x.tolist()
    assert "seed2: from (-1.0, 0.5), backward, style 1, hidden in the window: backward: ran the full" in text
