"""The CSV of a window's trajectories: the main run and every seed for the full duration T, streamed to the file.

The window's seeds share a sample budget so that a redraw stays fast, and with
many seeds over a long run each is cut short on screen. The file holds every
sample instead: the seeds run for T in batches of at most ``SEED_SAMPLE_BUDGET``
samples, and rows go to the file as they are formatted, so memory stays bounded
however large the file. Ctrl-C stops the export between two batches of rows
and the old file stays. Numbers are written with Python's shortest round-trip
``repr``, so reading the file back gives exactly the arrays ``simulate`` returned.
"""

from __future__ import annotations

import dataclasses
import json
import os
from collections.abc import Iterator, Sequence

import springlab
from springlab.app.compute.seed_runs import SEED_SAMPLE_BUDGET, SeedRun, run_seeds
from springlab.app.files.session_io import atomic_write
from springlab.app.state.seeds import Seed
from springlab.interrupt import stop_if_interrupted
from springlab.model import SCHEMES, Oscillator, RunSettings, Solution, simulate

__all__ = ["csv_text", "csv_chunks", "full_seed_runs", "window_csv", "save_csv"]

#: Rows formatted per piece written (under a MB of text): Ctrl-C waits for one piece at most.
ROWS_PER_CHUNK = 10_000


def _value(value: object) -> str:
    return json.dumps(value, ensure_ascii=False) if isinstance(value, str) else repr(value)


def full_seed_runs(osc: Oscillator, seeds: Sequence[Seed], run: RunSettings, box) -> Iterator[dict[int, SeedRun]]:
    """Every seed (hidden ones too) run for the full T, a batch at a time within ``SEED_SAMPLE_BUDGET`` samples."""
    per_run = round(run.t_end / run.dt) + 1
    batch = max(1, SEED_SAMPLE_BUDGET // (2 * per_run))  # a seed run both ways takes two runs
    for first in range(0, len(seeds), batch):
        stop_if_interrupted()
        chosen = [dataclasses.replace(s, visible=True) for s in seeds[first:first + batch]]
        yield run_seeds(osc, chosen, run, box, budget=None)


def _header(oscillator: Oscillator, run: RunSettings, solution: Solution, seeds: Sequence[Seed],
            reasons: dict[int, str]) -> list[str]:
    scheme = SCHEMES[run.scheme]
    lines = [
        f"# SpringLab {springlab.__version__}: trajectories of m·x″ = F(t) − b(v) − k(x)",
        "# parameters and laws (every Oscillator field):",
    ]
    lines += [f"#   oscillator.{f.name} = {_value(getattr(oscillator, f.name))}"
              for f in dataclasses.fields(oscillator) if f.name != "constants"]
    lines += [f"#   oscillator.constants.{name} = {value!r}" for name, value in oscillator.constants.items()]
    lines += [
        "# run:",
        f"#   run.scheme = {_value(run.scheme)} ({scheme.label}, order {scheme.order})",
        f"#   run.dt = {run.dt!r} s",
        f"#   run.t_end = {run.t_end!r} s ({round(run.t_end / run.dt):,} steps)",
        f"#   run.x0 = {run.x0!r} m",
        f"#   run.v0 = {run.v0!r} m/s",
        "# trajectories:",
        f"#   main: from (x0, v0) = ({run.x0!r}, {run.v0!r}), {solution.status}"
        + (f": {solution.message}" if solution.message else ""),
    ]
    for number, seed in enumerate(seeds, start=1):
        reason = reasons.get(seed.id, "not computed")
        shown = "shown" if seed.visible else "hidden in the window"
        lines.append(f"#   seed{number}: from ({seed.x0!r}, {seed.v0!r}), {seed.direction}, style {seed.style}, "
                     f"{shown}: {reason}")
    lines += ["# columns: trajectory, t [s], x [m], v [m/s]", "trajectory,t,x,v"]
    return lines


def _rows(label: str, t, x, v) -> Iterator[str]:
    for start in range(0, len(t), ROWS_PER_CHUNK):
        stop_if_interrupted()
        end = start + ROWS_PER_CHUNK
        yield "".join(f"{label},{a!r},{b!r},{c!r}\n" for a, b, c in zip(t[start:end].tolist(), x[start:end].tolist(),
                                                                         v[start:end].tolist(), strict=True))


def csv_chunks(oscillator: Oscillator, run: RunSettings, solution: Solution, seeds: Sequence[Seed], box,
               ) -> Iterator[str]:
    """The CSV in pieces: the commented header, then the rows (long format: one row per sample).

    When every seed's samples fit in one batch the seeds run once; otherwise a first pass
    learns why each one stopped (for the header) and a second formats its rows, so that no
    more than one batch of trajectories is held at a time.
    """
    total = sum(2 if s.direction == "both" else 1 for s in seeds) * (round(run.t_end / run.dt) + 1)
    kept = list(full_seed_runs(oscillator, seeds, run, box)) if total <= SEED_SAMPLE_BUDGET else None
    reasons = {seed_id: seed_run.stop_reason for batch in (kept or full_seed_runs(oscillator, seeds, run, box))
               for seed_id, seed_run in batch.items()}
    yield "\n".join(_header(oscillator, run, solution, seeds, reasons)) + "\n"
    yield from _rows("main", solution.t, solution.x, solution.v)
    numbers = {seed.id: number for number, seed in enumerate(seeds, start=1)}
    for batch in kept if kept is not None else full_seed_runs(oscillator, seeds, run, box):
        for seed_id, seed_run in batch.items():
            yield from _rows(f"seed{numbers[seed_id]}", seed_run.t, seed_run.x, seed_run.v)


def csv_text(oscillator: Oscillator, run: RunSettings, solution: Solution, seeds: Sequence[Seed] = (),
             box=None) -> str:
    """The whole CSV as one string (a small session; ``save_csv`` streams a large one)."""
    return "".join(csv_chunks(oscillator, run, solution, seeds, box))


def _window_chunks(window) -> Iterator[str]:
    osc, run = window.state.oscillator, window.state.run
    solution = simulate(osc, run.x0, run.v0, run.t_end, run.dt, run.scheme)
    return csv_chunks(osc, run, solution, tuple(window.seeds.seeds), window.phase_plot.escape_box())


def window_csv(window) -> str:
    """The window's trajectories, recomputed from its state so the file matches the state exactly."""
    return "".join(_window_chunks(window))


def save_csv(window, path: str | os.PathLike) -> None:
    """Write the window's CSV atomically, piece by piece: a failure or Ctrl-C keeps the old file."""
    atomic_write(path, (chunk.encode("utf-8") for chunk in _window_chunks(window)))
