"""A formula is committed, never half-applied: typed as a user types it, key by key, with pauses.

Nothing the field holds while it is being typed reaches the state: the law
in use, its constants' rows, the plots and the undo history stay as they
were until Enter, leaving the field or a pick from the law list commits the
text, as one undo step. The line under the field says meanwhile whether the
text reads, and keeps its room so that nothing moves when it speaks.
"""

from __future__ import annotations

import numpy as np
import pytest
from gui import settle
from PySide6.QtCore import QEvent, QPoint, QRect, Qt
from PySide6.QtGui import QFocusEvent
from PySide6.QtWidgets import QApplication, QComboBox, QDoubleSpinBox, QSlider

import springlab.app.shell.window_layout as window_layout
import springlab.app.shell.workspaces as workspaces
from springlab.app import MainWindow
from springlab.app.views.law_field import RESERVED_TEXT

#: A pause between keys [ms], longer than any wait a field could have before applying what it holds.
PAUSE_MS = 700
TYPED = "k*x + eps*x**3"


@pytest.fixture
def screen(monkeypatch):
    """A 1024 × 768 screen for the window and its workspaces (offscreen, the screen is faked)."""
    area = QRect(0, 0, 1024, 768)
    for module in (window_layout, workspaces):
        monkeypatch.setattr(module, "available_geometry", lambda _window, area=area: QRect(area))
    return area


@pytest.fixture
def classroom_window(qtbot, screen):
    """The window as it opens on a 1024 × 768 projector, in *Phase plane*, active, its first redraw done."""
    win = MainWindow(workspace="phase_plane")
    qtbot.addWidget(win)
    win.show()
    qtbot.waitExposed(win)
    win.activateWindow()
    qtbot.waitActive(win)
    settle(qtbot, win)
    qtbot.waitUntil(lambda: win.features["first_start"].note is None, timeout=60_000)
    qtbot.wait(20)  # the workspace's second sizing pass
    yield win
    win.demo.clock.pause()


def snapshot(win):
    """What typing must leave alone: the oscillator, the undo history, the constant rows, the plotted x(t)."""
    _t, x = win.time_plot.curve.samples
    rows = sorted(s.objectName() for s in win.parameter_panel.findChildren(QSlider))
    return win.state.oscillator, win.state.history.count(), rows, np.array(x, copy=True)


def assert_untouched(win, before, step: str) -> None:
    oscillator, count, rows, x = before
    now = snapshot(win)
    assert now[0] == oscillator, step
    assert now[1] == count, step
    assert now[2] == rows, step
    assert np.array_equal(now[3], x), step


def where(widget, win) -> QRect:
    return QRect(widget.mapTo(win, QPoint(0, 0)), widget.size())


def test_a_formula_typed_key_by_key_with_pauses_is_applied_once_on_enter(qtbot, classroom_window):
    win = classroom_window
    panel = win.law_panel
    field, preview = panel.fields["spring"], panel.previews["spring"]
    field.setFocus()
    field.selectAll()
    before = snapshot(win)
    below = panel.fields["damping"]
    layout = (where(field, win), where(preview, win), where(below, win))
    said = []
    for i, key in enumerate(TYPED):
        qtbot.keyClicks(field, key)
        qtbot.wait(PAUSE_MS)  # the pause after "e" and after "ep" that once applied k*x + e
        typed = TYPED[: i + 1]
        assert field.text() == typed
        assert_untouched(win, before, typed)
        assert win.findChild(QSlider, "slider_ep") is None and win.findChild(QDoubleSpinBox, "param_ep") is None
        assert (where(field, win), where(preview, win), where(below, win)) == layout, typed  # nothing moves
        assert preview.heightForWidth(preview.width()) <= preview.height(), typed  # the whole message shows
        said.append(preview.text())
    # Each state of the text is said: it reads (with its form), or what is wrong with it.
    assert said[1] == "✗ It cannot be read: check for a missing operator, number or parenthesis."  # "k*"
    assert said[6].startswith("✓ = k·x + e.")  # "k*x + e": Euler's e, not applied
    assert said[7].startswith("✓ = k·x + ep (new constant ep).")
    assert said[-1] == "✓ = k·x + eps·x³ (new constant eps). Enter applies it, Esc keeps k·x."
    assert not field.property("invalid")  # nothing was refused: nothing was committed
    qtbot.keyClick(field, Qt.Key.Key_Return)
    assert win.state.oscillator.spring == TYPED and win.state.oscillator.constants == {"eps": 1.0}
    assert win.state.history.count() == before[1] + 1  # one commit, one undo step
    rows = sorted(s.objectName() for s in win.parameter_panel.findChildren(QSlider))
    assert rows == sorted([*before[2], "slider_eps"])  # one new constant row, eps
    assert preview.text() == "= k·x + eps·x³"
    settle(qtbot, win)
    win.state.history.undo()  # one undo brings k*x back, without eps
    assert win.state.oscillator == before[0] and field.text() == "k*x"
    qtbot.waitUntil(lambda: win.findChild(QSlider, "slider_eps") is None)  # its row goes (deleted later)


def test_leaving_the_field_commits_it_and_the_window_losing_the_focus_does_not(qtbot, classroom_window):
    win = classroom_window
    field = win.law_panel.fields["damping"]
    field.setFocus()
    field.selectAll()
    count = win.state.history.count()
    qtbot.keyClicks(field, "b*v + 0.1*v**3")
    # Another window or a popup takes the focus: the user has not left the field.
    for reason in (Qt.FocusReason.ActiveWindowFocusReason, Qt.FocusReason.PopupFocusReason):
        QApplication.sendEvent(field, QFocusEvent(QEvent.Type.FocusOut, reason))
        assert win.state.oscillator.damping == "b*v" and win.state.history.count() == count
    qtbot.keyClick(field, Qt.Key.Key_Tab)  # Tab to the next control leaves the field
    qtbot.waitUntil(lambda: not field.hasFocus())
    assert win.state.oscillator.damping == "b*v + 0.1*v**3"
    assert win.state.history.count() == count + 1
    assert win.law_panel.previews["damping"].text() == "= b·v + 0.1·v³"
    field.setFocus()
    field.selectAll()
    qtbot.keyClicks(field, "b*v + 0.2*v**3")
    win.law_panel.fields["forcing"].setFocus()  # a click in another field leaves it too
    qtbot.waitUntil(lambda: not field.hasFocus())
    assert win.state.oscillator.damping == "b*v + 0.2*v**3" and win.state.history.count() == count + 2


def test_picking_from_the_law_list_commits_it_over_a_draft(qtbot, classroom_window):
    win = classroom_window
    panel = win.law_panel
    field = panel.fields["damping"]
    field.setFocus()
    field.selectAll()
    qtbot.keyClicks(field, "b*v + ")  # a draft that does not read
    count = win.state.history.count()
    picker = win.findChild(QComboBox, "law_damping_picker")
    picker.setFocus()  # leaving the field commits the draft: refused, marked, the state as it was
    qtbot.waitUntil(lambda: not field.hasFocus())
    assert panel.invalid["damping"] and win.state.history.count() == count
    assert picker.currentText() == "Linear"
    qtbot.keyClick(picker, Qt.Key.Key_Down)  # the next named law, as the keyboard picks it
    assert picker.currentText() != "Linear"
    assert win.state.oscillator.damping == field.text() == picker.currentData()
    assert win.state.history.count() == count + 1 and not panel.invalid["damping"]


def test_typing_then_escape_brings_back_the_law_in_use(qtbot, classroom_window):
    win = classroom_window
    panel = win.law_panel
    field, preview = panel.fields["spring"], panel.previews["spring"]
    field.setFocus()
    field.selectAll()
    before = snapshot(win)
    qtbot.keyClicks(field, "k*x + 3*x**")
    assert preview.property("warn")
    qtbot.keyClick(field, Qt.Key.Key_Escape)
    assert field.text() == "k*x" and preview.text() == "= k·x" and not preview.property("warn")
    panel.fields["damping"].setFocus()  # leaving the field afterwards commits nothing new
    qtbot.waitUntil(lambda: not field.hasFocus())
    assert_untouched(win, before, "escape")
    # A refused commit is also undone by Escape: the text back, the mark gone.
    field.setFocus()
    field.selectAll()
    qtbot.keyClicks(field, "x/0")
    qtbot.keyClick(field, Qt.Key.Key_Return)
    assert panel.invalid["spring"] and field.text() == "x/0"
    qtbot.keyClick(field, Qt.Key.Key_Escape)
    assert field.text() == "k*x" and not panel.invalid["spring"]
    assert_untouched(win, before, "escape after a refusal")


def test_a_refused_commit_keeps_the_text_marked_with_its_own_reason(qtbot, classroom_window):
    win = classroom_window
    panel = win.law_panel
    field, preview = panel.fields["spring"], panel.previews["spring"]
    before = snapshot(win)
    for text, words, stale in (("x/0", "division by zero in x/0", "not finite"),
                               ("1/(x-x)", "not finite anywhere", "division by zero"),
                               ("k*x + t*x", "the name 't' is not a variable of the spring law", "not finite")):
        field.setFocus()
        field.selectAll()
        qtbot.keyClicks(field, text)
        qtbot.keyClick(field, Qt.Key.Key_Return)
        assert field.text() == text and panel.invalid["spring"], text
        assert preview.text().startswith("Not applied: ") and words in preview.text(), preview.text()
        assert stale not in preview.text(), preview.text()  # the latest reason, never the one before
        assert preview.text().endswith("The law in use stays k·x.")
        assert_untouched(win, before, text)


def test_at_the_largest_zoom_the_preview_is_on_screen_and_keeps_its_room(qtbot, classroom_window):
    """At the largest zoom a 1024 × 768 window allows, the line under a field that gets the focus is
    scrolled into view with it, grows with the text, and nothing moves when it speaks."""
    win = classroom_window
    while True:
        zoom = win.zoom
        win.step_zoom(+1)
        qtbot.wait(20)
        if win.zoom <= zoom:
            break
    settle(qtbot, win)
    assert win.zoom > 1.0
    panel = win.law_panel
    field, preview = panel.fields["spring"], panel.previews["spring"]
    assert preview.font().pointSizeF() == win.font().pointSizeF()
    field.setFocus()
    viewport = win.parameter_dock.widget().viewport()
    shown = QRect(preview.mapTo(viewport, QPoint(0, 0)), preview.size())
    assert viewport.rect().contains(shown), (shown, viewport.rect())
    field.selectAll()
    place = (where(field, win), where(preview, win))
    qtbot.keyClicks(field, "k*x +")
    qtbot.wait(20)
    assert preview.text() == RESERVED_TEXT
    assert (where(field, win), where(preview, win)) == place
    assert preview.heightForWidth(preview.width()) <= preview.height()
