"""The Fit panel: fit the model to the imported measurement, see how well it fits, and apply it.

A check box per quantity the fit may free (m, k, b, A, ω, the laws'
constants, x₀, v₀, the recording's equilibrium x_eq or, for an
accelerometer, its zero a₀, and the start t₀) and the scheme the fit
integrates with; both are the state's ``panels.fit``. Fit asks the engine
for its ``model_fit`` product once: it runs in the engine's pool with
progress and Cancel, so the window never waits for it. The result is a
table of values with standard errors, the residuals against the run's time
(the plot follows x(t)'s time axis), and Apply, which sets the sliders and
the start in one undo step. A fit the data cannot decide is refused in the
panel's words and changes nothing.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
import pyqtgraph as pg
from PySide6.QtCore import Signal
from PySide6.QtWidgets import QCheckBox, QComboBox, QGridLayout, QHBoxLayout, QLabel, QPushButton, QWidget

from springlab.app.compute.engine import Engine
from springlab.app.compute.fitting import described, fittable, free_names, measurement_of
from springlab.app.compute.products import Result
from springlab.app.drawing.scatter import Scatter
from springlab.app.drawing.theme import Theme
from springlab.app.state.fit_apply import apply_fit
from springlab.app.views.binding import autoconnect
from springlab.app.views.compute_row import error_text
from springlab.app.views.fit_results import FitTable, symbol_of
from springlab.app.views.side_panel import SidePanel
from springlab.model.schemes import SCHEMES

if TYPE_CHECKING:
    from springlab.model.fit import Fit
    from springlab.model.recording import Measurement

__all__ = ["FitPanel", "NO_MEASUREMENT", "BINDINGS"]

NO_MEASUREMENT = ("No measurement yet: File ▸ Import measurement… or drop a CSV file on the window "
                  "(a motion sensor's, a phone's or Tracker's export).")
#: Check boxes per row of the free-quantity grid.
BOXES_PER_ROW = 5
#: The panel's controls bound to the state by name (the check boxes write ``panels.fit.free`` together).
BINDINGS = {"fit_scheme": "panels.fit.scheme"}


class FitPanel(SidePanel):
    """Free quantities and scheme, Fit / progress / Cancel, the values ± errors, the residuals and Apply."""

    #: The newest fit (or ``None`` once it no longer belongs to the measurement shown).
    fitted = Signal(object)

    def __init__(self, engine: Engine, theme: Theme, parent: QWidget | None = None) -> None:
        super().__init__(engine, theme, "fit", ("Time t [s]", "Residual [m]"),
                         "Residuals: the measurement minus the fitted model, against x(t)'s time. Noise "
                         "scatters evenly about zero; a pattern means the model lacks something.", parent)
        self.result: Fit | None = None
        self._fitted_measurement: Measurement | None = None
        self.boxes: dict[str, QCheckBox] = {}
        self.points = Scatter(size=3, pen=None)
        self.points.setObjectName("fit_residual_points")
        self.plot.addItem(self.points)
        self.zero = pg.InfiniteLine(pos=0.0, angle=0, movable=False)
        self.plot.addItem(self.zero)

        self.source = QLabel(self)
        self.source.setObjectName("fit_source")
        self.source.setWordWrap(True)
        self.free_grid = QGridLayout()
        self.scheme = QComboBox(self)
        self.scheme.setObjectName("fit_scheme")
        self.scheme.setToolTip("The scheme that integrates the model during the fit")
        for name, scheme in SCHEMES.items():
            self.scheme.addItem(scheme.label, name)
        self.product = self.subscribe("model_fit", self._done, self._failed)
        self.compute_row(self.product, "Fit", "Fit the model to the measurement (it runs in the background)",
                         self.start, self._cancelled)
        self.table = FitTable(self)
        self.apply_button = QPushButton("Apply", self)
        self.apply_button.setObjectName("fit_apply")
        self.apply_button.setToolTip("Set the sliders and the start to the fitted values (one undo step)")
        self.apply_button.setEnabled(False)
        self.apply_button.clicked.connect(self.apply)

        ticked = QLabel("Tick the quantities to fit; the others are held:", self)
        ticked.setWordWrap(True)
        scheme_row = QHBoxLayout()
        scheme_row.addWidget(QLabel("Scheme", self))
        scheme_row.addWidget(self.scheme)
        scheme_row.addStretch(1)
        for index, part in enumerate((self.source, ticked, self.free_grid, scheme_row, self.row, self.status)):
            if isinstance(part, QWidget):
                self.body.insertWidget(index, part)
            else:
                self.body.insertLayout(index, part)
        self.body.insertWidget(6, self.table)
        self.body.addWidget(self.apply_button)

        self.bindings = autoconnect(self, self._state, BINDINGS)
        self._state.edited.connect(self._state_edited)
        self.set_theme(theme)
        self._show_measurement()

    # -- look ---------------------------------------------------------------
    def restyle(self) -> None:
        self.points.setBrush(pg.mkBrush(self.theme.measurement))
        self.zero.setPen(pg.mkPen(self.theme.foreground, width=1))

    # -- the free quantities -------------------------------------------------------
    def names(self) -> tuple[str, ...]:
        """The quantities a fit of the current oscillator to the current measurement may free, in order."""
        return fittable(self._state.session)

    def free(self) -> tuple[str, ...]:
        """The ticked quantities that this oscillator and measurement have."""
        return free_names(self._state.session)

    def _fill_boxes(self) -> None:
        names = self.names()
        if tuple(self.boxes) != names:
            for box in self.boxes.values():
                self.free_grid.removeWidget(box)
                box.deleteLater()
            self.boxes = {}
            for index, name in enumerate(names):
                box = QCheckBox(symbol_of(name), self)
                box.setObjectName(f"fit_free_{name}")
                box.setToolTip(described(name))
                box.toggled.connect(lambda checked, n=name: self._toggled(n, checked))
                self.free_grid.addWidget(box, index // BOXES_PER_ROW, index % BOXES_PER_ROW)
                self.boxes[name] = box
        chosen = self._state.session.panels.fit.free
        for name, box in self.boxes.items():
            box.blockSignals(True)
            box.setChecked(name in chosen)
            box.blockSignals(False)

    def _toggled(self, name: str, checked: bool) -> None:
        chosen = [n for n in self._state.session.panels.fit.free if n != name]
        if checked:
            chosen.append(name)
        self._state.set_panel("fit", free=tuple(chosen))

    # -- the state --------------------------------------------------------------
    def _state_edited(self, fields: frozenset[str]) -> None:
        if "measurement" in fields:
            self._show_measurement()
        elif fields & {"oscillator", "panels"}:
            self._fill_boxes()
            if "panels" in fields:
                self._show_residuals()

    def _show_measurement(self) -> None:
        measurement = self._state.session.measurement
        self._fill_boxes()
        if measurement is not self._fitted_measurement:
            if self.product.pending:
                self.product.cancel()
            self.row.set_busy(False)
            self._show_result(None)
        if measurement is None:
            self.source.setText(NO_MEASUREMENT)
            self.status.setText("")
            return
        what = "positions" if measurement.quantity == "x" else "accelerations"
        skipped = f", {measurement.skipped:,} rows without numbers skipped" if measurement.skipped else ""
        name = measurement.source.partition(": ")[0] or "The measurement"
        drawn = "" if measurement.quantity == "x" else (" No positions to draw over x(t): the fit and its "
                                                        "residuals are here.")
        self.source.setText(f"{name}: {len(measurement):,} {what} over {measurement.duration:.3g} s{skipped}."
                            f"{drawn}")
        self.source.setToolTip(measurement.source)
        self.status.setText("Tick what to fit, then press Fit. Weigh the mass: from free motion m, k and b "
                            "cannot all be found.")

    # -- fitting ------------------------------------------------------------------
    def start(self) -> bool:
        """Fit the model to the measurement in the background; False (said in the status) with nothing to fit."""
        if self._state.session.measurement is None:
            self.status.setText(f"Not fitted: {NO_MEASUREMENT}")
            return False
        free = self.free()
        self.status.setText(f"Fitting {', '.join(symbol_of(n) for n in free) or 'nothing'}…")
        self.engine.compute_once("model_fit")
        return True

    def _done(self, result: Result) -> None:
        measurement = self._state.session.measurement
        fitted: Fit = result.value
        if measurement is None or measurement_of(result) is not measurement:
            return  # the fit of a measurement since replaced
        self._fitted_measurement = measurement
        self._show_result(fitted)
        unit = "m" if measurement.quantity == "x" else "m/s²"
        converged = "" if fitted.converged else f" {fitted.message}."
        self.status.setText(f"Fitted: residual rms {fitted.residual_rms:.3g} {unit} ({fitted.evaluations} runs "
                            f"of the model).{converged} Apply sets the sliders.")

    def _failed(self, message: str) -> None:
        self.status.setText(f"Not fitted: {error_text(message)}")

    def _cancelled(self) -> None:
        self.status.setText("Fit cancelled; nothing changed.")

    def _show_result(self, result: Fit | None) -> None:
        self.result = result
        self.table.show_fit(result)
        self.apply_button.setEnabled(result is not None)
        if result is None:
            self._fitted_measurement = None
        self._show_residuals()
        self.fitted.emit(result)

    def _show_residuals(self) -> None:
        """The residuals at the times the points are drawn (the run's t0 at the first sample, then on)."""
        measurement = self._state.session.measurement
        unit = "m" if measurement is None or measurement.quantity == "x" else "m/s²"
        self.plot.getPlotItem().setLabel("left", f"Residual [{unit}]")
        if self.result is None or measurement is None:
            self.points.setData([], [])
            return
        t = self._state.session.panels.fit.t0 + (measurement.t - measurement.t[0])
        residuals = self.result.residuals
        self.points.setData(t, residuals)
        spread = float(np.max(np.abs(residuals))) * 1.1 or 1.0
        self.plot.getPlotItem().getViewBox().setRange(xRange=(float(t[0]), float(t[-1])), yRange=(-spread, spread))

    def apply(self) -> bool:
        """Set the sliders and the start to the fit (one undo step); False when there is none or it is refused."""
        measurement = self._state.session.measurement
        if self.result is None or measurement is None:
            return False
        if not apply_fit(self._state, self.result, measurement):
            self.status.setText("Not applied: the fitted values are outside what the sliders take; "
                                "see the message above the plots.")
            return False
        names = ", ".join(symbol_of(n) for n in self.result.free)
        self.status.setText(f"Applied {names} to the sliders and the start. Edit ▸ Undo takes it back.")
        return True
