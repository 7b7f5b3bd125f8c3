"""Rough edges a new user meets: seeds cut at the view's edge, clipped notes, legends, Tab, Escape."""

from __future__ import annotations

import itertools

import numpy as np
from gui import settle
from PySide6.QtCore import Qt, QTimer
from PySide6.QtTest import QTest
from PySide6.QtWidgets import QApplication, QDialog, QDoubleSpinBox, QLineEdit, QMessageBox, QPushButton

from springlab.app.compute.seed_runs import SeedRun, escape_box, outgrown, rerun_when_view_grows
from springlab.app.shell.features.exports import ExportDialog
from springlab.app.state.presets import find_preset
from springlab.app.views.help_dialogs import show_about, show_guide
from springlab.app.views.phase_controls import parameter_tab_order, set_tab_order
from springlab.app.views.resonance_panel import NO_DRIVING


def view_of(window):
    return window.phase_plot.getPlotItem().getViewBox()


# -- a refused value is not left in its box ----------------------------------------
def _type_into(box, text: str) -> None:
    box.setFocus()
    box.selectAll()
    QTest.keyClicks(box, text)
    QTest.keyClick(box, Qt.Key.Key_Return)


def test_a_refused_typed_value_gives_way_to_the_value_in_use_when_the_edit_ends(qtbot, window):
    window.activateWindow()
    t_end = window.findChild(QDoubleSpinBox, "param_t_end")
    dt = window.findChild(QDoubleSpinBox, "param_dt")
    _type_into(t_end, "900")
    settle(qtbot, window)
    assert window.state.run.t_end == 900.0
    in_use = window.state.run.dt
    _type_into(dt, "0.00001")  # 90,000,000 steps: refused
    settle(qtbot, window)
    assert "Not applied" in window.banner.text()
    assert window.state.run.dt == in_use
    assert dt.value() == round(in_use, dt.decimals())  # the box shows what is drawn, not what was refused
    _type_into(t_end, "9000")  # 900 is kept on the way, 9000 refused
    settle(qtbot, window)
    assert window.state.run.t_end == 900.0 and t_end.value() == 900.0


def test_a_refused_value_set_from_code_shows_the_value_in_use_at_once(qtbot, window):
    dt = window.findChild(QDoubleSpinBox, "param_dt")
    in_use = window.state.run.dt
    window.findChild(QDoubleSpinBox, "param_t_end").setValue(9000.0)
    dt.setValue(0.00001)
    settle(qtbot, window)
    assert window.state.run.dt == in_use
    assert dt.value() == round(in_use, dt.decimals())
    window.state.set_value("dt", 0.005)  # the next accepted value reaches the box
    settle(qtbot, window)
    assert dt.value() == 0.005


def test_a_constants_value_shows_in_the_new_row_a_changed_law_builds(qtbot, window):
    assert window.apply_laws(spring="k*x + eps*x**3")
    assert window.state.set_value("eps", 0.7)
    settle(qtbot, window)
    assert window.apply_laws(spring="k*x + eps*x**3 + mu*x")  # a new set of constants: every row is built again
    settle(qtbot, window)
    box = window.findChild(QDoubleSpinBox, "param_eps")
    assert window.state.value("eps") == 0.7 and box.value() == 0.7


# -- a law error does not outlive a valid law ------------------------------------
def test_a_law_error_clears_once_a_valid_law_is_typed_or_picked(qtbot, window):
    panel = window.law_panel
    field = window.findChild(QLineEdit, "law_spring")
    for valid in ("k*x + x**3", None):  # typed with Enter, then picked from the list
        field.setFocus()
        field.selectAll()
        QTest.keyClicks(field, "k*x +")
        QTest.keyClick(field, Qt.Key.Key_Return)
        assert panel.invalid["spring"] and panel.previews["spring"].text().startswith("Not applied")
        if valid is None:
            picker = panel.pickers["spring"]
            picker.setCurrentIndex(0)
            picker.activated.emit(0)
        else:
            field.selectAll()
            QTest.keyClicks(field, valid)
            QTest.keyClick(field, Qt.Key.Key_Return)
        settle(qtbot, window)
        assert not panel.invalid["spring"] and not panel.previews["spring"].property("warn")
        assert panel.previews["spring"].text().startswith("= ") and not window.banner.isVisible()


# -- seeds cut at the escape box run on when the view grows ----------------------
def escaping_seed(qtbot, window):
    window.state.update(k=-1.0, b=0.0)  # a saddle: every seed runs off
    settle(qtbot, window)
    seed = window.seeds.add(0.3, 0.1)
    settle(qtbot, window)
    run = window.seed_runs[seed.id]
    assert "left the region" in run.stop_reason and len(run.escaped_at) == 1
    return seed, run


def test_outgrown_needs_the_stop_point_inside_the_new_box():
    run = SeedRun(1, np.zeros(2), np.zeros(2), np.zeros(2), 0, "left", ((45.0, 0.0),))
    old = escape_box((-4.0, 4.0), (-3.0, 3.0))  # ±40 along x: the stop at x = 45 is outside
    assert not outgrown({1: run}, old)
    assert outgrown({1: run}, escape_box((-5.0, 5.0), (-3.0, 3.0)))  # ±50: it could go on
    assert not outgrown({1: run}, escape_box((-2.0, 2.0), (-3.0, 3.0)))  # zoomed in: nothing to add
    complete = SeedRun(2, np.zeros(2), np.zeros(2), np.zeros(2), 0, "ran the full duration")
    assert not outgrown({2: complete}, escape_box((-1e3, 1e3), (-1e3, 1e3)))


def test_an_escaped_seed_is_run_again_when_the_view_zooms_out(qtbot, window):
    seed, run = escaping_seed(qtbot, window)
    (x0, x1), (y0, y1) = window.phase_plot.view_limits()
    stop_x, stop_v = run.escaped_at[0]
    assert not (escape_box((x0, x1), (y0, y1))[0] < stop_x < escape_box((x0, x1), (y0, y1))[1]
                and escape_box((x0, x1), (y0, y1))[2] < stop_v < escape_box((x0, x1), (y0, y1))[3])
    view_of(window).scaleBy((4.0, 4.0))  # zoom out: the box now holds the stop point
    settle(qtbot, window)
    again = window.seed_runs[seed.id]
    assert again is not run and len(again.t) > len(run.t)
    assert again.escaped_at[0] != run.escaped_at[0]
    calls = []
    rerun_when_view_grows(window.phase_plot, lambda: window.seed_runs, lambda: calls.append(1))
    view_of(window).scaleBy((0.5, 0.5))  # zooming in leaves the longer run alone
    assert calls == []


# -- the field-time note is never cut off ------------------------------------------
def test_the_field_time_note_wraps_instead_of_widening_the_phase_area(qtbot, window):
    window.apply_preset(find_preset("Resonance"))
    settle(qtbot, window)
    controls = window.phase_controls
    label = controls.time_label
    controls.time_slider.setValue(controls.time_slider.maximum())
    short_label = controls.minimumSizeHint().width()
    label.setText(" · ".join([label.text()] * 3))  # three times as long: the least width must not follow
    assert controls.minimumSizeHint().width() == short_label
    qtbot.waitUntil(lambda: label.height() >= label.heightForWidth(label.width()), timeout=2000)  # every line
    assert label.wordWrap() and label.height() > label.fontMetrics().height()  # it wrapped, and it is all there
    assert label.geometry().right() <= controls.width()
    controls.time_slider.setValue(controls.time_slider.maximum() - 1)
    assert "ωt mod 2π" in label.text() and label.text().endswith(" rad")


# -- the resonance explorer --------------------------------------------------------
def legend_labels(panel) -> list[str]:
    return [label.text for _sample, label in panel.legend.items]


def test_the_resonance_legend_lists_only_the_curves_drawn(qtbot, window):
    window.apply_preset(find_preset("Resonance"))
    window.docks["resonance"].show()
    settle(qtbot, window)
    panel = window.panel("resonance")
    assert legend_labels(panel) == ["closed form (linear)"]
    window.apply_preset(find_preset("Duffing, hardening"))
    qtbot.waitUntil(lambda: panel.pending, timeout=10000)
    assert legend_labels(panel) == []  # no closed form for a Duffing spring, and no sweep yet
    qtbot.waitUntil(lambda: not panel.pending, timeout=120000)
    assert legend_labels(panel) == ["sweep up", "sweep down"]


def test_without_driving_the_resonance_explorer_says_so(qtbot, window):
    window.apply_preset(find_preset("Resonance"))
    window.docks["resonance"].show()
    settle(qtbot, window)
    panel = window.panel("resonance")
    window.state.set_value("A", 0.0)
    settle(qtbot, window)
    assert panel.hint.isVisible() and panel.hint.toPlainText().replace("\u00a0", " ") == NO_DRIVING
    assert NO_DRIVING in panel.status.text()
    (_x0, _x1), (low, high) = panel.plot.getPlotItem().getViewBox().viewRange()
    assert low == 0.0 and high >= 0.5  # not an empty axis up to 1e-9
    assert legend_labels(panel) == [] and not panel.pending
    window.state.set_value("A", 0.5)
    settle(qtbot, window)
    assert not panel.hint.isVisible() and legend_labels(panel) == ["closed form (linear)"]


def test_a_nonlinear_law_without_driving_starts_no_sweep(qtbot, window):
    window.docks["resonance"].show()
    window.apply_preset(find_preset("Pendulum"))  # A = 0
    settle(qtbot, window)
    panel = window.panel("resonance")
    assert panel.hint.isVisible() and not panel.pending


def test_the_resonance_status_has_the_full_width(qtbot, window):
    window.apply_preset(find_preset("Resonance"))
    window.docks["resonance"].show()
    settle(qtbot, window)
    panel = window.panel("resonance")
    assert panel.status.width() >= panel.plot.width() - 2


# -- Tab reads left to right, top to bottom ------------------------------------------
def tab_through(qtbot, window, first, count: int) -> list:
    window.activateWindow()
    first.setFocus()
    visited = []
    for _ in range(count):
        widget = QApplication.focusWidget()
        while widget is not None and widget.parentWidget() is not None and widget.objectName().startswith("qt_"):
            widget = widget.parentWidget()  # a spin box's line edit stands for the spin box
        visited.append(widget)
        QTest.keyClick(QApplication.focusWidget(), Qt.Key.Key_Tab)
    return visited


def test_the_parameter_editors_tab_in_reading_order_with_a_laws_constant(qtbot, window):
    assert window.apply_laws(spring="k*x + eps*x**3")
    settle(qtbot, window)
    panel = window.parameter_panel
    order = parameter_tab_order(panel)
    names = [widget.objectName() for widget in order]
    assert names[:12] == ["slider_m", "param_m", "slider_k", "param_k", "slider_b", "param_b", "slider_A",
                          "param_A", "slider_omega", "param_omega", "slider_eps", "param_eps"]
    assert names[12:] == ["param_x0", "param_v0", "param_t_end", "param_dt", "param_scheme"]
    set_tab_order(order)
    assert tab_through(qtbot, window, order[0], len(order)) == order
    centres = [widget.mapTo(panel, widget.rect().center()) for widget in order]
    for a, b in itertools.pairwise(centres):  # each editor right of the last on its row, or on a lower row
        assert (abs(a.y() - b.y()) <= 4 and a.x() < b.x()) or a.y() + 4 < b.y()


def test_the_phase_controls_tab_left_to_right(qtbot):
    names = ["field_visible", "field_density", "field_style", "show_nullclines", "show_equilibria", "show_manifolds",
             "field_time"]
    from springlab.app.state.simulation import SimulationState
    from springlab.app.views.phase_controls import PhaseControls

    controls = PhaseControls(SimulationState())
    qtbot.addWidget(controls)
    chain, widget = [], controls.field_box
    for _ in range(len(names)):
        chain.append(widget.objectName())
        widget = widget.nextInFocusChain()
        while widget.focusPolicy() & Qt.FocusPolicy.TabFocus == Qt.FocusPolicy.NoFocus or widget.focusProxy():
            widget = widget.nextInFocusChain()
    assert chain == names


# -- Escape closes every dialog ----------------------------------------------------------
def press_escape_soon(dialog: QDialog) -> None:
    """Escape in ``dialog`` (on its focused control) once the event loop of its ``exec()`` runs.

    Sent to the dialog's own focus widget: offscreen, a new window is not made the active one.
    """
    QTimer.singleShot(100, dialog, lambda: QTest.keyClick(dialog.focusWidget() or dialog, Qt.Key.Key_Escape))


def test_escape_closes_the_guide(qtbot, window):
    dialog = show_guide(window)
    qtbot.waitExposed(dialog)
    dialog.browser.setFocus()
    QTest.keyClick(dialog.browser, Qt.Key.Key_Escape)
    assert not dialog.isVisible() and dialog.result() == QDialog.DialogCode.Rejected
    show_guide(window)
    assert dialog.isVisible()  # the same dialog, shown again
    dialog.reject()


def test_escape_cancels_the_export_dialog(qtbot, window):
    dialog = ExportDialog(window)
    qtbot.addWidget(dialog)
    QTimer.singleShot(3000, dialog, lambda: dialog.done(7))  # a safety net: 7 would mean Escape did nothing
    press_escape_soon(dialog)
    assert dialog.exec() == QDialog.DialogCode.Rejected


def test_escape_closes_the_about_box(qtbot, window):
    seen = []

    def escape():
        box = QApplication.activeModalWidget()
        seen.append(isinstance(box, QMessageBox))
        QTest.keyClick(box.focusWidget() or box, Qt.Key.Key_Escape)
        if box.isVisible():  # a safety net, failing below
            seen.append("still open")
            box.done(0)

    QTimer.singleShot(150, escape)
    show_about(window)
    assert seen == [True]


# -- the "stopped" column shows its whole text -----------------------------------------------
def test_the_stopped_column_is_as_wide_as_its_reasons(qtbot, window):
    window.seeds.add(0.5, 0.2, "both")
    settle(qtbot, window)
    table = window.seed_panel.table
    item = table.item(0, 4)
    assert item.text().startswith("forward: ") and "backward: " in item.text()
    needed = table.fontMetrics().horizontalAdvance(item.text())
    assert table.columnWidth(4) >= needed
    assert table.columnWidth(4) >= table.sizeHintForColumn(4)


def test_new_reasons_reach_the_table_in_one_change_sized_to_fit(qtbot, window):
    """The column sizes itself to its contents on every change of the model: one change per row would take seconds."""
    window.state.update(k=-1.0, b=0.0)  # a saddle: every seed leaves the region, when depends on b
    for k in range(6):
        window.seeds.add(0.2 + 0.1 * k, 0.1, "both")
    settle(qtbot, window)
    table = window.seed_panel.table
    before = [table.item(row, 4).text() for row in range(6)]
    changes = []
    table.model().dataChanged.connect(lambda *args: changes.append(args))
    window.state.set_value("b", 0.4)
    settle(qtbot, window)
    after = [table.item(row, 4).text() for row in range(6)]
    assert after == [window.seed_runs[seed.id].stop_reason for seed in window.seeds]
    assert sum(a != b for a, b in zip(after, before, strict=True)) > 1
    assert len(changes) == 1
    assert table.columnWidth(4) >= max(table.fontMetrics().horizontalAdvance(text) for text in after)



def test_the_guide_and_export_dialogs_reject_on_cancel(qtbot, window):
    for dialog, button in ((show_guide(window), "Close"), (ExportDialog(window), "Cancel")):
        rejected = []
        dialog.rejected.connect(lambda found=rejected: found.append(1))
        dialog.show()
        qtbot.waitExposed(dialog)
        next(b for b in dialog.findChildren(QPushButton) if b.text().replace("&", "") == button).click()
        assert rejected == [1] and not dialog.isVisible()
