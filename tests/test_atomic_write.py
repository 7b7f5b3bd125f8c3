"""Atomic writes: a failure at any step, or Ctrl-C while the pieces are made, keeps the old file, leaves no
temporary one, and names the file the user chose."""

from __future__ import annotations

import os

import pytest
from test_session_window import make_window, settle

from springlab.app.files import session_io


@pytest.fixture
def window(qtbot, settings_dir):
    return make_window(qtbot)


def test_a_failed_save_keeps_the_old_file(qtbot, window, tmp_path, monkeypatch):
    path = tmp_path / "keep.springlab.json"
    assert window.sessions.save_to(path)
    old = path.read_bytes()
    window.state.update(b=1.25)
    settle(qtbot, window)

    def broken_replace(src, dst):
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(os, "replace", broken_replace)
    assert not window.sessions.save_to(path)
    assert path.read_bytes() == old
    assert sorted(p.name for p in tmp_path.iterdir()) == ["keep.springlab.json", "settings"]  # no temp file left
    assert "No space left on device" in window.sessions.errors[0]
    assert window.sessions.dirty


@pytest.mark.parametrize("step", ["create", "chmod", "replace"])
def test_a_failed_write_names_the_users_file_not_the_temporary_one(tmp_path, monkeypatch, step):
    """A read-only folder fails at creating the temporary file, a full disk at writing or renaming it: the error
    names the file the user chose, and no temporary file is left."""
    path = tmp_path / "new.png"
    real = {"create": os.open, "chmod": os.chmod, "replace": os.replace}[step]

    def failing(name, *args, **kwargs):
        if str(name).endswith(".tmp"):
            raise OSError(30, "Read-only file system", str(name))
        return real(name, *args, **kwargs)

    monkeypatch.setattr(os, {"create": "open", "chmod": "chmod", "replace": "replace"}[step], failing)
    with pytest.raises(OSError) as caught:
        session_io.atomic_write(path, b"picture")
    monkeypatch.undo()
    assert caught.value.filename == str(path), caught.value
    assert caught.value.strerror == "Read-only file system" and ".tmp" not in str(caught.value)
    assert list(tmp_path.iterdir()) == []


def test_a_write_that_fails_halfway_leaves_the_old_file(tmp_path, monkeypatch):
    path = tmp_path / "data.json"
    session_io.atomic_write(path, b"old contents")

    def failing_fsync(fd):
        raise OSError(5, "Input/output error")

    monkeypatch.setattr(os, "fsync", failing_fsync)
    with pytest.raises(OSError, match="Input/output error"):
        session_io.atomic_write(path, b"new contents that never land")
    assert path.read_bytes() == b"old contents"
    assert [p.name for p in tmp_path.iterdir()] == ["data.json"]


def test_atomic_write_keeps_the_file_mode(tmp_path):
    path = tmp_path / "shared.json"
    path.write_bytes(b"x")
    path.chmod(0o640)
    session_io.atomic_write(path, b"y")
    assert path.read_bytes() == b"y" and (path.stat().st_mode & 0o777) == 0o640


def test_ctrl_c_while_the_pieces_are_made_keeps_the_old_file(tmp_path):
    path = tmp_path / "data.csv"
    session_io.atomic_write(path, b"old contents")

    def pieces():
        yield b"new "
        raise KeyboardInterrupt  # as stop_if_interrupted raises between two pieces

    with pytest.raises(KeyboardInterrupt):
        session_io.atomic_write(path, pieces())
    assert path.read_bytes() == b"old contents"
    assert [p.name for p in tmp_path.iterdir()] == ["data.csv"]
    session_io.atomic_write(path, (piece for piece in (b"new ", b"contents")))
    assert path.read_bytes() == b"new contents"
