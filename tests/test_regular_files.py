"""Only regular files are opened or replaced: named pipes, folders, sockets and devices are refused at once.

Each test that could block on a named pipe if the check regressed runs either in a
subprocess with a timeout or under ``unblock_after``, which writes to the pipe after a
few seconds so a blocked read returns and the test fails instead of hanging.
"""

from __future__ import annotations

import contextlib
import os
import socket
import stat
import subprocess
import sys
import threading
from pathlib import Path

import pytest

from springlab.app.files import session_io
from springlab.app.files.session_file import APP_LIMITS
from springlab.regular_files import NotRegularFileError, check_regular, check_target, open_regular
from springlab.session import read_session

ROOT = Path(__file__).resolve().parent.parent
VALID = Path(__file__).parent / "data" / "broken_sessions" / "valid.springlab.json"
#: Longer than any refusal takes; a blocked open waits for ever.
DEADLINE_S = 60.0


@contextlib.contextmanager
def unblock_after(fifo: Path, seconds: float = 5.0):
    """If the body is still running after ``seconds``, write to ``fifo`` so a blocked reader returns.

    Yields a list that holds True when that was needed: a regression, which the test asserts against.
    """
    done = threading.Event()
    needed: list[bool] = []

    def rescue() -> None:
        if done.wait(seconds):
            return
        try:
            fd = os.open(fifo, os.O_WRONLY | os.O_NONBLOCK)  # succeeds only if someone is reading
        except OSError:
            return
        needed.append(True)
        with contextlib.suppress(OSError):
            os.write(fd, b"{}")
        os.close(fd)

    thread = threading.Thread(target=rescue, daemon=True)
    thread.start()
    try:
        yield needed
    finally:
        done.set()
        thread.join()


@pytest.fixture
def fifo(tmp_path) -> Path:
    path = tmp_path / "s.springlab.json"
    os.mkfifo(path)
    return path


@pytest.fixture
def unix_socket(tmp_path):
    path = tmp_path / "sock.springlab.json"
    server = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
    try:
        server.bind(str(path))
    except OSError as error:  # a path too long for AF_UNIX on this machine
        server.close()
        pytest.fail(f"cannot bind a unix socket at {path}: {error}")
    yield path
    server.close()


def run_cli(*args: str, cwd: Path) -> subprocess.CompletedProcess:
    env = dict(os.environ)
    env["PYTHONPATH"] = str(ROOT) + os.pathsep + env.get("PYTHONPATH", "")
    env["QT_QPA_PLATFORM"] = "offscreen"
    return subprocess.run([sys.executable, "-m", "springlab", *args], cwd=cwd, env=env,
                          capture_output=True, text=True, timeout=DEADLINE_S)


def test_the_refusal_names_the_file_and_what_it_is(fifo, tmp_path):
    with pytest.raises(NotRegularFileError) as caught:
        check_regular(fifo)
    assert str(caught.value) == ("s.springlab.json is not a regular file (it is a named pipe): "
                                 "SpringLab opens only session files")
    with pytest.raises(NotRegularFileError, match=r"it is a folder"):
        check_regular(tmp_path)
    with pytest.raises(NotRegularFileError, match=r"null is not a regular file \(it is a character device\)"):
        check_target(os.devnull)
    check_target(tmp_path / "new.png")  # a missing target is fine: it will be created
    with pytest.raises(FileNotFoundError):
        check_regular(tmp_path / "gone.springlab.json")


def test_a_socket_is_refused(unix_socket):
    with pytest.raises(NotRegularFileError, match="it is a socket"):
        open_regular(unix_socket)


def test_read_session_refuses_a_named_pipe_without_blocking(fifo):
    with unblock_after(fifo) as needed, pytest.raises(NotRegularFileError, match="named pipe"):
        read_session(fifo, APP_LIMITS)
    assert not needed, "read_session blocked on the named pipe"


def test_open_regular_refuses_a_pipe_swapped_in_after_the_check(fifo, tmp_path, monkeypatch):
    """The stat passes (a regular file), then the path is a pipe: the O_NONBLOCK open and fstat still refuse."""
    import springlab.regular_files as regular_files

    monkeypatch.setattr(regular_files, "check_regular", lambda path, purpose="": None)
    with unblock_after(fifo) as needed, pytest.raises(NotRegularFileError, match="named pipe"):
        open_regular(fifo)
    assert not needed


def test_open_regular_reads_a_regular_file_normally():
    with open_regular(VALID) as handle:
        assert handle.read() == VALID.read_bytes()


@pytest.mark.parametrize("kind", ["fifo", "folder", "socket"])
def test_atomic_write_never_replaces_what_is_not_a_regular_file(tmp_path, kind, unix_socket):
    target = {"fifo": tmp_path / "out.png", "folder": tmp_path / "out.png", "socket": unix_socket}[kind]
    if kind == "fifo":
        os.mkfifo(target)
    elif kind == "folder":
        target.mkdir()
    mode = target.stat().st_mode
    with pytest.raises(NotRegularFileError):
        session_io.atomic_write(target, b"data")
    assert target.stat().st_mode == mode  # still the pipe, folder or socket it was
    assert [p.name for p in tmp_path.iterdir() if p.name.endswith(".tmp")] == []


def test_export_from_a_named_pipe_session_refuses_at_once(fifo, tmp_path):
    result = run_cli("export", "--session", fifo.name, "--png", "o.png", cwd=tmp_path)
    assert result.returncode == 2
    assert result.stderr.strip() == ("springlab: s.springlab.json is not a regular file (it is a named pipe): "
                                     "SpringLab opens only session files")
    assert not (tmp_path / "o.png").exists()


def test_the_app_refuses_a_named_pipe_session_before_any_window(fifo, tmp_path):
    result = run_cli(fifo.name, cwd=tmp_path)
    assert result.returncode == 2 and "is not a regular file (it is a named pipe)" in result.stderr


@pytest.mark.parametrize("option", ["--png", "--svg", "--csv"])
def test_export_refuses_a_pipe_a_folder_and_a_socket_as_targets(tmp_path, option, unix_socket):
    os.mkfifo(tmp_path / "pipe.out")
    (tmp_path / "folder.out").mkdir()
    for target, kind in (("pipe.out", "a named pipe"), ("folder.out", "a folder"),
                         (str(unix_socket), "a socket")):
        result = run_cli("export", "--preset", "damped", option, target, cwd=tmp_path)
        assert result.returncode == 2, result.stderr
        name = Path(target).name
        assert result.stderr.strip() == (f"springlab: {name} is not a regular file (it is {kind}): "
                                         "SpringLab writes only regular files")
    assert stat.S_ISFIFO((tmp_path / "pipe.out").stat().st_mode)
    assert (tmp_path / "folder.out").is_dir()


# -- the window ----------------------------------------------------------------------
@pytest.fixture
def controller(qtbot, settings_dir):
    from springlab.app import MainWindow

    win = MainWindow()
    qtbot.addWidget(win)
    ctl = win.sessions
    ctl.errors = []
    ctl.show_error = lambda title, text: ctl.errors.append(text)
    ctl.ask_restore = lambda what: pytest.fail(f"unexpected recovery prompt for {what}")
    yield ctl
    ctl.started = False


def test_file_open_of_a_named_pipe_shows_one_message_and_changes_nothing(controller, fifo):
    with unblock_after(fifo) as needed:
        assert not controller.open_path(fifo)
    assert not needed, "File ▸ Open blocked on the named pipe"
    assert controller.errors == ["s.springlab.json is not a regular file (it is a named pipe): SpringLab opens "
                                 "only session files\n\nThe current session is unchanged."]
    assert controller.path is None


def test_a_named_pipe_in_the_recent_list_is_refused(controller, fifo):
    session_io.add_recent(controller.settings, fifo)
    controller.window.sessions.recent_menu.aboutToShow.emit()
    entry = next(a for a in controller.window.sessions.recent_menu.actions() if a.text().endswith("s.springlab.json"))
    with unblock_after(fifo) as needed:
        entry.trigger()
    assert not needed and "named pipe" in controller.errors[-1]


def test_a_named_pipe_as_the_last_session_is_skipped_at_start(controller, fifo, caplog):
    controller.settings.setValue(session_io.LAST_KEY, str(fifo))
    with unblock_after(fifo) as needed, caplog.at_level("WARNING"):
        controller.start()
    assert not needed, "start blocked on the last session, a named pipe"
    assert controller.path is None and not controller.errors
    assert any("named pipe" in record.getMessage() for record in caplog.records)


def test_a_named_pipe_recovery_file_is_not_read(controller, settings_dir, caplog):
    folder = session_io.recovery_dir(controller.settings)
    folder.mkdir(parents=True)
    pipe = folder / "1-abcdef12.springlab.json"
    os.mkfifo(pipe)
    with unblock_after(pipe) as needed:
        assert not controller.offer_recovery()
    assert not needed


def test_settings_that_are_a_named_pipe_give_defaults(qtbot, settings_dir, caplog):
    ini = settings_dir / "SpringLab" / "SpringLab.ini"
    ini.parent.mkdir(parents=True)
    os.mkfifo(ini)
    with unblock_after(ini) as needed, caplog.at_level("WARNING"):
        settings = session_io.open_settings()
        assert session_io.recent_files(settings) == []
    assert not needed
    assert Path(settings.fileName()) != ini
    assert any("SpringLab keeps its settings only in a regular file" in r.getMessage() for r in caplog.records)


def test_the_whole_app_starts_with_a_named_pipe_as_its_last_session(tmp_path):
    """The user's report: with a pipe as the last session, ``springlab`` never showed a window."""
    fifo = tmp_path / "last.springlab.json"
    os.mkfifo(fifo)
    script = f"""
import sys
from PySide6.QtCore import QSettings, QTimer
QSettings.setPath(QSettings.Format.IniFormat, QSettings.Scope.UserScope, {str(tmp_path / 'settings')!r})
from springlab.app.files import session_io
from springlab.app.files.session_io import open_settings
settings = open_settings()
settings.setValue(session_io.LAST_KEY, {str(fifo)!r})
settings.sync()
import springlab.cli as cli
from PySide6.QtWidgets import QApplication
cli._application()
def shown():
    window = next(w for w in QApplication.topLevelWidgets() if w.objectName() == "main_window")
    print("shown", window.isVisible(), flush=True)
    window.sessions.started = False
    QApplication.quit()
QTimer.singleShot(500, shown)
sys.exit(cli.main([]))
"""
    env = dict(os.environ, QT_QPA_PLATFORM="offscreen")
    env["PYTHONPATH"] = str(ROOT) + os.pathsep + env.get("PYTHONPATH", "")
    result = subprocess.run([sys.executable, "-c", script], env=env, capture_output=True, text=True,
                            timeout=DEADLINE_S)
    assert result.returncode == 0, result.stderr
    assert "shown True" in result.stdout
