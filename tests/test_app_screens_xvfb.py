"""Real windows on real X screens: every workspace fits 1024 × 768 up to 4K, at zoom 1 and at the largest zoom.

Each screen is an Xvfb server with openbox as its window manager, started
here (a display number of its own, killed at teardown). The app runs in a
subprocess on Qt's xcb platform: this file run as a script with ``--probe``.
It shows each workspace at zoom 1, zooms in until the zoom stops growing,
goes back with Ctrl+0, and writes the geometry of the window (frame
included) and of every plot in global coordinates as JSON, with a screenshot
of the root window (``import -window root``) at each step. The tests check
the geometry, not the pixels; the screenshots are for looking at.

Xvfb, openbox, xprop and ImageMagick's ``import`` are Debian packages
(``xvfb openbox x11-utils imagemagick`` and the xcb libraries Qt's xcb
plugin loads); without them these tests fail and say what to install.
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
import time
from pathlib import Path

import pytest

#: (name, width, height, QT_SCALE_FACTOR) of each screen.
SCREENS = [
    ("1024x768", 1024, 768, 1),
    ("1280x720", 1280, 720, 1),
    ("1920x1080", 1920, 1080, 1),
    ("3840x2160", 3840, 2160, 1),
    ("3840x2160-dpr2", 3840, 2160, 2),
]
TOOLS = {"Xvfb": "xvfb", "openbox": "openbox", "xprop": "x11-utils", "import": "imagemagick"}
WORKSPACE_KEYS = ("phase_plane", "resonance", "chaos", "classroom")
#: The preset each workspace is shown with, so the screenshots show what the workspace is for.
PRESET_OF = {"phase_plane": "Phase plane, damped", "resonance": "Duffing, hardening", "chaos": "Ueda, chaotic",
             "classroom": "Driven"}
#: Workspaces of three columns or two rows that a screen under 1000 px high leaves at zoom 1: every text
#: there is whole at zoom 1, and one step more would shrink a legend's text or outgrow a dock.
CROWDED = ("chaos", "classroom")
#: Probes running at once (one per core of the 2-core machine the suite runs on).
PARALLEL_PROBES = 2
#: One probe takes about 60 s on a quiet 2-core machine; the limit only catches a hang, so it leaves room
#: for a loaded one.
PROBE_TIMEOUT_S = 400
#: Where the screenshots go; SPRINGLAB_SCREENSHOTS chooses another folder.
SHOTS_ENV = "SPRINGLAB_SCREENSHOTS"


def missing_tools() -> list[str]:
    return [f"{tool} (Debian package {package})" for tool, package in TOOLS.items() if shutil.which(tool) is None]


class XScreen:
    """An Xvfb server with openbox on it, on a free display number."""

    def __init__(self, width: int, height: int) -> None:
        read, write = os.pipe()
        self.server = subprocess.Popen(
            ["Xvfb", "-displayfd", str(write), "-screen", "0", f"{width}x{height}x24", "-nolisten", "tcp",
             "-noreset"], pass_fds=(write,), stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        os.close(write)
        with os.fdopen(read) as pipe:
            number = pipe.readline().strip()
        if not number:
            self.server.kill()
            raise RuntimeError("Xvfb did not start (no display number)")
        self.display = f":{number}"
        self.env = {**os.environ, "DISPLAY": self.display}
        self.wm = subprocess.Popen(["openbox", "--sm-disable"], env=self.env, stdout=subprocess.DEVNULL,
                                   stderr=subprocess.DEVNULL)
        deadline = time.monotonic() + 10
        while time.monotonic() < deadline:
            out = subprocess.run(["xprop", "-root", "_NET_SUPPORTING_WM_CHECK"], env=self.env, capture_output=True,
                                 text=True).stdout
            if "window id" in out:
                return
            time.sleep(0.05)
        self.close()
        raise RuntimeError("openbox did not start on the Xvfb screen")

    def close(self) -> None:
        for process in (self.wm, self.server):
            process.terminate()
            try:
                process.wait(timeout=5)
            except subprocess.TimeoutExpired:
                process.kill()
                process.wait()


@pytest.fixture(scope="module")
def probes(tmp_path_factory) -> dict[str, dict]:
    """The probe's JSON for every screen; two probes run at a time, each on its own X server."""
    missing = missing_tools()
    if missing:
        pytest.fail("These tests need an X server and a window manager; missing: " + ", ".join(missing)
                    + ". Install them with: apt-get install -y xvfb openbox x11-utils imagemagick "
                    "libxcb-icccm4 libxcb-keysyms1 libxcb-cursor0 libxcb-xinerama0 libxcb-randr0 "
                    "libxcb-render-util0 libxcb-image0 libxcb-shape0 libxkbcommon-x11-0", pytrace=False)
    root = Path(os.environ.get(SHOTS_ENV) or tmp_path_factory.mktemp("screens"))
    screens, running, results = [], [], {}

    def start(name: str, width: int, height: int, scale: int) -> None:
        screen = XScreen(width, height)
        screens.append(screen)
        out = root / name
        out.mkdir(parents=True, exist_ok=True)
        env = {**screen.env, "QT_QPA_PLATFORM": "xcb", "QT_SCALE_FACTOR": str(scale),
               "SPRINGLAB_PROBE_SHOTS": "phase_plane" if width > 1920 else "all",  # 4K shots are slow
               "XDG_CONFIG_HOME": str(out / "config"), "PYTHONPATH": str(Path(__file__).parents[1])}
        env.pop("QT_SCREEN_SCALE_FACTORS", None)
        log = open(out / "probe.log", "w")  # noqa: SIM115  closed in finish or below
        process = subprocess.Popen([sys.executable, __file__, "--probe", str(out)], env=env, stdout=log,
                                   stderr=subprocess.STDOUT)
        running.append((name, process, log, out, time.monotonic() + PROBE_TIMEOUT_S))

    def finish() -> None:
        name, process, log, out, deadline = running[0]
        try:
            code = process.wait(timeout=max(1.0, deadline - time.monotonic()))
        except subprocess.TimeoutExpired:
            process.kill()
            process.wait()
            code = "timeout"
        log.close()
        running.pop(0)
        text = (out / "probe.log").read_text()
        assert code == 0, f"{name}: the probe failed ({code}):\n{text[-3000:]}"
        results[name] = json.loads((out / "geometry.json").read_text())

    try:
        for screen in SCREENS:
            if len(running) >= PARALLEL_PROBES:
                finish()
            start(*screen)
        while running:
            finish()
        return results
    finally:
        for _name, process, log, _out, _deadline in running:
            if process.poll() is None:
                process.kill()
                process.wait()
            log.close()
        for screen in screens:
            screen.close()


def inside(rect: list[int], area: list[int]) -> bool:
    x, y, w, h = rect
    ax, ay, aw, ah = area
    return x >= ax and y >= ay and x + w <= ax + aw and y + h <= ay + ah


def test_the_tools_are_installed() -> None:
    missing = missing_tools()
    assert not missing, ("missing: " + ", ".join(missing)
                         + " (apt-get install -y xvfb openbox x11-utils imagemagick and the xcb libraries)")


@pytest.mark.parametrize("screen", [s[0] for s in SCREENS])
def test_every_workspace_fits_the_screen(probes, screen: str) -> None:
    result = probes[screen]
    area = result["available"]
    for key in WORKSPACE_KEYS:
        for zoom in ("zoom1", "max"):
            shot = result["workspaces"][key][zoom]
            where = f"{screen} {key} {zoom} (zoom {shot['zoom']:.2f})"
            assert inside(shot["window"], area), f"{where}: window {shot['window']} is not inside {area}"
            assert shot["plots"], f"{where}: no plot on screen"
            for name, rect in shot["plots"].items():
                assert inside(rect, area), f"{where}: {name} {rect} is not inside {area}"
                assert inside(rect, shot["window"]), f"{where}: {name} {rect} is not inside the window"


@pytest.mark.parametrize("screen", [s[0] for s in SCREENS])
def test_the_phase_plane_workspace_gives_the_plane_the_room(probes, screen: str) -> None:
    result = probes[screen]
    _x, _y, width, height = result["available"]
    least = int(min(0.35 * width, 0.45 * height))
    for zoom in ("zoom1", "max"):
        plots = result["workspaces"]["phase_plane"][zoom]["plots"]
        phase = plots["phase_plot"]
        assert min(phase[2], phase[3]) >= least, f"{screen} {zoom}: phase plot {phase} has a side under {least}"
        area = phase[2] * phase[3]
        others = {name: r[2] * r[3] for name, r in plots.items() if name != "phase_plot"}
        assert all(area > other for other in others.values()), f"{screen} {zoom}: {plots}"


@pytest.mark.parametrize("screen", [s[0] for s in SCREENS])
def test_zoom_never_resizes_the_window_and_ctrl_0_restores_it(probes, screen: str) -> None:
    small = probes[screen]["available"][3] < 1000
    for key in WORKSPACE_KEYS:
        steps = probes[screen]["workspaces"][key]
        if not (small and key in CROWDED):
            assert steps["max"]["zoom"] > 1.0, f"{screen} {key}: the zoom did not grow"
        assert steps["max"]["window"][2:] == steps["zoom1"]["window"][2:], f"{screen} {key}: {steps}"
        assert steps["reset"]["window"] == steps["zoom1"]["window"], f"{screen} {key}: {steps}"
        assert steps["reset"]["font"] == steps["zoom1"]["font"]


@pytest.mark.parametrize("screen", [s[0] for s in SCREENS])
def test_every_text_is_whole_at_zoom_1_and_at_the_largest_zoom(probes, screen: str) -> None:
    found = []
    for key in WORKSPACE_KEYS:
        for zoom in ("zoom1", "max"):
            shot = probes[screen]["workspaces"][key][zoom]
            found.extend(f"{key} {zoom} (zoom {shot['zoom']:.2f}): {problem}" for problem in shot["problems"])
    assert not found, f"{screen}:\n" + "\n".join(found)


@pytest.mark.parametrize("screen", [s[0] for s in SCREENS])
def test_the_seed_table_has_room_for_three_rows(probes, screen: str) -> None:
    for key in WORKSPACE_KEYS:
        for zoom in ("zoom1", "max"):
            rows = probes[screen]["workspaces"][key][zoom].get("seed_rows")
            assert rows is None or rows >= 3, f"{screen} {key} {zoom}: room for {rows:.1f} rows"


@pytest.mark.parametrize("screen", [s[0] for s in SCREENS])
def test_legend_text_grows_with_the_zoom(probes, screen: str) -> None:
    for key in WORKSPACE_KEYS:
        steps = probes[screen]["workspaces"][key]
        before, after = steps["zoom1"]["legend_px"], steps["max"]["legend_px"]
        assert before, f"{screen} {key}: no legend on screen"
        if steps["max"]["zoom"] == 1.0:
            continue  # a crowded workspace on a small screen (see the zoom test)
        for plot, px in before.items():
            assert after.get(plot, 0) > px, f"{screen} {key}: {plot}'s legend text {px} px, zoomed {after.get(plot)}"


def test_the_window_manager_sees_the_window_on_screen(probes) -> None:
    for screen, result in probes.items():
        width, height = result["physical_screen"]
        for key in WORKSPACE_KEYS:
            x, y, w, h = result["workspaces"][key]["zoom1"]["x11"]
            assert x >= 0 and y >= 0 and x + w <= width and y + h <= height, f"{screen} {key}: {x, y, w, h}"


# -- the probe: runs in the subprocess, on the xcb platform ---------------------------------------
def _probe(out: Path) -> None:
    import pyqtgraph as pg
    import screen_checks  # beside this file, which runs as a script
    from PySide6.QtCore import QEventLoop, QPoint, QTimer
    from PySide6.QtWidgets import QDockWidget, QGraphicsView, QWidget

    from springlab.app.shell.main_window import MainWindow, ensure_application
    from springlab.app.state.presets import PRESETS
    from springlab.pg_setup import configure_pyqtgraph

    app = ensure_application()
    configure_pyqtgraph()

    def wait(ms: int) -> None:
        loop = QEventLoop()
        QTimer.singleShot(ms, loop.quit)
        loop.exec()

    def rect(r) -> list[int]:
        return [r.x(), r.y(), r.width(), r.height()]

    def settle(window) -> None:
        """Until the engine drew what was asked and the geometry stayed the same for 150 ms (at most 3 s)."""
        deadline = time.monotonic() + 60
        while time.monotonic() < deadline and window.engine.busy:
            wait(50)
        last, deadline = None, time.monotonic() + 3
        while time.monotonic() < deadline:
            wait(150)
            now = (rect(window.frameGeometry()), [rect(p.geometry()) for p in window.findChildren(pg.PlotWidget)])
            if now == last:
                return
            last = now

    def behind_a_tab(window, view) -> bool:
        # Qt keeps a dock tabbed behind another "visible", moved above and left of the window.
        dock = view.parentWidget()
        while dock is not None and not isinstance(dock, QDockWidget):
            dock = dock.parentWidget()
        inside = view.mapTo(window, QPoint(view.width(), view.height()))
        return dock is not None and bool(window.tabifiedDockWidgets(dock)) and inside.x() < 0 and inside.y() < 0

    def plots(window) -> dict[str, list[int]]:
        found = {}
        for view in window.findChildren(QGraphicsView):
            if view.isVisible() and view.width() > 0 and not behind_a_tab(window, view):
                corner = view.mapToGlobal(QPoint(0, 0))
                found[view.objectName() or type(view).__name__] = [corner.x(), corner.y(), view.width(),
                                                                   view.height()]
        return found

    def controls(window) -> dict[str, object]:
        """The parameter sliders and boxes a lesson needs in view (wholly, without scrolling)."""
        found = {}
        for name in ("m", "k", "b", "A", "omega"):
            for kind in ("slider", "param"):
                widget = window.findChild(QWidget, f"{kind}_{name}")
                if widget is not None:
                    found[f"{kind}_{name}"] = widget
        return found

    def x11(window) -> list[int]:
        info = subprocess.run(["xwininfo", "-id", str(int(window.winId()))], capture_output=True, text=True).stdout
        values = {}
        for line in info.splitlines():
            if ":" in line:
                name, _, value = line.strip().partition(":")
                values[name] = value.strip()
        return [int(values["Absolute upper-left X"]), int(values["Absolute upper-left Y"]), int(values["Width"]),
                int(values["Height"])]

    def record(window, name: str) -> dict:
        shot = {"zoom": window.zoom, "window": rect(window.frameGeometry()), "client": rect(window.geometry()),
                "font": window.font().pointSizeF(), "plots": plots(window),
                "problems": screen_checks.problems(window), "legend_px": screen_checks.legend_text_px(window),
                "controls": {name: screen_checks.on_screen(widget, window) and widget.visibleRegion().boundingRect()
                             == widget.rect() for name, widget in controls(window).items()}}
        table = window.seed_panel.table
        if screen_checks.on_screen(table, window):
            shot["seed_rows"] = screen_checks.seed_rows_in_view(table)
        if shutil.which("xwininfo"):
            shot["x11"] = x11(window)
        if shots == "all" or name.startswith("phase_plane"):
            subprocess.run(["import", "-window", "root", str(out / f"{name}.png")], check=False)
        return shot

    shots = os.environ.get("SPRINGLAB_PROBE_SHOTS", "all")
    window = MainWindow(paint_first=True)  # as the app starts
    window.show()
    deadline = time.monotonic() + 5
    while time.monotonic() < deadline and window.frameGeometry() == window.geometry():
        wait(50)  # until openbox has framed it
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline and window.features["first_start"].note is not None:
        wait(100)  # a cold start's note over the plots stays until the kernels are compiled
    settle(window)
    screen = window.screen()
    available = screen.availableGeometry()
    result = {"available": rect(available), "dpr": screen.devicePixelRatio(), "initial": rect(window.frameGeometry()),
              "physical_screen": [round(screen.geometry().width() * screen.devicePixelRatio()),
                                  round(screen.geometry().height() * screen.devicePixelRatio())],
              "workspaces": {}}
    actions = {a.objectName(): a for a in window.actions()}
    for key in WORKSPACE_KEYS:
        steps = {}
        preset = next((p for p in PRESETS if p.name == PRESET_OF[key]), None)
        if preset is not None:
            window.apply_preset(preset)
        actions[f"workspace_{key}"].trigger()
        settle(window)
        if key in ("resonance", "chaos"):
            wait(2500 if key == "resonance" else 1500)  # the sweeps and the section run in the background
        steps["zoom1"] = record(window, f"{key}-zoom1")
        for _ in range(12):
            before = window.zoom
            actions["action_zoom_in"].trigger()  # each step lays out at once; the window paints at the end
            if window.zoom == before:
                break
        settle(window)
        steps["max"] = record(window, f"{key}-max")
        actions["action_zoom_reset"].trigger()
        settle(window)
        steps["reset"] = {"zoom": window.zoom, "window": rect(window.frameGeometry()),
                          "font": window.font().pointSizeF()}
        result["workspaces"][key] = steps
    (out / "geometry.json").write_text(json.dumps(result, indent=1))
    window.close()
    app.processEvents()


if __name__ == "__main__" and sys.argv[1:2] == ["--probe"]:
    _probe(Path(sys.argv[2]))
