"""Windows never destroy each other's work: recovery files per window under a live lock, saves that
notice another program's change, leftovers of a crashed save removed, and a failed autosave shown.

Other windows are real: a second ``MainWindow`` in this process, and a separate Python
process that holds a recovery lock (alive, then killed with SIGKILL, as a crash would).
"""

from __future__ import annotations

import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from springlab.app import MainWindow
from springlab.app.files import session_io
from springlab.app.files.recovery import find_orphans
from springlab.app.files.session_file import capture

ROOT = Path(__file__).resolve().parent.parent
VALID = Path(__file__).parent / "data" / "broken_sessions" / "valid.springlab.json"

HOLDER = """
import shutil, sys, time
from pathlib import Path
from springlab.app.files.recovery import InstanceRecovery
recovery = InstanceRecovery(Path(sys.argv[1]))
recovery.claim()
shutil.copyfile(sys.argv[2], recovery.file)
recovery.source_file.write_text("")
print(recovery.instance, flush=True)
time.sleep(300)
"""


def make_window(qtbot, restore=None):
    win = MainWindow()
    qtbot.addWidget(win)
    ctl = win.sessions
    ctl.errors = []
    ctl.offers = []
    ctl.show_error = lambda title, text: ctl.errors.append(text)

    def ask_restore(what):
        ctl.offers.append(what)
        assert restore is not None, f"unexpected recovery prompt for {what}"
        return restore

    ctl.ask_restore = ask_restore
    ctl.ask_unsaved = lambda: "discard"
    return win


@pytest.fixture
def holder(settings_dir):
    """Another SpringLab process with unsaved work: its recovery file, under its live lock."""
    folder = session_io.recovery_dir(session_io.open_settings())
    env = dict(os.environ)
    env["PYTHONPATH"] = str(ROOT) + os.pathsep + env.get("PYTHONPATH", "")
    process = subprocess.Popen([sys.executable, "-c", HOLDER, str(folder), str(VALID)], env=env,
                               stdout=subprocess.PIPE, text=True)
    instance = process.stdout.readline().strip()
    assert instance, "the holder process did not start"
    yield process, folder / f"{instance}.springlab.json"
    if process.poll() is None:
        process.kill()
    process.wait(timeout=30)


def test_two_windows_keep_separate_recovery_files(qtbot, settings_dir):
    first, second = make_window(qtbot), make_window(qtbot)
    first.state.update(b=0.41)
    second.state.update(b=0.42)
    assert first.sessions.autosave_now() and second.sessions.autosave_now()
    assert first.sessions.recovery_file != second.sessions.recovery_file
    third = make_window(qtbot)
    third.sessions.start()  # both owners are alive: nothing is offered, nothing deleted
    assert third.sessions.offers == []
    assert first.sessions.recovery_file.exists() and second.sessions.recovery_file.exists()
    second.sessions.started = True
    second.installEventFilter(second.sessions)
    assert second.close()  # a clean close removes its own file only
    assert not second.sessions.recovery_file.exists()
    assert first.sessions.recovery_file.exists()
    third.sessions.started = False


def test_a_live_process_work_is_never_offered_nor_deleted(qtbot, settings_dir, holder):
    _process, live_file = holder
    win = make_window(qtbot, restore=False)
    win.sessions.start()
    assert win.sessions.offers == []
    assert live_file.exists()
    win.state.update(k=2.5)
    assert win.sessions.autosave_now()
    win.sessions.started = False


def test_declining_an_orphan_keeps_the_live_process_work(qtbot, settings_dir, holder):
    from sessions_support import abandon_recovery

    _process, live_file = holder
    crashed = make_window(qtbot)
    crashed.state.update(b=0.37)
    assert crashed.sessions.autosave_now()
    orphan_file = crashed.sessions.recovery_file
    abandon_recovery(crashed.sessions)

    win = make_window(qtbot, restore=False)
    win.sessions.start()
    assert win.sessions.offers == ["an unsaved session"]  # the dead window's work only
    assert not orphan_file.exists()
    assert live_file.exists()
    win.sessions.started = False


def test_work_of_a_killed_process_is_offered_back(qtbot, settings_dir, holder):
    process, recovered_file = holder
    process.send_signal(signal.SIGKILL)
    process.wait(timeout=30)
    assert recovered_file.with_suffix("").with_suffix(".lock").exists()  # a crash leaves its lock behind
    win = make_window(qtbot, restore=True)
    win.sessions.start()
    assert win.sessions.offers == ["an unsaved session"]
    assert win.state.oscillator.b == pytest.approx(0.1) and win.sessions.dirty
    assert not recovered_file.exists() and win.sessions.recovery_file.exists()
    win.sessions.started = False


def test_an_orphan_is_offered_by_one_window_only(qtbot, settings_dir):
    from sessions_support import abandon_recovery

    crashed = make_window(qtbot)
    crashed.state.update(b=0.33)
    assert crashed.sessions.autosave_now()
    folder = crashed.sessions.recovery.directory
    abandon_recovery(crashed.sessions)
    held = find_orphans(folder)
    assert len(held) == 1
    assert find_orphans(folder) == []  # while one start offers it, another does not
    held[0].release()
    assert len(find_orphans(folder)) == 1


# -- saving over a file another program changed ------------------------------------------
def test_saving_over_a_file_changed_on_disk_asks_first(qtbot, settings_dir, tmp_path):
    win = make_window(qtbot)
    path = tmp_path / "shared.springlab.json"
    shutil.copyfile(VALID, path)
    assert win.sessions.open_path(path)
    asked: list[str] = []
    answers = [False, True]
    win.sessions.ask_overwrite_changed = lambda name: asked.append(name) or answers.pop(0)

    win.state.update(b=0.5)
    assert win.sessions.save()  # unchanged on disk: no question
    assert asked == []

    edited = path.read_text("utf-8").replace('"b": 0.5', '"b": 0.25')
    path.write_text(edited, "utf-8")
    os.utime(path, ns=(time.time_ns() + 5_000_000_000,) * 2)
    win.state.update(b=0.75)
    assert not win.sessions.save()  # refused: the other program's change stays
    assert asked == ["shared.springlab.json"] and path.read_text("utf-8") == edited
    assert win.sessions.dirty
    assert win.sessions.save()  # asked again, and this time replaced
    assert len(asked) == 2 and '"b": 0.75' in path.read_text("utf-8")


def test_a_touched_file_with_the_same_content_saves_without_asking(qtbot, settings_dir, tmp_path):
    win = make_window(qtbot)
    path = tmp_path / "touched.springlab.json"
    assert win.sessions.save_to(path)
    os.utime(path, ns=(time.time_ns() + 5_000_000_000,) * 2)
    win.sessions.ask_overwrite_changed = lambda name: pytest.fail("asked about an unchanged file")
    win.state.update(k=1.5)
    assert win.sessions.save()


# -- leftovers of a save that crashed -------------------------------------------------------
def test_stale_temporary_files_are_removed_at_start_and_only_ours(qtbot, settings_dir, tmp_path):
    from sessions_support import dead_pid

    win = make_window(qtbot)
    saved = tmp_path / "work" / "lesson.springlab.json"
    saved.parent.mkdir()
    assert win.sessions.save_to(saved)
    folder = saved.parent
    old = time.time() - 600
    dead, alive = dead_pid(), os.getppid()
    crashed = folder / f".lesson.springlab.json.{dead}.ab12cd34.tmp"
    young = folder / f".lesson.springlab.json.{dead}.zz99yy88.tmp"
    running = folder / f".lesson.springlab.json.{alive}.qq11ww22.tmp"
    foreign = folder / ".lesson.springlab.json.swp"
    other_pattern = folder / f".notes.{dead}.tmp"
    for path in (crashed, young, running, foreign, other_pattern):
        path.write_bytes(b"partial")
    for path in (crashed, running, foreign, other_pattern):
        os.utime(path, (old, old))

    again = make_window(qtbot)
    again.sessions.start()
    assert not crashed.exists()  # a dead process's, ten minutes old
    assert young.exists()  # under a minute old: perhaps a save still in progress
    assert running.exists()  # its process still runs
    assert foreign.exists() and other_pattern.exists()  # not names SpringLab writes
    assert saved.exists()
    again.sessions.started = False


def test_atomic_write_names_its_temporary_file_with_its_pid(tmp_path, monkeypatch):
    seen: list[str] = []
    real_replace = os.replace

    def spy(source, target):
        seen.append(Path(source).name)
        real_replace(source, target)

    monkeypatch.setattr(os, "replace", spy)
    session_io.atomic_write(tmp_path / "a.springlab.json", b"{}")
    assert session_io.temporary_name_pattern().match(seen[0])["pid"] == str(os.getpid())


# -- a failed autosave ------------------------------------------------------------------------
def test_a_failed_autosave_shows_a_banner_until_a_save_succeeds(qtbot, settings_dir, tmp_path):
    win = make_window(qtbot)
    win.show()
    qtbot.waitExposed(win)
    blocked = session_io.recovery_dir(win.sessions.settings)
    blocked.parent.mkdir(parents=True, exist_ok=True)
    blocked.write_text("a file where the recovery folder should be")
    win.state.update(b=0.44)
    assert not win.sessions.autosave_now()
    banner = win.sessions.autosave_banner
    assert banner.isVisible() and "Autosave failed" in banner.text()
    qtbot.wait(7000)  # longer than a status-bar message lasts
    assert banner.isVisible()
    win.state.update(b=0.45)
    assert not win.sessions.autosave_now()
    assert banner.isVisible()
    assert win.sessions.save_to(tmp_path / "kept.springlab.json")
    assert not banner.isVisible()
    assert capture(win).oscillator.b == 0.45


def test_the_single_recovery_file_of_an_older_version_is_offered_once(qtbot, settings_dir, tmp_path):
    settings = session_io.open_settings()
    legacy = Path(settings.fileName()).parent / "recovery.springlab.json"
    legacy.parent.mkdir(parents=True, exist_ok=True)
    shutil.copyfile(VALID, legacy)
    source = tmp_path / "lesson.springlab.json"
    settings.setValue(session_io.LEGACY_SOURCE_KEY, str(source))
    settings.sync()
    win = make_window(qtbot, restore=True)
    win.sessions.start()
    assert win.sessions.offers == ["unsaved changes to lesson.springlab.json"]
    assert win.state.oscillator.b == pytest.approx(0.1) and win.sessions.dirty
    assert win.sessions.path == source
    assert not legacy.exists() and win.sessions.recovery_file.exists()
    assert win.sessions.settings.value(session_io.LEGACY_SOURCE_KEY) is None
    again = make_window(qtbot)
    again.sessions.start()  # offered once: nothing now (the first window's own file is live)
    assert again.sessions.offers == []
    win.sessions.started = again.sessions.started = False
