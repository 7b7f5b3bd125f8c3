"""Before the first window: can Qt load its X11 platform plugin? If not, say which libraries to install.

A fresh Debian or Ubuntu desktop often lacks a few of the small xcb libraries
that Qt's ``xcb`` plugin needs (libxcb-icccm4, libxcb-keysyms1, libxcb-cursor0,
…). Qt then prints a paragraph about plugins and aborts with a core dump. Here
the plugin is loaded first with ``dlopen``, which costs nothing when it works
(Qt loads the same libraries a moment later); when it fails, ``ldd`` on the
plugin lists every missing library and the Debian packages that provide them
are named in one message. Only for the ``xcb`` platform on Linux, and without
importing Qt.
"""

from __future__ import annotations

import ctypes
import importlib.util
import os
import shutil
import subprocess
import sys
from collections.abc import Mapping
from pathlib import Path

__all__ = ["DEBIAN_PACKAGES", "platform_name", "plugin_path", "missing_libraries", "problem", "check"]

#: The Debian package of each shared library Qt's xcb plugin and the Qt libraries under it may need
#: beyond a minimal system (the names of Debian 12 and Ubuntu 22.04 and later).
DEBIAN_PACKAGES: dict[str, str] = {
    "libxcb.so.1": "libxcb1",
    "libxcb-cursor.so.0": "libxcb-cursor0",
    "libxcb-glx.so.0": "libxcb-glx0",
    "libxcb-icccm.so.4": "libxcb-icccm4",
    "libxcb-image.so.0": "libxcb-image0",
    "libxcb-keysyms.so.1": "libxcb-keysyms1",
    "libxcb-randr.so.0": "libxcb-randr0",
    "libxcb-render.so.0": "libxcb-render0",
    "libxcb-render-util.so.0": "libxcb-render-util0",
    "libxcb-shape.so.0": "libxcb-shape0",
    "libxcb-shm.so.0": "libxcb-shm0",
    "libxcb-sync.so.1": "libxcb-sync1",
    "libxcb-util.so.1": "libxcb-util1",
    "libxcb-xfixes.so.0": "libxcb-xfixes0",
    "libxcb-xinerama.so.0": "libxcb-xinerama0",
    "libxcb-xinput.so.0": "libxcb-xinput0",
    "libxcb-xkb.so.1": "libxcb-xkb1",
    "libxkbcommon.so.0": "libxkbcommon0",
    "libxkbcommon-x11.so.0": "libxkbcommon-x11-0",
    "libX11.so.6": "libx11-6",
    "libX11-xcb.so.1": "libx11-xcb1",
    "libXau.so.6": "libxau6",
    "libXdmcp.so.6": "libxdmcp6",
    "libSM.so.6": "libsm6",
    "libICE.so.6": "libice6",
    "libEGL.so.1": "libegl1",
    "libGL.so.1": "libgl1",
    "libGLX.so.0": "libglx0",
    "libGLdispatch.so.0": "libglvnd0",
    "libOpenGL.so.0": "libopengl0",
    "libfontconfig.so.1": "libfontconfig1",
    "libfreetype.so.6": "libfreetype6",
    "libdbus-1.so.3": "libdbus-1-3",
    "libglib-2.0.so.0": "libglib2.0-0",
    "libgthread-2.0.so.0": "libglib2.0-0",
    "libpng16.so.16": "libpng16-16",
    "libdrm.so.2": "libdrm2",
    "libgbm.so.1": "libgbm1",
    "libwayland-client.so.0": "libwayland-client0",
    "libwayland-cursor.so.0": "libwayland-cursor0",
    "libwayland-egl.so.1": "libwayland-egl1",
}


def platform_name(env: Mapping[str, str] = os.environ) -> str:
    """The platform plugin Qt will load: ``QT_QPA_PLATFORM`` (its first choice), else Qt's default.

    Qt 6 picks wayland in a Wayland session (``XDG_SESSION_TYPE``) and xcb otherwise.
    """
    chosen = env.get("QT_QPA_PLATFORM", "").split(";")[0].split(":")[0].strip()
    if chosen:
        return chosen
    return "wayland" if env.get("XDG_SESSION_TYPE") == "wayland" else "xcb"


def plugin_path(name: str, env: Mapping[str, str] = os.environ) -> Path | None:
    """The file of platform plugin ``name``: in ``QT_QPA_PLATFORM_PLUGIN_PATH`` if set, else PySide6's.

    Found without importing PySide6 (importing it needs the very libraries this checks).
    """
    folder = env.get("QT_QPA_PLATFORM_PLUGIN_PATH")
    if not folder:
        spec = importlib.util.find_spec("PySide6")
        if spec is None or spec.origin is None:
            return None
        folder = str(Path(spec.origin).parent / "Qt" / "plugins" / "platforms")
    path = Path(folder) / f"libq{name}.so"
    return path if path.is_file() else None


def missing_libraries(binary: Path) -> list[str]:
    """The shared libraries ``binary`` needs that the dynamic loader cannot find, from ``ldd``."""
    ldd = shutil.which("ldd")
    if ldd is None:
        return []
    try:
        output = subprocess.run([ldd, str(binary)], capture_output=True, text=True, timeout=30).stdout
    except (OSError, subprocess.SubprocessError):
        return []
    missing = [line.split()[0] for line in output.splitlines() if "not found" in line]
    return sorted(set(missing))


def _loads(path: Path) -> str:
    """"" if ``path`` loads with all it needs, else the dynamic loader's reason."""
    try:
        ctypes.CDLL(str(path), mode=os.RTLD_LAZY | os.RTLD_LOCAL)
    except OSError as error:
        return str(error)
    return ""


def problem(env: Mapping[str, str] = os.environ) -> str | None:
    """The message for a platform plugin that cannot load, or None when it loads (or is not ours to check)."""
    if not sys.platform.startswith("linux"):
        return None
    name = platform_name(env)
    if name != "xcb":
        return None
    path = plugin_path(name, env)
    if path is None:
        return None  # Qt will say it has no such plugin; nothing to add
    reason = _loads(path)
    if not reason:
        return None
    missing = missing_libraries(path)
    lines = [f"springlab: Qt cannot load its {name} platform plugin (for X11 desktops)."]
    if missing:
        lines.append("Missing libraries: " + ", ".join(missing) + ".")
        packages = sorted({DEBIAN_PACKAGES[s] for s in missing if s in DEBIAN_PACKAGES})
        unknown = [s for s in missing if s not in DEBIAN_PACKAGES]
        if packages:
            lines.append("On Debian or Ubuntu install them with:  sudo apt install " + " ".join(packages))
        if unknown:
            lines.append("No Debian package is known here for: " + ", ".join(unknown)
                         + " (apt-file search NAME finds it).")
    else:
        lines.append(f"The dynamic loader says: {reason}")
    lines.append("Without a desktop, springlab export draws figures headless (see springlab export --help).")
    return "\n".join(lines)


def check(env: Mapping[str, str] = os.environ) -> bool:
    """Print the message and return False when Qt could not start its platform; True otherwise."""
    message = problem(env)
    if message is None:
        return True
    print(message, file=sys.stderr)
    return False
