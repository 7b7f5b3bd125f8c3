"""The orbit diagram, basins and spectrum/Lyapunov panels: they compute, show, react to clicks, cancel, refuse."""

from __future__ import annotations

import math

import numpy as np
import pytest
from gui import engine_over
from PySide6.QtCore import QPointF, QRect, Qt
from PySide6.QtWidgets import QTabBar

from springlab.app.drawing.theme import DARK, LIGHT
from springlab.app.shell import window_layout, workspaces
from springlab.app.shell.workspaces import by_key, main_view_is_largest
from springlab.app.state.presets import find_preset
from springlab.app.state.simulation import SimulationState
from springlab.app.views.basins_panel import BasinsPanel, colour_table
from springlab.app.views.orbit_diagram_panel import OrbitDiagramPanel
from springlab.app.views.spectrum_panel import SpectrumPanel, verdict

BUSY_TIMEOUT = 60_000  # ms: a bound for a failure, not a speed requirement


def shown(qtbot, panel):
    qtbot.addWidget(panel)
    panel.resize(520, 640)
    panel.show()
    qtbot.waitExposed(panel)
    return panel


def click_at(qtbot, plot, x: float, y: float) -> None:
    """A left click on ``plot`` at the data point (x, y)."""
    view = plot.getPlotItem().getViewBox()
    scene = view.mapViewToScene(QPointF(x, y))
    qtbot.mouseClick(plot.viewport(), Qt.MouseButton.LeftButton, pos=plot.mapFromScene(scene))


def wait_idle(qtbot, row) -> None:
    qtbot.waitUntil(lambda: not row.busy, timeout=BUSY_TIMEOUT)


@pytest.fixture
def ueda():
    return SimulationState(find_preset("Ueda, chaotic"))


def small_orbit_diagram(panel, low="7", high="8", values=5, periods=8, transient=10, parameter="A"):
    panel.parameter.setCurrentIndex(panel.parameter.findData(parameter))
    panel.low.setText(low)
    panel.high.setText(high)
    panel.values.setValue(values)
    panel.periods.setValue(periods)
    panel.transient.setValue(transient)


# -- orbit diagram ---------------------------------------------------------------------------------------------
def test_orbit_diagram_computes_and_draws_every_point(qtbot, ueda):
    panel = shown(qtbot, OrbitDiagramPanel(engine_over(ueda), LIGHT))
    small_orbit_diagram(panel)
    assert panel.compute()
    assert panel.row.busy and panel.row.progress.isVisible() and panel.row.cancel.isVisible()
    wait_idle(qtbot, panel.row)
    xs, ys = panel.points.getData()
    assert len(xs) == 5 * 8
    np.testing.assert_allclose(np.unique(xs), np.linspace(7, 8, 5))
    np.testing.assert_array_equal(ys, panel.diagram.points[:, :, 0].ravel())
    assert "5 values of A" in panel.status.text()
    assert panel.marker.isVisible() and panel.marker.value() == pytest.approx(7.5)


def test_a_click_on_the_orbit_diagram_sets_the_parameter_and_moves_the_line(qtbot, ueda):
    panel = shown(qtbot, OrbitDiagramPanel(engine_over(ueda), LIGHT))
    small_orbit_diagram(panel)
    panel.compute()
    wait_idle(qtbot, panel.row)
    y = float(np.nanmean(panel.diagram.points[:, :, 0]))
    click_at(qtbot, panel.plot, 7.76, y)
    assert ueda.value("A") == pytest.approx(7.75)  # the computed value nearest the click
    assert panel.marker.value() == pytest.approx(7.75)
    assert "A = 7.75" in panel.status.text()
    click_at(qtbot, panel.plot, 7.0, y)
    assert ueda.value("A") == pytest.approx(7.0)


def test_the_diagram_is_faded_when_other_parameters_change_and_not_when_the_swept_one_does(qtbot, ueda):
    panel = shown(qtbot, OrbitDiagramPanel(engine_over(ueda), LIGHT))
    small_orbit_diagram(panel)
    panel.compute()
    wait_idle(qtbot, panel.row)
    ueda.set_value("A", 7.25)
    assert panel.points.opacity() == 1.0
    ueda.set_value("b", 0.06)
    assert panel.points.opacity() < 1.0 and "Press Compute" in panel.status.text()


def test_cancel_stops_the_orbit_diagram_and_a_newer_compute_wins(qtbot, ueda):
    panel = shown(qtbot, OrbitDiagramPanel(engine_over(ueda), LIGHT))
    small_orbit_diagram(panel, values=1000, periods=200, transient=2000)  # minutes of work
    panel.compute()
    qtbot.waitUntil(lambda: panel.row.progress.value() > 0, timeout=BUSY_TIMEOUT)
    panel.row.cancel.click()
    assert not panel.row.busy and not panel.row.progress.isVisible() and "Cancelled" in panel.status.text()
    small_orbit_diagram(panel, values=3, periods=4)
    panel.compute()  # waits behind the cancelled job, which must stop at its next slice
    wait_idle(qtbot, panel.row)
    assert len(panel.diagram.values) == 3 and len(panel.points.getData()[0]) == 12


@pytest.mark.parametrize(("low", "high", "words"), [
    ("abc", "8", "type a number"),
    ("8", "7", "'from' must be less than 'to'"),
    ("", "8", "type a number"),
    ("inf", "8", "finite number"),
    ("-1e308", "1e308", "Not computed: A must be between -1e6 and 1e6; got 1e+308"),
    ("7", "2e6", "Not computed: A must be between -1e6 and 1e6; got 2000000.0"),
    ("7", "7.000000000000001", "Not computed: The orbit diagram's range must be wider than the rounding"),
])
def test_a_bad_range_is_refused_in_words(qtbot, ueda, low, high, words):
    panel = shown(qtbot, OrbitDiagramPanel(engine_over(ueda), LIGHT))
    small_orbit_diagram(panel, low=low, high=high)
    assert not panel.compute()
    assert words in panel.status.text() and not panel.row.busy and panel.diagram is None


def test_a_range_of_omega_must_stay_positive_and_the_system_driven(qtbot, ueda):
    panel = shown(qtbot, OrbitDiagramPanel(engine_over(ueda), LIGHT))
    panel.parameter.setCurrentIndex(panel.parameter.findData("omega"))
    assert panel.low.text() == "0.75" and panel.high.text() == "1.25"  # ±25 % around ω = 1
    panel.low.setText("-1")
    assert not panel.compute() and "greater than 0" in panel.status.text()
    undriven = OrbitDiagramPanel(engine_over(SimulationState(find_preset("Damped"))), LIGHT)
    qtbot.addWidget(undriven)
    undriven.parameter.setCurrentIndex(undriven.parameter.findData("b"))
    assert not undriven.compute() and "driving force" in undriven.status.text()


def test_a_pendulum_diagram_is_folded_to_plus_minus_pi(qtbot):
    state = SimulationState(find_preset("Pendulum"))
    state.update(A=1.07, omega=2 / 3, b=0.5, forcing="A*cos(omega*t)")
    panel = shown(qtbot, OrbitDiagramPanel(engine_over(state), LIGHT))
    small_orbit_diagram(panel, low="1.0", high="1.5", values=4, periods=20, transient=20)
    panel.compute()
    wait_idle(qtbot, panel.row)
    assert panel.diagram.wrap == pytest.approx(2 * math.pi)
    _, ys = panel.points.getData()
    assert np.all(np.abs(ys) <= math.pi) and "folded" in panel.plot.getPlotItem().getAxis("left").labelText


def test_constants_of_the_laws_can_be_swept(qtbot):
    state = SimulationState(find_preset("Duffing, period 1"))
    state.set_laws(spring="k*x + eps*x**3")
    panel = shown(qtbot, OrbitDiagramPanel(engine_over(state), LIGHT))
    assert panel.parameter.findData("eps") >= 0


def test_a_click_on_a_diagram_of_a_constant_the_laws_dropped_is_refused_in_words(qtbot):
    """Swept over a law's constant, then the law changed (or undone) so the constant is gone: a click on the
    old diagram sets nothing and says why."""
    state = SimulationState(find_preset("Duffing, period 1"))
    state.set_laws(spring="k*x + eps*x**3")
    panel = shown(qtbot, OrbitDiagramPanel(engine_over(state), LIGHT))
    small_orbit_diagram(panel, low="0.1", high="0.3", values=3, periods=4, transient=4, parameter="eps")
    assert panel.compute()
    wait_idle(qtbot, panel.row)
    assert panel.diagram.parameter == "eps"
    assert state.set_laws(spring="k*x")
    before = state.session
    assert panel.select(0.2) is False
    assert state.session is before
    assert "eps, which the force laws no longer use" in panel.status.text()


# -- basins ----------------------------------------------------------------------------------------------------
@pytest.fixture
def double_well():
    state = SimulationState(find_preset("Damped"))
    state.set_laws(spring="-k*x + x**3")
    return state


def test_basins_of_the_double_well_are_drawn_with_their_equilibria(qtbot, double_well):
    seeds = []
    panel = shown(qtbot, BasinsPanel(engine_over(double_well), LIGHT, seed=lambda x, v: seeds.append((x, v)) or True))
    for key, text in (("x_from", "-2"), ("x_to", "2"), ("v_from", "-2"), ("v_to", "2")):
        panel.edits[key].setText(text)
    panel.grid.setValue(16)
    assert panel.compute()
    wait_idle(qtbot, panel.row)
    image = panel.image.image
    assert image.shape == (16, 16)
    np.testing.assert_array_equal(image, (panel.result.labels + 1).T)
    assert set(np.unique(image)) <= {0, 1, 2} and {1, 2} <= set(np.unique(image))
    xs, _ = panel.markers.getData()
    assert sorted(np.round(xs, 3)) == [-1.0, 1.0]  # the two equilibria x = ±√k
    assert panel.legend.text().count("equilibrium") == 2
    assert panel.plot.getPlotItem().getViewBox().viewRange()[0] == pytest.approx([-2 - 4 / 30, 2 + 4 / 30])
    rect = panel.image.boundingRect()
    assert panel.image.mapRectToParent(rect).left() == pytest.approx(-2 - 4 / 15 / 2)


def test_a_click_on_the_basins_seeds_the_window_phase_plane(qtbot, window):
    window.state.set_laws(spring="-k*x + x**3")
    window.docks["basins"].show()
    panel = window.panel("basins")
    qtbot.waitExposed(panel)
    panel.set_region(((-2.0, 2.0), (-1.0, 1.0)))
    panel.grid.setValue(12)
    panel.compute()
    wait_idle(qtbot, panel.row)
    assert len(window.seeds) == 0
    click_at(qtbot, panel.plot, 0.5, -0.25)
    assert len(window.seeds) == 1
    seed = window.seeds.seeds[0]
    assert seed.x0 == pytest.approx(0.5, abs=0.05) and seed.v0 == pytest.approx(-0.25, abs=0.05)
    assert seed.direction == "forward" and "added" in panel.status.text()


def test_basins_refuse_a_bad_region_and_cancel(qtbot, double_well):
    panel = shown(qtbot, BasinsPanel(engine_over(double_well), LIGHT))
    panel.edits["v_to"].setText("-3")
    assert not panel.compute() and "Range of v₀" in panel.status.text()
    panel.edits["v_to"].setText("2")
    panel.grid.setValue(1000)
    assert panel.compute()
    panel.row.cancel.click()
    assert not panel.row.busy and "Cancelled" in panel.status.text()
    qtbot.wait(200)
    assert panel.result is None


@pytest.mark.parametrize(("low", "high", "words"), [
    ("-1e308", "1e308", "within ±1e+12; got [-1e+308, 1e+308]"),
    ("1", "1.0000000000000002", "wider than the rounding of its ends; got [1.0, 1.0000000000000002]"),
])
def test_basins_refuse_a_region_past_the_floats_in_words(qtbot, double_well, low, high, words):
    """A range the grid cannot hold is refused in the panel's status, and nothing is left "Computing"."""
    panel = shown(qtbot, BasinsPanel(engine_over(double_well), LIGHT))
    panel.edits["x_from"].setText(low)
    panel.edits["x_to"].setText(high)
    assert not panel.compute()
    assert not panel.row.busy and panel.status.text().startswith("Not computed: The basins x₀ range must")
    assert words in panel.status.text()


@pytest.mark.parametrize("region", [((-1e12, 1e12), (-1.0, 1.0)), ((1e-300, 2e-300), (-1e-300, 1e-300)),
                                    ((1e11, 1e11 + 1.0), (-1e12, 1e12))])
def test_basins_over_the_widest_and_narrowest_regions_draw_quietly(qtbot, qtlog, double_well, region):
    panel = shown(qtbot, BasinsPanel(engine_over(double_well), LIGHT))
    panel.set_region(region)
    for key, value in zip(("x_from", "x_to", "v_from", "v_to"), (*region[0], *region[1]), strict=True):
        panel.edits[key].setText(repr(value))
    panel.grid.setValue(10)
    assert panel.compute()
    wait_idle(qtbot, panel.row)
    assert panel.result is not None and panel.result.labels.shape == (10, 10), panel.status.text()
    assert panel.status.text().startswith("10 × 10 starts")
    assert not [record.message for record in qtlog.records if not record.ignored]


def test_the_largest_grid_the_panel_takes_is_within_the_models_work_bound(qtbot, double_well):
    """The model refuses more than MAX_WORK_STEPS before it starts: that refusal would come at once."""
    from springlab.app.views.basins_panel import MAX_GRID

    panel = shown(qtbot, BasinsPanel(engine_over(double_well), LIGHT))
    panel.grid.setValue(10_000)
    assert panel.grid.value() == MAX_GRID
    failures: list[str] = []
    panel.product.failed.connect(failures.append)
    assert panel.compute() and double_well.session.panels.basins.grid == MAX_GRID
    qtbot.wait(1500)
    assert failures == [] and panel.row.busy
    panel.row.cancel.click()
    assert not panel.row.busy


def test_basin_colours_put_undecided_first_in_grey():
    table = colour_table(DARK, 3)
    assert table.shape == (4, 4)
    assert len({tuple(row) for row in table}) == 4
    red, green, blue, _ = table[0]
    assert red == green == blue  # grey
    assert tuple(table[1][:3]) == tuple(int(DARK.main_curve[i:i + 2], 16) for i in (1, 3, 5))


# -- spectrum and Lyapunov exponent ------------------------------------------------------------------------------
def test_the_spectrum_marks_omega_and_omega0_and_reads_the_driving_peak(qtbot):
    state = SimulationState(find_preset("Driven"))  # ω = 3, ω₀ = √(k/m) = 1
    state.update(t_end=200.0, dt=0.01, scheme="rk4")
    panel = shown(qtbot, SpectrumPanel(engine_over(state), LIGHT))
    qtbot.waitUntil(lambda: panel.result is not None, timeout=BUSY_TIMEOUT)  # the engine's, of the state's run
    assert panel.omega_line.isVisible() and panel.omega_line.value() == pytest.approx(3.0)
    assert panel.natural_line.isVisible() and panel.natural_line.value() == pytest.approx(1.0)
    assert "driving" in panel.omega_line.label.format and "natural" in panel.natural_line.label.format
    xs, ys = panel.curve.getData()
    assert xs[0] == 0.0 and xs[-1] <= 7.5 + panel.result.resolution
    assert float(xs[np.argmax(ys)]) == pytest.approx(3.0, abs=panel.result.resolution)
    steady = 0.5 / math.hypot(1 - 9, 0.3 * 3)
    assert panel.peak_dot.getData()[1][0] == pytest.approx(steady, rel=1e-3)
    assert "the driving frequency" in panel.status.text() and "ω = 3 rad/s" in panel.status.text()


def test_an_undriven_spectrum_has_no_omega_line(qtbot):
    state = SimulationState(find_preset("Phase plane, undamped"))
    panel = shown(qtbot, SpectrumPanel(engine_over(state), LIGHT))
    qtbot.waitUntil(lambda: panel.result is not None, timeout=BUSY_TIMEOUT)
    assert not panel.omega_line.isVisible() and panel.natural_line.value() == pytest.approx(1.0)
    assert "near the natural frequency" in panel.status.text()


@pytest.mark.parametrize(("preset", "words"), [("Driven", "settles"), ("Ueda, chaotic", "chaotic")])
def test_the_lyapunov_exponent_is_told_with_its_unit_and_verdict(qtbot, preset, words):
    state = SimulationState(find_preset(preset))
    panel = shown(qtbot, SpectrumPanel(engine_over(state), LIGHT))
    assert panel.compute_lyapunov()
    wait_idle(qtbot, panel.row)
    text = panel.lyapunov_label.text()
    assert "1/s" in text and words in text
    if preset == "Driven":
        assert panel.lyapunov.exponent == pytest.approx(-0.15, abs=1e-3)  # −b/2m
    state.set_value("b", 0.31)
    assert panel.lyapunov_label.text().startswith("For the previous parameters")


def test_the_lyapunov_computation_can_be_cancelled(qtbot, ueda):
    panel = shown(qtbot, SpectrumPanel(engine_over(ueda), LIGHT))
    panel.periods.setValue(100_000)
    panel.compute_lyapunov()
    panel.row.cancel.click()
    assert not panel.row.busy and "cancelled" in panel.lyapunov_label.text()
    qtbot.wait(200)
    assert panel.lyapunov is None


def test_verdict_words():
    assert verdict(0.1, 0.001, 1000.0).startswith("chaotic")
    assert verdict(-0.1, 0.0, 1000.0).startswith("the motion settles")
    assert verdict(1e-5, 0.0, 1000.0).startswith("λ ≈ 0")
    assert "diverged" in verdict(math.nan, math.nan, 1000.0)


# -- settings in the state ---------------------------------------------------------------------------------------
def test_the_panels_settings_are_the_states_and_a_session_keeps_them(qtbot, ueda):
    engine = engine_over(ueda)
    orbit = shown(qtbot, OrbitDiagramPanel(engine, LIGHT))
    small_orbit_diagram(orbit, low="7.1", high="7.9", values=4, periods=3, transient=2)
    orbit.compute()
    settings = ueda.session.panels.orbit
    assert (settings.values, settings.periods, settings.transient, settings.value_range) == (4, 3, 2, (7.1, 7.9))
    spectrum = shown(qtbot, SpectrumPanel(engine, LIGHT))
    spectrum.skip.setValue(20)
    assert ueda.session.panels.spectrum.skip_percent == 20
    ueda.set_panel("spectrum", lyapunov_periods=700)  # a session opened: the widgets show the state
    assert spectrum.periods.value() == 700
    assert not ueda.set_panel("spectrum", lyapunov_periods=5) and spectrum.periods.value() == 700  # refused
    wait_idle(qtbot, orbit.row)


def test_a_hidden_side_panel_computes_nothing_and_lets_go_of_its_product(qtbot):
    state = SimulationState(find_preset("Driven"))
    engine = engine_over(state)
    panel = shown(qtbot, SpectrumPanel(engine, LIGHT))
    qtbot.waitUntil(lambda: panel.result is not None, timeout=BUSY_TIMEOUT)
    panel.hide()
    assert panel.result is None and engine.result("spectrum") is None and not engine.is_wanted("spectrum")
    computed = engine.computed["spectrum"]
    state.set_value("k", 4.0)
    qtbot.wait(50)
    assert engine.computed["spectrum"] == computed
    panel.show()
    qtbot.waitUntil(lambda: panel.result is not None, timeout=BUSY_TIMEOUT)
    assert panel.natural_line.value() == pytest.approx(2.0)


@pytest.mark.parametrize(("name", "held"), [("basins", "result"), ("orbit_diagram", "diagram"),
                                           ("spectrum", "lyapunov")])
def test_a_closed_dock_lets_go_of_what_it_computed_on_request(qtbot, window, name, held):
    window.apply_preset(find_preset("Ueda, chaotic"))
    window.workspace_actions["chaos"].trigger()
    dock = window.docks[name]
    dock.show()
    dock.raise_()
    panel = window.panel(name)
    qtbot.waitExposed(panel)
    if name == "basins":
        panel.grid.setValue(10)
        assert panel.compute()
    elif name == "orbit_diagram":
        small_orbit_diagram(panel)
        assert panel.compute()
    else:
        window.state.set_panel("spectrum", lyapunov_periods=100)
        assert panel.compute_lyapunov()
    qtbot.waitUntil(lambda: getattr(panel, held) is not None, timeout=BUSY_TIMEOUT)
    product = "lyapunov" if name == "spectrum" else name
    assert window.engine.result(product) is not None
    dock.close()
    assert getattr(panel, held) is None and window.engine.result(product) is None


# -- in the window -----------------------------------------------------------------------------------------------
def test_the_docks_open_from_view_follow_the_theme_and_stop_on_close(qtbot, window):
    actions = {a.objectName(): a for a in window.findChildren(type(window.quit_action))}
    for name, prefix in (("orbit_diagram", "orbit"), ("basins", "basins"), ("spectrum", "spectrum")):
        actions[f"action_{name}"].trigger()
        dock = window.docks[name]
        assert dock.widget().isVisible(), name
        panel = window.panel(name)
        assert panel.plot.objectName() == f"{prefix}_plot" and panel.status.objectName() == f"{prefix}_status"
    window.set_theme("dark")
    assert window.panel("orbit_diagram").plot.backgroundBrush().color().name().upper() == DARK.background
    qtbot.waitUntil(lambda: window.panel("spectrum").result is not None, timeout=BUSY_TIMEOUT)  # the window's run
    window.panel("basins").grid.setValue(1000)
    window.panel("basins").compute()
    window.close()
    assert not window.panel("basins").row.busy and window.engine._closed


def test_the_chaos_workspace_keeps_the_poincare_section_in_front(qtbot, window, monkeypatch):
    area = QRect(0, 0, 1024, 768)  # the smallest screen the workspaces are made for (offscreen's is 800 × 600)
    for module in (window_layout, workspaces):
        monkeypatch.setattr(module, "available_geometry", lambda _window: QRect(area))
    window.setGeometry(4, 30, 1016, 734)
    window.workspace_actions["chaos"].trigger()
    qtbot.wait(20)
    tabs = {dock.objectName() for dock in window.tabifiedDockWidgets(window.docks["poincare"])}
    assert {"orbit_diagram_dock", "basins_dock", "spectrum_dock"} <= tabs
    bar = next(bar for bar in window.findChildren(QTabBar) if bar.isVisible() and bar.count() == 4)
    assert bar.tabText(bar.currentIndex()) == "Poincaré section"
    assert main_view_is_largest(window, by_key("chaos"))
    assert not window.rect().intersects(window.docks["orbit_diagram"].geometry())  # behind its tab
