"""A measurement in the window: import by menu and by drop, the columns dialog, the Fit panel, Apply, sessions.

The shipped sample (``sample-spring.csv``) was made from known parameters
(tests/make_sample_spring.py): m = 0.200 kg, k = 7.90 N/m, b = 0.0450 N·s/m,
released at rest 5.0 cm from an equilibrium 0.412 m from the sensor. Dialogs
are replaced by plain functions, so nothing modal waits.
"""

from __future__ import annotations

import threading
import warnings
from importlib.resources import files

import numpy as np
import pytest
from gui import settle
from PySide6.QtCore import QMimeData, QPoint, QPointF, Qt, QUrl
from PySide6.QtGui import QDragEnterEvent, QDropEvent
from PySide6.QtWidgets import QApplication, QDoubleSpinBox
from test_app_themes import delta_e

from springlab.app import MainWindow
from springlab.app.compute import fitting as fitting_module
from springlab.app.drawing.theme import THEMES
from springlab.app.files import session_file
from springlab.app.views.measurement_dialog import ColumnsDialog
from springlab.model.work import CancelledError, checkpoint

SAMPLE = str(files("springlab.resources") / "sample-spring.csv")
TRUE = {"k": 7.90, "b": 0.045, "x0": 0.05, "v0": 0.0, "x_eq": 0.412}


@pytest.fixture
def window(qtbot, settings_dir):
    win = MainWindow()
    qtbot.addWidget(win)
    win.show()
    qtbot.waitExposed(win)
    settle(qtbot, win)
    controller = win.features["fit"]
    controller.errors = []
    controller.show_error = lambda title, text: controller.errors.append(text)
    controller.ask_columns = lambda *args: pytest.fail("the header is clear: no dialog expected")
    win.sessions.show_error = lambda title, text: pytest.fail(text)
    return win


def fitted(qtbot, window, free=None):
    """The Fit panel after a fit of the sample with m weighed (0.2 kg)."""
    assert window.features["fit"].import_path(SAMPLE)
    window.state.set_value("m", 0.2)
    panel = window.panel("fit")
    if free is not None:
        window.state.set_panel("fit", free=free)
    panel.row.compute.click()
    qtbot.waitUntil(lambda: not panel.row.busy, timeout=60_000)
    return panel


def write(tmp_path, text, name="run.csv"):
    path = tmp_path / name
    path.write_text(text, encoding="utf-8")
    return str(path)


def test_import_by_the_file_menu_draws_the_points_on_both_plots(qtbot, window):
    controller = window.features["fit"]
    controller.ask_path = lambda: SAMPLE
    window.action("import_measurement").trigger()
    measurement = window.state.session.measurement
    assert measurement is not None and len(measurement) == 584 and measurement.quantity == "x"
    layer = controller.layer
    assert layer.time_points.isVisible() and layer.phase_points.isVisible()
    x, _ = layer.time_points.getData()
    assert len(x) == 584 and abs(float(x[0])) < 1e-9  # the first sample at the run's start
    _, v = layer.phase_points.getData()
    assert np.max(np.abs(v)) == pytest.approx(0.05 * 6.285, rel=0.05)  # the Savitzky-Golay velocity
    assert window.docks["fit"].isVisible()
    assert "584 positions" in window.panel("fit").source.text()
    assert not controller.strip.shown  # no fit yet: x(t) keeps its whole height
    assert window.sessions.dirty


def drop_on(window, path) -> bool:
    """Drag ``path`` over the window and drop it, as a file manager does; whether the drag was accepted."""
    mime = QMimeData()
    mime.setUrls([QUrl.fromLocalFile(str(path))])
    with warnings.catch_warnings():  # PySide6 marks the only constructor Qt has as deprecated
        warnings.simplefilter("ignore", DeprecationWarning)
        enter = QDragEnterEvent(QPoint(200, 200), Qt.DropAction.CopyAction, mime, Qt.MouseButton.LeftButton,
                                Qt.KeyboardModifier.NoModifier)
    QApplication.sendEvent(window, enter)
    drop = QDropEvent(QPointF(200, 200), Qt.DropAction.CopyAction, mime, Qt.MouseButton.LeftButton,
                      Qt.KeyboardModifier.NoModifier)
    QApplication.sendEvent(window, drop)
    return enter.isAccepted()


def test_import_by_dropping_a_file_on_the_window(qtbot, window):
    assert drop_on(window, SAMPLE)
    assert window.state.session.measurement is not None
    assert len(window.state.session.measurement) == 584


def test_a_session_file_dropped_on_the_window_is_opened(qtbot, window, tmp_path):
    assert window.features["fit"].import_path(SAMPLE)
    path = tmp_path / "lab.springlab.json"
    assert window.sessions.save_to(path)
    window.state.set_measurement(None)
    window.sessions.maybe_discard = lambda: True  # the question of unsaved work, answered
    assert drop_on(window, path)
    assert len(window.state.session.measurement) == 584


def test_a_phone_accelerometer_draws_no_points_and_offers_its_zero(qtbot, window, tmp_path):
    t = np.linspace(0.0, 10.0, 400)
    a = 9.81 - 1.8 * np.cos(6.0 * t) * np.exp(-0.1 * t)
    rows = "\n".join(f"{ti:.4f},{ai:.5f}" for ti, ai in zip(t, a, strict=True))
    assert window.features["fit"].import_path(write(tmp_path, '"Time (s)","Acceleration x (m/s^2)"\n' + rows))
    settle(qtbot, window)
    assert window.state.session.measurement.quantity == "a"
    assert not window.features["fit"].layer.time_points.isVisible()
    panel = window.panel("fit")
    assert "400 accelerations" in panel.source.text() and "No positions to draw" in panel.source.text()
    assert "a_offset" in panel.boxes and "x_eq" not in panel.boxes and panel.boxes["a_offset"].isChecked()


def test_an_unclear_header_asks_for_columns_and_units(qtbot, window, tmp_path):
    t = np.linspace(0.0, 4000.0, 81)  # ms
    rows = "\n".join(f"{a:g},{5 * np.cos(a / 300):.5f},{0.1 * a:g}" for a in t)
    path = write(tmp_path, "when,where,other\n" + rows)
    asked = []

    def ask(name, columns, reason, guess):
        dialog = ColumnsDialog(name, columns, reason, guess, window)
        qtbot.addWidget(dialog)
        asked.append((columns, reason))
        dialog.time_unit.setCurrentIndex(dialog.time_unit.findData("ms"))
        dialog.value_column.setCurrentIndex(dialog.value_column.findData(1))
        dialog.value_unit.setCurrentIndex(dialog.value_unit.findData("cm"))
        return dialog.choice()

    window.features["fit"].ask_columns = ask
    assert window.features["fit"].import_path(path)
    (columns, reason), = asked
    assert columns == ("when", "where", "other") and "no column of the header is the time" in reason
    measurement = window.state.session.measurement
    assert measurement.duration == pytest.approx(4.0)
    assert float(np.max(measurement.x)) == pytest.approx(0.05)


def test_a_header_without_units_asks_and_cancelling_changes_nothing(qtbot, window, tmp_path):
    rows = "\n".join(f"{a:g},{np.cos(a):.4f},{np.sin(a):.4f}" for a in np.linspace(0, 8, 40))
    path = write(tmp_path, "mass A\nt,x,y\n" + rows)
    guesses = []
    window.features["fit"].ask_columns = lambda name, columns, reason, guess: guesses.append((reason, guess))
    before = window.state.session
    assert not window.features["fit"].import_path(path)
    (reason, guess), = guesses
    assert "does not say the time's unit or the motion's unit" in reason
    assert (guess.time, guess.time_unit, guess.value_unit) == (0, "s", "m")
    assert window.state.session is before and window.features["fit"].errors == []


@pytest.mark.parametrize("content,expected", [
    (b"\x89PNG\r\n\x1a\n\0\0\0\rIHDR", "is not a text table"),
    (b"t (s),x (m)\n0,0.1\n0.1,oops\n", "line 3: 'x (m)' holds 'oops'"),
])
def test_a_refused_file_is_said_in_words_and_leaves_the_state_as_it_was(qtbot, window, tmp_path, content,
                                                                        expected):
    path = tmp_path / "bad.csv"
    path.write_bytes(content)
    before, version = window.state.session, window.state.version
    assert not window.features["fit"].import_path(str(path))
    (message,) = window.features["fit"].errors
    assert expected in message and "The session is unchanged" in message
    assert "Not imported" in window.statusBar().currentMessage()
    assert window.state.session is before and window.state.version == version


def test_a_fit_of_the_sample_in_the_panel_recovers_its_parameters_within_errors(qtbot, window):
    panel = fitted(qtbot, window)
    result = panel.result
    assert result is not None and result.free == ("k", "b", "x0", "v0", "x_eq")
    for name, true in TRUE.items():
        assert abs(result.values[name] - true) <= 2 * result.stderr[name], name
    rows = panel.table.row_texts()
    assert rows[0][0] == "k" and " ± " in rows[0][1] and rows[0][1].endswith(" N/m")
    residual_t, residuals = panel.points.getData()
    assert float(residual_t[0]) == 0.0 and float(residual_t[-1]) == pytest.approx(14.97, abs=0.01)
    assert len(residuals) == 584 and float(np.sqrt(np.mean(residuals ** 2))) == pytest.approx(5e-4, rel=0.2)
    strip = window.features["fit"].strip  # the same residuals under x(t), on its time axis
    assert strip.shown and strip.item.getViewBox().linkedView(0) is window.time_plot.getPlotItem().getViewBox()
    np.testing.assert_array_equal(strip.points.getData()[1], residuals)
    assert panel.apply_button.isEnabled() and "residual rms" in panel.status.text()
    assert window.features["fit"].layer.fit_curve.isVisible()


def test_the_free_boxes_and_the_scheme_are_the_states_fit_settings(qtbot, window):
    assert window.features["fit"].import_path(SAMPLE)
    panel = window.panel("fit")
    panel.boxes["m"].click()
    panel.boxes["x_eq"].click()
    panel.scheme.setCurrentIndex(panel.scheme.findData("euler-cromer"))
    settings = window.state.session.panels.fit
    assert "m" in settings.free and "x_eq" not in settings.free and settings.scheme == "euler-cromer"
    assert panel.free() == ("m", "k", "b", "x0", "v0")
    window.state.set_panel("fit", free=("k",), scheme="rk4")  # the state's change shows in the panel
    assert [name for name, box in panel.boxes.items() if box.isChecked()] == ["k"]
    assert panel.scheme.currentData() == "rk4"


def test_a_fit_the_data_cannot_decide_is_refused_in_words_and_changes_nothing(qtbot, window):
    assert window.features["fit"].import_path(SAMPLE)
    window.state.set_panel("fit", free=("m", "k", "b", "x0", "v0", "x_eq"))
    panel = window.panel("fit")
    before = window.state.session
    panel.row.compute.click()
    qtbot.waitUntil(lambda: not panel.row.busy, timeout=60_000)
    assert "Not fitted: m, k and b cannot all be found from free motion: fix one" in panel.status.text()
    assert panel.result is None and not panel.apply_button.isEnabled()
    assert window.state.session is before


def test_cancel_stops_the_fit_inside_the_model_and_delivers_nothing(qtbot, window, monkeypatch):
    running, stopped = threading.Event(), threading.Event()

    def slow_fit(*args, **kwargs):
        running.set()
        try:
            while True:
                checkpoint(0.5)
                threading.Event().wait(0.005)
        except CancelledError:
            stopped.set()
            raise

    monkeypatch.setattr(fitting_module, "fit", slow_fit)
    assert window.features["fit"].import_path(SAMPLE)
    panel = window.panel("fit")
    before = window.state.session
    panel.row.compute.click()
    qtbot.waitUntil(running.is_set, timeout=10_000)  # the engine starts it at its next turn
    assert panel.row.busy and panel.row.cancel.isVisible()
    qtbot.waitUntil(lambda: panel.row.progress.value() == 50, timeout=5000)  # the model's checkpoint(0.5)
    panel.row.cancel.click()
    assert stopped.wait(10)
    qtbot.wait(50)
    assert not panel.row.busy and panel.result is None and not panel.apply_button.isEnabled()
    assert panel.status.text() == "Fit cancelled; nothing changed."
    assert window.state.session is before


def test_apply_sets_the_sliders_as_one_undo_step(qtbot, window):
    panel = fitted(qtbot, window)
    state = window.state
    before = (state.oscillator, state.run)
    steps = state.history.index()
    panel.apply_button.click()
    result = panel.result
    assert state.oscillator.k == result.values["k"] and state.oscillator.b == result.values["b"]
    assert (state.run.x0, state.run.v0) == (result.x0, result.v0)
    assert state.session.panels.fit.x_eq == result.x_eq
    assert window.panel("fit").boxes["k"].isChecked()
    assert window.parameter_panel.findChild(QDoubleSpinBox, "param_k").value() == pytest.approx(7.9, abs=0.01)
    assert state.history.index() == steps + 1 and "k" in state.history.undo_text()
    window.action("undo").trigger()
    assert (state.oscillator, state.run) == before


def test_a_session_keeps_the_measurement_and_the_fit_settings(qtbot, window, tmp_path):
    panel = fitted(qtbot, window)
    panel.boxes["x_eq"].setChecked(False)
    panel.apply()
    path = tmp_path / "lab.springlab.json"
    assert window.sessions.save_to(path)
    saved = window.state.session
    loaded = session_file.load(path)
    np.testing.assert_array_equal(loaded.measurement.t, saved.measurement.t)
    np.testing.assert_array_equal(loaded.measurement.x, saved.measurement.x)
    assert loaded.measurement.source == saved.measurement.source and loaded.measurement.skipped == 16
    assert loaded.panels.fit == saved.panels.fit and "x_eq" not in loaded.panels.fit.free
    other = MainWindow()
    qtbot.addWidget(other)
    other.sessions.show_error = lambda title, text: pytest.fail(text)
    assert other.sessions.open_path(path)
    settle(qtbot, other)
    assert len(other.state.session.measurement) == 584
    assert other.features["fit"].layer.time_points.isVisible()
    assert not other.panel("fit").boxes["x_eq"].isChecked()


@pytest.mark.parametrize("name", list(THEMES))
def test_the_measurement_has_a_colour_of_its_own_in_every_theme(name):
    theme = THEMES[name]
    others = [*theme.seed_colours, theme.main_curve, theme.foreground, theme.background]
    assert delta_e([theme.measurement], others).min() >= 40.0
    assert len({t.measurement for t in THEMES.values()}) == len(THEMES)  # each theme its own
