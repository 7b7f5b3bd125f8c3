"""The started app builds its hidden panels ahead of need, one per event-loop turn, after its first curves."""

from __future__ import annotations

from PySide6.QtWidgets import QDockWidget, QLabel, QWidget

from springlab.app import MainWindow
from springlab.app.shell.lazy_panel import LazyPanel
from springlab.app.shell.panels_ahead import PanelsAhead, build_order
from springlab.pg_setup import configure_pyqtgraph

configure_pyqtgraph()


def lazy_panels(host: QWidget, names: list[str], calls: list[str]) -> dict[str, LazyPanel]:
    panels = {}
    for name in names:
        dock = QDockWidget(name, host)
        dock.setObjectName(f"{name}_dock")
        panels[name] = LazyPanel(dock, lambda name=name: calls.append(name) or QLabel(name))
    return panels


def test_the_workspaces_docks_come_first_in_the_order_the_workspaces_show_them():
    names = ["extra", "spectrum", "comparison", "poincare", "energy", "resonance"]
    assert build_order(names) == ["resonance", "poincare", "spectrum", "energy", "extra", "comparison"]


def test_panels_are_built_one_per_turn_from_the_next_turn_on(qtbot):
    host = QWidget()
    qtbot.addWidget(host)
    calls: list[str] = []
    panels = lazy_panels(host, ["a", "b", "c"], calls)
    ahead = PanelsAhead(host, panels, interval_ms=20)
    panels["b"].get()  # asked for before its turn: built then, and skipped later
    ahead.build()
    assert calls == ["b"] and not ahead.done
    qtbot.waitUntil(lambda: len(calls) == 2, timeout=2000)
    assert calls == ["b", "a"] and not panels["c"].is_built  # one build per turn
    qtbot.waitUntil(lambda: ahead.done, timeout=2000)
    assert calls == ["b", "a", "c"]
    qtbot.wait(60)
    assert calls == ["b", "a", "c"]  # each built once


def test_a_bare_window_builds_no_hidden_panel_ahead(qtbot):
    win = MainWindow()
    qtbot.addWidget(win)
    win.show()
    qtbot.waitUntil(lambda: win.panels_ahead.done and win._lazy_panels["comparison"].is_built, timeout=5000)
    qtbot.wait(100)
    assert not win._lazy_panels["resonance"].is_built and not win._lazy_panels["poincare"].is_built


def test_the_started_app_builds_every_panel_after_its_first_curves_and_computes_nothing_for_them(qtbot):
    win = MainWindow(paint_first=True)
    qtbot.addWidget(win)
    built_at_first_curves = []
    win.first_drawn.connect(lambda: built_at_first_curves.append(win._lazy_panels["resonance"].is_built))
    with qtbot.waitSignal(win.first_drawn, timeout=300_000):
        win.show()
    assert built_at_first_curves == [False]  # the first curves never wait for a panel
    qtbot.waitUntil(lambda: all(lazy.is_built for lazy in win._lazy_panels.values()), timeout=10_000)
    qtbot.wait(100)
    for name, dock in win.docks.items():
        assert dock.widget() is win.panel(name), name  # no placeholder left to swap on a first show
    panels_products = {"energy", "spectrum", "resonance", "poincare", "comparison", "orbit_diagram", "basins",
                       "lyapunov", "model_fit"}
    assert not panels_products & set(win.engine.computed), win.engine.computed  # hidden: built, but idle
    win.apply_workspace("chaos")
    qtbot.waitUntil(lambda: win.engine.computed["poincare"] >= 1, timeout=60_000)  # a shown panel computes


def test_a_closed_window_builds_nothing_more_ahead(qtbot):
    host = QWidget()
    qtbot.addWidget(host)
    calls: list[str] = []
    ahead = PanelsAhead(host, lazy_panels(host, ["a", "b"], calls), interval_ms=20)
    ahead.build()
    qtbot.waitUntil(lambda: calls == ["a"], timeout=2000)
    ahead.stop()
    qtbot.wait(100)
    assert calls == ["a"]
