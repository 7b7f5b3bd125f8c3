"""A missing X11 library gives one message naming it and its Debian package, not Qt's abort.

The broken machine is made for real: a copy of PySide6's xcb plugin whose Qt library
(libQt6XcbQpa) asks for two libraries under names no system has (one letter changed in
libxcb-icccm.so.4 and libxcb-keysyms.so.1), so the dynamic loader fails on it exactly as on
a desktop that lacks libxcb-icccm4 and libxcb-keysyms1. Qt is pointed at the copy with its
own ``QT_QPA_PLATFORM_PLUGIN_PATH``.
"""

from __future__ import annotations

import importlib.util
import os
import subprocess
import sys
import time
from pathlib import Path

import pytest

from springlab import qt_platform

ROOT = Path(__file__).resolve().parent.parent
QT = Path(importlib.util.find_spec("PySide6").origin).parent / "Qt"
RENAMED = {b"libxcb-icccm.so.4": b"libxcb-iccXm.so.4", b"libxcb-keysyms.so.1": b"libxcb-keysXms.so.1"}


@pytest.fixture
def broken_plugins(tmp_path) -> Path:
    """A platforms folder whose xcb plugin cannot load: two of its libraries are 'missing'."""
    lib = tmp_path / "Qt" / "lib"
    platforms = tmp_path / "Qt" / "plugins" / "platforms"
    lib.mkdir(parents=True)
    platforms.mkdir(parents=True)
    for real in (QT / "lib").iterdir():
        if real.name != "libQt6XcbQpa.so.6":
            (lib / real.name).symlink_to(real)
    data = (QT / "lib" / "libQt6XcbQpa.so.6").read_bytes()
    for name, fake in RENAMED.items():
        assert data.count(name + b"\0") == 1 and len(name) == len(fake)
        data = data.replace(name + b"\0", fake + b"\0")
    (lib / "libQt6XcbQpa.so.6").write_bytes(data)
    (platforms / "libqxcb.so").write_bytes((QT / "plugins" / "platforms" / "libqxcb.so").read_bytes())
    return platforms


def test_the_platform_qt_will_use():
    assert qt_platform.platform_name({}) == "xcb"
    assert qt_platform.platform_name({"XDG_SESSION_TYPE": "wayland"}) == "wayland"
    assert qt_platform.platform_name({"QT_QPA_PLATFORM": "offscreen"}) == "offscreen"
    assert qt_platform.platform_name({"QT_QPA_PLATFORM": "xcb:dpi=96;wayland"}) == "xcb"


def run_python(code: str, **env_set: str) -> subprocess.CompletedProcess:
    """``code`` in a fresh interpreter: a plugin loaded once stays loaded, so each check gets its own process."""
    env = dict(os.environ, **env_set)
    env["PYTHONPATH"] = str(ROOT) + os.pathsep + env.get("PYTHONPATH", "")
    return subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, timeout=120)


def test_the_real_plugin_loads_and_the_check_says_nothing():
    result = run_python("from springlab import qt_platform\n"
                        "print(qt_platform.problem({'QT_QPA_PLATFORM': 'xcb'}), "
                        "qt_platform.problem({'QT_QPA_PLATFORM': 'offscreen'}))")
    assert result.stdout.split() == ["None", "None"], result.stderr


def test_missing_libraries_are_named_with_their_packages(broken_plugins):
    code = ("from springlab import qt_platform\n"
            "qt_platform.DEBIAN_PACKAGES.update({'libxcb-iccXm.so.4': 'libxcb-icccm4', "
            "'libxcb-keysXms.so.1': 'libxcb-keysyms1'})\n"
            f"env = {{'QT_QPA_PLATFORM': 'xcb', 'QT_QPA_PLATFORM_PLUGIN_PATH': {str(broken_plugins)!r}}}\n"
            "print(qt_platform.problem(env))")
    message = run_python(code).stdout
    assert "Missing libraries: libxcb-iccXm.so.4, libxcb-keysXms.so.1." in message
    assert "sudo apt install libxcb-icccm4 libxcb-keysyms1" in message


def test_springlab_prints_the_missing_libraries_instead_of_aborting(broken_plugins):
    env = dict(os.environ, QT_QPA_PLATFORM="xcb", QT_QPA_PLATFORM_PLUGIN_PATH=str(broken_plugins), DISPLAY=":99")
    env["PYTHONPATH"] = str(ROOT) + os.pathsep + env.get("PYTHONPATH", "")
    result = subprocess.run([sys.executable, "-m", "springlab"], env=env, capture_output=True, text=True,
                            timeout=120)
    assert result.returncode == 1, (result.returncode, result.stderr)  # not Qt's abort (SIGABRT, -6)
    assert result.stderr.startswith("springlab: Qt cannot load its xcb platform plugin")
    assert "Missing libraries: libxcb-iccXm.so.4, libxcb-keysXms.so.1." in result.stderr
    assert "No Debian package is known here for: libxcb-iccXm.so.4, libxcb-keysXms.so.1" in result.stderr
    assert "could not load the Qt platform plugin" not in result.stderr.lower()


@pytest.mark.perf
def test_the_check_is_cheap_when_the_plugin_loads():
    """Loading the plugin is work Qt does anyway at start; the check itself adds little."""
    probe = ("import time; t = time.perf_counter(); from springlab import qt_platform; "
             "assert qt_platform.problem({'QT_QPA_PLATFORM': 'xcb'}) is None; "
             "print(time.perf_counter() - t)")
    env = dict(os.environ, PYTHONPATH=str(ROOT) + os.pathsep + os.environ.get("PYTHONPATH", ""))
    started = time.perf_counter()
    times = [float(subprocess.run([sys.executable, "-c", probe], env=env, capture_output=True, text=True,
                                  check=True, timeout=60).stdout) for _ in range(3)]
    assert min(times) < 0.5, times
    assert time.perf_counter() - started < 60
