"""A settings file holding garbage never stops the app: each value of the wrong type is ignored with a warning.

Every case in ``tests/data/broken_settings/`` becomes the user's settings file, and a window's
session controller starts against it as the app's ``main`` does: it must not raise, it must
warn (in the log) about what it ignored, and the window must keep its default layout.
"""

from __future__ import annotations

import json
import logging
import shutil
from pathlib import Path

import pytest

from springlab.app import MainWindow
from springlab.app.files import session_io

CORPUS = Path(__file__).parent / "data" / "broken_settings"
EXPECTED: dict[str, str] = json.loads((CORPUS / "expected.json").read_text("utf-8"))


def test_the_corpus_is_covered():
    assert sorted(p.name for p in CORPUS.glob("*.ini")) == sorted(EXPECTED)


@pytest.mark.parametrize("name", sorted(EXPECTED))
def test_the_window_starts_with_defaults_on_a_broken_settings_file(qtbot, settings_dir, caplog, name):
    ini = settings_dir / "SpringLab" / "SpringLab.ini"
    ini.parent.mkdir(parents=True)
    shutil.copyfile(CORPUS / name, ini)
    win = MainWindow()
    qtbot.addWidget(win)
    ctl = win.sessions
    errors: list[str] = []
    ctl.show_error = lambda title, text: errors.append(text)
    ctl.ask_restore = lambda what: pytest.fail(f"unexpected recovery prompt for {what}")
    layout = bytes(win.saveState().data())
    with caplog.at_level(logging.WARNING):
        ctl.start()
    try:
        assert bytes(win.saveState().data()) == layout  # nothing garbled was restored
        win.show()
        qtbot.waitExposed(win)
        warnings = [r.getMessage() for r in caplog.records if r.levelno >= logging.WARNING]
        if EXPECTED[name]:
            assert any(EXPECTED[name] in w for w in warnings), warnings
        assert win.parameter_dock.isVisibleTo(win) and win.seed_dock.isVisibleTo(win)
        assert ctl.path is None and not errors
    finally:
        ctl.started = False


def test_every_reader_returns_its_default_for_the_wrong_type(settings_dir, caplog):
    settings = session_io.open_settings()
    settings.setValue(session_io.LAST_KEY, ["a", "b"])
    settings.setValue(session_io.GEOMETRY_KEY, "hello")
    settings.setValue(session_io.RECENT_KEY, 42)
    with caplog.at_level(logging.WARNING):
        assert session_io.read_text(settings, session_io.LAST_KEY) == ""
        assert session_io.read_bytes(settings, session_io.GEOMETRY_KEY) is None
        assert session_io.recent_files(settings) == []
    assert len([r for r in caplog.records if r.levelno == logging.WARNING]) == 3


def test_a_recent_list_keeps_its_paths_and_drops_what_is_not_one(settings_dir, caplog):
    settings = session_io.open_settings()
    settings.setValue(session_io.RECENT_KEY, ["/a.springlab.json", 7, "/b.springlab.json"])
    with caplog.at_level(logging.WARNING):
        assert session_io.recent_files(settings) == ["/a.springlab.json", "/b.springlab.json"]
    assert any("not paths" in r.getMessage() for r in caplog.records)


def test_a_settings_folder_that_is_a_file_starts_with_defaults_and_says_so(qtbot, settings_dir, caplog):
    settings_dir.mkdir(parents=True, exist_ok=True)
    (settings_dir / "SpringLab").write_text("not a folder", "utf-8")
    win = MainWindow()
    qtbot.addWidget(win)
    ctl = win.sessions
    errors: list[str] = []
    ctl.show_error = lambda title, text: errors.append(text)
    with caplog.at_level(logging.WARNING):
        ctl.start()
    try:
        warnings = [r.getMessage() for r in caplog.records if r.levelno >= logging.WARNING]
        assert any("is not a folder (it is a regular file)" in w and "using defaults" in w for w in warnings), warnings
        assert ctl.path is None and not errors
        win.seeds.add(0.5, 0.5)
        assert ctl.autosave_now()  # the work of this run is still protected, in the stand-in folder
        assert (settings_dir / "SpringLab").read_text("utf-8") == "not a folder"
    finally:
        ctl.started = False
        ctl.clear_recovery()


def test_a_path_holding_a_nul_is_refused_in_words_by_every_file_check(tmp_path):
    from springlab.app.files.session_io import remove_stale_temporaries
    from springlab.regular_files import BadPathError, check_regular, check_target, open_regular

    bad = str(tmp_path / "a\0b.springlab.json")
    for check in (check_regular, check_target, open_regular):
        with pytest.raises(BadPathError, match="holds a NUL character"):
            check(bad)
    assert remove_stale_temporaries([bad, str(tmp_path)]) == []
