"""A dock's View entry shows the state's ``display.docks``: ticking it, closing the dock, a workspace, a session."""

from __future__ import annotations

import dataclasses
import json

from gui import shown_window

from springlab.app.files.session_file import APP_LIMITS
from springlab.app.shell.workspaces import dock_widgets
from springlab.session import dumps, loads


def _on_screen(window) -> tuple[str, ...]:
    return tuple(sorted(key for key, dock in dock_widgets(window).items() if not dock.isHidden()))


def _checks_agree(window) -> None:
    docks = window.state.display.docks
    for key, dock in dock_widgets(window).items():
        entry = next(a for a in dock.findChildren(type(window.quit_action)) if a.isCheckable() and a.parent() is dock)
        assert entry.isChecked() == (key in docks), key


def test_the_entry_opens_the_dock_through_the_state_and_its_check_is_the_state_s(qtbot):
    window = shown_window(qtbot)
    assert window.state.display.docks == _on_screen(window)
    entry = window.action("poincare")
    assert not entry.isChecked() and "poincare" not in window.state.display.docks
    entry.trigger()
    assert "poincare" in window.state.display.docks
    assert window.docks["poincare"].isVisible() and entry.isChecked()
    assert not window.state.history.can_undo()  # how the window looks is not an undo step
    window.state.set_display(docks=tuple(k for k in window.state.display.docks if k != "poincare"))
    assert window.docks["poincare"].isHidden() and not entry.isChecked()
    _checks_agree(window)


def test_a_dock_closed_by_its_own_button_leaves_the_state(qtbot):
    window = shown_window(qtbot)
    window.action("poincare").trigger()
    window.docks["poincare"].close()
    assert "poincare" not in window.state.display.docks
    assert not window.action("poincare").isChecked()
    window.docks["energy"].close()
    assert "energy" not in window.state.display.docks
    _checks_agree(window)


def test_each_workspace_writes_the_docks_it_shows(qtbot):
    window = shown_window(qtbot)
    for key in ("chaos", "resonance", "classroom", "phase_plane"):
        window.apply_workspace(key)
        qtbot.wait(10)
        assert window.state.display.docks == _on_screen(window), key
        _checks_agree(window)


def test_a_session_file_leaves_the_docks_to_its_workspace(qtbot):
    """The open docks are the window's layout (kept with its geometry), not part of a session file."""
    window = shown_window(qtbot)
    window.apply_workspace("chaos")
    window.action("resonance").trigger()
    text = dumps(window.state.session)
    assert "docks" not in json.loads(text)["display"]
    window.apply_workspace("phase_plane")
    window.state.restore(loads(text, APP_LIMITS))
    qtbot.waitUntil(lambda: window.workspace == "chaos")
    assert window.state.display.docks == _on_screen(window)
    assert "poincare" in window.state.display.docks
    _checks_agree(window)


def test_a_restored_value_that_names_docks_opens_those(qtbot):
    window = shown_window(qtbot)
    window.apply_workspace("chaos")
    session = window.state.session
    named = ("basins", "no_such_dock", "poincare", "resonance")
    window.state.restore(dataclasses.replace(session, display=dataclasses.replace(session.display, docks=named)))
    assert window.state.display.docks == ("basins", "poincare", "resonance") == _on_screen(window)
    _checks_agree(window)


def test_the_entry_s_shortcut_opens_and_closes_the_dock(qtbot):
    from PySide6.QtCore import Qt

    window = shown_window(qtbot)
    window.activateWindow()
    window.phase_plot.setFocus()
    keys = Qt.KeyboardModifier.ControlModifier | Qt.KeyboardModifier.ShiftModifier
    qtbot.keyClick(window.phase_plot, Qt.Key.Key_P, keys)
    qtbot.waitUntil(lambda: "poincare" in window.state.display.docks)
    assert window.docks["poincare"].isVisible() and window.action("poincare").isChecked()
    qtbot.keyClick(window.phase_plot, Qt.Key.Key_P, keys)
    qtbot.waitUntil(lambda: "poincare" not in window.state.display.docks)
    assert window.docks["poincare"].isHidden()
