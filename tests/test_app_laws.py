"""Formula laws in the window, the resonance explorer and the Poincaré section."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from gui import settle
from PySide6.QtCore import QEvent, QPoint, QPointF, Qt
from PySide6.QtGui import QMouseEvent
from PySide6.QtWidgets import QApplication, QComboBox, QDoubleSpinBox, QLineEdit, QSlider

from springlab.app.state.presets import find_preset
from springlab.app.state.simulation import SimulationState
from springlab.model import Oscillator, simulate, steady_state_amplitude
from springlab.pg_setup import configure_pyqtgraph

configure_pyqtgraph()


def points(curve) -> int:
    x, _ = curve.getData()
    return 0 if x is None else len(x)


def plotted_equals(win, osc: Oscillator) -> bool:
    run = win.state.run
    expected = simulate(osc, run.x0, run.v0, run.t_end, run.dt, run.scheme)
    _t, x = win.time_plot.curve.samples
    return len(x) == len(expected.x) and np.array_equal(x, expected.x)


def drag(widget, start: QPoint, end: QPoint) -> None:
    """Press, move with the button held, release (QTest's mouseMove cannot hold a button)."""
    left, none = Qt.MouseButton.LeftButton, Qt.MouseButton.NoButton

    def send(kind, point, button, buttons):
        event = QMouseEvent(kind, QPointF(point), QPointF(widget.mapToGlobal(point)), button, buttons,
                            Qt.KeyboardModifier.NoModifier)
        QApplication.sendEvent(widget, event)

    send(QEvent.Type.MouseButtonPress, start, left, left)
    for i in range(1, 11):
        send(QEvent.Type.MouseMove, start + (end - start) * i / 10, none, left)
    send(QEvent.Type.MouseButtonRelease, end, left, none)


def test_typing_previews_a_formula_and_enter_applies_it(qtbot, window):
    field = window.findChild(QLineEdit, "law_spring")
    before = window.state.oscillator
    field.setFocus()
    field.selectAll()
    qtbot.keyClicks(field, "k*x + 0.2*x**")  # incomplete: said while typing, never applied
    preview = window.law_panel.previews["spring"]
    assert preview.text().startswith("✗ It cannot be read") and preview.property("warn")
    assert not field.property("invalid")  # a draft is not marked as refused: nothing was committed
    assert window.state.oscillator == before
    qtbot.keyClicks(field, "3")
    assert preview.text().startswith("✓ = k·x + 0.2·x³") and not preview.property("warn")
    assert window.state.oscillator == before
    qtbot.keyClick(field, Qt.Key.Key_Return)
    assert window.state.oscillator.spring == "k*x + 0.2*x**3"
    settle(qtbot, window)
    assert plotted_equals(window, dataclasses.replace(before, spring="k*x + 0.2*x**3"))
    assert preview.text() == "= k·x + 0.2·x³"


def test_a_never_seen_formula_is_applied_at_once_on_enter_with_no_helper_and_no_file(qtbot, window, tmp_path,
                                                                                  monkeypatch):
    import multiprocessing
    import subprocess

    started = []
    monkeypatch.setattr(subprocess.Popen, "__init__", lambda *a, **k: started.append(a) or None)
    monkeypatch.setattr(multiprocessing.Process, "start", lambda *a, **k: started.append(a))
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path))
    field = window.findChild(QLineEdit, "law_damping")
    field.selectAll()
    qtbot.keyClicks(field, "b*v + 0.0111*v**3 + 0.00123*v*abs(v)")
    qtbot.keyClick(field, Qt.Key.Key_Return)
    assert window.state.oscillator.damping == "b*v + 0.0111*v**3 + 0.00123*v*abs(v)"  # applied now, not later
    settle(qtbot, window)
    assert plotted_equals(window, window.state.oscillator)
    assert window.law_panel.previews["damping"].text().startswith("= b·v + 0.0111·v³")
    assert started == [] and list(tmp_path.iterdir()) == []


def test_a_formula_with_a_new_name_gets_a_slider_that_redraws_and_goes_when_unused(qtbot, window):
    field = window.findChild(QLineEdit, "law_spring")
    field.selectAll()
    qtbot.keyClicks(field, "k*x + eps*x**3")
    qtbot.keyClick(field, Qt.Key.Key_Return)
    assert window.state.oscillator.constants == {"eps": 1.0}
    slider = window.findChild(QSlider, "slider_eps")
    box = window.findChild(QDoubleSpinBox, "param_eps")
    assert slider is not None and box is not None and box.value() == 1.0
    box.setValue(0.3)
    assert window.state.oscillator.constants == {"eps": 0.3}
    settle(qtbot, window)
    literal = dataclasses.replace(window.state.oscillator, spring="k*x + 0.3*x**3", constants={})
    assert plotted_equals(window, literal)  # exactly the literal law's arithmetic
    slider.setValue(slider.value() + 50)  # a slider step is 0.02: 0.3 + 1.0
    assert window.state.oscillator.constants["eps"] == pytest.approx(1.3)
    settle(qtbot, window)
    assert "eps = 1.3" in window.readout.labels["note"].text()
    field.selectAll()
    qtbot.keyClicks(field, "k*x")
    qtbot.keyClick(field, Qt.Key.Key_Return)
    assert window.state.oscillator.constants == {}
    settle(qtbot, window)
    assert window.findChild(QSlider, "slider_eps") is None
    field.selectAll()
    qtbot.keyClicks(field, "k*x + eps*x**3")  # the name comes back with the value it had
    qtbot.keyClick(field, Qt.Key.Key_Return)
    assert window.state.oscillator.constants["eps"] == pytest.approx(1.3)


def test_a_constant_slider_range_can_be_changed_and_a_typed_value_widens_it(qtbot, window):
    assert window.apply_laws(forcing="A*sin(omega*t) + A2*sin(2*omega*t)")
    panel = window.parameter_panel
    panel.set_constant_range("A2", 0.0, 2.0)
    slider = window.findChild(QSlider, "slider_A2")
    slider.setValue(slider.maximum())
    assert window.state.oscillator.constants["A2"] == pytest.approx(2.0)
    window.findChild(QDoubleSpinBox, "param_A2").setValue(50.0)
    assert window.state.oscillator.constants["A2"] == 50.0
    assert panel.specs["A2"].slider_range[1] >= 50.0 and slider.value() < slider.maximum()
    refused: list[str] = []
    window.state.rejected.connect(refused.append)
    assert not panel.set_constant_range("A2", 3.0, 1.0)
    assert "A2" in refused[0] and "smaller to a larger" in refused[0]
    assert window.state.session.constant_range("A2") == (0.0, 2.0)  # the range in use is kept
    again = SimulationState()
    again.restore(window.state.session)  # the state keeps the chosen range: a session file does too
    assert again.session.constant_range("A2") == (0.0, 2.0)


def test_a_constant_may_not_shadow_a_name_with_a_meaning(qtbot, window):
    for text, words in (("k*x + omega2*x", None), ("k*x + sin*x", "sin is a function"),
                        ("k*x + t*x", "not a variable of the spring law"), ("k*x + x0*x", "already has a meaning")):
        field = window.findChild(QLineEdit, "law_spring")
        field.selectAll()
        qtbot.keyClicks(field, text)
        qtbot.keyClick(field, Qt.Key.Key_Return)
        if words is None:
            assert window.state.oscillator.constants == {"omega2": 1.0}
        else:
            assert words in window.law_panel.previews["spring"].text() and field.property("invalid")


@pytest.mark.parametrize("text", ["x.__class__", "__import__('os')", "open('f')", "lambda: 1", "x[0]", "x^2"])
def test_injections_in_the_field_are_refused_without_a_crash(qtbot, window, text):
    field = window.findChild(QLineEdit, "law_spring")
    before = window.state.oscillator
    field.selectAll()
    qtbot.keyClicks(field, text)
    qtbot.keyClick(field, Qt.Key.Key_Return)
    qtbot.wait(50)
    assert field.property("invalid")
    message = window.law_panel.previews["spring"].text()
    assert message.startswith("Not applied: ") and message.endswith("The law in use stays k·x.")
    assert "spring" in field.toolTip()  # the whole message, with what is allowed, is the field's tooltip
    assert not any(name in message for name in ("Attribute", "Subscript", "Lambda", "BinOp", "Call"))
    assert window.state.oscillator == before


def test_named_law_picker_fills_the_formula(qtbot, window):
    picker = window.findChild(QComboBox, "law_damping_picker")
    picker.setCurrentIndex(picker.findText("Quadratic drag"))
    picker.activated.emit(picker.currentIndex())
    qtbot.waitUntil(lambda: window.state.oscillator.damping == "b*v*abs(v)", timeout=30000)
    assert window.findChild(QLineEdit, "law_damping").text() == "b*v*abs(v)"
    assert window.law_panel.previews["damping"].text() == "= b·v·|v|"
    settle(qtbot, window)
    assert plotted_equals(window, window.state.oscillator)


def test_readout_says_when_it_linearises(qtbot, window):
    window.apply_preset(find_preset("Pendulum"))
    qtbot.waitUntil(lambda: window.state.preset_name == "Pendulum", timeout=30000)
    settle(qtbot, window)
    note = window.readout.labels["note"]
    assert not note.isHidden() and "linearised at x = 0" in note.text()
    assert window.readout.labels["omega0"].text() == "ω₀ = 1.000 rad/s"
    kinds = {eq.kind for eq in window.phase_plot.equilibria}
    assert "saddle" in kinds or window.phase_plot.view_limits()[0][1] < np.pi


def test_resonance_panel_linear_curve_and_marker(qtbot, window):
    window.apply_preset(find_preset("Resonance"))
    window.docks["resonance"].show()
    settle(qtbot, window)
    panel = window.panel("resonance")
    assert panel.plot.objectName() == "resonance_plot"
    omegas, amplitude = panel.analytic.getData()
    osc = window.state.oscillator
    expected = [steady_state_amplitude(dataclasses.replace(osc, omega=w)) for w in omegas]
    np.testing.assert_allclose(amplitude, expected)
    assert panel.marker.value() == pytest.approx(1.0)
    window.state.set_value("omega", 2.5)
    assert panel.marker.value() == pytest.approx(2.5)


def test_dragging_the_marker_moves_the_omega_slider(qtbot, window):
    window.apply_preset(find_preset("Resonance"))
    window.docks["resonance"].show()
    panel = window.panel("resonance")
    qtbot.waitExposed(panel.plot)
    view = panel.plot.getPlotItem().getViewBox()
    qtbot.waitUntil(lambda: view.viewRange()[0][1] >= 4.9, timeout=3000)  # the sweep range is shown
    qtbot.wait(50)
    _, (y0, y1) = view.viewRange()
    y = 0.5 * (y0 + y1)

    def pixel(w: float) -> QPoint:
        return panel.plot.mapFromScene(view.mapViewToScene(QPointF(w, y)))

    drag(panel.plot.viewport(), pixel(1.0), pixel(2.0))
    settle(qtbot, window)
    omega = window.state.oscillator.omega
    assert omega == pytest.approx(2.0, abs=0.05)
    slider = window.findChild(QSlider, "slider_omega")
    assert slider.value() == window.parameter_panel.specs["omega"].to_slider(omega)


def test_nonlinear_sweeps_run_in_the_background_and_show_hysteresis(qtbot, window):
    window.docks["resonance"].show()
    window.apply_preset(find_preset("Duffing, hardening"))
    panel = window.panel("resonance")
    qtbot.waitUntil(lambda: points(panel.up) > 0, timeout=60000)
    omegas, up = panel.up.getData()
    _, down = panel.down.getData()
    assert len(omegas) == 200
    assert np.nanmax(np.abs(up - down)) > 0.1  # the jump
    assert "hysteresis" in panel.status.text()
    assert points(panel.analytic) == 0


def test_stale_sweeps_are_dropped(qtbot, window):
    window.docks["resonance"].show()
    window.apply_preset(find_preset("Duffing, hardening"))
    qtbot.waitUntil(lambda: window.state.preset_name == "Duffing, hardening", timeout=30000)
    panel = window.panel("resonance")
    window.state.set_value("b", 0.2)
    window.state.set_value("b", 0.3)  # supersedes the sweep for b = 0.2
    qtbot.waitUntil(lambda: points(panel.up) > 0 and not panel.progress.isVisible(),
                    timeout=60000)
    from springlab.app.views.resonance_panel import sweep_both_ways, sweep_omegas

    osc = window.state.oscillator
    up, _ = sweep_both_ways(osc, sweep_omegas(osc))
    np.testing.assert_allclose(panel.up.getData()[1], up)


def test_poincare_section_and_click_to_seed(qtbot, window):
    window.docks["poincare"].show()
    window.docks["poincare"].raise_()
    window.apply_preset(find_preset("Ueda, chaotic"))
    panel = window.panel("poincare")
    qtbot.waitUntil(lambda: len(panel.sections) == 1, timeout=60000)
    xs, vs = panel.sections[0]
    assert panel.plot.objectName() == "poincare_plot"
    assert len(xs) == panel.periods.value() + 1 and np.ptp(xs) > 1.0
    view = panel.plot.getPlotItem().getViewBox()
    qtbot.wait(300)  # let the automatic range settle on the new points before aiming
    target = QPointF(float(np.mean(xs)), float(np.mean(vs)))
    pixel = panel.plot.mapFromScene(view.mapViewToScene(target))
    qtbot.mouseClick(panel.plot.viewport(), Qt.MouseButton.LeftButton, pos=pixel)
    qtbot.waitUntil(lambda: len(panel.sections) == 2, timeout=60000)
    assert panel.starts[0] == pytest.approx((target.x(), target.y()), rel=0.05, abs=0.05)
    assert panel.colour(0) != panel.colour(1)


def test_a_click_on_the_section_points_seeds_an_orbit_without_picking_points(qtbot, window):
    """pyqtgraph's point picking built a SpotItem for every point on each click (the soak saw 78,000
    of them and clicks of 3 s); the section's points leave the click to the panel."""
    window.docks["poincare"].show()
    window.docks["poincare"].raise_()
    window.apply_preset(find_preset("Ueda, chaotic"))
    panel = window.panel("poincare")
    qtbot.waitUntil(lambda: len(panel.sections) == 1 and not panel.pending, timeout=60000)
    qtbot.wait(300)  # let the automatic range settle on the new points before aiming
    xs, vs = panel.sections[0]
    view = panel.plot.getPlotItem().getViewBox()
    pixel = panel.plot.mapFromScene(view.mapViewToScene(QPointF(float(xs[5]), float(vs[5]))))  # on a point
    qtbot.mouseClick(panel.plot.viewport(), Qt.MouseButton.LeftButton, pos=pixel)
    assert all(spot is None for spot in panel.scatters[0].data["item"])  # no per-point objects made
    qtbot.waitUntil(lambda: len(panel.sections) == 2, timeout=60000)  # and the click still seeded an orbit


def test_poincare_says_when_undriven(qtbot, window):
    window.docks["poincare"].show()
    qtbot.waitUntil(lambda: "needs a periodic driving" in window.panel("poincare").status.text(), timeout=5000)


def test_a_constant_row_that_the_laws_drop_edits_nothing_while_it_goes(qtbot, window):
    """The slider and box of a constant the laws drop change nothing while they are being deleted."""
    assert window.apply_laws(spring="k*x + abc*x**3")
    slider = window.findChild(QSlider, "slider_abc")
    box = window.findChild(QDoubleSpinBox, "param_abc")
    assert window.apply_laws(spring="k*x")
    slider.valueChanged.emit(3)  # as a drag in progress would, before deleteLater runs
    box.valueChanged.emit(2.5)
    window.parameter_panel._slider_moved("abc", 7)
    window.parameter_panel._box_changed("abc", 1.5)
    assert window.state.oscillator.constants == {} and window.state.oscillator.spring == "k*x"


def test_a_preset_replaces_a_rejected_formula_even_with_the_same_law(qtbot, window):
    field = window.findChild(QLineEdit, "law_spring")
    field.selectAll()
    qtbot.keyClicks(field, "k*x + ")
    qtbot.keyClick(field, Qt.Key.Key_Return)  # refused: the law in use stays k*x
    assert field.property("invalid")
    window.apply_preset(find_preset("Damped"))  # its spring is the same k*x
    assert field.text() == "k*x" and not field.property("invalid")
    assert window.law_panel.previews["spring"].text() == "= k·x"


def test_a_law_error_takes_the_warning_colour_of_the_theme_and_keeps_the_zoomed_font(qtbot, window):
    from PySide6.QtGui import QColor, QPalette

    from springlab.app.drawing.theme import DARK, LIGHT

    field = window.findChild(QLineEdit, "law_spring")
    preview = window.law_panel.previews["spring"]
    field.selectAll()
    qtbot.keyClicks(field, "k*x^3")
    qtbot.keyClick(field, Qt.Key.Key_Return)
    ink = QPalette.ColorRole.WindowText

    def tinted(theme) -> bool:
        base, warning = field.palette().color(QPalette.ColorRole.Base), QColor(theme.banner)
        plain = window.law_panel.fields["damping"].palette().color(QPalette.ColorRole.Base)
        return base != plain and abs(base.redF() - warning.redF()) < abs(plain.redF() - warning.redF())

    assert preview.palette().color(ink) == QColor(LIGHT.banner) and tinted(LIGHT)
    window.set_theme("dark")
    assert preview.palette().color(ink) == QColor(DARK.banner) and tinted(DARK)
    window.set_theme("light")
    assert preview.palette().color(ink) == QColor(LIGHT.banner)
    window.apply_zoom(1.3)
    assert preview.font().pointSizeF() == field.font().pointSizeF() == window.font().pointSizeF() > 11.0


@pytest.mark.parametrize("order", [("x/0", "1/(x-x)"), ("1/(x-x)", "x/0"), ("1/(x-x)", "k*x + 1/(x-x)")])
def test_a_law_field_shows_the_reason_of_its_own_refusal(qtbot, window, order):
    """Each refused formula shows its own reason, whether the parser or the model refused it."""
    from PySide6.QtWidgets import QLabel

    field = window.findChild(QLineEdit, "law_spring")
    error = window.findChild(QLabel, "law_spring_math")
    reasons = {"x/0": "division by zero in x/0", "1/(x-x)": "not finite anywhere",
               "k*x + 1/(x-x)": "not finite anywhere"}
    for text in order:
        field.selectAll()
        qtbot.keyClicks(field, text)
        qtbot.keyClick(field, Qt.Key.Key_Return)
        assert field.property("invalid") and field.text() == text
        assert reasons[text] in error.text() and reasons[text] in field.toolTip(), (text, error.text())
        assert window.state.oscillator.spring == "k*x"
        other = next(r for t, r in reasons.items() if r != reasons[text])
        assert other not in error.text()
