"""No start can be made to fail by what a previous run left: the last session, a recovery file, or
another window's save of the same file; and a write that cannot encode the session says so.

Every broken session of the corpus is tried as the last session and as a recovery file.
"""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import pytest
from sessions_support import abandon_recovery
from test_session_instances import make_window

from springlab.app.files import session_file, session_io
from springlab.app.files.recovery import find_orphans
from springlab.app.state.presets import DEFAULT_PRESET
from springlab.session import dumps

CORPUS = Path(__file__).parent / "data" / "broken_sessions"
EXPECTED: dict[str, str] = json.loads((CORPUS / "expected.json").read_text("utf-8"))


@pytest.mark.parametrize("name", sorted(EXPECTED))
def test_a_broken_last_session_never_stops_a_start(qtbot, settings_dir, tmp_path, name):
    last = tmp_path / name
    shutil.copyfile(CORPUS / name, last)
    session_io.open_settings().setValue(session_io.LAST_KEY, str(last))
    win = make_window(qtbot)
    win.sessions.start()
    try:
        assert len(win.sessions.errors) == 1 and EXPECTED[name] in win.sessions.errors[0]
        assert win.sessions.path is None and win.state.oscillator == DEFAULT_PRESET.oscillator
    finally:
        win.sessions.started = False


@pytest.mark.parametrize("name", sorted(EXPECTED))
def test_a_broken_recovery_file_is_set_aside_once_and_never_offered(qtbot, settings_dir, name):
    crashed = make_window(qtbot)
    crashed.state.update(b=0.33)
    assert crashed.sessions.autosave_now()
    orphan = crashed.sessions.recovery_file
    shutil.copyfile(CORPUS / name, orphan)
    abandon_recovery(crashed.sessions)

    win = make_window(qtbot)  # any recovery prompt fails the test: a broken file is not offered
    win.sessions.start()
    try:
        assert len(win.sessions.errors) == 1, win.sessions.errors
        assert EXPECTED[name] in win.sessions.errors[0] and "will not be offered again" in win.sessions.errors[0]
        assert win.state.oscillator == DEFAULT_PRESET.oscillator
        kept = orphan.with_name(orphan.name.replace(".springlab.json", ".unusable.springlab.json"))
        assert not orphan.exists() and kept.read_bytes() == (CORPUS / name).read_bytes()
        assert find_orphans(orphan.parent) == []
    finally:
        win.sessions.started = False
    again = make_window(qtbot)
    again.sessions.start()
    assert again.sessions.errors == []
    again.sessions.started = False


def test_another_windows_later_save_of_the_file_does_not_discard_the_autosave(qtbot, settings_dir, tmp_path):
    """A opens, edits, autosaves; B opens the same file, edits, saves (a newer file); A is killed."""
    path = tmp_path / "lesson.springlab.json"
    shutil.copyfile(CORPUS / "valid.springlab.json", path)
    a, b = make_window(qtbot), make_window(qtbot)
    assert a.sessions.open_path(path)
    a.state.update(k=4.25)
    assert a.sessions.autosave_now()
    orphan = a.sessions.recovery_file
    assert b.sessions.open_path(path)
    b.state.update(m=3.5)
    assert b.sessions.save()
    assert path.stat().st_mtime >= orphan.stat().st_mtime  # the file is newer than A's autosave
    abandon_recovery(a.sessions)

    c = make_window(qtbot, restore=True)
    c.sessions.start()
    try:
        assert c.sessions.offers == ["unsaved changes to lesson.springlab.json"]
        assert c.state.oscillator.k == 4.25 and c.state.oscillator.m == 1.0 and c.sessions.dirty
        assert not orphan.exists() and c.sessions.recovery_file.exists()
    finally:
        c.sessions.started = False


def test_an_autosave_that_the_file_already_holds_is_removed_without_asking(qtbot, settings_dir, tmp_path):
    path = tmp_path / "lesson.springlab.json"
    shutil.copyfile(CORPUS / "valid.springlab.json", path)
    a = make_window(qtbot)
    assert a.sessions.open_path(path)
    a.state.update(k=4.25)
    assert a.sessions.autosave_now()
    orphan = a.sessions.recovery_file
    path.write_text(dumps(session_file.capture(a)), "utf-8")  # the same work, saved by another window
    abandon_recovery(a.sessions)
    c = make_window(qtbot)  # a prompt would fail the test
    c.sessions.start()
    assert not orphan.exists() and c.sessions.errors == []
    c.sessions.started = False


def test_a_session_text_that_cannot_be_encoded_fails_the_save_and_the_autosave_in_words(
        qtbot, settings_dir, tmp_path, monkeypatch):
    win = make_window(qtbot)
    win.state.update(b=0.21)
    real_capture = session_file.capture
    monkeypatch.setattr(session_file, "capture",
                        lambda window: real_capture(window).__class__(
                            **{**real_capture(window).__dict__, "preset": "\ud800"}))
    assert not win.sessions.autosave_now()
    assert win.sessions.autosave_failing and "cannot be written as UTF-8" in win.sessions.autosave_banner.text()
    target = tmp_path / "out.springlab.json"
    assert not win.sessions.save_to(target)
    assert "cannot be written as UTF-8 (character U+D800)" in win.sessions.errors[-1] and not target.exists()
    assert list(tmp_path.iterdir()) == [settings_dir]


def test_from_the_desktop_a_refused_file_is_reported_in_the_window(monkeypatch, capsys):
    """Started by the desktop entry (no terminal), a refused file opened nothing and said nothing anywhere seen."""
    import springlab.cli as cli

    started = []
    monkeypatch.setattr(cli, "_run_app", lambda path, preset, refused=False: started.append((path, refused)) or 0)
    bad = str(CORPUS / "negative_mass.springlab.json")
    assert cli.main(["--desktop", bad]) == 0
    assert started == [(bad, True)]
    assert capsys.readouterr().err.count("oscillator.m: must") == 1  # the line for a journal, too
    assert cli.main([bad]) == 2 and len(started) == 1  # from a terminal: one line and status 2, as ever
    assert cli.main(["--desktop", str(CORPUS / "valid.springlab.json")]) == 0
    assert started[-1] == (str(CORPUS / "valid.springlab.json"), False)


def test_the_window_says_why_the_file_was_refused_over_the_last_session(qtbot, settings_dir, tmp_path):
    from springlab.cli import start_window

    last = tmp_path / "last.springlab.json"
    shutil.copyfile(CORPUS / "valid.springlab.json", last)
    session_io.open_settings().setValue(session_io.LAST_KEY, str(last))
    win = make_window(qtbot)
    start_window(win, str(CORPUS / "negative_mass.springlab.json"), None, refused=True)
    try:
        qtbot.waitUntil(lambda: bool(win.sessions.errors), timeout=5_000)
        assert win.isVisible()
        (message,) = win.sessions.errors
        assert "negative_mass.springlab.json" in message and EXPECTED["negative_mass.springlab.json"] in message
        assert win.sessions.path == last.resolve()  # the last session, as it was
        assert not win.sessions.dirty
    finally:
        win.sessions.started = False
