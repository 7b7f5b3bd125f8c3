"""Sessions in the window: save/open round trip, refusals that change nothing (atomic saves: test_atomic_write),
the dirty flag and prompts, recent files, autosave and recovery, and restoring on start.

Settings go to a temporary folder (``QSettings.setPath``), dialogs are replaced by
plain functions, so no test touches the user's files or waits on a modal dialog.
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from PySide6.QtCore import QSettings
from PySide6.QtWidgets import QFileDialog

from springlab.app import MainWindow
from springlab.app.files import session_io
from springlab.app.files.session_file import capture
from springlab.app.state.presets import DEFAULT_PRESET, find_preset
from springlab.pg_setup import configure_pyqtgraph
from springlab.session import VERSION

CORPUS = Path(__file__).parent / "data" / "broken_sessions"
EXPECTED: dict[str, str] = json.loads((CORPUS / "expected.json").read_text("utf-8"))

configure_pyqtgraph()


def settle(qtbot, win) -> None:
    qtbot.waitUntil(lambda: not win.engine.busy, timeout=15000)  # a wait, not a measure: a loaded machine is slow


def make_window(qtbot, answers=None):
    win = MainWindow()
    qtbot.addWidget(win)
    win.show()
    qtbot.waitExposed(win)
    settle(qtbot, win)
    ctl = win.sessions
    ctl.errors = []
    ctl.show_error = lambda title, text: ctl.errors.append(text)
    ctl.answers = list(answers or [])
    ctl.asked = []

    def ask_unsaved():
        ctl.asked.append("unsaved")
        assert ctl.answers, "an unexpected unsaved-changes prompt"
        return ctl.answers.pop(0)

    ctl.ask_unsaved = ask_unsaved
    ctl.ask_restore = lambda what: pytest.fail(f"unexpected recovery prompt for {what}")
    return win


@pytest.fixture
def window(qtbot, settings_dir):
    return make_window(qtbot)


def decorate(qtbot, win) -> None:
    """A session that uses every saved feature, away from every default."""
    assert win.state.update(m=2.0, k=3.5, b=0.25, A=0.75, omega=1.3, x0=0.5, v0=-1.0, t_end=25.0, dt=0.005,
                            scheme="rk4")
    for x0, v0 in ((1.0, 0.5), (-1.5, 1.0), (0.25, -2.0), (2.0, 2.0)):
        win.seeds.add(x0, v0)
    win.seeds.remove(win.seeds.seeds[1].id)  # leaves a gap in the styles: 0, 2, 3
    win.seeds.edit(win.seeds.seeds[1].id, visible=False, direction="both")
    controls = win.phase_controls
    controls.nullcline_box.setChecked(True)
    controls.equilibria_box.setChecked(False)
    controls.density_box.setValue(37)
    controls.style_box.setCurrentIndex(controls.style_box.findData(True))
    controls.time_slider.setValue(250)
    win.set_theme("dark")
    win.apply_zoom(1.3)
    settle(qtbot, win)
    view = win.phase_plot.getPlotItem().getViewBox()
    win.phase_plot.ranges.automatic = False
    view.setRange(xRange=(-3.25, 4.5), yRange=(-2.0, 2.75), padding=0)
    view.sigRangeChangedManually.emit(view.state["mouseEnabled"])  # as a drag ends
    settle(qtbot, win)


def abandon(win) -> None:
    """As if the window's process died: its recovery file stays, its lock names a pid that no longer runs."""
    from sessions_support import abandon_recovery

    abandon_recovery(win.sessions)


def snapshot(win) -> dict:
    """Everything a refused file must leave as it was."""
    seeds = win.seeds
    return {
        "session": capture(win),
        "seeds": seeds.seeds,
        "undo": (seeds.history.count(), seeds.history.index()),
        "selected": seeds.selected_id,
        "preset": win.state.preset_name,
        "title": win.windowTitle(),
        "modified": win.isWindowModified(),
        "path": win.sessions.path,
        "dirty": win.sessions.dirty,
        "banner": (win.banner.text(), win.banner.isVisible()),
        "solution": (len(win.solution), float(win.solution.x[-1]), float(win.solution.v[-1])),
    }


def test_save_then_open_reproduces_the_session_exactly(qtbot, window, tmp_path):
    decorate(qtbot, window)
    before = capture(window)
    path = tmp_path / "demo.springlab.json"
    assert window.sessions.save_to(path)
    document = json.loads(path.read_text("utf-8"))
    assert document["version"] == VERSION and len(document["seeds"]) == 3

    other = make_window(qtbot)
    assert other.sessions.open_path(path)
    settle(qtbot, other)
    after = capture(other)
    assert after == before  # oscillator, run, seeds, both views, panel choices, theme and zoom
    assert [(s.style, s.visible, s.direction) for s in other.seeds.seeds] == [(0, True, "forward"),
                                                                               (2, False, "both"),
                                                                               (3, True, "forward")]
    assert other.phase_plot.ranges.automatic is False and other.time_plot.ranges.automatic is True
    assert other.theme.name == "dark" and other.zoom == pytest.approx(1.3)
    assert other.phase_plot.show_nullclines and not other.phase_plot.show_equilibria
    assert other.phase_plot.density == 37 and other.phase_plot.field_scaled
    assert other.seeds.history.count() == 0  # an opened file starts a fresh history
    assert not other.sessions.dirty and other.sessions.path == path.resolve()
    assert other.windowTitle() == "demo.springlab.json[*] — SpringLab" and not other.isWindowModified()
    assert not other.sessions.errors


def test_a_preset_session_keeps_its_preset_name(qtbot, window, tmp_path):
    window.apply_preset(find_preset("resonance"))
    settle(qtbot, window)
    path = tmp_path / "resonance.springlab.json"
    assert window.sessions.save_to(path)
    other = make_window(qtbot)
    assert other.sessions.open_path(path)
    assert other.state.preset_name == "Resonance"
    assert other.state.oscillator == find_preset("resonance").oscillator


@pytest.fixture(scope="module")
def corpus_window(qapp, tmp_path_factory):
    """One decorated window with unsaved work, shared by the corpus cases: each must leave it as it was."""
    folder = tmp_path_factory.mktemp("corpus")
    QSettings.setPath(QSettings.Format.IniFormat, QSettings.Scope.UserScope, str(folder / "settings"))

    class Bot:  # the few qtbot calls make_window and decorate need, at module scope
        @staticmethod
        def addWidget(widget):
            pass

        @staticmethod
        def waitExposed(widget):
            pass

        @staticmethod
        def waitUntil(condition, timeout=3000):
            import time

            end = time.monotonic() + timeout / 1000
            while not condition():
                assert time.monotonic() < end, "timed out"
                qapp.processEvents()

    win = make_window(Bot)
    decorate(Bot, win)
    assert win.sessions.save_to(folder / "good.springlab.json")
    win.seeds.add(0.75, 0.75)  # unsaved work on top
    win.seeds.select(win.seeds.seeds[0].id)
    Bot.waitUntil(lambda: not win.engine.busy)
    yield win, Bot
    win.close()


@pytest.mark.parametrize("name", sorted(EXPECTED))
def test_a_broken_file_names_the_problem_and_changes_nothing(corpus_window, name):
    window, bot = corpus_window
    window.sessions.errors.clear()
    before = snapshot(window)
    assert not window.sessions.open_path(CORPUS / name)
    settle(bot, window)
    assert len(window.sessions.errors) == 1
    message = window.sessions.errors[0]
    assert EXPECTED[name] in message and name in message and "unchanged" in message
    assert snapshot(window) == before


def test_a_missing_file_changes_nothing(window, tmp_path):
    before = snapshot(window)
    assert not window.sessions.open_path(tmp_path / "gone.springlab.json")
    assert "cannot read it" in window.sessions.errors[0]
    assert snapshot(window) == before


def test_the_dirty_flag_follows_edits_and_saves(qtbot, window, tmp_path):
    ctl = window.sessions
    assert not ctl.dirty and window.windowTitle() == "SpringLab"
    window.state.update(k=2.0)
    assert ctl.dirty and window.windowTitle() == "Untitled[*] — SpringLab" and window.isWindowModified()
    assert ctl.save_to(tmp_path / "a.springlab.json")
    assert not ctl.dirty and not window.isWindowModified()
    window.seeds.add(1.0, 1.0)
    assert ctl.dirty
    assert ctl.save()  # to the same file, no question asked
    window.phase_controls.nullcline_box.setChecked(True)
    assert ctl.dirty


def test_unsaved_changes_are_asked_about_before_new_and_open(qtbot, settings_dir, tmp_path):
    win = make_window(qtbot, answers=["cancel", "discard", "cancel"])
    ctl = win.sessions
    path = tmp_path / "other.springlab.json"
    assert ctl.save_to(path)
    win.state.update(b=0.9)
    win.seeds.add(0.5, 0.5)
    before = snapshot(win)
    assert not ctl.new_session()  # cancel
    assert snapshot(win) == before
    assert ctl.new_session()  # discard
    assert win.state.oscillator == DEFAULT_PRESET.oscillator and win.state.run == DEFAULT_PRESET.run
    assert win.state.preset_name == DEFAULT_PRESET.name
    assert len(win.seeds) == 0 and win.seeds.history.count() == 0
    assert ctl.path is None and not ctl.dirty and win.windowTitle() == "SpringLab"
    win.state.update(b=0.7)
    ctl.ask_open_path = lambda: pytest.fail("no file is asked for after cancel")
    assert not ctl.open_dialog()  # cancel
    assert ctl.asked == ["unsaved"] * 3


def test_save_is_chosen_from_the_prompt(qtbot, settings_dir, tmp_path):
    win = make_window(qtbot, answers=["save"])
    ctl = win.sessions
    target = tmp_path / "chosen.springlab.json"
    ctl.ask_save_path = lambda suggested: str(target)
    win.state.update(b=0.55)
    assert ctl.new_session()
    assert json.loads(target.read_text("utf-8"))["oscillator"]["b"] == 0.55


def test_menu_dialogs_can_be_replaced(qtbot, window, tmp_path, monkeypatch):
    ctl = window.sessions
    path = tmp_path / "picked"
    monkeypatch.setattr(QFileDialog, "getSaveFileName", lambda *args, **kwargs: (str(path), ""))
    assert ctl.save_as()
    saved = Path(str(path) + ".springlab.json")
    assert saved.exists()
    monkeypatch.setattr(QFileDialog, "getOpenFileName", lambda *args, **kwargs: (str(saved), ""))
    window.state.update(k=4.0)
    ctl.answers.append("discard")
    assert ctl.open_dialog()
    assert window.state.oscillator.k == 1.0


def test_file_menu_commands_and_shortcuts(window):
    names = {a.objectName(): a for a in window.actions()}
    expected = {"action_new": "Ctrl+N", "action_open": "Ctrl+O", "action_save": "Ctrl+S",
                "action_save_as": "Ctrl+Shift+S"}
    for name, keys in expected.items():
        assert names[name].shortcut().toString() == keys
    texts = [a.text() for a in window.menus["file"].actions() if not a.isSeparator()]
    assert texts[:5] == ["&New session", "&Open…", "Open &Recent", "&Save", "Save &As…"]
    assert texts[-1] == "&Quit"


def test_recent_files(qtbot, window, tmp_path):
    ctl = window.sessions
    first, second = tmp_path / "one.springlab.json", tmp_path / "two.springlab.json"
    assert ctl.save_to(first) and ctl.save_to(second)
    assert session_io.recent_files(ctl.settings) == [str(second.resolve()), str(first.resolve())]
    assert ctl.save_to(first)
    assert session_io.recent_files(ctl.settings)[0] == str(first.resolve())
    window.sessions.recent_menu.aboutToShow.emit()
    entries = [a.text() for a in window.sessions.recent_menu.actions() if not a.isSeparator()]
    assert entries[:2] == ["&1 one.springlab.json", "&2 two.springlab.json"]
    second.unlink()
    recent = next(a for a in window.sessions.recent_menu.actions() if a.text().endswith("two.springlab.json"))
    recent.trigger()
    assert "cannot read it" in ctl.errors[-1]
    assert session_io.recent_files(ctl.settings) == [str(first.resolve())]


def test_autosave_writes_a_recovery_file_only_when_there_is_new_work(qtbot, window):
    ctl = window.sessions
    assert not ctl.autosave_now()  # nothing unsaved
    window.state.update(b=0.42)
    assert ctl.autosave_now()
    assert json.loads(ctl.recovery_file.read_text("utf-8"))["oscillator"]["b"] == 0.42
    assert not ctl.autosave_now()  # unchanged since the last autosave
    window.seeds.add(1.0, -1.0)
    assert ctl.autosave_now()


def test_after_a_crash_the_autosaved_work_is_offered_back(qtbot, settings_dir, tmp_path):
    crashed = make_window(qtbot)
    decorate(qtbot, crashed)
    assert crashed.sessions.autosave_now()
    lost = capture(crashed)
    crashed.sessions.started = False  # as if the process died: no close handling
    abandon(crashed)

    win = make_window(qtbot)
    offers = []
    win.sessions.ask_restore = lambda what: offers.append(what) or True
    win.sessions.start()
    settle(qtbot, win)
    assert offers == ["an unsaved session"]
    assert capture(win) == lost
    assert win.sessions.dirty and win.windowTitle() == "Untitled[*] — SpringLab"
    assert not crashed.sessions.recovery_file.exists()  # now kept in the new window's own file
    assert win.sessions.recovery_file.exists()
    win.sessions.started = False


def test_declined_or_stale_recovery_is_removed(qtbot, settings_dir, tmp_path):
    first = make_window(qtbot)
    first.state.update(b=0.31)
    assert first.sessions.autosave_now()
    declined = first.sessions.recovery_file
    abandon(first)
    win = make_window(qtbot)
    win.sessions.ask_restore = lambda what: False
    win.sessions.start()
    assert not declined.exists()
    assert win.state.oscillator.b == DEFAULT_PRESET.oscillator.b
    win.sessions.started = False

    saved = tmp_path / "saved.springlab.json"
    assert first.sessions.save_to(saved)
    first.state.update(b=0.32)
    assert first.sessions.autosave_now()
    recovery = first.sessions.recovery_file
    saved.write_bytes(recovery.read_bytes())  # the same work saved to the file after the autosave
    abandon(first)
    assert not win.sessions.offer_recovery()  # nothing to offer: the file holds that work
    assert not recovery.exists()


def test_start_restores_the_last_session_and_the_geometry(qtbot, settings_dir, tmp_path):
    win = make_window(qtbot)
    win.sessions.start()
    decorate(qtbot, win)
    path = tmp_path / "last.springlab.json"
    assert win.sessions.save_to(path)
    win.seed_dock.hide()
    geometry = bytes(win.saveGeometry().data())
    expected = capture(win)
    assert win.close()

    again = make_window(qtbot)
    restored = []
    # The offscreen screen is 800 px wide, smaller than the window: Qt clamps what it restores,
    # so check the saved geometry is what start() hands to Qt, and the dock layout really comes back.
    again.restoreGeometry = lambda data: restored.append(bytes(data.data())) or True
    assert again.seed_dock.isVisibleTo(again)
    again.sessions.start()
    settle(qtbot, again)
    assert restored == [geometry]
    assert not again.seed_dock.isVisibleTo(again)
    assert again.sessions.path == path.resolve()
    assert capture(again).seeds == expected.seeds and capture(again).oscillator == expected.oscillator
    again.sessions.started = False


def test_closing_asks_about_unsaved_changes(qtbot, settings_dir):
    win = make_window(qtbot, answers=["cancel", "discard"])
    win.sessions.start()
    win.state.update(k=5.0)
    assert win.sessions.autosave_now()
    assert not win.close()
    assert win.isVisible() and win.sessions.recovery_file.exists()
    assert win.close()
    assert not win.isVisible()
    assert not win.sessions.recovery_file.exists()  # a clean exit leaves no recovery file


def test_opening_a_session_with_a_new_law_and_constants_applies_it_at_once(qtbot, tmp_path, settings_dir):
    writer = make_window(qtbot)
    assert writer.apply_laws(spring="k*x + eps*x**3 + 0.0317*x**5")
    assert writer.state.set_value("eps", 0.4)
    path = tmp_path / "law.springlab.json"
    assert writer.sessions.save_to(path)
    win = make_window(qtbot)
    assert win.sessions.open_path(path)  # nothing to compile first, no dialog
    assert win.state.oscillator.spring == "k*x + eps*x**3 + 0.0317*x**5"
    assert win.state.oscillator.constants == {"eps": 0.4}
    assert win.parameter_panel.spin_boxes["eps"].value() == 0.4
    assert not win.sessions.errors
