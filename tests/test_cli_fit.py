"""``springlab fit``: the sample recording against the parameters it was made from, the output, the refusals."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from make_sample_spring import TRUTH, write_sample

from springlab.cli_fit import SAMPLE_MASS, SAMPLE_NAME, main, parse_assignments, plus_minus
from springlab.model import Oscillator, exact_solution

ROOT = Path(__file__).resolve().parent.parent


def run(*args: str) -> subprocess.CompletedProcess:
    env = dict(os.environ)
    env["PYTHONPATH"] = str(ROOT) + os.pathsep + env.get("PYTHONPATH", "")
    return subprocess.run([sys.executable, "-m", "springlab", "fit", *args], cwd=ROOT, env=env,
                          capture_output=True, text=True, timeout=120)


def fitted(capsys, *args: str) -> dict:
    assert main([*args, "--json"]) == 0
    return json.loads(capsys.readouterr().out)


def test_the_shipped_sample_is_what_its_script_writes(tmp_path):
    copy = tmp_path / SAMPLE_NAME
    write_sample(copy)
    assert copy.read_bytes() == (ROOT / "springlab" / "resources" / SAMPLE_NAME).read_bytes()
    assert TRUTH["m"] == SAMPLE_MASS


def test_the_sample_gives_back_the_parameters_it_was_made_from(capsys):
    report = fitted(capsys, "--sample")
    assert report["free"] == ["k", "b", "x0", "v0", "x_eq"] and report["oscillator"]["m"] == SAMPLE_MASS
    for name in report["free"]:
        assert abs(report["values"][name] - TRUTH[name]) < 4 * report["stderr"][name], name
    assert report["stderr"]["k"] < 1e-3 * TRUTH["k"]
    assert report["residual_rms"] == pytest.approx(5e-4, rel=0.1) and report["converged"]


def test_fixed_quantities_leave_the_default_free_list(capsys):
    report = fitted(capsys, "--sample", "--fix", f"x_eq={TRUTH['x_eq']},v0=0")
    assert report["free"] == ["k", "b", "x0"]
    assert report["x_eq"] == TRUTH["x_eq"] and report["v0"] == 0.0
    for name in report["free"]:
        assert abs(report["values"][name] - TRUTH[name]) < 4 * report["stderr"][name], name


def test_a_user_runs_it_and_reads_values_with_errors():
    result = run("--sample", "--fix", "m=0.2")
    assert result.returncode == 0, result.stderr
    lines = result.stdout.splitlines()
    assert lines[0].startswith("sample-spring.csv: 'Run 1: Time (s)' and 'Run 1: Position (m)', 584 samples over")
    assert "16 rows without numbers skipped" in lines[0]
    k_line = next(line for line in lines if line.strip().startswith("k "))
    assert k_line.endswith(" N/m") and " ± " in k_line
    value, error = (float(part.split()[0]) for part in k_line.split("=")[1].split("±"))
    assert abs(value - TRUTH["k"]) < 4 * error
    assert lines[-1].startswith("residual rms 0.000488 m over 584 samples")
    assert result.stderr == ""


def test_a_duffing_law_with_its_constant_from_a_file(tmp_path, capsys):
    osc = Oscillator(m=0.5, k=4.0, b=0.08, spring="k*x + eps*x**3", constants={"eps": 30.0})
    rng = np.random.default_rng(11)
    t = np.sort(rng.uniform(0.0, 15.0, 1200))
    t[0] = 0.0
    from scipy.integrate import solve_ivp

    sol = solve_ivp(lambda s, y: osc.rhs(y, s), (0.0, 15.0), [0.3, 0.0], method="DOP853", t_eval=t, rtol=1e-12,
                    atol=1e-14)
    x = 100 * (0.2 + sol.y[0] + rng.normal(0.0, 1e-3, t.size))  # in cm, with semicolons and decimal commas
    path = tmp_path / "duffing.csv"
    lines = (f"{a:.5f};{b:.4f}".replace(".", ",") for a, b in zip(t, x, strict=True))
    path.write_text("t (s);x (cm)\n" + "\n".join(lines))
    report = fitted(capsys, str(path), "--law", "k*x + eps*x**3", "--free", "k,b,eps,x0,v0,x_eq", "--fix",
                    "m=0.5", "--start", "k=3,eps=10")
    truth = {"k": 4.0, "b": 0.08, "eps": 30.0, "x0": 0.3, "v0": 0.0, "x_eq": 0.2}
    for name, value in truth.items():
        assert abs(report["values"][name] - value) < 4 * report["stderr"][name], name
    assert report["oscillator"]["constants"] == {"eps": report["values"]["eps"]}


def test_a_driven_recording_with_fixed_driving(tmp_path, capsys):
    osc = Oscillator(m=0.3, k=12.0, b=0.3, A=0.2, omega=4.0)
    t = np.linspace(0.0, 15.0, 1000)
    x, _ = exact_solution(osc, 0.0, 0.0, t)
    path = tmp_path / "driven.txt"
    noise = np.random.default_rng(12).normal(0.0, 5e-4, t.size)
    path.write_text("Time (s)\tPosition (m)\n" + "\n".join(f"{a}\t{b}" for a, b in zip(t, x + noise, strict=True)))
    report = fitted(capsys, str(path), "--fix", "m=0.3,A=0.2,omega=4,x0=0,v0=0", "--start", "k=11,b=0.2",
                    "--free", "k,b,x_eq")
    for name, value in {"k": 12.0, "b": 0.3, "x_eq": 0.0}.items():
        assert abs(report["values"][name] - value) < 4 * report["stderr"][name], name


@pytest.mark.parametrize("args,expected", [
    (["--sample", "--free", "m,k,b,x0,v0,x_eq"],
     "springlab fit: m, k and b cannot all be found from free motion: fix one (usually m, weighed)"),
    (["--sample", "--free", "k,zeta"], "springlab fit: 'zeta' is not a quantity of this fit"),
    (["--sample", "--fix", "q=1"], "springlab fit: q: not a quantity of this fit"),
    (["--sample", "--law", "k*x + +"], "springlab fit: spring"),
    (["missing.csv"], "springlab fit: missing.csv: no such file"),
    (["--sample", "--unit", "furlong"], "the unit 'furlong' of 'Run 1: Position (m)' is not one SpringLab reads"),
])
def test_refusals_are_one_line_with_status_2(capsys, args, expected):
    assert main(args) == 2
    captured = capsys.readouterr()
    assert captured.out == ""
    assert captured.err.startswith("springlab fit: ") and expected in captured.err
    assert captured.err.count("\n") == 1 and "Traceback" not in captured.err


@pytest.mark.parametrize("args,expected", [
    (["--sample", "--fix", "m=0.2", "--free", "m,k"], "m cannot be both fixed (--fix) and free (--free)"),
    (["--sample", "--fix", "m"], "expected NAME=VALUE such as m=0.2"),
    (["--sample", "--fix", "m=heavy"], "m must be set to a number, e.g. m=0.2; got 'heavy'"),
    (["--sample", "--free", ","], "name at least one quantity to fit"),
    ([], "one of the arguments DATA.csv --sample is required"),
])
def test_usage_errors_exit_2_with_the_usage(capsys, args, expected):
    with pytest.raises(SystemExit) as caught:
        main(args)
    assert caught.value.code == 2
    err = capsys.readouterr().err
    assert err.startswith("usage: springlab fit") and expected in err


def test_help_is_registered_and_imports_no_numpy():
    probe = ("import sys, contextlib, io\nimport springlab.cli as cli\n"
             "with contextlib.redirect_stdout(io.StringIO()) as out:\n"
             "    try:\n        cli.main(['fit', '--help'])\n    except SystemExit as e:\n        code = e.code\n"
             "print(code, 'numpy' in sys.modules, 'springlab fit' in out.getvalue(), '--free' in out.getvalue())")
    env = dict(os.environ)
    env["PYTHONPATH"] = str(ROOT) + os.pathsep + env.get("PYTHONPATH", "")
    result = subprocess.run([sys.executable, "-c", probe], env=env, capture_output=True, text=True, timeout=60)
    assert result.stdout.split() == ["0", "False", "True", "True"], result.stderr


def test_formatting_helpers():
    assert plus_minus(7.900549, 0.00079) == "7.90055 ± 0.00079"
    assert plus_minus(0.411992, 2.03e-5) == "0.411992 ± 0.000020"
    assert plus_minus(-4.1234, 3.3) == "-4.1 ± 3.3"
    assert plus_minus(1234.5, 56.0) == "1234 ± 56"
    assert parse_assignments("m=0.2, A=0") == {"m": 0.2, "A": 0.0}
