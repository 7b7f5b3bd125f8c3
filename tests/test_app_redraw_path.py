"""The redraw after a parameter change does only what changed: no relayout, no rebuilt markers, no idle items."""

from __future__ import annotations

import pyqtgraph as pg
import pytest
from gui import settle
from PySide6.QtCore import QEvent, QObject

from springlab.app.state.presets import find_preset
from springlab.pg_setup import configure_pyqtgraph

configure_pyqtgraph()


class LayoutRequests(QObject):
    """Counts LayoutRequest events posted to a widget."""

    def __init__(self, widget) -> None:
        super().__init__()
        self.count = 0
        widget.installEventFilter(self)

    def eventFilter(self, obj, event) -> bool:
        if event.type() == QEvent.Type.LayoutRequest:
            self.count += 1
        return False


def fits(label) -> bool:
    return label.width() >= label.sizeHint().width() and label.height() >= label.sizeHint().height()


def test_new_readout_numbers_repaint_the_labels_without_laying_the_window_out_again(qtbot, window):
    labels = window.readout.labels
    window.state.set_value("b", 0.25)  # the labels take the sizes of numbers like these
    settle(qtbot, window)
    requests = LayoutRequests(window.readout)
    before = {key: label.geometry() for key, label in labels.items()}
    window.state.set_value("b", 0.35)
    settle(qtbot, window)
    qtbot.wait(20)
    assert labels["zeta"].text().startswith("ζ = 0.175")
    assert requests.count == 0
    assert {key: label.geometry() for key, label in labels.items()} == before


def test_readout_labels_grow_to_fit_longer_texts_and_follow_the_zoom(qtbot, window):
    labels = window.readout.labels
    narrow = labels["zeta"].width()
    window.state.update(b=2.0, k=1.0, m=1.0)  # "critically damped" is longer than "underdamped"
    settle(qtbot, window)
    assert "critically" in labels["zeta"].text() and labels["zeta"].width() > narrow
    assert all(fits(label) for label in labels.values() if label.isVisible())
    window.apply_zoom(1.6)
    assert all(fits(label) for label in labels.values() if label.isVisible())
    window.state.update(b=0.123456)  # new numbers measured in the zoomed font
    settle(qtbot, window)
    assert all(fits(label) for label in labels.values() if label.isVisible())
    window.apply_zoom(1.0)  # and shrink back with the text
    assert all(label.width() == label.sizeHint().width() for label in labels.values() if label.isVisible())


def test_equilibrium_markers_are_rebuilt_only_when_an_equilibrium_moves_or_changes_kind(qtbot, window, monkeypatch):
    plot = window.phase_plot
    rebuilt = []
    original = plot.equilibrium_markers.setData
    monkeypatch.setattr(plot.equilibrium_markers, "setData", lambda *a, **k: rebuilt.append(1) or original(*a, **k))
    window.state.set_value("b", 0.35)  # still a stable spiral at the origin
    settle(qtbot, window)
    assert rebuilt == []
    spot_data = plot.equilibrium_markers.data["data"]
    assert list(spot_data) == plot.equilibria  # the tooltips describe the new linearisation
    assert plot.equilibria[0].eigenvalues[0].real == pytest.approx(-0.175)
    window.state.set_value("b", 3.0)  # b = 3: a stable node, drawn again
    settle(qtbot, window)
    assert rebuilt == [1] and plot.equilibria[0].kind == "stable node"
    window.set_theme("dark")  # new colours: drawn again
    assert rebuilt == [1, 1]


def test_empty_marker_items_are_hidden_and_shown_again_with_points(qtbot, window):
    plot = window.phase_plot
    assert not window.state.oscillator.is_driven
    assert not plot.time_dots.isVisible() and not plot.seed_layer.starts.isVisible()
    window.seeds.add(0.5, 0.5)
    settle(qtbot, window)
    assert plot.seed_layer.starts.isVisible() and len(plot.seed_layer.starts.data) == 1
    window.apply_preset(find_preset("Driven"))
    settle(qtbot, window)
    assert plot.time_dots.isVisible() and len(plot.time_dots.data) >= 1
    window.seeds.clear()
    settle(qtbot, window)
    assert not plot.seed_layer.starts.isVisible()


def test_the_start_marker_follows_the_start_and_only_it(qtbot, window, monkeypatch):
    plot = window.phase_plot
    moved = []
    original = plot.start_marker.setData
    monkeypatch.setattr(plot.start_marker, "setData", lambda *a, **k: moved.append(1) or original(*a, **k))
    window.state.set_value("k", 2.0)
    settle(qtbot, window)
    assert moved == []
    window.state.set_value("x0", 0.5)
    settle(qtbot, window)
    assert moved == [1] and plot.start_marker.getData()[0][0] == 0.5


def test_a_redraw_that_moves_the_view_draws_the_field_and_equilibria_once(qtbot, window, monkeypatch):
    import springlab.app.compute.plane as plane

    fields, scans = [], []
    field, scan = plane.field_segments, plane.find_equilibria
    monkeypatch.setattr(plane, "field_segments", lambda *a, **k: fields.append(1) or field(*a, **k))
    monkeypatch.setattr(plane, "find_equilibria", lambda *a, **k: scans.append(1) or scan(*a, **k))
    view = window.phase_plot.getPlotItem().getViewBox()
    before = view.viewRange()
    window.state.set_value("x0", 4.0)  # a wider trajectory: the view grows
    settle(qtbot, window)
    assert view.viewRange() != before
    assert (len(fields), len(scans)) == (1, 1)
    xs, _ = window.phase_plot.field.getData()
    (x0, x1), _ = view.viewRange()
    assert xs.min() >= x0 and xs.max() <= x1 and xs.max() - xs.min() > 0.8 * (x1 - x0)  # drawn for the new view


def empty_but_shown(plot) -> list[str]:
    """The plot's items that are visible with nothing to draw (each still costs its bounds and a paint)."""
    found = []
    for item in plot.getPlotItem().getViewBox().addedItems:
        if isinstance(item, pg.PlotCurveItem):
            data = item.xData
        elif isinstance(item, pg.ScatterPlotItem):
            data = item.data
        else:
            continue
        if item.isVisible() and data is not None and len(data) == 0:
            found.append(f"{type(item).__name__} {item.objectName() or getattr(item, 'opts', {}).get('name')}")
    return found


def test_no_empty_item_is_left_visible_in_either_plot(qtbot, window):
    window.state.set_value("b", 0.25)
    settle(qtbot, window)
    assert empty_but_shown(window.phase_plot) == [] and empty_but_shown(window.time_plot) == []
    window.state.set_phase(nullclines=True, manifolds=True)  # drawn: shown (no saddle: the manifolds stay hidden)
    settle(qtbot, window)
    assert window.phase_plot.nullcline_x.isVisible() and window.phase_plot.nullcline_v.isVisible()
    assert [entry.label for entry in window.phase_plot.overlay_legend.entries][:2] == ["x-nullcline", "v-nullcline"]
    assert empty_but_shown(window.phase_plot) == []
    window.state.set_phase(nullclines=False)
    settle(qtbot, window)
    assert not window.phase_plot.nullcline_x.isVisible() and empty_but_shown(window.phase_plot) == []


def test_readout_labels_fit_every_number_a_sweep_of_b_shows(qtbot, window):
    """Texts are measured once per shape (digits at their widest): no number is ever cut off."""
    for b in (0.01, 0.0111, 0.888, 1.11, 1.9999, 0.4747, 2.0, 0.123456, 3.3, 0.7):
        window.state.set_value("b", b)
        settle(qtbot, window)
        for key, label in window.readout.labels.items():
            if label.isVisible():
                assert label.width() >= label.fontMetrics().horizontalAdvance(label.text()), (key, label.text())
                assert fits(label), (key, label.text())
