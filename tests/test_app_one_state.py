"""The window's one state: a single ``Session`` value, one history for parameters and seeds.

Edits go through ``SimulationState``; saving is that value as a document and
opening replaces it; undo and redo cover parameter edits, laws, presets and
seeds on one stack, a slider drag being one step.
"""

from __future__ import annotations

import dataclasses
import gc

import pytest
from PySide6.QtCore import Qt

from springlab.app import MainWindow
from springlab.app.files.session_file import capture
from springlab.app.state import history as history_module
from springlab.app.state import simulation
from springlab.app.state.presets import find_preset
from springlab.app.state.simulation import SimulationState
from springlab.app.state.value import Seed, Session, changed_fields
from springlab.document import ViewRecord


@pytest.fixture
def window(qtbot):
    win = MainWindow()
    qtbot.addWidget(win)
    return win


def test_every_edit_makes_a_new_value_and_names_the_fields_it_changed(qtbot):
    state = SimulationState()
    seen: list[frozenset] = []
    state.edited.connect(seen.append)
    first = state.session
    assert state.set_value("k", 3.0)
    state.set_phase(nullclines=True)
    state.set_display(theme="dark")
    assert isinstance(state.session, Session) and state.session is not first
    assert first.oscillator.k != 3.0  # the old value is untouched: values are immutable
    assert seen == [frozenset({"oscillator", "preset"}), frozenset({"phase"}), frozenset({"display"})]


def test_a_refused_edit_changes_nothing_and_adds_no_undo_step(qtbot):
    state = SimulationState()
    before, steps = state.session, state.history.count()
    messages: list[str] = []
    state.rejected.connect(messages.append)
    assert not state.set_value("m", -1.0)
    assert state.session is before and state.history.count() == steps
    assert messages and "m" in messages[0]


def test_undo_and_redo_cover_parameter_edits(window, qtbot):
    k = window.state.oscillator.k
    assert window.state.set_value("k", k + 1.0)
    assert window.state.history.can_undo()
    window.state.history.undo()
    assert window.state.oscillator.k == k
    assert window.parameter_panel.spin_boxes["k"].value() == pytest.approx(k)  # the editors show it
    window.state.history.redo()
    assert window.state.oscillator.k == k + 1.0
    assert window.parameter_panel.spin_boxes["k"].value() == pytest.approx(k + 1.0)


def test_a_slider_drag_is_one_undo_step(window, qtbot):
    slider = window.findChild(type(window.parameter_panel.sliders["b"]), "slider_b")
    start, steps = window.state.oscillator.b, window.state.history.count()
    for position in range(slider.value() + 1, slider.value() + 40):
        slider.setValue(position)
    assert window.state.oscillator.b != start
    assert window.state.history.count() == steps + 1
    window.state.history.undo()
    assert window.state.oscillator.b == start


def test_a_long_drag_keeps_one_step_and_no_copies_of_the_values_it_passed(qtbot):
    """A drag is one step holding two values, however many it passed."""
    from springlab.app.state.history import Step

    state = SimulationState()
    for i in range(300):
        state.set_value("b", 0.2 + 0.001 * i)
    gc.collect()
    steps = [o for o in gc.get_objects() if isinstance(o, Step) and o in state.history._steps]
    kept = [o for o in gc.get_objects() if isinstance(o, Step) and o.merge_key == "b"
            and o.after["oscillator"].b == state.oscillator.b]
    assert state.history.count() == 1 and len(steps) == 1 and kept == steps
    state.history.undo()
    assert state.oscillator.b == SimulationState().oscillator.b


def test_a_step_after_undo_is_new_and_the_undone_one_is_gone(qtbot):
    state = SimulationState()
    state.set_value("b", 0.5)
    state.set_value("b", 0.6)
    state.history.undo()
    state.set_value("b", 0.7)  # not merged into the undone step
    assert state.history.count() == 1
    state.history.undo()
    assert state.oscillator.b == SimulationState().oscillator.b


def test_edits_of_different_fields_are_separate_steps(window, qtbot):
    steps = window.state.history.count()
    window.state.set_value("k", 2.0)
    window.state.set_value("b", 0.5)
    assert window.state.history.count() == steps + 2


def test_edits_far_apart_in_time_are_separate_steps(qtbot, monkeypatch):
    clock = [100.0]
    monkeypatch.setattr(history_module.time, "monotonic", lambda: clock[0])
    state = SimulationState()
    state.set_value("k", 2.0)
    clock[0] += 10 * history_module.MERGE_WINDOW
    state.set_value("k", 3.0)
    assert state.history.count() == 2
    state.history.undo()
    assert state.oscillator.k == 2.0


def test_seeds_and_parameters_share_one_history(window, qtbot):
    k = window.state.oscillator.k
    window.seeds.add(1.0, 0.5)
    window.state.set_value("k", k + 2.0)
    window.seeds.add(-1.0, 0.25)
    stack = window.state.history
    assert window.seeds.history is stack
    stack.undo()
    assert len(window.seeds) == 1 and window.state.oscillator.k == k + 2.0
    stack.undo()
    assert window.state.oscillator.k == k and len(window.seeds) == 1
    stack.undo()
    assert len(window.seeds) == 0


def test_undo_restores_what_the_user_made_not_how_the_window_looks(window, qtbot):
    window.state.set_value("k", 4.0)
    window.phase_controls.nullcline_box.setChecked(True)
    window.set_theme("dark")
    window.state.history.undo()
    assert window.state.oscillator.k != 4.0
    assert window.state.phase.nullclines and window.state.display.theme == "dark"


def test_a_preset_is_one_undo_step_and_undo_brings_the_laws_back(window, qtbot):
    assert window.apply_laws(spring="k*x + eps*x**3")
    window.state.set_value("eps", 0.4)
    window.apply_preset(find_preset("Phase plane, undamped"))
    assert window.state.preset_name == "Phase plane, undamped"
    window.state.history.undo()
    assert window.state.oscillator.spring == "k*x + eps*x**3"
    assert window.state.oscillator.constants["eps"] == 0.4
    assert window.law_panel.fields["spring"].text() == "k*x + eps*x**3"
    assert window.parameter_panel.spin_boxes["eps"].value() == pytest.approx(0.4)


def test_the_phase_plane_options_live_in_the_state(window, qtbot):
    controls = window.phase_controls
    controls.density_box.setValue(40)
    controls.manifold_box.setChecked(True)
    assert window.state.phase.density == 40 and window.state.phase.manifolds
    assert window.phase_plot.density == 40 and window.phase_plot.show_manifolds
    window.state.set_phase(density=15, manifolds=False)  # and a change of the state shows in both
    assert controls.density_box.value() == 15 and not controls.manifold_box.isChecked()
    assert window.phase_plot.density == 15 and not window.phase_plot.show_manifolds


def test_the_field_time_is_the_states_and_never_past_the_run(window, qtbot):
    window.apply_preset(find_preset("Resonance"))
    controls = window.phase_controls
    controls.time_slider.setValue(controls.time_slider.maximum() // 2)
    half = window.state.run.t_end / 2
    assert window.state.phase.field_time == pytest.approx(half)
    assert window.phase_plot.field_time == pytest.approx(half)
    assert window.state.set_value("t_end", half / 2)
    window.flush_redraw()
    assert capture(window).phase.field_time == pytest.approx(half / 2)  # saved within the run


def test_the_plots_ranges_and_the_look_are_in_the_state(window, qtbot):
    view = window.phase_plot.getPlotItem().getViewBox()
    view.setRange(xRange=(-3.0, 4.0), yRange=(-2.0, 2.5), padding=0)
    view.sigRangeChangedManually.emit(view.state["mouseEnabled"])  # what a pan or a wheel zoom reports
    window.apply_zoom(1.3)
    window.set_theme("projector")
    session = window.state.session
    assert session.phase_view.x == pytest.approx((-3.0, 4.0)) and not session.phase_view.automatic
    assert session.display.zoom == pytest.approx(1.3) and session.display.theme == "projector"


def test_save_is_the_state_as_a_document(window, qtbot):
    window.seeds.add(0.5, -0.5, "both")
    window.state.set_phase(equilibria=False)
    assert capture(window) is window.state.session is window.state.to_session()


def test_opening_replaces_the_whole_value_and_starts_a_fresh_history(window, qtbot):
    window.seeds.add(0.5, 0.5)
    other_state = SimulationState(find_preset("Phase plane, undamped"))
    other_state.set_phase(density=33, nullclines=True)
    other_state.set_display(theme="dark")
    document = dataclasses.replace(other_state.to_session(), seeds=window.state.to_session().seeds * 2)
    from springlab.app.files import session_file

    session_file.apply(window, document)
    shown = window.state.to_session()
    assert session_file.content_of(shown) == session_file.content_of(document)
    # The open docks are the window's layout, written back once the opened session is arranged.
    assert dataclasses.replace(shown.display, docks=None) == document.display and shown.preset == document.preset
    assert shown.display.docks is not None
    assert window.state.history.count() == 0
    assert window.phase_controls.density_box.value() == 33 and window.phase_controls.nullcline_box.isChecked()
    assert window.theme.name == "dark"
    assert len({seed.id for seed in window.seeds}) == 2  # each seed a fresh id


def test_a_session_round_trips_through_its_file_with_every_setting(qtbot):
    from springlab.app.files.session_file import APP_LIMITS
    from springlab.session import dumps, loads

    state = SimulationState()
    state.set_value("k", 2.5)
    state.set_laws(spring="k*x + eps*x**3")
    assert state.set_constant_range("eps", -2.0, 3.0)
    assert state.set_panel("basins", grid=123, x_range=(-1.5, 2.0))
    assert state.set_panel("orbit", parameter="omega", value_range=(0.5, 1.5), restart=True)
    assert state.set_panel("poincare", periods=250)
    assert state.set_panel("spectrum", skip_percent=20, lyapunov_periods=500)
    assert state.set_panel("comparison", schemes=("rk4",), dt=0.05)
    state.set_display(workspace="chaos", zoom=1.2, theme="projector")
    state.set_view("time", ViewRecord((0.0, 5.0), (-1.0, 1.0), False))
    state.set_view("phase", ViewRecord((-3.0, 4.0), (-2.0, 2.5), False))
    state.set_seeds((Seed(0.5, 0.0, id=7),), "Add seed")
    again = loads(dumps(state.session), APP_LIMITS)
    assert again == state.session  # the seed's id is no part of the value
    assert changed_fields(state.session, again) == frozenset({"seeds"})  # ... but the views see new ids


def test_a_refused_panel_setting_keeps_the_value_and_says_why(qtbot):
    state = SimulationState()
    before = state.session
    messages: list[str] = []
    state.rejected.connect(messages.append)
    assert not state.set_panel("basins", grid=5)
    assert not state.set_constant_range("eps", 0.0, 5e-324)
    assert state.session is before
    assert "basins grid" in messages[0] and "10" in messages[0] and "eps" in messages[1]


def test_a_draw_that_writes_the_state_is_an_error(qtbot):
    state = SimulationState()
    with state.drawing(), pytest.raises(simulation.DrawWriteError):
        state.set_phase(nullclines=True)
    assert not state.session.phase.nullclines
    state.set_phase(nullclines=True)  # outside a draw, a write is fine
    assert state.session.phase.nullclines


def test_undo_and_redo_are_in_the_edit_menu_with_their_shortcuts(window, qtbot):
    undo = next(a for a in window.actions() if a.objectName() == "action_undo")
    window.state.set_value("k", 6.0)
    assert undo.isEnabled() and "k" in undo.text()
    undo.trigger()
    assert window.state.oscillator.k != 6.0
    assert undo.shortcut().matches(Qt.Key.Key_Z | Qt.KeyboardModifier.ControlModifier) is not None


# -- one compute path: a frame computed from the state alone, published to the views --------------------
def test_a_frame_is_computed_from_the_state_value_alone(qtbot):
    from springlab.app.compute.frame import compute_frame
    from springlab.model import simulate

    state = SimulationState(find_preset("Resonance"))
    state.set_phase(field_time=3.0)
    frame = compute_frame(state.session)
    run = state.run
    direct = simulate(state.oscillator, run.x0, run.v0, run.t_end, run.dt, run.scheme)
    assert frame.state is state.session
    assert (frame.solution.x == direct.x).all() and frame.field_time == 3.0
    assert frame.seed_runs == {} and frame.messages == ()


def test_every_view_draws_the_same_published_frame(window, qtbot):
    frames = []
    window.engine.ready.connect(lambda name, result: frames.append(result.value) if name == "frame" else None)
    window.seeds.add(0.5, 0.5)
    window.flush_redraw()
    frame = window.frame
    assert frames and frames[-1] is frame
    assert window.solution is frame.solution
    assert set(frame.seed_runs) == {seed.id for seed in window.seeds}
    assert window.seed_panel._runs == frame.seed_runs
    assert (window.time_plot._solution.x == frame.solution.x).all()


def test_seeds_stop_ten_views_away_also_before_the_plane_has_a_view(qtbot):
    from springlab.app.compute.frame import compute_frame
    state = SimulationState(find_preset("Phase plane, undamped"))
    assert state.session.phase_view is None
    state.set_seeds((Seed(0.5, 0.0, id=1),), "Add seed")
    frame = compute_frame(state.session)
    assert frame.seed_runs[1].stop_reason  # run, not refused: the box comes from the run's extent


def test_an_orbit_diagram_over_a_constant_a_new_law_drops_sweeps_the_default_instead(window, qtbot):
    """The soak committed a law without the constant the orbit diagram swept: every later edit raised KeyError."""
    assert window.state.set_laws(spring="k*x + abc*x**3")
    assert window.state.set_panel("orbit", parameter="abc", value_range=(0.1, 0.5))
    window.action("orbit_diagram").trigger()  # shown, its product is wanted from now on
    qtbot.wait(20)
    assert window.state.set_laws(spring="k*x")
    assert "abc" not in window.state.oscillator.constants
    assert window.state.session.panels.orbit.parameter == "A"
    assert window.state.session.panels.orbit.value_range is None
    window.state.update(b=0.3)  # an edit after it computes again, with no error
    qtbot.wait(20)
