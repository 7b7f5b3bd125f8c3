"""The command line, run as a user would: ``python -m springlab ...`` in a subprocess."""

from __future__ import annotations

import argparse
import io
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from PySide6.QtGui import QImage

import springlab
from springlab.app.state.presets import PRESETS, find_preset
from springlab.cli import parse_size
from springlab.model import simulate

ROOT = Path(__file__).resolve().parent.parent
CORPUS = Path(__file__).parent / "data" / "broken_sessions"


def run(*args: str, cwd: Path | None = None, env_drop: tuple[str, ...] = (), timeout: float = 120,
        **env_set: str) -> subprocess.CompletedProcess:
    env = {k: v for k, v in os.environ.items() if k not in env_drop}
    env["PYTHONPATH"] = str(ROOT) + os.pathsep + env.get("PYTHONPATH", "")
    env.update(env_set)
    return subprocess.run([sys.executable, "-m", "springlab", *args], cwd=cwd or ROOT, env=env,
                          capture_output=True, text=True, timeout=timeout)


def test_help_exits_0_and_shows_the_options():
    result = run("--help")
    assert result.returncode == 0
    assert result.stdout.startswith("usage: springlab")
    for option in ("--preset", "--list-presets", "--version", "SESSION", "springlab export"):
        assert option in result.stdout
    export_help = run("export", "--help")
    assert export_help.returncode == 0 and "--png" in export_help.stdout and "--size" in export_help.stdout


def test_version():
    result = run("--version")
    assert result.returncode == 0 and result.stdout.strip() == f"springlab {springlab.__version__}"


@pytest.mark.parametrize("args", [
    ("--bogus",),
    ("--preset",),
    ("--preset", "no such preset"),
    ("a.springlab.json", "b.springlab.json"),
    ("export",),
    ("export", "--png", "x.png"),
    ("export", "--preset", "resonance"),
    ("export", "--preset", "resonance", "--png", "x.png", "--size", "big"),
    ("export", "--preset", "resonance", "--session", "s.json", "--png", "x.png"),
])
def test_bad_arguments_print_the_usage_and_exit_2(args, tmp_path):
    result = run(*args, cwd=tmp_path)
    assert result.returncode == 2
    assert "usage: springlab" in result.stderr and "Traceback" not in result.stderr
    assert not list(tmp_path.iterdir())


def test_list_presets_needs_no_display_and_no_qt_window():
    result = run("--list-presets", env_drop=("DISPLAY", "WAYLAND_DISPLAY", "QT_QPA_PLATFORM"))
    assert result.returncode == 0, result.stderr
    lines = result.stdout.splitlines()
    assert [line.split("  ")[0].strip() for line in lines] == [p.name for p in PRESETS]


def test_parsing_and_help_import_no_qt():
    code = ("import sys, contextlib, io\n"
            "import springlab.cli as cli\n"
            "with contextlib.suppress(SystemExit), contextlib.redirect_stdout(io.StringIO()):\n"
            "    cli.main(['--help'])\n"
            "print(sorted(m for m in sys.modules if m.startswith(('PySide6', 'pyqtgraph'))))\n")
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    result = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, timeout=60)
    assert result.returncode == 0, result.stderr
    assert result.stdout.strip() == "[]"


def test_export_writes_a_png_of_the_requested_size_and_the_csv(tmp_path):
    png, csv = tmp_path / "resonance.png", tmp_path / "resonance.csv"
    result = run("export", "--preset", "RESONANCE", "--png", str(png), "--size", "1600x900", "--csv", str(csv),
                 env_drop=("DISPLAY", "WAYLAND_DISPLAY", "QT_QPA_PLATFORM"))
    assert result.returncode == 0, result.stderr
    assert result.stderr == ""  # no Qt chatter for scripts
    assert "wrote" in result.stdout
    image = QImage(str(png))
    assert (image.width(), image.height()) == (1600, 900)
    text = csv.read_text("utf-8")
    assert text.startswith("# SpringLab")
    body = [line for line in text.splitlines() if not line.startswith("#")]
    assert body[0] == "trajectory,t,x,v"
    values = np.loadtxt(io.StringIO("\n".join(row.split(",", 1)[1] for row in body[1:])), delimiter=",")
    preset = find_preset("resonance")
    run_settings = preset.run
    expected = simulate(preset.oscillator, run_settings.x0, run_settings.v0, run_settings.t_end,
                        run_settings.dt, run_settings.scheme)
    np.testing.assert_array_equal(values[:, 0], expected.t)
    np.testing.assert_array_equal(values[:, 1], expected.x)
    np.testing.assert_array_equal(values[:, 2], expected.v)


def test_export_of_a_session_file_and_one_plot(tmp_path):
    png, svg = tmp_path / "phase.png", tmp_path / "phase.svg"
    result = run("export", "--session", str(CORPUS / "valid.springlab.json"), "--plot", "phase",
                 "--png", str(png), "--svg", str(svg), "--size", "800x800")
    assert result.returncode == 0, result.stderr
    image = QImage(str(png))
    assert (image.width(), image.height()) == (800, 800)
    assert "<svg" in svg.read_text("utf-8")


@pytest.mark.parametrize(("args", "name", "problem"), [
    (("{file}",), "nan_literal.springlab.json", "seeds[3].x0: must be a finite number, got NaN"),
    (("{file}",), "truncated.springlab.json", "not valid JSON"),
    (("{file}",), "missing.springlab.json", "cannot read it: No such file or directory"),
    (("export", "--session", "{file}", "--png", "out.png"), "latin1.springlab.json", "not UTF-8 text"),
    (("export", "--session", "{file}", "--png", "out.png"), "negative_mass.springlab.json", "oscillator.m: must"),
])
def test_a_bad_session_file_prints_one_line_and_exits_2(tmp_path, args, name, problem):
    path = CORPUS / name
    result = run(*(a.format(file=path) for a in args), cwd=tmp_path)
    assert result.returncode == 2
    lines = result.stderr.splitlines()
    assert len(lines) == 1, result.stderr
    assert lines[0].startswith(f"springlab: {path}: ") and problem in lines[0]
    assert "Traceback" not in result.stderr and not list(tmp_path.iterdir())


@pytest.mark.skipif(sys.platform != "linux", reason="the display check is for Linux desktops")
def test_no_display_gives_one_helpful_line():
    result = run(env_drop=("DISPLAY", "WAYLAND_DISPLAY", "QT_QPA_PLATFORM"))
    assert result.returncode == 2
    assert result.stderr.strip().splitlines() == [
        "springlab: no display found (DISPLAY and WAYLAND_DISPLAY are unset). "
        "Run it on a desktop, or set QT_QPA_PLATFORM=offscreen for headless use."]


def test_parse_size():
    assert parse_size("1920x1080") == (1920, 1080)
    assert parse_size(" 800 × 600 ") == (800, 600)
    for bad in ("1920", "x", "0x100", "100000x10", "-5x5", "1e3x2"):
        with pytest.raises(argparse.ArgumentTypeError):
            parse_size(bad)


def test_a_listing_read_only_in_part_ends_quietly():
    """`springlab --list-presets | head -1`: the closed pipe is not an error with a traceback."""
    import subprocess
    import sys

    process = subprocess.Popen([sys.executable, "-m", "springlab", "--list-presets"], stdout=subprocess.PIPE,
                               stderr=subprocess.PIPE)
    process.stdout.read(10)
    process.stdout.close()  # the reader goes away before the listing is written out
    _, error = process.communicate(timeout=60)
    assert process.returncode == 0 and b"Traceback" not in error, error
