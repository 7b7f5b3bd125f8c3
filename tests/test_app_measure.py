"""Measure on x(t): clicks snap to peaks, two peaks give period and damping, a linear motion splits in two."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from PySide6.QtCore import QEvent, QPoint, QPointF, Qt
from PySide6.QtGui import QColor, QMouseEvent
from PySide6.QtWidgets import QApplication, QToolButton

from springlab.app.drawing.theme import DARK, LIGHT
from springlab.app.views.time_panel import TimePlot
from springlab.model import Oscillator, exact_solution, peaks, simulate
from springlab.pg_setup import configure_pyqtgraph

configure_pyqtgraph()

#: Lightly damped and free: ζ = b/(2√(km)) = 0.05, ω_d = ω₀·√(1 − ζ²).
FREE = Oscillator(m=1.0, k=1.0, b=0.1, A=0.0, omega=0.0)
ZETA = 0.05
OMEGA_D = math.sqrt(1.0 - ZETA**2)
DRIVEN = Oscillator(m=1.0, k=4.0, b=0.4, A=1.0, omega=1.5)


@pytest.fixture
def plot(qtbot):
    widget = TimePlot(LIGHT)
    qtbot.addWidget(widget)
    widget.resize(700, 450)
    widget.show()
    qtbot.waitExposed(widget)
    widget.show_solution(simulate(FREE, 1.0, 0.0, 40.0, 0.005, "rk4"))
    qtbot.wait(10)
    return widget


def pixel(plot: TimePlot, t: float, x: float) -> QPoint:
    scene = plot.getPlotItem().getViewBox().mapViewToScene(QPointF(t, x))
    return plot.mapFromScene(scene)


def click(qtbot, plot: TimePlot, t: float, x: float, offset: QPoint | None = None) -> None:
    """Press and release at (t, x) plus ``offset`` pixels, sent as events (a plot alone accepts no press)."""
    point = pixel(plot, t, x) + (offset or QPoint(0, 0))
    viewport = plot.viewport()
    for kind, buttons in ((QEvent.Type.MouseButtonPress, Qt.MouseButton.LeftButton),
                          (QEvent.Type.MouseButtonRelease, Qt.MouseButton.NoButton)):
        event = QMouseEvent(kind, QPointF(point), QPointF(viewport.mapToGlobal(point)), Qt.MouseButton.LeftButton,
                            buttons, Qt.KeyboardModifier.NoModifier)
        QApplication.sendEvent(viewport, event)


def test_the_measure_button_is_on_the_plot(plot):
    button = plot.findChild(QToolButton, "measure_toggle")
    assert button is plot.measure.button and button.isCheckable() and button.isVisible()
    area = plot.mapFromScene(plot.getPlotItem().getViewBox().sceneBoundingRect()).boundingRect()
    assert area.contains(button.geometry())


def test_in_a_narrow_plot_the_buttons_go_above_the_curve_and_come_back_when_it_widens(qtbot, plot):
    """The Resonance workspace's x(t) on a projector: stacked over the plot they hid its top right peaks."""
    plot.show_solution(simulate(DRIVEN, 1.0, 0.0, 40.0, 0.005, "rk4"), oscillator=DRIVEN)  # both buttons shown
    buttons = [plot.measure.button, plot.measure.split_button]
    view = plot.getPlotItem().getViewBox()

    def area():
        return plot.mapFromScene(view.sceneBoundingRect()).boundingRect()

    assert all(area().contains(b.geometry()) for b in buttons) and not plot.measure.buttons_above
    tall_height = area().height()
    for width in (260, 170):  # at 170 px only the short text of the split fits beside Measure
        plot.resize(width, 600)
        qtbot.waitUntil(lambda: plot.measure.buttons_above)
        qtbot.wait(10)
        for button in buttons:
            assert button.isVisible() and not area().intersects(button.geometry())
            assert plot.rect().contains(button.geometry())
        assert not buttons[0].geometry().intersects(buttons[1].geometry())
    plot.resize(700, 450)
    qtbot.waitUntil(lambda: not plot.measure.buttons_above)
    qtbot.wait(10)
    assert area().height() == tall_height  # the strip is given back
    assert all(area().contains(b.geometry()) for b in buttons)


def test_in_a_short_plot_the_buttons_stay_on_it(qtbot, plot):
    """A short x(t) (the Classroom workspace's) keeps its height for the curve: no strip above it."""
    plot.show_solution(simulate(DRIVEN, 1.0, 0.0, 40.0, 0.005, "rk4"), oscillator=DRIVEN)
    plot.resize(300, 150)
    qtbot.wait(50)
    assert not plot.measure.buttons_above
    view = plot.getPlotItem().getViewBox()
    area = plot.mapFromScene(view.sceneBoundingRect()).boundingRect()
    assert area.contains(plot.measure.button.geometry())


def test_a_click_near_a_peak_snaps_to_it(qtbot, plot):
    found = peaks(plot.measure.solution)
    click(qtbot, plot, found.t[2], found.x[2])  # off: measure mode is not on, nothing is picked
    assert plot.measure.picked == []
    plot.measure.button.click()
    click(qtbot, plot, found.t[2], found.x[2], QPoint(12, 9))
    assert plot.measure.picked == [2]
    t, x = plot.measure.marks.getData()
    np.testing.assert_allclose([t[0], x[0]], [found.t[2], found.x[2]])
    assert "Click another peak" in plot.measure.readout.text()


def test_a_click_far_from_every_peak_picks_nothing(qtbot, plot):
    plot.measure.button.click()
    found = peaks(plot.measure.solution)
    trough_t = 0.5 * (found.t[1] + found.t[2])  # half a period on: a minimum, far below both peaks
    click(qtbot, plot, trough_t, float(np.interp(trough_t, plot.measure.solution.t, plot.measure.solution.x)))
    assert plot.measure.picked == [] and "No peak near the click" in plot.measure.readout.text()


def test_two_peaks_give_the_period_and_damping_ratio(qtbot, plot):
    plot.measure.button.click()
    found = peaks(plot.measure.solution)
    click(qtbot, plot, found.t[1], found.x[1], QPoint(-5, 6))
    click(qtbot, plot, found.t[4], found.x[4], QPoint(4, 4))
    measured = plot.measure.measurement()
    assert plot.measure.picked == [1, 4] and measured.cycles == 3
    assert measured.period == pytest.approx(2 * math.pi / OMEGA_D, rel=0.01)
    assert measured.frequency == pytest.approx(OMEGA_D, rel=0.01)
    assert measured.damping_ratio == pytest.approx(ZETA, rel=0.01)
    text = plot.measure.readout.text()
    assert f"T = {measured.period:.4g} s" in text and f"ζ = {measured.damping_ratio:.4g}" in text
    assert "δ = " in text and "over 3 periods" in text and "driven" not in text


def test_escape_and_toggling_off_clear_the_marks(qtbot, plot):
    plot.measure.button.click()
    found = peaks(plot.measure.solution)
    for i in (0, 1):
        click(qtbot, plot, found.t[i], found.x[i])
    assert len(plot.measure.picked) == 2
    plot.setFocus()
    qtbot.keyClick(plot, Qt.Key.Key_Escape)
    assert plot.measure.picked == [] and len(plot.measure.marks.getData()[0]) == 0
    click(qtbot, plot, found.t[3], found.x[3])
    assert plot.measure.picked == [3]
    plot.measure.button.click()  # off
    assert plot.measure.picked == [] and not plot.measure.readout.isVisible()
    assert len(plot.measure.marks.getData()[0]) == 0


def test_a_second_click_on_a_marked_peak_unmarks_it(qtbot, plot):
    plot.measure.button.click()
    found = peaks(plot.measure.solution)
    click(qtbot, plot, found.t[2], found.x[2])
    click(qtbot, plot, found.t[2], found.x[2])
    assert plot.measure.picked == []


def test_the_marks_follow_a_new_run_to_its_peaks(qtbot, plot):
    plot.measure.button.click()
    found = peaks(plot.measure.solution)
    click(qtbot, plot, found.t[1], found.x[1])
    click(qtbot, plot, found.t[3], found.x[3])
    plot.show_solution(simulate(dataclasses.replace(FREE, b=0.2), 1.0, 0.0, 40.0, 0.005, "rk4"))
    assert plot.measure.picked == [1, 3]
    assert plot.measure.measurement().damping_ratio == pytest.approx(0.1, rel=0.01)


# -- transient and steady state --------------------------------------------------------
def test_transient_plus_steady_is_the_linear_driven_run(qtbot, plot):
    solution = simulate(DRIVEN, 1.0, 0.5, 30.0, 0.002, "rk4")
    plot.show_solution(solution, oscillator=DRIVEN)
    split = plot.measure.split_button
    assert split.isVisible() and not plot.measure.transient.isVisible()
    assert plot.measure.legend_labels() == []  # nothing extra drawn: no legend
    split.click()
    transient, steady = plot.measure.transient.samples[1], plot.measure.steady.samples[1]
    np.testing.assert_allclose(transient + steady, solution.x, atol=1e-7)
    np.testing.assert_allclose(transient + steady, exact_solution(DRIVEN, 1.0, 0.5, solution.t)[0], atol=1e-9)
    assert abs(transient[-1]) < 0.01 * abs(transient[0])  # the transient dies away, as e^(−b·t/2m)
    assert plot.measure.legend_labels() == ["x(t)", "transient", "steady state"]
    split.click()
    assert not plot.measure.transient.isVisible() and plot.measure.legend_labels() == []


def test_the_split_is_offered_for_linear_laws_only(qtbot, plot):
    plot.show_solution(simulate(DRIVEN, 1.0, 0.5, 10.0, 0.01, "rk4"), oscillator=DRIVEN)
    plot.measure.split_button.click()
    duffing = dataclasses.replace(DRIVEN, spring="k*x + x**3")
    plot.show_solution(simulate(duffing, 1.0, 0.5, 10.0, 0.01, "rk4"), oscillator=duffing)
    assert not plot.measure.split_button.isVisible() and not plot.measure.split_button.isChecked()
    assert not plot.measure.steady.isVisible() and plot.measure.legend_labels() == []
    plot.show_solution(simulate(FREE, 1.0, 0.0, 10.0, 0.01, "rk4"), oscillator=FREE)
    assert not plot.measure.split_button.isVisible()  # undriven: the whole motion is the transient
    undamped = dataclasses.replace(DRIVEN, b=0.0, omega=2.0)  # at resonance: no steady state to split off
    plot.show_solution(simulate(undamped, 1.0, 0.5, 10.0, 0.01, "rk4"), oscillator=undamped)
    assert plot.measure.split_button.isVisible()
    plot.measure.split_button.click()
    assert plot.measure.split() is None and not plot.measure.steady.isVisible()


def test_the_readout_follows_the_theme(plot):
    plot.measure.button.click()
    assert plot.measure.readout.isVisible()
    for theme in (DARK, LIGHT):
        plot.set_theme(theme)
        assert f"color: {QColor(theme.foreground).name()};" in plot.measure.readout.styleSheet()


def test_the_window_has_the_measure_tool_on_x_of_t(window):
    button = window.findChild(QToolButton, "measure_toggle")
    assert button is not None and button.parent() is window.time_plot and button.isVisible()


def test_the_readout_has_the_plots_font_also_when_zoomed(plot):
    plot.measure.button.click()
    font = plot.font()
    font.setPointSizeF(17.0)
    plot.setFont(font)
    assert plot.measure.readout.font().pointSizeF() == 17.0
