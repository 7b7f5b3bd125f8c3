"""Exports: PNG at the requested size, SVG, the clipboard, and CSV rows equal to the model's."""

from __future__ import annotations

import dataclasses
import io
import os

import numpy as np
import pytest
from gui import settle, shown_window
from PySide6.QtGui import QGuiApplication, QImage

from springlab.app.compute.seed_runs import run_seeds
from springlab.app.files import export
from springlab.app.shell.features.exports import ExportDialog, ImageRequest
from springlab.app.state.presets import find_preset
from springlab.model import Oscillator, simulate
from springlab.pg_setup import configure_pyqtgraph

configure_pyqtgraph()


@pytest.fixture
def window(qtbot):
    """The resonance preset with two seeds, one hidden; export errors are collected, not shown."""
    win = shown_window(qtbot)
    win.apply_preset(find_preset("resonance"))
    win.seeds.add(1.5, -0.5)
    win.seeds.add(-2.0, 1.0, "both")
    win.seeds.edit(win.seeds.seeds[1].id, visible=False)
    settle(qtbot, win)
    win.exports.errors = []
    win.exports.show_error = lambda title, text: win.exports.errors.append(text)
    return win



def distinct_colours(image: QImage) -> int:
    small = image.scaled(160, 90)
    return len({small.pixel(x, y) for x in range(small.width()) for y in range(small.height())})


@pytest.mark.parametrize(("target", "size"), [("window", (1600, 900)), ("phase", (1920, 1080)),
                                               ("time", (800, 600))])
def test_png_has_the_requested_size(window, tmp_path, target, size):
    path = tmp_path / f"{target}.png"
    widget = window.exports.target(target)
    before = widget.size()
    export.save_image(widget, path, size)
    image = QImage(str(path))
    assert (image.width(), image.height()) == size
    assert distinct_colours(image) > 20  # curves, field and text, not an empty canvas
    assert widget.size() == before  # the plot is back at its place in the window


def test_phase_png_shows_the_seed_colours(window, tmp_path):
    path = tmp_path / "phase.png"
    export.save_image(window.phase_plot, path, (1280, 720))
    image = QImage(str(path))
    colours = {image.pixelColor(x, y).name() for x in range(0, 1280, 2) for y in range(0, 720, 2)}
    assert window.theme.seed_colours[0].lower() in colours  # the first seed's orange
    assert window.theme.main_curve.lower() in colours


def test_svg_is_a_vector_drawing(window, tmp_path):
    for widget, name in ((window.phase_plot, "phase.svg"), (window, "window.svg")):
        export.save_image(widget, tmp_path / name)
        text = (tmp_path / name).read_text("utf-8")
        assert text.lstrip().startswith("<?xml") and "<svg" in text and "</svg>" in text


def test_unknown_image_type_is_refused(window, tmp_path):
    with pytest.raises(ValueError, match=r"\.png or \.svg"):
        export.save_image(window, tmp_path / "figure.gif")
    assert not (tmp_path / "figure.gif").exists()


def test_copy_puts_the_plot_on_the_clipboard(window):
    window.exports.copy("phase")
    image = QGuiApplication.clipboard().image()
    assert (image.width(), image.height()) == (window.phase_plot.width() * 2, window.phase_plot.height() * 2)


def read_csv(text: str):
    header = [line for line in text.splitlines() if line.startswith("#")]
    body = [line for line in text.splitlines() if not line.startswith("#")]
    assert body[0] == "trajectory,t,x,v"
    labels = np.array([row.split(",", 1)[0] for row in body[1:]])
    values = np.loadtxt(io.StringIO("\n".join(row.split(",", 1)[1] for row in body[1:])), delimiter=",")
    return header, labels, values


def test_csv_rows_equal_simulate_and_the_header_records_everything(window, tmp_path):
    path = tmp_path / "data.csv"
    assert window.exports.export_data(path)
    header, labels, values = read_csv(path.read_text("utf-8"))
    osc, run = window.state.oscillator, window.state.run
    expected = simulate(osc, run.x0, run.v0, run.t_end, run.dt, run.scheme)
    main = values[labels == "main"]
    np.testing.assert_array_equal(main[:, 0], expected.t)
    np.testing.assert_array_equal(main[:, 1], expected.x)
    np.testing.assert_array_equal(main[:, 2], expected.v)
    text = "\n".join(header)
    for field in dataclasses.fields(Oscillator):
        if field.name != "constants":  # one line per constant (see the test below)
            assert f"oscillator.{field.name} = " in text
    assert f"run.dt = {run.dt!r} s" in text and '"euler-cromer"' in text
    # Every seed, the hidden one too, as the window integrates it.
    seeds = window.seeds.seeds
    runs = run_seeds(osc, [dataclasses.replace(s, visible=True) for s in seeds], run,
                     window.phase_plot.escape_box())
    for number, seed in enumerate(seeds, start=1):
        rows = values[labels == f"seed{number}"]
        np.testing.assert_array_equal(rows[:, 0], runs[seed.id].t)
        np.testing.assert_array_equal(rows[:, 1], runs[seed.id].x)
        np.testing.assert_array_equal(rows[:, 2], runs[seed.id].v)
    assert "seed2: from (-2.0, 1.0), both, style 1, hidden in the window" in text


def test_export_commands_use_the_injected_questions(window, tmp_path):
    commands = window.exports
    commands.ask_image_options = lambda: ImageRequest("time", (1024, 640), "png")
    commands.ask_path = lambda kind, suggested: str(tmp_path / "chosen")
    assert commands.image_dialog()
    image = QImage(str(tmp_path / "chosen.png"))
    assert (image.width(), image.height()) == (1024, 640)
    commands.ask_path = lambda kind, suggested: None
    assert not commands.data_dialog()


def test_a_failed_export_keeps_the_old_file(window, tmp_path, monkeypatch):
    path = tmp_path / "figure.png"
    path.write_bytes(b"old")

    def broken_replace(src, dst):
        raise OSError(13, "Permission denied")

    monkeypatch.setattr(os, "replace", broken_replace)
    assert not window.exports.export_image(ImageRequest("window", (640, 480)), path)
    assert path.read_bytes() == b"old" and "Permission denied" in window.exports.errors[0]
    assert sorted(p.name for p in tmp_path.iterdir()) == ["figure.png"]


def test_export_dialog_sizes(qtbot):
    dialog = ExportDialog(target="phase")
    qtbot.addWidget(dialog)
    dialog.size_box.setCurrentIndex(2)
    assert dialog.request() == ImageRequest("phase", (3840, 2160), "png")
    dialog.format_box.setCurrentIndex(1)
    dialog.width_box.setValue(1000)
    assert dialog.request() == ImageRequest("phase", (1000, 2160), "svg")


def test_export_menu_entries(window):
    names = {a.objectName(): a for a in window.actions()}
    assert names["action_export_image"].shortcut().toString() == "Ctrl+E"
    assert names["action_export_csv"].shortcut().toString() == "Ctrl+Shift+E"
    assert names["action_copy_phase"].shortcut().toString() == "Ctrl+Shift+C"
    file_texts = [a.text() for a in window.menus["file"].actions()]
    assert file_texts.index("Export &image…") < file_texts.index("&Quit")


def test_csv_header_names_each_constant_of_the_laws(window, tmp_path):
    assert window.apply_laws(spring="k*x + eps*x**3", forcing="A*sin(omega*t) + A2*sin(2*omega*t)")
    window.state.set_value("eps", 0.25)
    path = tmp_path / "data.csv"
    assert window.exports.export_data(path)
    header = "\n".join(line for line in path.read_text("utf-8").splitlines() if line.startswith("#"))
    assert "#   oscillator.constants.A2 = 1.0" in header and "#   oscillator.constants.eps = 0.25" in header
    assert '#   oscillator.spring = "k*x + eps*x**3"' in header
