"""The animation as a pendulum for a k·sin(x) law, and dragging the mass to set x₀ and v₀."""

from __future__ import annotations

import math

import numpy as np
import pytest
from gui import settle
from PySide6.QtCore import QEvent, QPoint, QPointF, Qt
from PySide6.QtGui import QMouseEvent
from PySide6.QtWidgets import QApplication

from springlab.app.drawing.theme import LIGHT
from springlab.app.state.presets import find_preset
from springlab.app.views.animation_view import REACH, X_EQUILIBRIUM, AnimationView
from springlab.app.views.pendulum_drawing import ROD, is_pendulum
from springlab.model import Oscillator, simulate


@pytest.mark.parametrize("law, constants", [
    ("k*sin(x)", {}), ("k * sin( x )", {}), ("sin(x)*k", {}), ("2*sin(x)", {}), ("g/L*sin(x)", {"g": 9.81, "L": 2.0}),
    ("m*k*sin(x)", {}),
])
def test_pendulum_laws_are_recognised(law, constants):
    assert is_pendulum(Oscillator(spring=law, constants=constants))


@pytest.mark.parametrize("law", ["k*x", "k*x + 0.5*x**3", "k*sin(2*x)", "k*sin(x) + 0.1*x", "-sin(x)", "k*x**3"])
def test_other_laws_are_not(law):
    assert not is_pendulum(Oscillator(spring=law))


def test_k_sin_x_is_a_pendulum_whatever_the_sign_of_k():
    assert is_pendulum(Oscillator(k=-0.5, spring="k*sin(x)"))
    assert is_pendulum(Oscillator(k=0.0, spring="k*sin(x)"))


def pendulum_window(qtbot, window):
    window.state.apply_preset(find_preset("pendulum"))
    settle(qtbot, window)
    return window.demo.animation


def test_the_pendulum_preset_draws_a_pendulum_at_the_angle_x(qtbot, window):
    view = pendulum_window(qtbot, window)
    assert view.mode == "pendulum"
    assert not any(item.isVisible() for item in view.spring_items)
    drawing = view.pendulum
    assert drawing.rod.isVisible() and drawing.bob.isVisible()
    demo, sol = window.demo, window.solution
    for t in (0.0, 1.5, 7.25):
        demo.clock.seek(t)
        i = round(t / window.state.run.dt)
        theta = float(sol.x[i])
        bob = drawing.bob.pos()
        assert (bob.x(), bob.y()) == pytest.approx((ROD * math.sin(theta), ROD * math.cos(theta)), abs=1e-9)
        assert drawing.rod.line().p2() == bob
        assert view.displayed_x == pytest.approx(math.remainder(theta, 2 * math.pi), abs=1e-9)
        assert drawing.angle_label.text() == f"θ = {theta:.2f} rad ({math.degrees(theta):.0f}°)".replace("-", "−")
    assert [label.text() for label in drawing.tick_labels] == ["0", "π/2", "−π/2", "±π"]
    assert "rad" in drawing.law_label.text() and "sin" in drawing.law_label.text()


def test_the_drawing_follows_the_law(qtbot, window):
    view = pendulum_window(qtbot, window)
    window.state.set_laws(spring="k*x")
    settle(qtbot, window)
    assert view.mode == "spring"
    assert view.block.isVisible() and not view.pendulum.bob.isVisible()
    assert view.cylinder.isVisible()  # b = 0.1: the dashpot comes back
    window.state.set_laws(spring="sin(x) * k")
    settle(qtbot, window)
    assert view.mode == "pendulum" and not view.cylinder.isVisible()


def test_a_driven_pendulum_shows_the_force_along_its_path(qtbot, window):
    view = pendulum_window(qtbot, window)
    window.state.update(A=0.5, omega=0.8)
    settle(qtbot, window)
    window.demo.clock.seek(2.0)
    drawing = view.pendulum
    assert drawing.arrow.isVisible() and not drawing.arrow.path().isEmpty()
    assert drawing.force_label.text().startswith("F = ")
    texts = [label.text() for label in drawing.readouts]
    assert texts[1] == drawing.force_label.text()
    tops = [label.pos().y() for label in (view.time_label, *drawing.readouts)]
    assert tops == sorted(tops) and len(set(tops)) == len(tops)  # one line each, none over another


# -- dragging ---------------------------------------------------------------------------------
def drag(view, start: QPointF, end: QPointF, modifier=Qt.KeyboardModifier.NoModifier) -> None:
    """Press on scene point ``start``, move with the button held, release at ``end``."""
    viewport = view.viewport()
    left, none = Qt.MouseButton.LeftButton, Qt.MouseButton.NoButton

    def send(kind, scene_point: QPointF, button, buttons):
        pixel = view.mapFromScene(scene_point)
        event = QMouseEvent(kind, QPointF(pixel), QPointF(viewport.mapToGlobal(pixel)), button, buttons, modifier)
        QApplication.sendEvent(viewport, event)

    send(QEvent.Type.MouseButtonPress, start, left, left)
    for i in range(1, 6):
        send(QEvent.Type.MouseMove, start + (end - start) * (i / 5), none, left)
    send(QEvent.Type.MouseButtonRelease, end, left, none)


def pixel_angle_tolerance(view) -> float:
    """The angle one pixel at the bob spans, plus the 0.01 rad grid."""
    return 1.5 / (ROD * view.transform().m11()) + 0.005


def test_dragging_the_bob_sets_x0_to_its_angle(qtbot, window):
    view = pendulum_window(qtbot, window)
    demo = window.demo
    demo.clock.seek(5.0)
    demo.clock.play()
    start = view.pendulum.bob_centre
    target = QPointF(ROD * math.sin(-1.0), ROD * math.cos(-1.0))
    drag(view, start, target)
    assert not demo.clock.playing and demo.clock.t == 0.0  # the drawing shows the state being set
    x0 = window.state.run.x0
    assert x0 == pytest.approx(-1.0, abs=pixel_angle_tolerance(view))
    assert x0 == round(x0, 2)  # on the spin box's 0.01 grid
    assert window.state.run.v0 == 0.0
    settle(qtbot, window)
    assert window.solution.x[0] == x0
    assert view.displayed_x == pytest.approx(x0, abs=1e-9)
    assert not view.drag_label.isVisible()


def test_shift_drag_sets_v0_along_the_path(qtbot, window):
    view = pendulum_window(qtbot, window)
    x0 = window.state.run.x0
    window.demo.clock.seek(0.0)
    start = view.pendulum.bob_centre
    tangent = view.pendulum.tangent()
    drag(view, start, start + tangent * (ROD / 2), Qt.KeyboardModifier.ShiftModifier)
    assert window.state.run.x0 == x0
    v0 = window.state.run.v0
    assert v0 > 0
    assert v0 == pytest.approx(0.5 * view.velocity_per_reach, abs=0.02 * view.velocity_per_reach)


def test_dragging_the_block_sets_x0_in_metres(qtbot, window):
    view = window.demo.animation
    assert view.mode == "spring"
    window.demo.clock.seek(0.0)
    scale = view.metres_per_reach
    start = view.block.sceneBoundingRect().center()
    drag(view, start, QPointF(X_EQUILIBRIUM - REACH / 2, start.y()))
    assert window.state.run.x0 == pytest.approx(-scale / 2, abs=0.01 + 1.5 * scale / (REACH * view.transform().m11()))
    window.demo.clock.seek(0.0)
    start = view.block.sceneBoundingRect().center()
    drag(view, start, start + QPointF(REACH / 4, 0.0), Qt.KeyboardModifier.ShiftModifier)
    assert window.state.run.v0 == pytest.approx(view.velocity_per_reach / 4, abs=0.02 * view.velocity_per_reach)


def test_a_press_beside_the_mass_changes_nothing(qtbot, window):
    view = window.demo.animation
    run = window.state.run
    corner = view.mapToScene(QPoint(3, 3))
    drag(view, corner, corner + QPointF(50.0, 0.0))
    assert window.state.run == run


def test_without_a_state_the_mass_cannot_be_dragged(qtbot):
    view = AnimationView(LIGHT)
    qtbot.addWidget(view)
    view.resize(600, 240)
    view.show()
    osc = Oscillator()
    view.set_system(osc, simulate(osc, 1.0, 0.0, 10.0, 0.01))
    view.show_sample(0.0, 1.0, 0.0)
    grabs = []
    view.grabbed.connect(lambda: grabs.append(1))
    start = view.block.sceneBoundingRect().center()
    drag(view, start, start + QPointF(30.0, 0.0))
    assert grabs == [] and view.displayed_x == pytest.approx(1.0)


def test_the_plots_axes_are_in_radians_for_a_pendulum_and_in_metres_for_a_spring(qtbot):
    from springlab.app import MainWindow
    from springlab.app.state.presets import find_preset

    window = MainWindow()
    qtbot.addWidget(window)

    def labels():
        phase, time = window.phase_plot.getPlotItem(), window.time_plot.getPlotItem()
        # the titles set, each shown in full or as its symbol and unit, whichever fits its axis
        return (phase.axis_titles.full("bottom"), phase.axis_titles.full("left"), time.axis_titles.full("left"))

    assert labels() == ("Position x [m]", "Velocity v [m/s]", "Position x [m]")
    window.apply_preset(find_preset("Pendulum"))
    window.flush_redraw()
    assert labels() == ("Angle θ = x [rad]", "Angular velocity θ′ = v [rad/s]", "Angle θ = x [rad]")
    window.apply_preset(find_preset("Damped"))
    window.flush_redraw()
    assert labels()[0] == "Position x [m]"


def test_a_small_bobs_mass_label_never_covers_the_scale(qtbot, window):
    view = pendulum_window(qtbot, window)
    drawing = view.pendulum
    assert drawing.radius < 22  # the 1 kg preset: the label sits outside the bob
    for theta in np.linspace(-math.pi, math.pi, 33):
        drawing.show(float(theta), 0.0)
        label = drawing.mass_label.sceneBoundingRect()
        assert not label.intersects(drawing.bob.sceneBoundingRect()), theta
        for tick in drawing.tick_labels:
            assert not label.intersects(tick.sceneBoundingRect()), (theta, tick.text())
