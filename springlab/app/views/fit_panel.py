"""The Fit panel: fit the model to the imported measurement, see how well it fits, and apply it.

A check box per quantity the fit may free (m, k, b, A, ω, the laws'
constants, x₀, v₀, the recording's equilibrium x_eq or, for an
accelerometer, its zero a₀, and the start t₀); which are ticked is the
state's ``panels.fit.free``. Fit runs ``springlab.model.fit`` in the
background (``ComputeJob``: progress, Cancel, the newest job wins), so the
window never waits for it. The result is a table of values with standard
errors, the residuals against the run's time, and Apply, which sets the
sliders and the start in one undo step. A fit the data cannot decide is
refused in the panel's words and changes nothing.
"""

from __future__ import annotations

from PySide6.QtCore import Signal
from PySide6.QtWidgets import QCheckBox, QGridLayout, QLabel, QPushButton, QVBoxLayout, QWidget

from springlab.app.drawing.theme import Theme
from springlab.app.state.fit_apply import apply_fit
from springlab.app.state.simulation import SimulationState
from springlab.app.views.compute_job import ComputeJob
from springlab.app.views.compute_row import ComputeRow, error_text
from springlab.app.views.fit_results import FitTable, ResidualPlot, symbol_of, unit_of
from springlab.model import Fit, Measurement, fit
from springlab.model.fit_checks import fittable_names
from springlab.model.fit_model import QUANTITIES

__all__ = ["FitPanel", "NO_MEASUREMENT"]

NO_MEASUREMENT = ("No measurement yet: File ▸ Import measurement… or drop a CSV file on the window "
                  "(a motion sensor's, a phone's or Tracker's export).")
#: Check boxes per row of the free-quantity grid.
BOXES_PER_ROW = 5


class FitPanel(QWidget):
    """Free quantities, Fit / progress / Cancel, the values ± errors, the residuals and Apply."""

    #: The newest fit (or ``None`` once it no longer belongs to the measurement shown).
    fitted = Signal(object)

    def __init__(self, state: SimulationState, theme: Theme, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.setObjectName("fit_panel")
        self._state = state
        self.theme = theme
        self.result: Fit | None = None
        self._fitted_measurement: Measurement | None = None
        self.boxes: dict[str, QCheckBox] = {}

        self.source = QLabel(self)
        self.source.setObjectName("fit_source")
        self.source.setWordWrap(True)
        self.free_grid = QGridLayout()
        self.row = ComputeRow("fit", "Fit", "Fit the model to the measurement (it runs in the background)", self)
        self.job = ComputeJob("fit", self.row, self, start=self.start, done=self._done, failed=self._failed,
                              cancelled=self._cancelled)
        self.status = QLabel(self)
        self.status.setObjectName("fit_status")
        self.status.setWordWrap(True)
        self.table = FitTable(self)
        self.plot = ResidualPlot(theme, self)
        self.apply_button = QPushButton("Apply", self)
        self.apply_button.setObjectName("fit_apply")
        self.apply_button.setToolTip("Set the sliders and the start to the fitted values (one undo step)")
        self.apply_button.setEnabled(False)
        self.apply_button.clicked.connect(self.apply)

        layout = QVBoxLayout(self)
        layout.setContentsMargins(0, 0, 0, 0)
        layout.addWidget(self.source)
        free_label = QLabel("Free (fitted); the others are held:", self)
        layout.addWidget(free_label)
        layout.addLayout(self.free_grid)
        layout.addWidget(self.row)
        layout.addWidget(self.status)
        layout.addWidget(self.table, 1)
        layout.addWidget(self.plot, 1)
        layout.addWidget(self.apply_button)

        state.edited.connect(self._state_edited)
        self._show_measurement()

    # -- look ---------------------------------------------------------------
    def set_theme(self, theme: Theme) -> None:
        self.theme = theme
        self.plot.set_theme(theme)

    def shutdown(self) -> None:
        self.job.shutdown()

    # -- the free quantities -------------------------------------------------------
    def names(self) -> tuple[str, ...]:
        """The quantities a fit of the current oscillator to the current measurement may free, in order."""
        measurement = self._state.session.measurement
        quantity = measurement.quantity if measurement is not None else "x"
        return fittable_names(self._state.oscillator, quantity)

    def free(self) -> tuple[str, ...]:
        """The ticked quantities that this oscillator and measurement have."""
        chosen = self._state.session.panels.fit.free
        return tuple(name for name in self.names() if name in chosen)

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
                box.setToolTip(QUANTITIES.get(name, f"{name}, a constant of the laws"))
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
            self.job.runner.cancel()
            self.row.set_busy(False)
            self._show_result(None)
        if measurement is None:
            self.source.setText(NO_MEASUREMENT)
            self.status.setText("")
            return
        what = "positions" if measurement.quantity == "x" else "accelerations"
        skipped = f", {measurement.skipped:,} rows without numbers skipped" if measurement.skipped else ""
        self.source.setText(f"{measurement.source}: {len(measurement):,} {what} over {measurement.duration:.3g} s"
                            f"{skipped}.")
        self.status.setText("Tick what to fit, then press Fit. Weigh the mass: from free motion m, k and b "
                            "cannot all be found.")

    # -- fitting ------------------------------------------------------------------
    def start(self) -> None:
        """Fit the model to the measurement in the background; refused in words when there is nothing to fit."""
        measurement = self._state.session.measurement
        if measurement is None:
            self.status.setText(f"Not fitted: {NO_MEASUREMENT}")
            return
        settings = self._state.session.panels.fit
        free = self.free()
        osc = self._state.oscillator
        x_eq = settings.x_eq if "x_eq" not in free and measurement.quantity == "x" else None
        t0 = settings.t0 if "t0" not in free else 0.0
        self.status.setText(f"Fitting {', '.join(symbol_of(n) for n in free) or 'nothing'}…")
        self.job.submit(lambda: fit(osc, measurement, free, x_eq=x_eq, t0=t0), key=measurement)

    def cancel(self) -> None:
        self.job.cancel()

    def _done(self, measurement: Measurement, result: Fit) -> None:
        if measurement is not self._state.session.measurement:
            return  # the fit of a measurement since replaced
        self._fitted_measurement = measurement
        self._show_result(result)
        unit = "m" if measurement.quantity == "x" else "m/s²"
        converged = "" if result.converged else f" {result.message}."
        self.status.setText(f"Fitted: residual rms {result.residual_rms:.3g} {unit} over {len(measurement):,} "
                            f"samples ({result.evaluations} runs of the model).{converged} Apply sets the sliders.")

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
        if self.result is None or measurement is None:
            self.plot.show_residuals(None, None)
            return
        t = self._state.session.panels.fit.t0 + (measurement.t - measurement.t[0])
        self.plot.show_residuals(t, self.result.residuals, "m" if measurement.quantity == "x" else "m/s²")

    def apply(self) -> bool:
        """Set the sliders and the start to the fit (one undo step); False when there is none or it is refused."""
        measurement = self._state.session.measurement
        if self.result is None or measurement is None:
            return False
        if not apply_fit(self._state, self.result, measurement):
            self.status.setText("Not applied: the fitted values are outside what the sliders take; "
                                "see the message above the plots.")
            return False
        names = ", ".join(f"{symbol_of(n)} = {self.result.values[n]:.4g} {unit_of(n)}".rstrip()
                          for n in self.result.free)
        self.status.setText(f"Applied: {names}. Edit ▸ Undo takes it back.")
        return True
