"""Panels of docks that start hidden or behind a tab are built when first shown, and are then complete."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from gui import settle
from PySide6.QtCore import Qt
from PySide6.QtWidgets import QApplication, QDockWidget, QLabel, QWidget

from springlab.app import MainWindow
from springlab.app.drawing.theme import DARK
from springlab.app.shell.lazy_panel import LazyPanel
from springlab.app.state.presets import find_preset
from springlab.app.views.comparison_panel import ComparisonPanel
from springlab.app.views.energy_panel import EnergyPanel
from springlab.app.views.poincare_panel import PoincarePanel
from springlab.app.views.resonance_panel import ResonancePanel
from springlab.model import energy_budget, steady_state_amplitude
from springlab.pg_setup import configure_pyqtgraph

configure_pyqtgraph()

LAZY = (EnergyPanel, ComparisonPanel, ResonancePanel, PoincarePanel)


def show_tab(qtbot, win, dock: QDockWidget) -> None:
    dock.raise_()
    qtbot.waitUntil(lambda: not dock.visibleRegion().isEmpty(), timeout=3000)
    settle(qtbot, win)


def built(win, kind) -> bool:
    return bool(win.findChildren(kind))


def test_construction_builds_no_hidden_or_tabbed_panel(qtbot):
    win = MainWindow()
    qtbot.addWidget(win)
    for kind in LAZY:
        assert not built(win, kind), kind.__name__
    for dock in (win.demo.energy_dock, win.demo.comparison_dock, win.docks["resonance"], win.docks["poincare"]):
        assert dock.widget().objectName() == f"{dock.objectName()}_placeholder"
    assert win.solution is not None  # the window itself is complete


def test_tabbed_panels_wait_for_the_first_paint_then_are_built_hidden_ones_stay_unbuilt(qtbot):
    win = MainWindow()
    qtbot.addWidget(win)
    qtbot.wait(30)  # event-loop turns, but nothing painted yet: the first frame never waits for them
    assert not built(win, EnergyPanel) and not built(win, ComparisonPanel)
    win.show()
    qtbot.waitUntil(lambda: built(win, EnergyPanel) and built(win, ComparisonPanel), timeout=3000)
    assert win.demo.energy_dock.widget() is win.demo.energy
    assert win.demo.energy.budget is None and win.demo.comparison.solutions == {}  # built, but idle behind the tab
    qtbot.wait(50)
    assert not built(win, ResonancePanel) and not built(win, PoincarePanel)


def test_a_tab_raised_before_its_panel_is_built_builds_it_at_once(qtbot):
    win = MainWindow()
    qtbot.addWidget(win)
    win.show()
    win.demo.comparison_dock.raise_()  # before the event loop has run: nothing was built yet
    assert isinstance(win.demo.comparison_dock.widget(), ComparisonPanel) and not built(win, EnergyPanel)
    win.demo.clock.pause()


def test_the_energy_panel_shown_draws_the_budget(qtbot, window):
    demo = window.demo
    show_tab(qtbot, window, demo.energy_dock)
    panel = demo.energy_dock.widget()
    assert isinstance(panel, EnergyPanel) and panel is demo.energy and panel.isVisible()
    expected = energy_budget(window.state.oscillator, window.solution)
    np.testing.assert_array_equal(panel.curves["total"].samples[1], expected.total)


def test_the_comparison_panel_built_on_show_computes_the_current_case(qtbot, window):
    demo = window.demo
    window.state.set_value("b", 0.0)
    settle(qtbot, window)
    show_tab(qtbot, window, demo.comparison_dock)
    panel = demo.comparison_dock.widget()
    assert isinstance(panel, ComparisonPanel) and panel is demo.comparison
    qtbot.waitUntil(lambda: not panel.pending and bool(panel.solutions), timeout=5000)
    assert panel.oscillator == window.state.oscillator and panel.active
    window.activateWindow()  # Space still plays and pauses from a spin box of a panel built later
    qtbot.waitUntil(lambda: QApplication.activeWindow() is window, timeout=3000)
    panel.dt_spin.setFocus()
    qtbot.waitUntil(panel.dt_spin.hasFocus, timeout=3000)
    dt = panel.dt_spin.value()
    qtbot.keyClick(panel.dt_spin, Qt.Key.Key_Space)
    assert demo.clock.playing and panel.dt_spin.value() == dt
    demo.clock.pause()


def test_reading_a_panel_builds_it_hidden_and_showing_keeps_it(qtbot):
    win = MainWindow()
    qtbot.addWidget(win)
    panel = win.demo.comparison  # code that asks gets the panel, before any show or idle turn
    assert isinstance(panel, ComparisonPanel) and not panel.active and panel.solutions == {}
    win.show()
    show_tab(qtbot, win, win.demo.comparison_dock)
    assert win.demo.comparison_dock.widget() is panel and win.findChildren(ComparisonPanel) == [panel]
    qtbot.waitUntil(lambda: bool(panel.solutions), timeout=5000)
    assert panel.oscillator == win.state.oscillator
    win.demo.clock.pause()


def test_a_side_panel_is_built_on_show_with_the_current_theme_and_case(qtbot, window):
    window.set_theme("dark")
    window.apply_preset(find_preset("Resonance"))
    settle(qtbot, window)
    assert not built(window, ResonancePanel)
    window.docks["resonance"].show()
    panel = window.docks["resonance"].widget()
    assert isinstance(panel, ResonancePanel) and panel is window.panel("resonance")
    settle(qtbot, window)
    osc = window.state.oscillator
    qtbot.waitUntil(lambda: panel.analytic.getData()[0] is not None, timeout=5000)  # the engine's closed form
    omegas, amplitude = panel.analytic.getData()
    np.testing.assert_allclose(amplitude, [steady_state_amplitude(dataclasses.replace(osc, omega=w)) for w in omegas])
    assert panel.plot.backgroundBrush().color().name().upper() == DARK.background.upper()
    window.set_theme("light")  # and follows the window from then on
    assert panel.plot.backgroundBrush().color().name().upper() != DARK.background.upper()


def test_the_poincare_panel_read_before_its_dock_opens_is_the_one_shown(qtbot, window):
    panel = window.panel("poincare")
    assert isinstance(panel, PoincarePanel) and not panel.isVisible()
    window.docks["poincare"].show()
    assert window.docks["poincare"].widget() is panel and window.panel("poincare") is panel
    qtbot.waitUntil(lambda: "needs a periodic driving" in panel.status.text(), timeout=5000)


def test_the_zoom_set_before_a_panel_is_built_reaches_it(qtbot):
    win = MainWindow()
    qtbot.addWidget(win)
    win.apply_zoom(1.5)
    assert not built(win, EnergyPanel)
    axis = win.demo.energy.plot.getPlotItem().getAxis("left")
    assert axis.label.font().pointSizeF() == pytest.approx(win.font().pointSizeF())
    assert win.font().pointSizeF() == pytest.approx(11.0 * 1.5)


# -- LazyPanel on its own -----------------------------------------------------------------------
def test_lazy_panel_builds_once_on_first_show(qtbot):
    host = QWidget()
    qtbot.addWidget(host)
    dock = QDockWidget("d", host)
    dock.setObjectName("d")
    calls = []
    lazy = LazyPanel(dock, lambda: calls.append(1) or QLabel("panel"))
    built = []
    lazy.built.connect(built.append)
    assert not lazy.is_built and calls == []
    host.show()
    dock.show()
    assert lazy.is_built and calls == [1] and dock.widget() is lazy.get() and built == [dock.widget()]
    dock.hide()
    dock.show()
    assert calls == [1] and built == [dock.widget()]


def test_a_failed_build_raises_and_can_be_retried(qtbot):
    host = QWidget()
    qtbot.addWidget(host)
    dock = QDockWidget("d", host)
    attempts = []

    def build() -> QWidget:
        attempts.append(1)
        if len(attempts) == 1:
            raise ValueError("first build fails")
        return QLabel("panel")

    lazy = LazyPanel(dock, build)
    with pytest.raises(ValueError):
        lazy.get()
    assert not lazy.is_built
    assert isinstance(lazy.get(), QLabel) and len(attempts) == 2


def test_asking_for_a_panel_while_it_is_built_is_an_error(qtbot):
    host = QWidget()
    qtbot.addWidget(host)
    dock = QDockWidget("d", host)
    dock.setObjectName("d")
    lazy = LazyPanel(dock, lambda: lazy.get())
    with pytest.raises(RuntimeError, match="while being built"):
        lazy.get()


def test_the_spectrum_tab_lets_go_of_its_spectrum_behind_another_and_shows_the_current_run_again(qtbot, window):
    dock = window.docks["spectrum"]
    dock.show()
    show_tab(qtbot, window, dock)
    panel = window.panel("spectrum")
    assert panel.result is not None and len(panel.curve.getData()[0]) > 0
    other = window.docks["resonance"]
    other.show()
    window.tabifyDockWidget(dock, other)
    show_tab(qtbot, window, other)
    drawn = panel.curve.getData()[0]
    assert panel.result is None and (drawn is None or len(drawn) == 0)
    window.state.set_value("k", 4.0)
    settle(qtbot, window)
    assert panel.result is None  # behind a tab: nothing is computed
    show_tab(qtbot, window, dock)
    assert panel.result is not None
    assert panel.natural_line.value() == pytest.approx(2.0)  # ω₀ = √(k/m) of the current run


def test_a_panel_closed_while_behind_another_tab_lets_go_of_what_it_computed_on_request(qtbot, window):
    """Behind a tab the orbit diagram keeps the diagram it was asked for; its dock closed, it holds nothing."""
    window.apply_preset(find_preset("Ueda, chaotic"))
    dock = window.docks["orbit_diagram"]
    dock.show()
    show_tab(qtbot, window, dock)
    panel = window.panel("orbit_diagram")
    panel.parameter.setCurrentIndex(panel.parameter.findData("A"))
    panel.low.setText("7")
    panel.high.setText("8")
    panel.values.setValue(5)
    panel.periods.setValue(8)
    panel.transient.setValue(10)
    assert panel.compute()
    qtbot.waitUntil(lambda: panel.diagram is not None, timeout=60_000)
    other = window.docks["resonance"]
    other.show()
    window.tabifyDockWidget(other, dock)
    show_tab(qtbot, window, other)
    assert panel.diagram is not None  # behind a tab: the diagram asked for stays
    dock.close()
    settle(qtbot, window)
    assert panel.diagram is None and len(panel.points.getData()[0]) == 0
    assert window.engine.result("orbit_diagram") is None


@pytest.mark.parametrize("preset", ["Resonance", "Duffing, hardening"])
def test_the_resonance_legend_sits_above_every_curve_at_any_dock_size(qtbot, window, preset):
    window.apply_preset(find_preset(preset))
    window.apply_workspace("resonance")
    dock = window.docks["resonance"]
    panel = window.panel("resonance")
    settle(qtbot, window, timeout=120_000)  # the sweeps of a Duffing spring run in the pool
    item = panel.plot.getPlotItem()
    view = item.getViewBox()
    for width in (340, 600):
        window.resizeDocks([dock], [width], Qt.Orientation.Horizontal)
        settle(qtbot, window)
        legend = panel.legend.sceneBoundingRect()
        assert 0 < legend.height() < 0.4 * view.height()  # a plot with room for its legend
        assert legend.bottom() <= view.sceneBoundingRect().top() + 1, (width, legend)  # above every curve
        drawn = [curve for curve in (panel.analytic, panel.up, panel.down) if curve.xData is not None]
        highest = max(float(np.nanmax(curve.yData)) for curve in drawn if len(curve.yData))
        assert view.viewRange()[1][1] >= highest  # and the peak is on the plot
