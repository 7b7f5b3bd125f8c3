"""The phase-lag curve under the amplitude curve in the resonance explorer, and the measured phase of sweeps."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from gui import engine_over
from PySide6.QtWidgets import QGraphicsView

from springlab.app.drawing.theme import LIGHT
from springlab.app.shell.side_dock import follow_zoom
from springlab.app.state.presets import find_preset
from springlab.app.state.simulation import SimulationState
from springlab.app.views.resonance_panel import ResonancePanel, points, sweep_both_ways, sweeps
from springlab.model import Oscillator, frequency_response, steady_state_phase
from springlab.pg_setup import configure_pyqtgraph

configure_pyqtgraph()

LINEAR = Oscillator(m=1.0, k=1.0, b=0.2, A=0.5, omega=1.0)
OMEGAS = np.array([0.3, 0.8, 1.0, 1.3, 2.5])


def closed_form_lag(osc: Oscillator, omega: float) -> float:
    return steady_state_phase(dataclasses.replace(osc, omega=float(omega)))


# -- the model: a measured phase, additive ---------------------------------------------------
def test_the_closed_form_response_carries_steady_state_phase():
    response = frequency_response(LINEAR, OMEGAS, method="analytic")
    np.testing.assert_allclose(response.phase, [closed_form_lag(LINEAR, w) for w in OMEGAS], rtol=1e-12)


def test_a_simulated_sweep_measures_the_linear_phase_lag():
    response = frequency_response(LINEAR, OMEGAS, method="simulate", with_phase=True)
    expected = [closed_form_lag(LINEAR, w) for w in OMEGAS]
    np.testing.assert_allclose(response.phase, expected, atol=1e-4)
    assert response.phase[2] == pytest.approx(math.pi / 2, abs=1e-4)  # at resonance


def test_the_lag_is_behind_the_force_whatever_its_form():
    cosine = dataclasses.replace(LINEAR, forcing="A*cos(omega*t)")
    response = frequency_response(cosine, OMEGAS, method="simulate", with_phase=True)
    np.testing.assert_allclose(response.phase, [closed_form_lag(LINEAR, w) for w in OMEGAS], atol=1e-4)


def test_measuring_the_phase_leaves_the_sweep_as_it_was():
    duffing = dataclasses.replace(LINEAR, b=0.1, A=0.3, spring="k*x + 0.5*x**3")
    omegas = np.linspace(0.5, 2.0, 30)
    plain = frequency_response(duffing, omegas, "down", method="simulate")
    measured = frequency_response(duffing, omegas, "down", method="simulate", with_phase=True)
    assert plain.phase is None and measured.phase is not None
    np.testing.assert_array_equal(plain.amplitude, measured.amplitude)
    assert plain.final == measured.final
    assert np.isfinite(measured.phase).all()
    assert (measured.phase > -0.1).all() and (measured.phase < math.pi + 0.1).all()


def test_with_phase_must_be_a_bool():
    with pytest.raises(ValueError, match="with_phase must be True or False"):
        frequency_response(LINEAR, OMEGAS, method="simulate", with_phase="yes")


def test_the_panels_sweeps_keep_their_amplitudes_with_the_phase():
    duffing = dataclasses.replace(LINEAR, b=0.1, A=0.3, spring="k*x + 0.5*x**3")
    omegas = np.linspace(0.5, 2.0, 45)
    swept = sweeps(duffing, omegas)
    up, down = sweep_both_ways(duffing, omegas)
    np.testing.assert_array_equal(swept.up, up)
    np.testing.assert_array_equal(swept.down, down)
    assert swept.up_phase.shape == omegas.shape and swept.down_phase.shape == omegas.shape
    assert np.nanmax(np.abs(swept.up_phase - swept.down_phase)) > 1.0  # the branches lag differently: the jump


# -- the panel --------------------------------------------------------------------------------
def legend_labels(panel) -> list[str]:
    return [label.text for _sample, label in panel.legend.items]


@pytest.fixture
def panel(qtbot):
    state = SimulationState(find_preset("Resonance"))
    widget = ResonancePanel(engine_over(state), LIGHT)
    qtbot.addWidget(widget)
    widget.resize(520, 600)
    widget.show()
    qtbot.waitExposed(widget)
    yield widget
    widget.shutdown()


def test_the_phase_curve_is_the_closed_form_for_a_linear_law(panel):
    osc = panel._state.oscillator
    omegas, lag = panel.analytic_phase.getData()
    assert len(omegas) > 100
    for w in (0.3, 0.9, 1.0, 1.1, 3.0):  # several ω, read off the curve drawn
        i = int(np.argmin(np.abs(omegas - w)))
        assert lag[i] == pytest.approx(math.degrees(closed_form_lag(osc, omegas[i])), abs=1e-9)
    assert np.min(lag) >= 0.0 and np.max(lag) <= 180.0


def test_the_phase_plot_shares_the_omega_axis_and_the_omega_line(panel):
    amplitude_view = panel.plot.getPlotItem().getViewBox()
    phase_view = panel.phase_plot.getViewBox()
    np.testing.assert_allclose(phase_view.viewRange()[0], amplitude_view.viewRange()[0])
    amplitude_view.setXRange(0.5, 2.0, padding=0)
    np.testing.assert_allclose(phase_view.viewRange()[0], [0.5, 2.0])
    panel._state.set_value("omega", 2.5)
    assert panel.marker.value() == pytest.approx(2.5) and panel.phase_marker.value() == pytest.approx(2.5)
    panel.phase_marker.setValue(1.5)  # dragging the phase plot's line moves ω
    assert panel._state.oscillator.omega == pytest.approx(1.5) and panel.marker.value() == pytest.approx(1.5)
    low, high = phase_view.viewRange()[1]
    assert low <= 0.0 and high >= 180.0


def test_the_explorer_stays_one_view_named_resonance_plot(panel):
    views = panel.findChildren(QGraphicsView)
    assert views == [panel.plot] and panel.plot.objectName() == "resonance_plot"
    amplitude = panel.plot.getPlotItem().getViewBox().sceneBoundingRect()
    phase = panel.phase_plot.getViewBox().sceneBoundingRect()
    assert phase.top() >= amplitude.bottom() and amplitude.height() > phase.height() > 60


def test_the_legend_lists_only_the_curves_drawn(qtbot, panel):
    assert legend_labels(panel) == ["closed form (linear)"]
    assert points(panel.analytic_phase) and not points(panel.up_phase) and not points(panel.down_phase)
    panel._state.set_value("A", 0.0)
    assert legend_labels(panel) == [] and not any(points(c) for c in panel.phase_of.values())
    panel._state.apply_preset(find_preset("Duffing, hardening"))
    qtbot.waitUntil(lambda: not panel.pending, timeout=120_000)
    assert legend_labels(panel) == ["sweep up", "sweep down"]
    assert not points(panel.analytic_phase) and points(panel.up_phase) and points(panel.down_phase)
    for curve in (panel.up, panel.down):  # each sweep's phase in its colour
        assert panel.phase_of[curve].opts["pen"].color() == curve.opts["pen"].color()


def test_the_phase_plot_follows_the_window_zoom(qtbot, panel):
    follow_zoom(panel, 15.0, 1.5)
    panel.setFont(panel.font())  # the window's zoom changes the fonts inside it
    qtbot.wait(10)
    panel._match_amplitude_plot()
    amplitude = panel.plot.getPlotItem()
    for name in ("bottom", "left"):
        assert panel.phase_plot.getAxis(name).style["tickFont"].pointSizeF() == 15.0
    assert panel.phase_plot.getAxis("left").width() == amplitude.getAxis("left").width()
    assert not amplitude.getAxis("bottom").label.isVisible()  # the ω label is the phase plot's alone
    assert panel.phase_plot.getAxis("bottom").label.isVisible()
