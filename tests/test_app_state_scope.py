"""What the one state covers: undo takes back what the user made, never how the window looks; a draw only reads.

The look (theme, zoom, workspace), the plots' ranges, the phase-plane
options, the panels' settings and the constants' slider ranges are all in
the state, and none of them is an undo step. Every frame is drawn inside
``state.drawing()``, so a view that writes the state while drawing raises.
"""

from __future__ import annotations

import inspect

import pytest
from gui import settle
from PySide6.QtGui import QAction

from springlab.app.state.simulation import DrawWriteError, SimulationState
from springlab.app.state.value import Seed
from springlab.document import ViewRecord

PHASE_VIEW = ViewRecord((-3.0, 4.0), (-2.0, 2.5), False)
TIME_VIEW = ViewRecord((0.0, 5.0), (-1.0, 1.0), False)


def look_at_it(state: SimulationState) -> None:
    """Every change of how the window looks at the value, none of what the value is."""
    state.set_display(theme="dark", zoom=1.3, workspace="chaos")
    state.set_view("phase", PHASE_VIEW)
    state.set_view("time", TIME_VIEW)
    state.set_phase(nullclines=True, density=31)
    assert state.set_panel("basins", grid=123)
    assert state.set_panel("poincare", periods=250)
    assert state.set_constant_range("eps", -2.0, 3.0)


def assert_looked_at(state: SimulationState) -> None:
    session = state.session
    assert (session.display.theme, session.display.zoom, session.display.workspace) == ("dark", 1.3, "chaos")
    assert session.phase_view == PHASE_VIEW and session.time_view == TIME_VIEW
    assert session.phase.nullclines and session.phase.density == 31
    assert session.panels.basins.grid == 123 and session.panels.poincare.periods == 250
    assert session.constant_range("eps") == (-2.0, 3.0)


def test_how_the_window_looks_is_no_undo_step():
    state = SimulationState()
    state.set_laws(spring="k*x + eps*x**3")
    steps = state.history.count()
    look_at_it(state)
    assert state.history.count() == steps
    assert state.history.undo_text() == "Change the force laws"


def test_undo_and_redo_leave_how_the_window_looks_as_it_is():
    state = SimulationState()
    state.set_laws(spring="k*x + eps*x**3")
    state.set_value("k", 4.0)
    state.set_seeds((Seed(0.5, 0.0, id=state.new_seed_id()),), "Add seed")
    look_at_it(state)
    state.history.undo()
    assert not state.seeds
    state.history.undo()
    assert state.oscillator.k != 4.0
    assert_looked_at(state)
    state.history.redo()
    state.history.redo()
    assert state.oscillator.k == 4.0 and len(state.seeds) == 1
    assert_looked_at(state)


def test_a_view_that_writes_the_state_while_a_frame_is_drawn_raises(window, qtbot, monkeypatch):
    def writing_readout(frame) -> None:
        window.state.set_phase(nullclines=True)

    before = window.state.session
    monkeypatch.setattr(window.readout, "show_frame", writing_readout)
    with pytest.raises(DrawWriteError):
        window.frames.show_frame(window.frame)
    assert window.state.session is before


def test_drawing_a_frame_writes_nothing_into_the_state(window, qtbot):
    """Fitting the plots to a new run (the ranges follow the data) records no view and counts no version."""
    window.state.set_value("A", 0.0)
    window.state.set_value("k", 9.0)  # a much smaller motion: both plots fit their ranges anew
    settle(qtbot, window)
    version, session = window.state.version, window.state.session
    window.frames.show_frame(window.frame)
    window.demo.show_time(0.5)
    assert window.state.version == version and window.state.session is session
    assert session.phase_view is None or session.phase_view.automatic


def test_the_state_and_its_undo_run_without_qt():
    """Every module of the state imported, edited and undone in a process that never loads Qt."""
    import subprocess
    import sys

    script = (
        "import pkgutil, importlib, sys\n"
        "import springlab.app.state as package\n"
        "for info in pkgutil.iter_modules(package.__path__):\n"
        "    importlib.import_module(f'springlab.app.state.{info.name}')\n"
        "from springlab.app.state.simulation import SimulationState\n"
        "state = SimulationState()\n"
        "state.set_value('k', 4.0)\n"
        "state.history.undo()\n"
        "assert state.oscillator.k != 4.0\n"
        "print(sorted(m for m in sys.modules if m.split('.')[0] in ('PySide6', 'pyqtgraph', 'shiboken6')))\n"
    )
    done = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    assert done.stdout.strip() == "[]"


def test_the_theme_entries_are_checked_from_the_state(window, qtbot):
    window.state.set_display(theme="dark")  # a script, an opened session: not the menu
    checked = [name for name, action in window.theme_control.actions.items() if action.isChecked()]
    assert checked == ["dark"] and window.theme.name == "dark"
    window.findChild(QAction, "theme_projector").trigger()
    assert window.state.display.theme == "projector"


def test_an_arranged_window_follows_the_states_workspace(qtbot):
    from springlab.app import MainWindow

    win = MainWindow(workspace="phase_plane")
    qtbot.addWidget(win)
    arranged: list[str] = []
    win.workspace_changed.connect(arranged.append)
    win.state.set_display(workspace="chaos")
    assert arranged == ["chaos"] and win.workspace == "chaos"
    assert [key for key, action in win.workspace_actions.items() if action.isChecked()] == ["chaos"]
    win.workspace_actions["classroom"].trigger()
    assert win.state.display.workspace == "classroom" and arranged == ["chaos", "classroom"]


def test_a_bare_window_checks_no_workspace_and_keeps_its_docks(qtbot):
    from springlab.app import MainWindow

    win = MainWindow()
    qtbot.addWidget(win)
    win.state.set_display(workspace="chaos")
    assert win.workspace is None
    assert not any(action.isChecked() for action in win.workspace_actions.values())


def test_the_core_entries_are_given_the_state_the_seeds_or_a_window_part(window, qtbot):
    from springlab.app.shell.window_menus import CORE_ACTIONS

    for declared in CORE_ACTIONS.values():
        names = set(inspect.signature(declared.trigger).parameters)
        assert names <= {"state", "seeds", "frames", "zoom", "parent"}, declared.name
    window.seeds.add(0.5, 0.0)
    window.seeds.select(window.seeds.seeds[0].id)
    window.action("delete_seed").trigger()
    assert not window.seeds.seeds and window.state.history.undo_text().startswith("Delete seed")
    window.action("delete_seed").trigger()  # nothing selected: nothing happens
    assert window.state.history.undo_text().startswith("Delete seed")


def test_every_dock_of_the_window_is_a_declared_panel(window, qtbot):
    """The window's own docks are declared as the features' are; no dock is made outside a declaration."""
    from PySide6.QtWidgets import QDockWidget

    from springlab.app.shell.window_layout import CORE_PANELS

    declared = {f"{panel.name}_dock" for panel in CORE_PANELS} | {f"{name}_dock" for name in window.docks}
    assert {dock.objectName() for dock in window.findChildren(QDockWidget)} == declared
    assert {"parameter_dock", "seed_dock", "readout_dock", "animation_dock", "energy_dock"} <= declared


def test_the_plots_show_the_views_the_state_holds(window, qtbot):
    """A script that sets a view moves the plot; setting it back to automatic fits the plot to its data."""
    window.state.set_view("phase", PHASE_VIEW)
    (x0, x1), (y0, y1) = window.phase_plot.getPlotItem().getViewBox().viewRange()
    assert (x0, x1) == pytest.approx(PHASE_VIEW.x) and (y0, y1) == pytest.approx(PHASE_VIEW.y)
    assert not window.phase_plot.ranges.automatic
    window.state.set_view("phase", None)
    assert window.phase_plot.ranges.automatic
    settle(qtbot, window)
    assert window.phase_plot.getPlotItem().getViewBox().viewRange()[0] != pytest.approx(PHASE_VIEW.x)
