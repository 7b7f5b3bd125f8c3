"""The phase plane: click-to-seed with real mouse events, seeds, undo, the field and equilibria."""

from __future__ import annotations

import numpy as np
import pytest
from gui import settle
from PySide6.QtCore import QEvent, QPoint, QPointF, Qt
from PySide6.QtGui import QAction, QHelpEvent, QMouseEvent
from PySide6.QtWidgets import QApplication, QPushButton, QToolTip

from springlab.app.state.presets import find_preset
from springlab.app.state.seeds import MAX_SEEDS
from springlab.model import Oscillator, simulate
from springlab.pg_setup import configure_pyqtgraph

configure_pyqtgraph()


def view_of(win):
    return win.phase_plot.getPlotItem().getViewBox()


def to_pixel(win, x: float, v: float) -> QPoint:
    """Viewport pixel of the data point (x, v)."""
    scene = view_of(win).mapViewToScene(QPointF(x, v))
    return win.phase_plot.mapFromScene(scene)


def click(qtbot, win, x: float, v: float, modifier=Qt.KeyboardModifier.NoModifier) -> QPoint:
    pixel = to_pixel(win, x, v)
    qtbot.mouseClick(win.phase_plot.viewport(), Qt.MouseButton.LeftButton, modifier, pixel)
    settle(qtbot, win)
    return pixel


def drag(win, start: QPoint, end: QPoint) -> None:
    """Press, move with the button held, release: QTest's mouseMove cannot hold a button."""
    viewport = win.phase_plot.viewport()
    left, none = Qt.MouseButton.LeftButton, Qt.MouseButton.NoButton
    mod = Qt.KeyboardModifier.NoModifier

    def send(kind, point, button, buttons):
        local = QPointF(point)
        event = QMouseEvent(kind, local, QPointF(viewport.mapToGlobal(point)), button, buttons, mod)
        QApplication.sendEvent(viewport, event)

    send(QEvent.Type.MouseButtonPress, start, left, left)
    steps = 8
    for i in range(1, steps + 1):
        point = start + (end - start) * i / steps
        send(QEvent.Type.MouseMove, point, none, left)
    send(QEvent.Type.MouseButtonRelease, end, left, none)


def pixel_size(win) -> tuple[float, float]:
    return view_of(win).viewPixelSize()


def test_click_adds_a_trajectory_from_the_clicked_point(qtbot, window):
    targets = [(0.4, 0.3), (-0.5, -0.4), (0.2, -0.6)]
    for x, v in targets:
        click(qtbot, window, x, v)
    assert len(window.seeds) == 3
    px, py = pixel_size(window)
    layer = window.phase_plot.seed_layer
    colours = {window.phase_plot.trajectory.opts["pen"].color().name()}
    for seed, (x, v) in zip(window.seeds, targets, strict=True):
        xs, vs = layer.curves[seed.id].samples
        assert abs(xs[0] - x) <= px and abs(vs[0] - v) <= py
        assert xs[0] == seed.x0 and vs[0] == seed.v0  # the trajectory starts exactly at the seed
        colours.add(layer.curves[seed.id].pen.color().name())
        # ... and its x(t) is in the time plot in the same colour
        time_curve = window.time_plot.seed_layer.curves[seed.id]
        assert time_curve.pen.color() == layer.curves[seed.id].pen.color()
        np.testing.assert_array_equal(time_curve.samples[1], xs)
    assert len(colours) == 4  # three seeds and the main trajectory, all different


def test_a_drag_pans_and_adds_nothing(qtbot, window):
    before = view_of(window).viewRange()
    start = to_pixel(window, 0.0, 0.0)
    drag(window, start, start + QPoint(120, 40))
    settle(qtbot, window)
    assert len(window.seeds) == 0
    assert view_of(window).viewRange() != before


def test_seeds_follow_parameter_changes(qtbot, window):
    click(qtbot, window, 0.5, 0.25)
    seed = window.seeds.seeds[0]
    window.parameter_panel.spin_boxes["b"].setValue(0.8)
    settle(qtbot, window)
    run = window.state.run
    expected = simulate(Oscillator(m=1, k=1, b=0.8), seed.x0, seed.v0, run.t_end, run.dt, run.scheme)
    xs, vs = window.phase_plot.seed_layer.curves[seed.id].samples
    assert (xs[0], vs[0]) == (seed.x0, seed.v0)
    np.testing.assert_array_equal(xs, expected.x)
    np.testing.assert_array_equal(vs, expected.v)


def test_shift_click_integrates_both_ways(qtbot, window):
    click(qtbot, window, 0.3, 0.3, Qt.KeyboardModifier.ShiftModifier)
    seed = window.seeds.seeds[0]
    assert seed.direction == "both"
    run = window.seed_runs[seed.id]
    assert run.t[0] < 0 < run.t[-1]
    assert (run.x[run.start], run.v[run.start]) == (seed.x0, seed.v0)


def test_undo_redo_delete_and_clear(qtbot, window):
    for x, v in ((0.1, 0.1), (0.2, 0.2), (0.3, 0.3)):
        click(qtbot, window, x, v)
    undo = window.findChild(QAction, "action_undo")
    redo = window.findChild(QAction, "action_redo")
    last = window.seeds.seeds[-1]
    undo.trigger()
    settle(qtbot, window)
    assert len(window.seeds) == 2 and last not in window.seeds.seeds
    assert last.id not in window.phase_plot.seed_layer.curves
    redo.trigger()
    settle(qtbot, window)
    assert window.seeds.seeds[-1] == last
    assert last.id in window.phase_plot.seed_layer.curves
    # keyboard shortcuts, as a user would press them
    qtbot.keyClick(window, Qt.Key.Key_Z, Qt.KeyboardModifier.ControlModifier)
    assert len(window.seeds) == 2
    qtbot.keyClick(window, Qt.Key.Key_Z, Qt.KeyboardModifier.ControlModifier | Qt.KeyboardModifier.ShiftModifier)
    assert len(window.seeds) == 3
    window.seeds.select(window.seeds.seeds[0].id)
    qtbot.mouseClick(window.seed_panel.findChild(QPushButton, "seed_delete"), Qt.MouseButton.LeftButton)
    assert len(window.seeds) == 2
    window.seeds.clear()
    settle(qtbot, window)
    assert len(window.seeds) == 0 and not window.phase_plot.seed_layer.curves
    undo.trigger()
    assert len(window.seeds) == 2


def test_typed_seed_and_table_edit(qtbot, window):
    panel = window.seed_panel
    panel.x0_box.setValue(0.75)
    panel.v0_box.setValue(-0.25)
    qtbot.mouseClick(panel.findChild(QPushButton, "seed_add"), Qt.MouseButton.LeftButton)
    settle(qtbot, window)
    seed = window.seeds.seeds[0]
    assert (seed.x0, seed.v0) == (0.75, -0.25)
    assert panel.table.rowCount() == 1
    panel.table.item(0, 1).setText("1.5")
    settle(qtbot, window)
    assert window.seeds.seeds[0].x0 == 1.5
    assert window.phase_plot.seed_layer.curves[seed.id].samples[0][0] == 1.5
    panel.table.item(0, 1).setText("abc")  # garbage is refused, the last good value kept
    settle(qtbot, window)
    assert window.seeds.seeds[0].x0 == 1.5
    assert panel.table.item(0, 1).text() == "1.5"


def test_hide_and_select(qtbot, window):
    click(qtbot, window, 0.2, 0.4)
    click(qtbot, window, -0.2, 0.4)
    first, second = window.seeds.seeds
    window.seed_panel.table.item(0, 0).setCheckState(Qt.CheckState.Unchecked)
    settle(qtbot, window)
    assert first.id not in window.phase_plot.seed_layer.curves
    assert second.id in window.phase_plot.seed_layer.curves
    window.seed_panel.table.selectRow(1)
    assert window.seeds.selected_id == second.id
    assert window.phase_plot.seed_layer.is_bold(second.id)
    layer = window.time_plot.seed_layer
    assert layer.is_on_top(second.id) and layer.over.zValue() > window.time_plot.curve.zValue()
    window.seed_panel.table.item(0, 0).setCheckState(Qt.CheckState.Checked)
    settle(qtbot, window)
    assert not layer.is_on_top(first.id) and layer.under.zValue() < window.time_plot.curve.zValue()
    assert layer.under.opacity() < 1.0 and not layer.is_bold(first.id)  # the others fade while one is selected


def test_palette_runs_out_into_dash_styles(qtbot, window):
    from springlab.app.drawing.theme import LIGHT

    for i in range(len(LIGHT.seed_colours) + 1):
        window.seeds.add(0.1 * i, 0.2)
    settle(qtbot, window)
    pens = [window.phase_plot.seed_layer.curves[s.id].pen for s in window.seeds]
    first = pens[: len(LIGHT.seed_colours)]
    assert len({p.color().name() for p in first}) == len(first)
    assert pens[-1].color() == pens[0].color() and pens[-1].style() != pens[0].style()


def test_stop_rules_are_visible(qtbot, window):
    window.state.update(k=-1.0, b=0.0)
    settle(qtbot, window)
    seed = window.seeds.add(0.3, 0.1)
    settle(qtbot, window)
    run = window.seed_runs[seed.id]
    assert "left the region" in run.stop_reason
    box = window.phase_plot.escape_box()
    assert not (box[0] <= run.x[-1] <= box[1] and box[2] <= run.v[-1] <= box[3])
    assert "left the region" in window.seed_panel.table.item(0, 4).text()
    # the pointer on the seed's curve (in view, away from its start marker) shows why it stopped
    viewport, curve = window.phase_plot.viewport(), window.phase_plot.seed_layer.curves[seed.id]
    start = to_pixel(window, seed.x0, seed.v0)
    pixel = next(p for p in (to_pixel(window, curve.x[k], curve.y[k]) for k in curve.drawn)
                 if viewport.rect().contains(p) and (p - start).manhattanLength() > 30)
    qtbot.wait(40)  # pyqtgraph's scene acts on one pointer move in so many milliseconds
    none, no_key = Qt.MouseButton.NoButton, Qt.KeyboardModifier.NoModifier
    move = QMouseEvent(QEvent.Type.MouseMove, QPointF(pixel), QPointF(viewport.mapToGlobal(pixel)), none, none, no_key)
    QApplication.sendEvent(viewport, move)
    QApplication.sendEvent(viewport, QHelpEvent(QEvent.Type.ToolTip, pixel, viewport.mapToGlobal(pixel)))
    assert QToolTip.text() == run.stop_reason


def test_seed_limit(qtbot, window):
    messages = []
    window.seeds.rejected.connect(messages.append)
    for i in range(MAX_SEEDS):
        window.seeds.add(0.001 * i, 0.0)
    assert window.seeds.add(1.0, 1.0) is None
    assert len(window.seeds) == MAX_SEEDS and f"at most {MAX_SEEDS}" in messages[-1]


@pytest.mark.parametrize("k, b, kind", [(1, 0.3, "stable spiral"), (1, 0, "centre"), (1, 3, "stable node"),
                                        (-1, 0, "saddle")])
def test_equilibria_are_classified(qtbot, window, k, b, kind):
    window.state.update(k=float(k), b=float(b))
    settle(qtbot, window)
    kinds = [eq.kind for eq in window.phase_plot.equilibria]
    assert kinds == [kind]
    eq = window.phase_plot.equilibria[0]
    assert (eq.x, eq.v) == pytest.approx((0.0, 0.0), abs=1e-9)
    assert "λ" in eq.description


def test_saddle_manifolds_are_drawn(qtbot, window):
    window.state.update(k=-1.0, b=0.0)
    window.phase_controls.manifold_box.setChecked(True)
    settle(qtbot, window)
    layer = window.phase_plot.manifolds
    xs, vs = layer.data()
    finite = np.isfinite(xs)
    assert finite.sum() > 100
    # For k = -1, b = 0 the manifolds are the lines v = ±x: unstable v = x, stable v = -x.
    assert np.allclose(np.abs(vs[finite]), np.abs(xs[finite]), atol=1e-3 * np.abs(xs[finite]).max())
    for name, sign in (("unstable", 1.0), ("stable", -1.0)):
        x, v = getattr(layer, name).getData()
        drawn = np.isfinite(x)
        assert drawn.sum() > 10 and np.isnan(x).sum() == 1  # two branches, one break
        assert np.allclose(v[drawn], sign * x[drawn], atol=1e-3 * np.abs(x[drawn]).max())
    assert window.phase_plot.field_note.toPlainText() == ""  # one saddle, the full duration: nothing to say


def test_nullclines_toggle(qtbot, window):
    window.phase_controls.nullcline_box.setChecked(True)
    xs, vs = window.phase_plot.nullcline_x.getData()
    assert len(xs) > 0 and np.allclose(vs, 0.0)
    window.phase_controls.nullcline_box.setChecked(False)
    settle(qtbot, window)  # a second edit in the same event-loop turn is computed on the next
    assert window.phase_plot.nullcline_x.getData()[0].size == 0


def field_endpoints(win):
    xs, ys = win.phase_plot.field.getData()
    return xs.reshape(-1, 2), ys.reshape(-1, 2)


def test_field_covers_the_view_after_zoom(qtbot, window):
    view = view_of(window)
    view.scaleBy((0.25, 0.25))
    settle(qtbot, window)
    (x0, x1), (y0, y1) = view.viewRange()
    xs, ys = field_endpoints(window)
    centres_x, centres_y = xs.mean(axis=1), ys.mean(axis=1)
    assert centres_x.min() >= x0 and centres_x.max() <= x1
    assert centres_y.min() >= y0 and centres_y.max() <= y1
    assert centres_x.max() - centres_x.min() > 0.9 * (x1 - x0)
    assert centres_y.max() - centres_y.min() > 0.9 * (y1 - y0)


def test_segments_have_equal_length_on_screen(qtbot, window):
    view = view_of(window)
    view.scaleBy((1.0, 3.0))  # a very unequal aspect
    settle(qtbot, window)
    xs, ys = field_endpoints(window)
    px, py = pixel_size(window)
    lengths = np.hypot((xs[:, 1] - xs[:, 0]) / px, (ys[:, 1] - ys[:, 0]) / py)
    nonzero = lengths[lengths > 0]
    assert nonzero.size > 0.9 * lengths.size
    assert np.allclose(nonzero, nonzero[0], rtol=1e-6)


@pytest.mark.parametrize("span", [(1e-300, 2e-300), (-1e300, 1e300), (1e8, 1e8 + 1e-6)])
def test_extreme_views_draw_equal_segments_without_a_warning(qtbot, window, span):
    """Zoomed to a pixel of 1e-303 the screen direction U/px would overflow to NaN segments (a RuntimeWarning,
    an error here); out at ±1e300 pyqtgraph's own pixel size is off by 1e17."""
    view = view_of(window)
    view.setRange(xRange=span, yRange=span, padding=0)
    settle(qtbot, window)
    xs, ys = field_endpoints(window)
    assert xs.size and np.isfinite(xs).all() and np.isfinite(ys).all()
    px, py = window.phase_plot._pixel()
    lengths = np.hypot((xs[:, 1] - xs[:, 0]) / px, (ys[:, 1] - ys[:, 0]) / py)
    nonzero = lengths[lengths > 0]
    if span[1] - span[0] > 1e-5:  # (at 1e8 ± 1e-6 the grid itself is below double precision)
        assert nonzero.size > 0.9 * lengths.size
        assert np.allclose(nonzero, nonzero[0], rtol=1e-3)


def test_field_density_style_and_hiding(qtbot, window):
    window.phase_controls.density_box.setValue(40)
    assert field_endpoints(window)[0].shape[0] == 40 * 40
    window.phase_controls.style_box.setCurrentIndex(1)  # scaled by speed
    settle(qtbot, window)  # a second edit in the same event-loop turn is computed on the next
    xs, ys = field_endpoints(window)
    px, py = pixel_size(window)
    lengths = np.hypot((xs[:, 1] - xs[:, 0]) / px, (ys[:, 1] - ys[:, 0]) / py)
    assert lengths.max() > 3 * np.median(lengths[lengths > 0]) or lengths.std() > 0.1 * lengths.mean()
    window.phase_controls.field_box.setChecked(False)
    settle(qtbot, window)
    assert window.phase_plot.field.getData()[0].size == 0


def test_driven_field_time_control(qtbot, window):
    window.apply_preset(find_preset("Driven"))
    settle(qtbot, window)
    window.seeds.add(0.5, 0.5)
    settle(qtbot, window)
    controls = window.phase_controls
    assert controls.time_slider.isEnabled()
    before = window.phase_plot.field.getData()[1].copy()
    controls.time_slider.setValue(250)
    settle(qtbot, window)
    t = controls.field_time
    assert t == pytest.approx(window.state.run.t_end / 4)
    assert f"t = {t:.2f} s" in controls.time_label.text() and "ωt mod 2π" in controls.time_label.text()
    assert not np.array_equal(window.phase_plot.field.getData()[1], before)
    dots_x, dots_v = window.phase_plot.time_dots.getData()
    assert len(dots_x) == 2  # the main trajectory and the seed
    solution = window.solution
    index = round(t / window.state.run.dt)
    assert (dots_x[0], dots_v[0]) == (solution.x[index], solution.v[index])
    assert window.time_plot.cursor.isVisible() and window.time_plot.cursor.value() == pytest.approx(t)


def test_a_periodic_law_in_a_wide_view_marks_the_equilibria_nearest_the_centre(qtbot, window):
    from springlab.app.views.phase_panel import MAX_EQUILIBRIA_SHOWN

    window.state.update(spring="k*sin(x)", k=1.0, b=0.2)
    settle(qtbot, window)
    view = window.phase_plot.getPlotItem().getViewBox()
    view.setRange(xRange=(-400.0, 400.0), yRange=(-3.0, 3.0), padding=0)
    settle(qtbot, window)
    marked = window.phase_plot.equilibria
    assert len(marked) == MAX_EQUILIBRIA_SHOWN  # of about 255 in view
    assert max(abs(eq.x) for eq in marked) < (MAX_EQUILIBRIA_SHOWN / 2 + 1) * np.pi
    assert f"the {MAX_EQUILIBRIA_SHOWN} nearest the centre" in window.phase_plot.field_note.toPlainText()
    view.setRange(xRange=(-4.0, 4.0), yRange=(-3.0, 3.0), padding=0)
    settle(qtbot, window)
    assert len(window.phase_plot.equilibria) == 3
    assert window.phase_plot.field_note.toPlainText() == ""
