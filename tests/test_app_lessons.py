"""Each workspace ready for its lesson on a 1024 × 768 projector.

Classroom shows m, k, b, A and ω without a scroll; Chaos carries A, ω, b
and the laws' constants under its Poincaré section, and without driving
says so in the plot with a button to a chaotic example; the ω slider gives
a lightly damped resonance peak room enough to be found with the mouse; the
ω line of the resonance explorer is inside the plot, labelled and under the
pointer at every ω; a period-1 section is drawn over a readable span.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from gui import settle
from PySide6.QtCore import QPoint, QPointF, QRect, QRectF, Qt
from PySide6.QtGui import QAction
from PySide6.QtWidgets import QDoubleSpinBox, QSlider, QStyle, QStyleOptionSlider

import springlab.app.shell.window_layout as window_layout
import springlab.app.shell.workspaces as workspaces
from springlab.app import MainWindow
from springlab.app.views.poincare_panel import least_span

OSCILLATOR = ("m", "k", "b", "A", "omega")


@pytest.fixture
def screen(monkeypatch):
    """A 1024 × 768 screen for the window and its workspaces (offscreen, the screen is faked)."""
    area = QRect(0, 0, 1024, 768)
    for module in (window_layout, workspaces):
        monkeypatch.setattr(module, "available_geometry", lambda _window, area=area: QRect(area))
    return area


@pytest.fixture
def win(qtbot, screen):
    window = MainWindow(workspace="phase_plane")
    qtbot.addWidget(window)
    window.show()
    qtbot.waitExposed(window)
    settle(qtbot, window)
    qtbot.waitUntil(lambda: window.features["first_start"].note is None, timeout=60_000)
    yield window
    window.demo.clock.pause()


def switch(qtbot, window, key: str) -> None:
    window.workspace_actions[key].trigger()
    settle(qtbot, window, timeout=60_000)
    qtbot.wait(50)  # the workspace's second sizing pass


def in_viewport(widget, scroll) -> bool:
    rect = QRect(widget.mapTo(scroll.viewport(), QPoint(0, 0)), widget.size())
    return widget.isVisible() and scroll.viewport().rect().contains(rect)


def inside(widget, outer) -> bool:
    return widget.isVisible() and outer.rect().contains(QRect(widget.mapTo(outer, QPoint(0, 0)), widget.size()))


def test_classroom_shows_m_k_b_a_and_omega_and_a_new_constant_without_scrolling(qtbot, win):
    switch(qtbot, win, "classroom")
    scroll = win.parameter_dock.widget()

    def assert_rows_shown(names, step):
        assert scroll.verticalScrollBar().value() == 0, step
        for name in names:
            for kind, prefix in ((QSlider, "slider"), (QDoubleSpinBox, "param")):
                widget = win.findChild(kind, f"{prefix}_{name}")
                assert in_viewport(widget, scroll), (step, widget.objectName(), scroll.viewport().size())

    assert_rows_shown(OSCILLATOR, "zoom 1")
    while True:  # and at the largest zoom the window allows
        zoom = win.zoom
        win.step_zoom(+1)
        qtbot.wait(50)
        if win.zoom <= zoom:
            break
    assert win.zoom > 1.0
    assert_rows_shown(OSCILLATOR, f"zoom {win.zoom:.2f}")
    win.apply_zoom(1.0)
    qtbot.wait(50)
    assert win.apply_laws(spring="k*x + eps*x**3")
    qtbot.waitUntil(lambda: win.findChild(QSlider, "slider_eps") is not None)
    qtbot.wait(50)
    assert_rows_shown((*OSCILLATOR, "eps"), "a constant added")


def test_chaos_has_a_omega_b_and_each_law_constant_under_the_section(qtbot, win):
    switch(qtbot, win, "chaos")
    panel = win.panel("poincare")
    for name in ("A", "omega", "b"):
        assert inside(panel.findChild(QDoubleSpinBox, f"poincare_{name}"), panel), name
    assert win.apply_laws(spring="k*x + eps*x**3")
    qtbot.waitUntil(lambda: panel.findChild(QDoubleSpinBox, "poincare_eps") is not None)
    qtbot.wait(50)
    assert inside(panel.findChild(QDoubleSpinBox, "poincare_eps"), panel)
    box = panel.findChild(QDoubleSpinBox, "poincare_A")
    count = win.state.history.count()
    box.setFocus()
    box.selectAll()
    qtbot.keyClicks(box, "0.75")
    assert win.state.oscillator.A == 0.0  # typing alone starts no new section
    qtbot.keyClick(box, Qt.Key.Key_Return)
    assert win.state.oscillator.A == 0.75 and win.state.history.count() == count + 1
    win.state.set_value("A", 0.25)  # a change from elsewhere shows in the box
    assert box.value() == 0.25


def test_without_driving_the_section_says_so_in_the_plot_and_one_click_shows_chaos(qtbot, win):
    switch(qtbot, win, "chaos")
    panel = win.panel("poincare")
    qtbot.waitUntil(lambda: panel.hint.isVisible())
    assert inside(panel.hint, panel.plot) and inside(panel.hint.button, panel.hint)
    assert "No driving" in panel.hint.label.text()
    qtbot.mouseClick(panel.hint.button, Qt.MouseButton.LeftButton)
    assert win.state.oscillator.spring == "k*x**3" and win.state.oscillator.A == 7.5
    qtbot.waitUntil(lambda: not panel.hint.isVisible() and bool(panel.sections), timeout=60_000)
    xs, vs = panel.sections[0]
    assert len(xs) > 100 and np.ptp(xs) > 0.5 and np.ptp(vs) > 0.5  # a strange attractor, not a point


def tick_labels(plot, name: str, low: float, high: float) -> list[str]:
    """The tick labels axis ``name`` draws over ``low`` … ``high``."""
    axis = plot.getAxis(name)
    length = axis.width() if name in ("left", "right") else axis.height()
    size = axis.height() if name in ("left", "right") else axis.width()
    labels = []
    for spacing, values in axis.tickValues(low, high, size or length):
        shown = [v for v in values if low <= v <= high]
        labels += [s for s in axis.tickStrings(shown, axis.autoSIPrefixScale, spacing) if s]
    return labels


def test_a_period_one_section_keeps_a_readable_span_with_tick_labels(qtbot, win):
    win.findChild(QAction, "preset_7").trigger()  # Duffing, period 1
    switch(qtbot, win, "chaos")
    panel = win.panel("poincare")
    qtbot.waitUntil(lambda: bool(panel.sections) and not panel.pending, timeout=60_000)
    qtbot.wait(100)
    xs, vs = panel.sections[0]
    assert np.ptp(xs) < 1e-3 and np.ptp(vs) < 1e-3  # period 1: one point, up to rounding
    (x0, x1), (v0, v1) = panel.plot.getPlotItem().getViewBox().viewRange()
    size = max(np.abs(xs).max(), np.abs(vs).max())
    for low, high, values in ((x0, x1, xs), (v0, v1, vs)):
        assert high - low >= 0.99 * least_span(panel.sections) >= 0.1 * size, (low, high)
        assert low < values.mean() < high
    for name, (low, high) in (("bottom", (x0, x1)), ("left", (v0, v1))):
        assert len(set(tick_labels(panel.plot, name, low, high))) >= 2, name


def peak_pixels(slider: QSlider, spec, m: float, k: float, b: float) -> int:
    """How many pixels of the slider's travel the amplitude stays above its peak / √2 for."""
    positions = np.arange(slider.minimum(), slider.maximum() + 1)
    omegas = np.array([spec.from_slider(int(p)) for p in positions])
    amplitude = 1.0 / np.hypot(k - m * omegas**2, b * omegas)
    above = positions[amplitude >= amplitude.max() / math.sqrt(2)]
    option = QStyleOptionSlider()
    slider.initStyleOption(option)
    style = slider.style()
    groove = style.subControlRect(QStyle.ComplexControl.CC_Slider, option, QStyle.SubControl.SC_SliderGroove, slider)
    handle = style.subControlRect(QStyle.ComplexControl.CC_Slider, option, QStyle.SubControl.SC_SliderHandle, slider)
    span = groove.width() - handle.width()
    ends = [QStyle.sliderPositionFromValue(slider.minimum(), slider.maximum(), int(p), span) for p in above[[0, -1]]]
    return ends[1] - ends[0]


@pytest.mark.parametrize("workspace", ["resonance", "classroom"])
def test_the_omega_slider_gives_a_lightly_damped_peak_fifteen_pixels(qtbot, win, workspace):
    switch(qtbot, win, workspace)
    slider = win.findChild(QSlider, "slider_omega")
    panel = win.parameter_panel
    # The peak's share of the range is about 1/Q, Q = m·ω₀/b: 15 px at the lesson's m = k = 1, b = 0.1
    # (Q = 10), more for a broader peak (Q = 7), fewer for a sharper one (Q = 14, Q = 20).
    for k, m, least in ((1.0, 1.0, 15), (0.5, 1.0, 15), (1.0, 2.0, 10), (4.0, 1.0, 7)):
        win.state.set_value("k", k)
        win.state.set_value("m", m)
        win.state.set_value("b", 0.1)
        spec = panel.specs["omega"]
        assert spec.centre == pytest.approx(math.sqrt(k / m))  # the range follows ω₀
        assert spec.slider_range == (0.0, pytest.approx(2 * math.sqrt(k / m)))
        assert peak_pixels(slider, spec, m, k, 0.1) >= least, (k, m)
    win.state.set_value("omega", 0.0)
    slider.setValue(slider.maximum() // 2)  # the middle of the slider is ω₀
    assert win.state.oscillator.omega == pytest.approx(2.0, abs=1e-3)  # ω₀ of k = 4, m = 1
    slider.setValue(0)
    assert win.state.oscillator.omega == 0.0
    win.state.set_value("omega", 50.0)  # past the slider's end: the box holds it, the slider sits at its end
    assert slider.value() == slider.maximum() and win.findChild(QDoubleSpinBox, "param_omega").value() == 50.0


def test_the_omega_line_is_inside_the_plot_labelled_and_grabbable_at_every_omega(qtbot, win):
    switch(qtbot, win, "resonance")
    panel = win.panel("resonance")
    win.state.set_value("A", 0.5)
    win.state.set_value("b", 0.1)
    view = panel.plot.getPlotItem().getViewBox()
    for omega in (0.0, 0.5, 1.0, 2.5, 4.9):
        win.state.set_value("omega", omega)
        settle(qtbot, win, timeout=60_000)
        qtbot.wait(20)
        box = view.sceneBoundingRect()
        at = view.mapViewToScene(QPointF(omega, 0.5 * sum(view.viewRange()[1]))).x()
        assert box.left() + 3 <= at <= box.right() - 3, (omega, at, box)
        grabbed = panel.plot.scene().items(QPointF(at, box.center().y()))
        assert panel.marker in grabbed, omega
        label = panel.marker.label
        assert label.isVisible() and label.toPlainText() == f"ω = {omega:.3g}"
        shown = label.mapRectToScene(label.boundingRect())
        assert QRectF(box).adjusted(-1, -1, 1, 1).contains(shown), (omega, shown, box)
        assert label.textItem.font().bold() and label.textItem.font().pointSizeF() >= panel.font().pointSizeF()
        assert label.color.name() == win.theme.foreground.lower()
