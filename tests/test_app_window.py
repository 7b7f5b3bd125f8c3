"""The main window: layout, two-way editors, live plots that equal the model."""

from __future__ import annotations

import math

import numpy as np
import pytest
from gui import settle
from PySide6.QtCore import Qt
from PySide6.QtWidgets import QComboBox, QDoubleSpinBox, QLabel, QSlider

from springlab.app.state.presets import PRESETS, find_preset
from springlab.app.state.specs import SPECS
from springlab.model import simulate
from springlab.model.oscillator import Oscillator
from springlab.pg_setup import configure_pyqtgraph

configure_pyqtgraph()

OSCILLATOR_FIELDS = ("m", "k", "b", "A", "omega")


def expected_solution(win, **overrides):
    osc, run = win.state.oscillator, win.state.run
    values = {name: getattr(osc, name) for name in OSCILLATOR_FIELDS}
    values.update({k: v for k, v in overrides.items() if k in OSCILLATOR_FIELDS})
    settings = {"x0": run.x0, "v0": run.v0, "t_end": run.t_end, "dt": run.dt, "scheme": run.scheme}
    settings.update({k: v for k, v in overrides.items() if k not in OSCILLATOR_FIELDS})
    return simulate(Oscillator(**values), settings["x0"], settings["v0"], settings["t_end"], settings["dt"],
                    settings["scheme"])


def assert_plots_show(win, expected) -> None:
    """Both plots hold exactly the model's samples (all kept, the drawn ones a subset)."""
    curve = win.time_plot.curve
    t_all, x_all = curve.samples
    np.testing.assert_array_equal(t_all, expected.t)
    np.testing.assert_array_equal(x_all, expected.x)
    t_drawn, x_drawn = curve.getData()
    np.testing.assert_array_equal(t_drawn, expected.t[curve.drawn])
    np.testing.assert_array_equal(x_drawn, expected.x[curve.drawn])
    assert curve.drawn[0] == 0 and curve.drawn[-1] == len(expected.t) - 1
    trajectory = win.phase_plot.trajectory
    np.testing.assert_array_equal(trajectory.samples[0], expected.x)
    np.testing.assert_array_equal(trajectory.samples[1], expected.v)
    px, pv = trajectory.getData()
    np.testing.assert_array_equal(px, expected.x[trajectory.drawn])
    np.testing.assert_array_equal(pv, expected.v[trajectory.drawn])


def test_layout_names_and_labels(window):
    assert window.windowTitle() == "SpringLab"
    for name in (*OSCILLATOR_FIELDS, "x0", "v0", "t_end", "dt"):
        assert window.findChild(QDoubleSpinBox, f"param_{name}") is not None, name
    for name in OSCILLATOR_FIELDS:
        slider = window.findChild(QSlider, f"slider_{name}")
        assert slider is not None and slider.orientation() == Qt.Orientation.Horizontal
        assert slider.toolTip()
    scheme = window.findChild(QComboBox, "param_scheme")
    assert [scheme.itemText(i) for i in range(scheme.count())] == ["Euler", "Euler-Cromer", "RK2 (midpoint)", "RK4"]
    assert window.time_plot.objectName() == "time_plot"
    assert window.phase_plot.objectName() == "phase_plot"
    time_item, phase_item = window.time_plot.getPlotItem(), window.phase_plot.getPlotItem()
    assert time_item.getAxis("bottom").labelText == "Time t [s]"
    assert time_item.getAxis("left").labelText == "Position x [m]"
    assert phase_item.getAxis("bottom").labelText == "Position x [m]"
    assert phase_item.getAxis("left").labelText == "Velocity v [m/s]"
    units = {"m": "kg", "k": "N/m", "b": "N·s/m", "A": "N", "omega": "rad/s"}
    labels = {label.buddy(): label.text() for label in window.parameter_panel.findChildren(QLabel)}
    for name, unit in units.items():
        box = window.findChild(QDoubleSpinBox, f"param_{name}")
        assert labels[box] == SPECS[name].label and f"[{unit}]" in SPECS[name].label
        assert box.suffix() == ""  # the row's label names the unit: the slider between them has the room


def test_ranges_fit_the_lesson(window):
    for name, low, high in (("m", 0.1, 10), ("k", 0, 10), ("b", 0, 3), ("A", 0, 5), ("omega", 0, 5)):
        spec = SPECS[name]
        assert spec.slider_range[0] <= low and spec.slider_range[1] >= high
    assert SPECS["omega"].step <= 0.01


def test_starts_on_damped_preset_with_the_lesson_curve(window):
    T = 12 * math.pi
    expected = simulate(Oscillator(m=1, k=1, b=0.3), 1.0, 0.0, T, T / 5000, "euler-cromer")
    assert window.state.preset_name == "Damped"
    assert_plots_show(window, expected)


@pytest.mark.parametrize("preset", PRESETS, ids=lambda p: p.name)
def test_presets_plot_their_case(qtbot, window, preset):
    window.apply_preset(preset)  # nonlinear laws compile in the background first
    qtbot.waitUntil(lambda: window.state.preset_name == preset.name, timeout=30000)
    settle(qtbot, window)
    run = preset.run
    expected = simulate(preset.oscillator, run.x0, run.v0, run.t_end, run.dt, run.scheme)
    assert_plots_show(window, expected)


@pytest.mark.parametrize("name, value", [("m", 2.5), ("k", 4.0), ("b", 0.75), ("A", 1.2), ("omega", 1.7)])
def test_spin_box_edits_redraw_to_the_model(qtbot, window, name, value):
    box = window.findChild(QDoubleSpinBox, f"param_{name}")
    box.setValue(value)
    settle(qtbot, window)
    assert getattr(window.state.oscillator, name) == pytest.approx(value)
    assert window.findChild(QSlider, f"slider_{name}").value() == window.parameter_panel.specs[name].to_slider(value)
    assert_plots_show(window, expected_solution(window, **{name: value}))


@pytest.mark.parametrize("name", OSCILLATOR_FIELDS)
def test_slider_edits_redraw_to_the_model(qtbot, window, name):
    slider = window.findChild(QSlider, f"slider_{name}")
    slider.setFocus()
    start = slider.value()
    qtbot.keyClick(slider, Qt.Key.Key_PageUp)  # a real user input, not a setter
    assert slider.value() != start
    settle(qtbot, window)
    value = window.parameter_panel.specs[name].from_slider(slider.value())
    assert getattr(window.state.oscillator, name) == pytest.approx(value)
    assert window.findChild(QDoubleSpinBox, f"param_{name}").value() == pytest.approx(value)
    assert_plots_show(window, expected_solution(window, **{name: value}))


def test_typed_value_reaches_the_plot(qtbot, window):
    box = window.findChild(QDoubleSpinBox, "param_b")
    box.selectAll()
    qtbot.keyClicks(box, "0.05")
    qtbot.keyClick(box, Qt.Key.Key_Return)
    settle(qtbot, window)
    assert window.state.oscillator.b == pytest.approx(0.05)
    assert_plots_show(window, expected_solution(window, b=0.05))


def test_run_settings_and_scheme(qtbot, window):
    window.findChild(QDoubleSpinBox, "param_x0").setValue(2.0)
    window.findChild(QDoubleSpinBox, "param_v0").setValue(-1.0)
    window.findChild(QDoubleSpinBox, "param_t_end").setValue(20.0)
    window.findChild(QDoubleSpinBox, "param_dt").setValue(0.01)
    combo = window.findChild(QComboBox, "param_scheme")
    combo.setCurrentIndex(combo.findData("rk4"))
    settle(qtbot, window)
    expected = expected_solution(window, x0=2.0, v0=-1.0, t_end=20.0, dt=0.01, scheme="rk4")
    assert len(expected.t) == 2001
    assert_plots_show(window, expected)
    assert window.phase_plot.start_marker.getData()[0][0] == 2.0


def test_burst_of_slider_changes_ends_on_the_last_value(qtbot, window):
    slider = window.findChild(QSlider, "slider_b")
    frames_before = window.engine.computed["frame"]
    for position in range(1, 101):
        slider.setValue(position * 10)
    settle(qtbot, window)
    last = SPECS["b"].from_slider(1000)
    assert window.state.oscillator.b == pytest.approx(last)
    assert_plots_show(window, expected_solution(window, b=last))
    # The first change drew at once; the other 99 coalesced into one frame.
    assert window.engine.computed["frame"] - frames_before <= 3


def test_first_change_draws_at_once(window):
    frames = window.engine.computed["frame"]
    window.state.set_value("k", 2.0)
    assert window.engine.computed["frame"] == frames + 1
    np.testing.assert_array_equal(window.time_plot.curve.samples[1], expected_solution(window).x)


def test_spin_box_and_slider_do_not_feed_back(qtbot, window):
    changes = []
    window.state.changed.connect(lambda: changes.append(window.state.oscillator.m))
    window.findChild(QDoubleSpinBox, "param_m").setValue(1.234)
    settle(qtbot, window)
    # One change, and a typed value finer than the slider's 0.01 grid is kept,
    # not snapped back by the slider it moved.
    assert changes == [pytest.approx(1.234)]
    assert window.findChild(QSlider, "slider_m").value() == SPECS["m"].to_slider(1.234)
    assert window.state.oscillator.m == pytest.approx(1.234)


def test_readout_for_m1_k4_b04(qtbot, window):
    window.state.update(m=1.0, k=4.0, b=0.4)
    settle(qtbot, window)
    labels = window.readout.labels
    assert labels["omega0"].text() == "ω₀ = 2.000 rad/s"
    assert labels["zeta"].text().startswith("ζ = 0.100")
    assert "underdamped" in labels["zeta"].text()
    assert labels["period"].text() == f"T₀ = {math.pi:.2f} s"
    assert labels["quality"].text() == "Q = 5.00"


def test_readout_calls_out_resonance(qtbot, window):
    window.apply_preset(find_preset("resonance"))
    settle(qtbot, window)
    assert not window.readout.badge.isHidden()
    assert window.readout.labels["amplitude"].text().startswith("X(ω) = 5.0")
    window.state.set_value("omega", 3.0)
    settle(qtbot, window)
    assert window.readout.badge.isHidden()


def test_diverging_run_draws_its_finite_part_and_says_why(qtbot, window):
    window.state.update(b=0.0, scheme="euler", dt=0.5, t_end=2000.0)
    settle(qtbot, window)
    solution = window.solution
    assert solution.status == "diverged"
    assert np.isfinite(window.time_plot.curve.getData()[1]).all()
    assert not window.banner.isHidden()
    assert "diverged at t =" in window.banner.text()


def test_invalid_run_is_refused_and_the_session_kept(qtbot, window):
    before = (window.state.oscillator, window.state.run)
    window.findChild(QDoubleSpinBox, "param_t_end").setValue(9000.0)
    window.findChild(QDoubleSpinBox, "param_dt").setValue(0.00001)
    settle(qtbot, window)
    assert window.state.oscillator == before[0]
    assert window.state.run.dt != 0.00001
    assert "at most" in window.banner.text() and "steps" in window.banner.text()


def test_reset_view_after_pan(qtbot, window):
    view = window.phase_plot.getPlotItem().getViewBox()
    view.translateBy(x=5.0, y=0.0)
    view.sigRangeChangedManually.emit(view.state["mouseEnabled"])
    assert not window.phase_plot.ranges.automatic
    window.state.set_value("b", 0.5)
    settle(qtbot, window)
    assert view.viewRange()[0][0] > 3.0  # the user's view is kept
    window.findChild(type(window.actions()[0]), "action_reset_view").trigger()
    settle(qtbot, window)
    assert window.phase_plot.ranges.automatic
    assert view.viewRange()[0][0] < 0.0


def test_axes_do_not_jitter_on_small_changes(qtbot, window):
    ranges = []
    for step in range(10):
        window.state.set_value("b", 0.30 + 0.002 * step)
        settle(qtbot, window)
        ranges.append(window.phase_plot.getPlotItem().getViewBox().viewRange())
    assert all(r == ranges[0] for r in ranges)


def test_presentation_zoom_scales_controls_and_axes(qtbot, window):
    box = window.findChild(QDoubleSpinBox, "param_m")
    before_control = box.font().pointSizeF()
    axis = window.time_plot.getPlotItem().getAxis("bottom")
    before_axis = axis.style["tickFont"].pointSizeF()
    qtbot.keyClick(window, Qt.Key.Key_Equal, Qt.KeyboardModifier.ControlModifier)
    assert box.font().pointSizeF() > before_control
    assert axis.style["tickFont"].pointSizeF() > before_axis
    qtbot.keyClick(window, Qt.Key.Key_0, Qt.KeyboardModifier.ControlModifier)
    assert box.font().pointSizeF() == pytest.approx(before_control)
    qtbot.keyClick(window, Qt.Key.Key_Minus, Qt.KeyboardModifier.ControlModifier)
    assert box.font().pointSizeF() < before_control


def test_themes_change_the_background_and_keep_curves_distinct(window):
    from springlab.app.drawing.theme import THEMES

    for name, theme in THEMES.items():
        window.set_theme(name)
        assert window.time_plot.backgroundBrush().color().name().upper() == theme.background.upper()
        colours = {theme.main_curve.upper(), *(c.upper() for c in theme.seed_colours)}
        assert len(colours) == 1 + len(theme.seed_colours)
        assert theme.background.upper() not in colours


def test_full_screen_toggles(window):
    window.toggle_full_screen()
    assert window.windowState() & Qt.WindowState.WindowFullScreen
    window.toggle_full_screen()
    assert not window.windowState() & Qt.WindowState.WindowFullScreen


def test_driven_field_says_it_is_at_t0(qtbot, window):
    assert window.phase_plot.field_note.toPlainText() == ""
    window.apply_preset(find_preset("Driven"))
    settle(qtbot, window)
    assert "t = 0" in window.phase_plot.field_note.toPlainText()
