"""Write springlab/resources/sample-spring.csv, the recording the fitting walk-through uses.

Made from known parameters, as a motion sensor under a hanging mass would
record it: m = 0.200 kg, k = 7.90 N/m, b = 0.0450 N·s/m, released at rest
5.0 cm from equilibrium, which sits 0.412 m from the sensor; 40 samples a
second for 15 s with 1 ms of timing jitter, 0.5 mm of noise, and a 0.4 s
dropout (blank cells) at 6 s. Run: python tests/make_sample_spring.py
(not collected by pytest; tests/test_cli_fit.py checks the file against
these numbers).
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from springlab.model import Oscillator, exact_solution  # noqa: E402

TRUTH = {"m": 0.200, "k": 7.90, "b": 0.0450, "x0": 0.050, "v0": 0.0, "x_eq": 0.412}
RATE, DURATION, JITTER, NOISE = 40.0, 15.0, 1e-3, 5e-4
DROPOUT = (6.0, 6.4)
TARGET = ROOT / "springlab" / "resources" / "sample-spring.csv"


def write_sample(target: Path = TARGET) -> int:
    """Write the sample recording to ``target``; returns its number of rows."""
    rng = np.random.default_rng(29)
    nominal = np.arange(0.0, DURATION, 1.0 / RATE)
    t = nominal + rng.normal(0.0, JITTER, nominal.size)
    t[0] = 0.0
    osc = Oscillator(m=TRUTH["m"], k=TRUTH["k"], b=TRUTH["b"])
    x, _ = exact_solution(osc, TRUTH["x0"], TRUTH["v0"], t)
    position = TRUTH["x_eq"] + x + rng.normal(0.0, NOISE, t.size)
    lines = ["Run 1: Time (s),Run 1: Position (m)"]
    for time, value, shown in zip(nominal, t, position, strict=True):
        lines.append(f"{value:.4f}," if DROPOUT[0] <= time < DROPOUT[1] else f"{value:.4f},{shown:.5f}")
    target.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return len(lines) - 1


def main() -> None:
    print(f"wrote {TARGET.relative_to(ROOT)}: {write_sample()} rows")


if __name__ == "__main__":
    main()
