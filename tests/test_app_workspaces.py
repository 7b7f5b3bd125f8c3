"""Workspaces, offscreen: each one fits each screen size, the zoom never resizes the window, panels open in front.

The screen is faked: ``available_geometry`` returns the size under test, so
one offscreen run checks 1024 × 768 up to 4K (a 4K screen at a device pixel
ratio of 2 is 1920 × 1080 logical pixels, the size Qt lays out in).
``test_app_screens_xvfb.py`` checks the same on real X screens.
"""

from __future__ import annotations

import time

import pytest
from gui import settle
from PySide6.QtCore import QPoint, QRect, Qt
from PySide6.QtWidgets import QApplication, QDockWidget, QGraphicsView, QScrollArea, QTabBar

import springlab.app.shell.window_layout as window_layout
import springlab.app.shell.workspaces as workspaces
from springlab.app import MainWindow
from springlab.app.shell.workspaces import WORKSPACES, by_key, initial_geometry, phase_plane_side
from springlab.app.state.presets import find_preset
from springlab.app.views.parameter_panel import SLIDER_CHARS

SCREENS = [(1024, 768), (1280, 720), (1920, 1080), (3840, 2160)]


@pytest.fixture
def screen(monkeypatch, request):
    """A fake available geometry of the given size, for the window and the workspaces."""
    width, height = request.param
    area = QRect(0, 0, width, height)
    for module in (window_layout, workspaces):
        monkeypatch.setattr(module, "available_geometry", lambda _window, area=area: QRect(area))
    return area


def open_window(qtbot) -> MainWindow:
    win = MainWindow(workspace="phase_plane")
    qtbot.addWidget(win)
    win.show()
    qtbot.waitExposed(win)
    settle(qtbot, win)
    # A cold first start shows a note over the plots until the kernels are compiled; its size is not the layout's.
    qtbot.waitUntil(lambda: win.features["first_start"].note is None, timeout=60_000)
    qtbot.wait(20)  # the workspace's second sizing pass, on the next event-loop turn
    return win


def plots_on_screen(win: MainWindow) -> dict[str, QRect]:
    """Every plot or animation that is on screen, in the window's coordinates.

    A dock in a tab behind another stays "visible" to Qt, which moves it above and left of the window:
    such a plot is not on screen, but only when its dock really is tabbed with others.
    """
    found = {}
    for view in win.findChildren(QGraphicsView):
        if view.isVisible():
            rect = QRect(view.mapTo(win, QPoint(0, 0)), view.size())
            if rect.right() < 0 and rect.bottom() < 0 and _tabbed(win, view):
                continue
            found[view.objectName()] = rect
    return found


def _tabbed(win: MainWindow, view: QGraphicsView) -> bool:
    widget = view.parentWidget()
    while widget is not None and not isinstance(widget, QDockWidget):
        widget = widget.parentWidget()
    return widget is not None and bool(win.tabifiedDockWidgets(widget))


def test_the_phase_plane_rule():
    assert phase_plane_side(QRect(0, 0, 1024, 768).size()) == 345
    assert phase_plane_side(QRect(0, 0, 1920, 1080).size()) == 486
    assert phase_plane_side(QRect(0, 0, 3840, 2160).size()) == 972


@pytest.mark.parametrize("size", [*SCREENS, (800, 600), (1366, 768), (2560, 1440)])
def test_the_first_window_lies_on_the_screen(size):
    area = QRect(0, 0, *size)
    inner = initial_geometry(area)
    frame = inner.marginsAdded(workspaces.FRAME_GUESS)
    assert area.contains(frame)
    assert inner.width() >= 0.85 * size[0] and inner.height() >= 0.85 * size[1]


@pytest.mark.parametrize("screen", SCREENS, indirect=True, ids=[f"{w}x{h}" for w, h in SCREENS])
def test_every_workspace_fits_the_screen(qtbot, screen):
    win = open_window(qtbot)
    assert screen.contains(win.frameGeometry())
    inside = win.rect()
    for workspace in WORKSPACES:
        win.workspace_actions[workspace.key].trigger()
        qtbot.wait(20)
        plots = plots_on_screen(win)
        assert plots, workspace.key
        for name, rect in plots.items():
            assert inside.contains(rect), (workspace.key, name, rect, inside)
        need = win.layout().totalMinimumSize()
        assert need.width() <= win.width() and need.height() <= win.height(), (workspace.key, need, win.size())
        if workspace.key == "phase_plane":
            phase = plots.pop("phase_plot")
            least = phase_plane_side(screen.size())
            assert min(phase.width(), phase.height()) >= least, (phase, least)
            area = phase.width() * phase.height()
            assert all(area > r.width() * r.height() for r in plots.values()), plots
        elif workspace.key == "resonance":
            assert win.docks["resonance"].isVisible() and win.panel("resonance").plot.isVisible()
            resonance = plots["resonance_plot"]
            assert resonance.width() >= plots["time_plot"].width(), plots
        elif workspace.key == "chaos":
            poincare = plots["poincare_plot"]
            assert all(poincare.width() * poincare.height() >= r.width() * r.height() for r in plots.values())
        elif workspace.key == "classroom":
            animation = plots["animation_view"]
            assert win.demo.energy_dock.widget().isVisible()
            side, area = min(animation.width(), animation.height()), animation.width() * animation.height()
            assert all(side >= min(r.width(), r.height()) or area >= r.width() * r.height()  # the largest view
                       for r in plots.values()), plots


@pytest.mark.parametrize("screen", [(1024, 768)], indirect=True)
def test_zoom_in_three_times_then_ctrl_0_restores_exactly(qtbot, screen):
    win = open_window(qtbot)
    actions = {a.objectName(): a for a in win.actions()}
    size, font = win.size(), win.font().pointSizeF()
    for _ in range(3):
        actions["action_zoom_in"].trigger()
        qtbot.wait(10)
        assert win.size() == size  # the zoom never resizes the window
    assert win.zoom > 1.0
    actions["action_zoom_reset"].trigger()
    qtbot.wait(10)
    assert win.size() == size and win.font().pointSizeF() == font and win.zoom == 1.0


def cut_at_the_side(win: MainWindow) -> list[str]:
    """The docks on screen whose controls run past their right edge (their scroll area scrolls sideways)."""
    return [dock.objectName() for dock in win.findChildren(QDockWidget)
            if dock.isVisible() and not dock.visibleRegion().isEmpty() and isinstance(dock.widget(), QScrollArea)
            and dock.widget().horizontalScrollBar().maximum() > 0]


@pytest.mark.parametrize("screen", [(1024, 768), (1280, 720)], indirect=True, ids=["1024x768", "1280x720"])
def test_no_dock_is_cut_at_the_side_at_zoom_1_or_the_largest_zoom(qtbot, screen):
    win = open_window(qtbot)
    least_slider = win.parameter_panel.fontMetrics().averageCharWidth() * SLIDER_CHARS
    for workspace in WORKSPACES:
        win.workspace_actions[workspace.key].trigger()
        settle(qtbot, win)
        assert cut_at_the_side(win) == [], (workspace.key, 1.0)
        for _ in range(15):
            win.step_zoom(+1)
            qtbot.wait(10)
        settle(qtbot, win)
        if not (screen.height() < 1000 and workspace.key in ("chaos", "classroom")):
            # a presentation zoom is left at every size; three columns or two rows of docks on a small
            # screen may have none (a step more would cut a text, shrink a legend or lose the main view)
            assert win.zoom > 1.0, workspace.key
        assert cut_at_the_side(win) == [], (workspace.key, win.zoom)
        least = win.parameter_panel.fontMetrics().averageCharWidth() * SLIDER_CHARS
        assert least > least_slider or win.zoom == 1.0
        if win.parameter_dock.isVisible():
            assert all(slider.width() >= least for slider in win.parameter_panel.sliders.values()), workspace.key
        if workspace.key == "classroom":  # the bar chart's y label is never cut: short where the plot is short
            bars = win.demo.energy.bars_plot
            axis = bars.getPlotItem().getAxis("left")
            text = axis.labelText
            assert text in ("Energy E [J]", "E [J]")
            assert axis.label.boundingRect().width() <= bars.getPlotItem().getViewBox().height() + 1, text
        win.apply_zoom(1.0)
        settle(qtbot, win)


@pytest.mark.parametrize("screen", [(1024, 768), (1920, 1080)], indirect=True)
def test_at_the_largest_zoom_the_seed_table_still_shows_a_whole_row(qtbot, screen):
    """Squeezed to its header, the table hid every seed clicked into the plane."""
    win = open_window(qtbot)
    win.seeds.add(0.3, 0.2, "forward")
    for _ in range(15):
        win.step_zoom(+1)
        qtbot.wait(10)
    settle(qtbot, win)
    assert win.zoom > 1.3  # 1.32 at 1024 × 768
    table = win.seed_panel.table
    assert table.isVisible() and table.rowCount() == 1
    assert table.rowHeight(0) >= table.fontMetrics().height()
    top = table.rowViewportPosition(0)
    assert top >= 0 and top + table.rowHeight(0) <= table.viewport().height()


@pytest.mark.parametrize("screen", [(1024, 768)], indirect=True)
def test_the_largest_zoom_still_fits(qtbot, screen):
    win = open_window(qtbot)
    size = win.size()
    for _ in range(15):
        win.step_zoom(+1)
        qtbot.wait(10)
    assert 1.0 < win.zoom < 3.0  # a 1024 × 768 screen stops before the absolute limit
    need = win.layout().totalMinimumSize()
    assert need.width() <= win.width() and need.height() <= win.height() and win.size() == size


@pytest.mark.parametrize("screen", [(1024, 768)], indirect=True)
def test_a_panel_that_opens_comes_to_the_front_and_leaves_the_window_alone(qtbot, screen):
    win = open_window(qtbot)
    size = win.size()
    names = ["action_resonance", "action_poincare", "action_show_animation_dock", "action_show_energy_dock",
             "action_show_comparison_dock"]
    actions = {a.objectName(): a for a in win.findChildren(type(win.quit_action))}
    for name in names:
        action = actions[name]
        if action.isChecked():
            action.trigger()  # close it first, to open it
        action.trigger()
        qtbot.wait(20)
        dock = action.parent()  # a dock's View entry is its child
        assert dock.widget().isVisible(), f"{name}: opened behind another tab"
        assert win.size() == size, name
    status = win.panel("poincare").status
    assert status.width() >= 16 * status.fontMetrics().averageCharWidth()  # never one word per line


def test_workspace_shortcuts_are_free_and_in_the_guide(window):
    from springlab.app.views.help_dialogs import shortcut_table

    keys = {}
    for action in window.findChildren(type(window.quit_action)):
        for sequence in action.shortcuts():
            text = sequence.toString()
            assert text not in keys, f"{text}: {keys.get(text)} and {action.objectName()}"
            keys[text] = action.objectName()
    table = " ".join(keys for _menu, _command, keys in shortcut_table(window))
    for workspace in WORKSPACES:
        for shortcut in workspace.shortcuts:
            assert shortcut in table


@pytest.mark.parametrize("screen", [(1280, 720)], indirect=True)
def test_the_app_reopens_in_the_workspace_it_closed_in(qtbot, screen, tmp_path):
    from PySide6.QtCore import QSettings

    from springlab.app.shell.main_window import WORKSPACE_KEY

    settings = QSettings(str(tmp_path / "SpringLab.ini"), QSettings.Format.IniFormat)
    first = open_window(qtbot)
    first.sessions.settings, first.sessions.started = settings, True  # as the running app's sessions
    first.workspace_actions["chaos"].trigger()
    assert settings.value(WORKSPACE_KEY) == "chaos"

    second = MainWindow(paint_first=True)
    qtbot.addWidget(second)
    second.sessions.settings, second.sessions.started = settings, True
    second.show()
    qtbot.waitUntil(lambda: second.workspace == "chaos", timeout=3000)
    assert second.workspace_actions["chaos"].isChecked() and second.docks["poincare"].isVisible()


def run_event_loop(seconds: float) -> None:
    """The event loop for ``seconds``, its timers included, as the running app has it."""
    app = QApplication.instance()
    end = time.monotonic() + seconds
    while time.monotonic() < end:
        app.processEvents()
        time.sleep(0.02)


@pytest.mark.parametrize("screen", [(1024, 768)], indirect=True)
def test_switching_workspaces_leaves_no_old_tab_bar_on_screen(qtbot, screen):
    win = MainWindow(paint_first=True)  # as the app starts
    qtbot.addWidget(win)
    win.show()
    run_event_loop(3.0)  # the first draw, the tabbed panels built after it
    win.apply_preset(find_preset("Ueda, chaotic"))
    for workspace in ("chaos", "resonance", "chaos", "phase_plane", "chaos"):
        win.apply_workspace(workspace)
        run_event_loop(1.0)
        inside = win.rect()
        bars = [bar for bar in win.findChildren(QTabBar) if bar.parent() is win and bar.isVisible()
                and bar.count() and inside.intersects(bar.geometry())]
        titles = [[bar.tabText(k) for k in range(bar.count())] for bar in bars]
        if workspace == "chaos":  # the side panels in one group, behind the Poincaré section: one tab bar
            assert titles == [["Poincaré section", "Orbit diagram", "Basins", "Spectrum, λ"]], titles
        else:
            assert all(not a.geometry().intersects(b.geometry()) for a in bars for b in bars if a is not b), titles


def tab_bars_on_screen(win: MainWindow) -> list[list[str]]:
    """The tabs of every tab bar the window shows on screen."""
    inside = win.rect()
    return [[bar.tabText(k) for k in range(bar.count())] for bar in win.findChildren(QTabBar)
            if bar.parent() is win and bar.isVisible() and bar.count() and inside.intersects(bar.geometry())]


@pytest.mark.parametrize("screen", [(1024, 768)], indirect=True)
def test_reopened_after_closing_in_chaos_it_shows_only_its_own_tab_bars(qtbot, screen, settings_dir):
    first = MainWindow(paint_first=True)
    qtbot.addWidget(first)
    first.sessions.start(restore_last=False)
    first.show()
    run_event_loop(2.0)
    first.apply_workspace("chaos")
    run_event_loop(1.0)
    first.sessions.maybe_discard = lambda: True
    first.close()  # saves the geometry, the dock layout and the workspace
    second = MainWindow(paint_first=True)
    qtbot.addWidget(second)
    second.sessions.start(restore_last=False)
    second.show()
    run_event_loop(2.0)
    for workspace in ("chaos", "phase_plane", "classroom", "chaos"):
        second.apply_workspace(workspace)
        run_event_loop(1.0)
        expected = {"chaos": [["Poincaré section", "Orbit diagram", "Basins", "Spectrum, λ"]], "phase_plane": [],
                    "classroom": []}[workspace]
        assert tab_bars_on_screen(second) == expected, workspace


def test_a_workspace_docks_again_a_panel_the_user_floated(qtbot):
    """Floated, the Chaos workspace's front panel came back floating and its tabs went nowhere (Qt warned)."""
    win = open_window(qtbot)
    win.apply_workspace("chaos")
    for key in ("poincare", "orbit_diagram"):
        win.docks[key].setFloating(True)
        qtbot.wait(10)
        win.apply_workspace("chaos")
        settle(qtbot, win)
        assert not any(dock.isFloating() for dock in win.docks.values()), key
        assert win.dockWidgetArea(win.docks["poincare"]) == Qt.DockWidgetArea.RightDockWidgetArea
        assert set(win.tabifiedDockWidgets(win.docks["poincare"])) == {
            win.docks[k] for k in ("orbit_diagram", "basins", "spectrum")}


@pytest.mark.parametrize("screen", [(1024, 768)], indirect=True)
@pytest.mark.parametrize(("workspace", "extra"), [("chaos", "resonance"), ("resonance", "poincare")])
def test_a_panel_opened_beside_a_workspace_column_joins_its_tabs(qtbot, screen, workspace, extra):
    """Reopened where it last was, a side panel split the workspace's right column into strips too short for a
    plot (Chaos' Resonance to 150 px, with its note over its axes) and cut the column's tabs."""
    win = open_window(qtbot)
    win.apply_workspace(workspace)
    settle(qtbot, win)
    column = win.docks[by_key(workspace).right[0]]
    height = column.height()
    action = win.findChild(type(win.quit_action), f"action_{extra}")
    action.trigger()
    settle(qtbot, win)
    dock = win.docks[extra]
    assert column in win.tabifiedDockWidgets(dock)
    assert not dock.visibleRegion().isEmpty() and column.visibleRegion().isEmpty()  # in front of the column
    assert dock.height() >= height - 30  # the column's whole height (less a tab bar's difference)
    assert win.panel(extra).plot.height() >= 160


@pytest.mark.parametrize("screen", [(1024, 768)], indirect=True)
def test_resonance_opened_over_the_classroom_keeps_both_its_plots_readable(qtbot, screen):
    """Over the Classroom's bottom row, Resonance's amplitude plot was squeezed to 40 px, its note over its axes."""
    win = open_window(qtbot)
    win.apply_workspace("classroom")
    settle(qtbot, win)
    win.findChild(type(win.quit_action), "action_resonance").trigger()
    panel = win.panel("resonance")
    qtbot.waitUntil(lambda: panel.status.text().startswith("No driving"), timeout=20_000)
    settle(qtbot, win)
    amplitude = panel.plot.getPlotItem().getViewBox().boundingRect()
    lag = panel.phase_plot.getViewBox().boundingRect()
    assert amplitude.height() >= 80 and lag.height() >= 30, (amplitude, lag)
    hint = panel.hint
    assert hint.isVisible() and hint.textItem.boundingRect().height() <= amplitude.height()
    for key in ("animation", "energy"):
        assert win.docks[key].widget().height() >= win.docks[key].widget().minimumSizeHint().height()


def test_the_no_driving_note_hides_where_it_would_cover_the_axes(qtbot):
    win = open_window(qtbot)
    win.findChild(type(win.quit_action), "action_resonance").trigger()
    panel = win.panel("resonance")
    qtbot.waitUntil(panel.hint.isVisible, timeout=20_000)
    view = panel.plot.getPlotItem().getViewBox()
    panel.hint.setTextWidth(60.0)  # as narrow as a word: taller than the plot area
    view.resize(view.width(), 30.0)
    qtbot.wait(10)
    assert not panel.hint.isVisible()
    assert panel.status.text().startswith("No driving")  # the status line still says it
