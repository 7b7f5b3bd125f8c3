"""The classroom demo in the window: playback, the shared cursor, animation, energy and schemes."""

from __future__ import annotations

import numpy as np
import pytest
from gui import engine_over, shown_window
from PySide6.QtCore import Qt
from PySide6.QtWidgets import QApplication, QDoubleSpinBox, QLineEdit, QPushButton

from springlab.app.drawing.theme import DARK
from springlab.app.state.simulation import SimulationState
from springlab.app.views.animation_view import BLOCK_SIDE_LIMITS, COILS, WALL_X
from springlab.app.views.comparison_panel import ERROR_FLOOR
from springlab.app.views.energy_panel import TERMS
from springlab.model import energy_budget, exact_solution, simulate
from springlab.pg_setup import configure_pyqtgraph

configure_pyqtgraph()


@pytest.fixture
def window(qtbot):
    """The shared shown window, once the demo's panels have also drawn their first case."""
    win = shown_window(qtbot)
    settle(qtbot, win)
    yield win
    win.demo.clock.pause()


def settle(qtbot, win) -> None:
    demo = win.demo  # long cases are computed in the panels' workers: wait for those too
    qtbot.waitUntil(lambda: not (win.engine.busy or demo.comparison.pending or demo.energy.pending),
                    timeout=10000)


def index_at(win, t: float) -> int:
    return min(round(t / win.state.run.dt), len(win.solution.t) - 1)


def show_dock(qtbot, win, dock) -> None:
    dock.raise_()
    qtbot.waitUntil(lambda: dock.visibleRegion().isEmpty() is False, timeout=3000)
    settle(qtbot, win)


# -- layout ---------------------------------------------------------------------------------
def test_docks_tabbed_at_the_bottom_with_animation_in_front(window):
    demo = window.demo
    docks = (demo.animation_dock, demo.energy_dock, demo.comparison_dock)
    assert [d.windowTitle() for d in docks] == ["Animation", "Energy", "Schemes"]
    for dock in docks:
        assert window.dockWidgetArea(dock) == Qt.DockWidgetArea.BottomDockWidgetArea
    assert set(window.tabifiedDockWidgets(demo.animation_dock)) == {demo.energy_dock, demo.comparison_dock}
    assert demo.showing == {"animation": True, "energy": False, "comparison": False}
    assert demo.animation.objectName() == "animation_view"
    titles = [a.text() for a in window.menuBar().actions()]
    assert "&Demo" in titles
    play = demo.play_action
    assert play.shortcut().toString() == "Space"
    assert play.shortcutContext() == Qt.ShortcutContext.WindowShortcut
    view_actions = {a.objectName() for a in window.menus["view"].actions()}
    assert {"action_show_animation_dock", "action_show_energy_dock", "action_show_comparison_dock"} <= view_actions


# -- playback and the shared cursor ---------------------------------------------------------
def test_playing_advances_and_pause_stops(qtbot, window):
    clock = window.demo.clock
    assert clock.t == 0.0 and not clock.playing
    clock.play()
    qtbot.waitUntil(lambda: clock.t > 0.1, timeout=3000)
    assert window.demo.cursors.line.value() > 0.0
    clock.pause()
    stopped = clock.t
    qtbot.wait(150)
    assert clock.t == stopped and not clock.playing
    assert window.demo.cursors.line.value() == pytest.approx(stopped)
    assert window.demo.controls.play_button.text() == "Play"


def test_the_cursor_picks_sample_round_t_over_dt(qtbot, window):
    demo = window.demo
    sol = window.solution
    for t in (0.0, 3.3, 10.01, 17.777, sol.t[-1]):
        demo.clock.seek(t)
        i = index_at(window, t)
        assert demo.cursors.line.value() == pytest.approx(t)
        (_, x, v), *_ = demo.cursors.points
        assert (x, v) == (sol.x[i], sol.v[i])
        dot = demo.cursors.dots[0].pos()
        assert (dot.x(), dot.y()) == (sol.x[i], sol.v[i])
        # the animated block stands at the same x
        assert demo.animation.displayed_x == pytest.approx(sol.x[i], abs=1e-12)
    demo.clock.seek(5.0)
    assert demo.controls.slider.value() == round(1000 * 5.0 / demo.clock.end)
    assert demo.controls.time_label.text().startswith("t = 5.00 s")


def test_the_time_slider_seeks(qtbot, window):
    demo = window.demo
    demo.controls.slider.setValue(250)
    assert demo.clock.t == pytest.approx(0.25 * demo.clock.end)
    i = index_at(window, demo.clock.t)
    assert demo.animation.displayed_x == pytest.approx(window.solution.x[i], abs=1e-12)


def test_seeded_trajectories_get_their_dot(qtbot, window):
    window.seeds.add(0.5, 0.5)
    window.seeds.add(-1.0, 0.2, "both")
    settle(qtbot, window)
    demo = window.demo
    t = 6.0
    demo.clock.seek(t)
    offset = round(t / window.state.run.dt)
    expected = {None: (window.solution.x[offset], window.solution.v[offset])}
    for seed_id, run in window.seed_runs.items():
        expected[seed_id] = (run.x[run.start + offset], run.v[run.start + offset])
    assert {sid: (x, v) for sid, x, v in demo.cursors.points} == expected
    shown = [dot for dot in demo.cursors.dots if dot.isVisible()]
    assert [(dot.pos().x(), dot.pos().y()) for dot in shown] == [p[1:] for p in demo.cursors.points]
    assert len(shown) == 3
    window.seeds.clear()
    settle(qtbot, window)
    assert sum(dot.isVisible() for dot in demo.cursors.dots) == 1  # dots of removed seeds go


def test_speed_two_advances_twice_as_fast_by_the_clock(qtbot, window):
    clock = window.demo.clock
    window.demo.controls.speed.setValue(2.0)
    assert clock.speed == 2.0
    clock.play()
    qtbot.wait(300)
    clock.pause()
    assert clock.elapsed_real > 0.2
    assert clock.advanced == pytest.approx(2.0 * clock.elapsed_real, rel=1e-9)
    assert clock.t == pytest.approx(clock.advanced, rel=1e-9)


def test_faster_and_slower_step_the_speed(window):
    demo = window.demo
    demo.step_speed(+1)
    assert demo.clock.speed == 1.5 and demo.controls.speed.value() == 1.5
    for _ in range(10):
        demo.step_speed(+1)
    assert demo.clock.speed == 4.0
    for _ in range(20):
        demo.step_speed(-1)
    assert demo.clock.speed == pytest.approx(0.1)


def test_changing_a_parameter_while_playing_keeps_the_time(qtbot, window):
    demo = window.demo
    demo.clock.play()
    qtbot.waitUntil(lambda: demo.clock.t > 0.2, timeout=3000)
    before = demo.clock.t
    window.state.set_value("b", 0.05)
    settle(qtbot, window)
    assert demo.clock.playing and demo.clock.t >= before
    demo.clock.pause()
    t = demo.clock.t
    i = index_at(window, t)
    new = simulate(window.state.oscillator, 1.0, 0.0, window.state.run.t_end, window.state.run.dt, "euler-cromer")
    np.testing.assert_array_equal(window.solution.x, new.x)  # the new trajectory ...
    assert demo.cursors.points[0][1:] == (new.x[i], new.v[i])  # ... is what the cursor reads
    assert demo.animation.displayed_x == pytest.approx(new.x[i], abs=1e-12)


def test_it_stops_at_the_end_or_loops(qtbot, window):
    clock = window.demo.clock
    clock.set_speed(4.0)
    clock.seek(clock.end - 0.2)
    clock.play()
    qtbot.waitUntil(lambda: not clock.playing, timeout=3000)
    assert clock.t == clock.end
    window.demo.controls.loop.setChecked(True)
    assert clock.loop and window.demo.loop_action.isChecked()
    clock.seek(clock.end - 0.2)
    clock.play()
    qtbot.waitUntil(lambda: clock.t < clock.end - 0.2, timeout=3000)  # wrapped around
    assert clock.playing


def test_space_plays_and_never_clicks_a_focused_button(qtbot, window):
    window.activateWindow()
    qtbot.waitUntil(lambda: QApplication.activeWindow() is window, timeout=3000)
    add = window.findChild(QPushButton, "seed_add")
    add.setFocus()
    qtbot.waitUntil(add.hasFocus, timeout=3000)
    clicks = []
    add.clicked.connect(lambda: clicks.append(1))
    qtbot.keyClick(add, Qt.Key.Key_Space)
    assert window.demo.clock.playing and clicks == [] and len(window.seeds) == 0
    spin = window.findChild(QDoubleSpinBox, "param_m")
    spin.setFocus()
    qtbot.waitUntil(spin.hasFocus, timeout=3000)
    qtbot.keyClick(spin, Qt.Key.Key_Space)
    assert not window.demo.clock.playing and window.state.oscillator.m == 1.0
    assert window.demo.controls.play_button.focusPolicy() == Qt.FocusPolicy.NoFocus


def test_space_types_in_a_text_field_and_brackets_reach_the_speed_from_a_spin_box(qtbot, window):
    window.activateWindow()
    qtbot.waitUntil(lambda: QApplication.activeWindow() is window, timeout=3000)
    clock = window.demo.clock
    field = window.findChild(QLineEdit, "law_spring")
    field.setFocus()
    qtbot.waitUntil(field.hasFocus, timeout=3000)
    field.setCursorPosition(len(field.text()))
    before = field.text()
    qtbot.keyClick(field, Qt.Key.Key_Space)
    assert field.text() == before + " " and not clock.playing
    spin = window.findChild(QDoubleSpinBox, "param_k")
    spin.setFocus()
    qtbot.waitUntil(spin.hasFocus, timeout=3000)
    speed, k = clock.speed, window.state.oscillator.k
    qtbot.keyClicks(spin, "]")
    assert clock.speed > speed and window.state.oscillator.k == k
    qtbot.keyClick(spin, Qt.Key.Key_Space)
    assert clock.playing
    clock.pause()
    qtbot.keyClick(spin, Qt.Key.Key_Up)  # keys that edit a number still edit it
    assert window.state.oscillator.k > k and not clock.playing


def test_the_time_cursor_can_be_hidden(window):
    demo = window.demo
    demo.cursor_action.setChecked(False)
    assert not demo.cursors.line.isVisible() and not demo.cursors.dots[0].isVisible()
    demo.cursor_action.setChecked(True)
    assert demo.cursors.line.isVisible()
    assert demo.cursors.line is not window.time_plot.cursor  # its own items, not the field-time ones
    assert window.phase_plot.time_dots not in demo.cursors.items


# -- animation --------------------------------------------------------------------------------
def test_the_drawing_follows_the_parameters(qtbot, window):
    view = window.demo.animation
    small = view.side
    window.state.update(m=8.0, b=0.0, A=0.0)
    settle(qtbot, window)
    assert view.side > small and BLOCK_SIDE_LIMITS[0] <= view.side <= BLOCK_SIDE_LIMITS[1]
    assert view.body.rect().width() == pytest.approx(view.side)
    assert not view.cylinder.isVisible()  # no damping, no dashpot
    assert not view.arrow.isVisible()  # no driving, no arrow
    window.state.update(b=1.5, A=0.8, omega=2.0)
    settle(qtbot, window)
    assert view.cylinder.isVisible() and view.arrow.isVisible()
    thin = view.fluid.rect().height()
    window.state.update(b=3.0)
    settle(qtbot, window)
    assert view.fluid.rect().height() > thin  # a stronger damper is drawn bigger
    osc = window.state.oscillator
    for t in (0.4, 2.0):  # the arrow points along F(t)
        window.demo.clock.seek(t)
        t_i = window.solution.t[index_at(window, t)]
        force = osc.A * np.sin(osc.omega * t_i)
        rect = view.arrow.path().boundingRect()
        centre = view.block.pos().x()
        assert view.force == pytest.approx(force)
        if force > 0:
            assert rect.right() > centre + 1 and rect.left() >= centre - 1
        else:
            assert rect.left() < centre - 1 and rect.right() <= centre + 1


def test_the_spring_keeps_its_coils_and_spans_wall_to_block(qtbot, window):
    view = window.demo.animation
    counts, widths = set(), []
    for t in (0.0, 1.5, 3.0, 4.5):
        window.demo.clock.seek(t)
        path = view.spring.path()
        counts.add(path.elementCount())
        rect = path.boundingRect()
        assert rect.left() == pytest.approx(WALL_X)
        assert rect.right() == pytest.approx(view.block.pos().x() - view.side / 2)
        widths.append(rect.width())
    assert counts == {2 * COILS + 4}
    assert len(set(np.round(widths, 6))) == 4  # it stretches and compresses


def test_a_change_of_b_at_the_same_time_redraws_no_spring_and_moves_no_dot_but_x0_does(qtbot, window, monkeypatch):
    demo = window.demo
    view = demo.animation
    demo.clock.seek(0.0)
    settle(qtbot, window)
    drawn, moved = [], []
    monkeypatch.setattr(view.spring, "setPath", lambda path: drawn.append(path.boundingRect()))
    dot = demo.cursors.dots[0]
    monkeypatch.setattr(dot, "setPos", lambda x, v: moved.append((x, v)))
    window.state.set_value("b", 0.7)
    settle(qtbot, window)
    assert drawn == [] and moved == []  # the block and the dot stay at x₀: nothing to redraw
    window.state.set_value("x0", 0.5)
    settle(qtbot, window)
    assert drawn and drawn[-1].right() == pytest.approx(view.block.pos().x() - view.side / 2)
    assert moved and moved[-1] == (pytest.approx(0.5), pytest.approx(0.0))
    assert view.displayed_x == pytest.approx(0.5)
    window.state.update(m=6.0)  # a bigger block at the same place: the spring ends at its new face
    settle(qtbot, window)
    assert drawn[-1].right() == pytest.approx(view.block.pos().x() - view.side / 2)


def test_themes_reach_the_demo(qtbot, window):
    window.set_theme("dark")
    assert window.demo.animation.backgroundBrush().color().name().upper() == DARK.background.upper()
    assert window.demo.energy.theme is DARK and window.demo.comparison.theme is DARK
    window.set_theme("light")
    assert window.demo.animation.theme.name == "light"


# -- energy -------------------------------------------------------------------------------------
def test_energy_panel_draws_the_model_budget_and_follows_the_cursor(qtbot, window):
    demo = window.demo
    show_dock(qtbot, window, demo.energy_dock)
    budget = demo.energy.budget
    expected = energy_budget(window.state.oscillator, window.solution)
    for key in ("kinetic", "potential", "total", "dissipated", "driving_work"):
        np.testing.assert_array_equal(demo.energy.curves[key].samples[1], getattr(expected, key))
    assert budget is not None
    assert demo.energy.plot.getPlotItem().axis_titles.full("left") == "Energy E [J]"  # or "E [J]" on a short axis
    assert demo.energy.legend.names() == [name for _key, name, _bar in TERMS]
    demo.clock.seek(4.2)
    i = index_at(window, 4.2)
    heights = demo.energy.bars.opts["height"]
    np.testing.assert_allclose(heights, [expected.kinetic[i], expected.potential[i], expected.total[i],
                                         expected.dissipated[i], expected.driving_work[i]])
    assert demo.energy.cursor.value() == pytest.approx(window.solution.t[i])


def test_hidden_docks_do_no_work_until_shown_and_hold_no_old_runs(qtbot, window):
    demo = window.demo
    assert demo.energy.budget is None and demo.comparison.solutions == {}  # never shown yet
    show_dock(qtbot, window, demo.energy_dock)
    assert demo.energy.budget is not None
    assert all(len(curve.samples[0]) == len(window.solution.t) for curve in demo.energy.curves.values())
    show_dock(qtbot, window, demo.animation_dock)
    assert demo.energy.budget is None and demo.energy.terms == {}  # behind a tab: the old run is let go
    assert all(len(curve.samples[0]) == 0 and len(curve.xData) == 0 for curve in demo.energy.curves.values())
    window.state.set_value("k", 2.0)
    settle(qtbot, window)
    assert demo.energy.budget is None  # hidden: not recomputed
    assert demo.comparison.solutions == {}
    show_dock(qtbot, window, demo.energy_dock)
    np.testing.assert_array_equal(demo.energy.budget.potential, 0.5 * 2.0 * window.solution.x ** 2)
    demo.clock.seek(4.2)
    assert demo.energy.bars.opts["height"][1] == pytest.approx(demo.energy.budget.potential[index_at(window, 4.2)])


def test_the_schemes_tab_lets_go_of_its_runs_when_hidden_and_recomputes_when_shown(qtbot, window):
    demo = window.demo
    panel = demo.comparison
    show_dock(qtbot, window, demo.comparison_dock)
    settle(qtbot, window)
    drawn = {name: len(curve.samples[0]) for name, curve in panel.curves.items() if curve.isVisible()}
    assert panel.solutions and all(drawn.values())
    show_dock(qtbot, window, demo.animation_dock)
    assert panel.solutions == {} and panel.errors == {} and panel.exact is None
    assert all(len(curve.samples[0]) == 0 for curve in (panel.exact_curve, *panel.curves.values()))
    assert all(len(curve.xData if curve.xData is not None else []) == 0 for curve in panel.error_curves.values())
    show_dock(qtbot, window, demo.comparison_dock)
    settle(qtbot, window)
    assert {name: len(panel.curves[name].samples[0]) for name in drawn} == drawn
    run = window.state.run
    expected = simulate(window.state.oscillator, run.x0, run.v0, run.t_end, panel.dt, "euler")
    np.testing.assert_array_equal(panel.solutions["euler"].x, expected.x)


# -- schemes ------------------------------------------------------------------------------------
def test_comparison_equals_simulate_and_the_error_equals_x_minus_exact(qtbot, window):
    demo = window.demo
    panel = demo.comparison
    show_dock(qtbot, window, demo.comparison_dock)
    panel.checks["rk4"].setChecked(True)
    panel.set_dt(0.05)
    settle(qtbot, window)
    osc, run = window.state.oscillator, window.state.run
    assert set(panel.solutions) == {"euler", "euler-cromer", "rk4"}
    assert panel.error_plot.getPlotItem().ctrl.logYCheck.isChecked()
    for name, solution in panel.solutions.items():
        expected = simulate(osc, run.x0, run.v0, run.t_end, 0.05, name)
        np.testing.assert_array_equal(solution.x, expected.x)
        np.testing.assert_array_equal(panel.curves[name].samples[1], expected.x)
        exact, _ = exact_solution(osc, run.x0, run.v0, expected.t)
        error = np.maximum(np.abs(expected.x - exact), ERROR_FLOOR)
        np.testing.assert_array_equal(panel.errors[name], error)
        np.testing.assert_array_equal(panel.error_curves[name].yData, error)
        assert panel.error_curves[name].isVisible()
    assert not panel.curves["rk2"].isVisible()
    np.testing.assert_array_equal(panel.exact_curve.samples[1],
                                  exact_solution(osc, run.x0, run.v0, panel.exact_curve.samples[0])[0])
    # Euler-Cromer beats Euler without damping at the same dt, and rk4 beats both
    assert panel.errors["rk4"].max() < panel.errors["euler-cromer"].max() < panel.errors["euler"].max()


def test_comparison_dt_is_live_and_follows_the_window(qtbot, window):
    demo = window.demo
    panel = demo.comparison
    show_dock(qtbot, window, demo.comparison_dock)
    panel.dt_slider.setValue(0)
    settle(qtbot, window)
    assert panel.dt == pytest.approx(0.001)
    assert len(panel.solutions["euler"].t) == round(window.state.run.t_end / 0.001) + 1
    window.state.set_value("b", 0.0)
    settle(qtbot, window)
    expected = simulate(window.state.oscillator, 1.0, 0.0, window.state.run.t_end, panel.dt, "euler")
    np.testing.assert_array_equal(panel.solutions["euler"].x, expected.x)
    assert window.state.run.dt != panel.dt  # its own dt: the window's run is untouched


def test_comparison_explains_when_there_is_no_exact_solution(qtbot, window):
    panel = window.demo.comparison
    panel.set_active(True)
    window.state.update(k=1.0, b=0.1, spring="k*x + 0.5*x**3")
    settle(qtbot, window)
    assert "No exact solution" in panel.note.text() and panel.reference_kind.startswith("rk4")
    assert all(np.all(error >= ERROR_FLOOR) for error in panel.errors.values())


def test_presentation_zoom_reaches_the_demo(window):
    axis = window.demo.energy.plot.getPlotItem().getAxis("left")
    before = axis.label.font().pointSizeF()
    window.apply_zoom(1.5)
    assert axis.label.font().pointSizeF() > before
    assert window.demo.animation.time_label.font().pointSizeF() == pytest.approx(window.font().pointSizeF())


def test_frames_move_items_and_never_simulate(qtbot, window, monkeypatch):
    import springlab.app.compute.comparison_runs as comparison_module
    import springlab.app.compute.runs as frame_module

    calls = []
    for module in (frame_module, comparison_module):
        original = module.simulate
        monkeypatch.setattr(module, "simulate", lambda *a, _f=original, **k: calls.append(1) or _f(*a, **k))
    show_dock(qtbot, window, window.demo.animation_dock)
    frames = window.engine.computed["frame"]
    clock = window.demo.clock
    clock.play()
    qtbot.waitUntil(lambda: clock.ticks >= 10, timeout=5000)
    clock.pause()
    assert calls == [] and window.engine.computed["frame"] == frames


def test_the_docks_do_not_widen_the_window(qtbot, window):
    qtbot.waitUntil(lambda: window.width() <= 1400, timeout=3000)  # the width MainWindow asks for
    for dock in (window.demo.animation_dock, window.demo.energy_dock, window.demo.comparison_dock):
        assert dock.minimumSizeHint().width() < 700


def test_plots_are_cached_only_while_playing(qtbot, window):
    from PySide6.QtGui import QPixmapCache
    from PySide6.QtWidgets import QGraphicsItem

    for k in range(15):
        window.seeds.add(-1.5 + 0.2 * k, 0.5)
    settle(qtbot, window)
    default = QPixmapCache.cacheLimit()
    limit = 1024  # [KiB]: less than the plots need, as the default 10 MiB is on a large screen
    QPixmapCache.setCacheLimit(limit)
    try:
        curve = window.phase_plot.trajectory
        window.demo.clock.play()
        assert curve.cacheMode() == QGraphicsItem.CacheMode.DeviceCoordinateCache
        assert window.demo.cursors.dots[0].cacheMode() == QGraphicsItem.CacheMode.NoCache
        assert window.phase_plot.seed_layer.under.cacheMode() == QGraphicsItem.CacheMode.DeviceCoordinateCache
        assert QPixmapCache.cacheLimit() > limit
        window.demo.clock.pause()
        assert curve.cacheMode() == QGraphicsItem.CacheMode.NoCache and QPixmapCache.cacheLimit() == limit
    finally:
        QPixmapCache.setCacheLimit(default)


def test_the_playback_label_shows_the_duration_before_playing(qtbot, window):
    label = window.demo.controls.time_label.text()
    assert label == f"t = 0.00 s of {window.state.run.t_end:.2f} s"
    window.state.set_value("t_end", 20.0)
    qtbot.waitUntil(lambda: window.demo.controls.time_label.text().endswith("of 20.00 s"), timeout=3000)


def test_a_zoom_far_in_while_playing_stops_caching_what_no_longer_fits_a_pixmap(qtbot, window):
    """Zoomed far in while playing, a curve too large for a pixmap is not cached: Qt would paint a null pixmap."""
    from PySide6.QtWidgets import QGraphicsItem

    settle(qtbot, window)
    curve = window.phase_plot.trajectory
    window.demo.clock.play()
    assert curve.cacheMode() == QGraphicsItem.CacheMode.DeviceCoordinateCache
    view = window.phase_plot.getPlotItem().getViewBox()
    (x0, x1), (y0, y1) = view.viewRange()
    cx, cy, wx, wy = (x0 + x1) / 2, (y0 + y1) / 2, (x1 - x0) * 1e-6, (y1 - y0) * 1e-6
    view.setRange(xRange=(cx - wx, cx + wx), yRange=(cy - wy, cy + wy), padding=0)  # before any paint
    assert curve.cacheMode() == QGraphicsItem.CacheMode.NoCache
    window.repaint()
    window.demo.clock.pause()


def test_the_error_plot_survives_a_zoom_out_past_any_run(qtbot, window):
    """The error plot draws a view ~1e16 s wide without an exception from pyqtgraph's downsampling."""
    window.demo.comparison_dock.show()
    comparison = window.demo.comparison
    settle(qtbot, window)
    view = comparison.error_plot.getPlotItem().getViewBox()
    view.setXRange(-1e16, 1e16, padding=0)  # as wide as the soak made it
    settle(qtbot, window)
    (x0, x1), _ = view.viewRange()
    assert -1e6 <= x0 < x1 <= 1e6
    comparison.error_plot.repaint()


@pytest.mark.parametrize("size, beside", [((420, 400), False), ((900, 320), True)])
def test_the_energy_panel_fits_its_legend_and_bars_in_a_narrow_or_a_wide_dock(qtbot, size, beside):
    from PySide6.QtWidgets import QWidget

    from springlab.app.drawing.theme import LIGHT
    from springlab.app.views.energy_panel import EnergyPanel

    holder = QWidget()
    state = SimulationState()
    state.update(k=4.0, b=0.2, A=0.0, x0=1.0, v0=0.0, t_end=20.0, dt=0.01, scheme="rk4")
    panel = EnergyPanel(LIGHT, engine_over(state), holder)
    panel.resize(*size)
    holder.resize(*size)
    qtbot.addWidget(holder)
    holder.show()
    qtbot.waitExposed(holder)
    panel.set_active(True)
    qtbot.waitUntil(lambda: not panel.pending, timeout=10_000)
    QApplication.processEvents()
    plot, bars = panel.plot.geometry(), panel.bars_plot.geometry()
    assert (bars.left() >= plot.right()) == beside and (bars.top() >= plot.bottom()) == (not beside)
    view = panel.plot.getPlotItem().getViewBox().sceneBoundingRect()
    whole = panel.plot.getPlotItem().sceneBoundingRect()
    legend = panel.legend.sceneBoundingRect()
    assert legend.height() > 0 and whole.left() - 1 <= legend.left() and legend.right() <= whole.right() + 1
    assert legend.bottom() <= view.top() + 1, (legend, view)  # above the curves: it covers none of them
    assert bars.right() <= panel.width() and bars.bottom() <= panel.height()
    box = panel.plot.getPlotItem().getViewBox()
    highest = max(float(np.max(curve.yData)) for curve in panel.curves.values() if curve.yData is not None)
    assert highest < box.viewRange()[1][1]  # every curve inside the view


def test_the_energy_panel_shows_a_run_that_blew_up_to_the_largest_float(qtbot):
    """Euler on a stiff cubic spring reaches 1.4e308 J: the room for the legend above it keeps the axis'
    top finite (pyqtgraph refuses an infinite range with an exception)."""
    from PySide6.QtWidgets import QWidget

    from springlab.app.drawing.theme import LIGHT
    from springlab.app.views.energy_panel import EnergyPanel

    holder = QWidget()
    state = SimulationState()
    state.update(m=0.01, k=140.0, b=3.0, A=0.0, omega=0.297, spring="k*x**3",
                 x0=2.5, v0=1.23, t_end=3.141, dt=0.007539822368615503, scheme="euler")
    panel = EnergyPanel(LIGHT, engine_over(state), holder)
    panel.resize(500, 400)
    holder.resize(500, 400)
    qtbot.addWidget(holder)
    holder.show()
    qtbot.waitExposed(holder)
    osc, run = state.oscillator, state.run
    solution = simulate(osc, run.x0, run.v0, run.t_end, run.dt, run.scheme)
    assert not solution.ok  # it diverged, and what it computed up to then is shown
    with qtbot.capture_exceptions() as exceptions:
        panel.set_active(True)
        qtbot.waitUntil(lambda: not panel.pending, timeout=10_000)
        QApplication.processEvents()
    assert exceptions == []
    low, high = panel.plot.getPlotItem().getViewBox().viewRange()[1]
    assert np.isfinite(low) and np.isfinite(high) and np.isfinite(high - low) and high > 1e300  # capped at 1e307


def test_the_energy_ranges_stay_finite_next_to_the_largest_float():
    """The bars' padding of 5 % above 1.75e308 J would overflow: the range is then the terms' own."""
    from springlab.app.views.energy_panel import _padded

    assert _padded(0.0, 10.0, 0.05, 0.05) == (-0.5, 10.5)
    assert _padded(-1e307, 1.75e308, 0.05, 0.05) == (-1e307, 1.75e308)
    assert _padded(-1.7e308, 1.7e308, 0.05, 0.0) == (-1.7e308, 1.7e308)  # even the span is past the float range


def test_the_force_arrow_scale_follows_what_the_driving_reads(qtbot, window):
    """The arrow's scale is the run's largest |F|: kept when m, k or b change under A·sin(ω·t), but
    recomputed when A changes, and when b changes under a driving law that reads b."""
    animation = window.demo.animation

    def scale_after(**values) -> float:
        window.state.update(**values)
        settle(qtbot, window)
        return animation.force_scale

    scale = scale_after(A=2.0, omega=1.3)
    assert scale > 0
    assert scale_after(b=0.7, k=2.0) == scale
    assert scale_after(A=4.0) == pytest.approx(scale / 2, rel=1e-3)
    assert window.apply_laws(forcing="b*sin(omega*t)")
    half = scale_after(b=0.5)
    assert scale_after(b=1.0) == pytest.approx(half / 2, rel=1e-3)
