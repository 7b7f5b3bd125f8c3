"""The basins picture shows each start where it is, whatever image axis order pyqtgraph was told to use."""

from __future__ import annotations

import numpy as np
import pyqtgraph as pg
import pytest
from gui import engine_over
from PySide6.QtCore import QPointF
from PySide6.QtGui import QColor

from springlab.app.drawing.grid_image import GridImage
from springlab.app.drawing.theme import LIGHT
from springlab.app.state.presets import find_preset
from springlab.app.state.simulation import SimulationState
from springlab.app.views.basins_panel import BasinsPanel, colour_table


@pytest.mark.parametrize("process_order", ["col-major", "row-major"])
def test_a_grid_image_reads_its_array_x_first_under_either_process_option(qtbot, monkeypatch, process_order):
    monkeypatch.setitem(pg.CONFIG_OPTIONS, "imageAxisOrder", process_order)  # as another program may set it
    image = GridImage(np.zeros((4, 2)))
    assert (image.width(), image.height()) == (4, 2)


@pytest.mark.parametrize("process_order", ["col-major", "row-major"])
def test_the_basins_picture_colours_each_start_by_its_own_attractor(qtbot, monkeypatch, process_order):
    monkeypatch.setitem(pg.CONFIG_OPTIONS, "imageAxisOrder", process_order)
    state = SimulationState(find_preset("Damped"))
    state.set_laws(spring="-k*x + x**3")
    panel = BasinsPanel(engine_over(state), LIGHT)
    qtbot.addWidget(panel)
    panel.resize(520, 640)
    panel.show()
    qtbot.waitExposed(panel)
    panel.set_region(((-2.0, 2.0), (-2.0, 2.0)))
    panel.grid.setValue(16)
    assert panel.compute()
    qtbot.waitUntil(lambda: not panel.row.busy, timeout=60_000)
    panel.markers.hide()  # the attractors' marks would cover cells
    result = panel.result
    labels, xs, vs = result.labels, result.x, result.v  # labels[i, j]: the start (xs[j], vs[i])
    table = colour_table(LIGHT, len(result.attractors))
    picture = panel.plot.grab().toImage()
    ratio = picture.devicePixelRatio()
    view = panel.plot.getPlotItem().getViewBox()
    asymmetric = list(zip(*np.nonzero((labels != labels.T) & (labels >= 0) & (labels.T >= 0)), strict=True))
    assert len(asymmetric) >= 10  # cells whose transposed twin differs: a transposed picture shows there
    for i, j in asymmetric:
        where = panel.plot.mapFromScene(view.mapViewToScene(QPointF(xs[j], vs[i])))
        shown = QColor(picture.pixel(int(where.x() * ratio), int(where.y() * ratio)))
        distances = np.abs(table[:, :3].astype(int) - (shown.red(), shown.green(), shown.blue())).sum(axis=1)
        assert int(np.argmin(distances)) == labels[i, j] + 1, (i, j)  # nearest in the table (grid lines blend)
