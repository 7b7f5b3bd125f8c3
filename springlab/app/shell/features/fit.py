"""Feature: a recorded measurement beside the model, and the Fit panel that fits the model to it.

File ▸ Import measurement… or a file dropped on the window reads a sensor's
CSV (``springlab.model.recording_csv``); when its header leaves the columns
or units to a guess, a small dialog asks. The measurement goes into the
state (``SimulationState.set_measurement``), so a session saves it; its
points (the engine's ``measured`` product) are drawn over x(t) and in the
phase plane (``MeasurementLayer``), with the Fit panel's newest fit.
A file that cannot be read is refused in words, and the state is left as
it was. A session file dropped on the window is opened as File ▸ Open would.
The dialogs are callables (``ask_path``, ``ask_columns``, ``show_error``)
that tests replace, so nothing modal blocks.
"""

from __future__ import annotations

import os
from pathlib import Path

from PySide6.QtCore import QEvent, QObject
from PySide6.QtWidgets import QFileDialog, QMessageBox

from springlab.app.compute.products import Result
from springlab.app.shell.declared import Action, Panel
from springlab.app.views.measurement_dialog import ColumnChoice, ask_columns
from springlab.app.views.measurement_layer import MeasurementLayer
from springlab.app.views.residual_strip import ResidualStrip
from springlab.app.views.subscription import Subscription
from springlab.model import Fit, Measurement
from springlab.model.recording_csv import HeaderError, RecordingError, Table, read_table
from springlab.session import SUFFIX

__all__ = ["FitController", "install", "ACTIONS", "PANELS", "FILE_FILTER"]

FILE_FILTER = "Measurements (*.csv *.txt *.tsv *.dat);;All files (*)"
#: What each guess of the reader is called in the dialog's sentence.
_UNCLEAR = {"time unit": "the time's unit", "value unit": "the motion's unit",
            "time column": "which column is the time", "value column": "which column is the motion"}


class FitController(QObject):
    """Imports measurements into the state, draws them, and links the Fit panel to the plots."""

    def __init__(self, window, state, engine, frames, theme) -> None:
        super().__init__(window)
        #: The window as a host: its docks, status line, drops and signals.
        self.window = window
        self.state = state
        time_plot, phase_plot = frames.plots
        self.layer = MeasurementLayer(time_plot, phase_plot, theme)
        self.result: Fit | None = None
        self.ask_path = self._dialog_path
        self.ask_columns = lambda name, columns, reason, guess: ask_columns(name, columns, reason, guess, window)
        self.show_error = lambda title, text: QMessageBox.warning(window, title, text)
        self.strip = ResidualStrip(time_plot, theme)
        for follower in (self.layer, self.strip):
            window.theme_changed.connect(follower.set_theme)
        window.zoomed.connect(lambda _zoom: self.strip.match_time_plot())
        self.points = Subscription(engine, "measured", self)
        self.points.ready.connect(self._points_ready)
        self.points.want()  # cheap and inline: None while there is no measurement
        window.setAcceptDrops(True)
        window.installEventFilter(self)

    # -- importing ------------------------------------------------------------------
    def import_dialog(self) -> bool:
        """File ▸ Import measurement…: ask for a file and import it."""
        path = self.ask_path()
        return self.import_path(path) if path else False

    def import_path(self, path: str | os.PathLike) -> bool:
        """Read ``path`` into the state (asking for columns when the header is unclear); False if refused."""
        name = Path(path).name
        try:
            table = self._read(path, name)
            if table is None:
                self._status(f"Import of {name} cancelled; nothing changed")
                return False
            measurement = Measurement.from_table(table, name)
            self.state.session.replace(measurement=measurement)  # what a session keeps: refused in words
        except (RecordingError, ValueError) as error:
            return self._refuse(str(error))
        self.state.set_measurement(measurement)
        skipped = f", {measurement.skipped:,} rows without numbers skipped" if measurement.skipped else ""
        self._status(f"Imported {name}: {len(measurement):,} samples over {measurement.duration:.3g} s{skipped}")
        dock = self.window.docks.get("fit")
        if dock is not None and not dock.isVisible():
            self.window.action("fit").trigger()  # opened as from View, wide enough to read
        return True

    def _read(self, path: str | os.PathLike, name: str) -> Table | None:
        """The table, as the header says or as the dialog chose; ``None`` when the dialog was cancelled."""
        try:
            table = read_table(path)
        except HeaderError as error:
            if not error.columns:
                raise
            columns, reason = error.columns, str(error)
            guess = ColumnChoice(0, min(1, len(columns) - 1), "s", "m")
        else:
            if not table.unclear:
                return table
            columns = table.columns
            reason = (f"The header of {name} does not say "
                      + " or ".join(_UNCLEAR[what] for what in table.unclear) + "; " + "; ".join(table.notes) + ".")
            time_unit, value_unit = table.units
            guess = ColumnChoice(table.time_index, table.value_index, time_unit or "s",
                                 value_unit or ("m/s^2" if table.quantity == "a" else "m"))
        choice = self.ask_columns(name, columns, reason, guess)
        if choice is None:
            return None
        return read_table(path, time=choice.time, value=choice.value, time_unit=choice.time_unit,
                          value_unit=choice.value_unit)

    def _refuse(self, message: str) -> bool:
        self._status(f"Not imported: {message}")
        self.show_error("Cannot import measurement", f"{message}\n\nThe session is unchanged.")
        return False

    def _status(self, text: str) -> None:
        self.window.statusBar().showMessage(text, 8000)

    def _dialog_path(self) -> str | None:
        path, _ = QFileDialog.getOpenFileName(self.window, "Import measurement", "", FILE_FILTER)
        return path or None

    # -- dropping a file on the window -------------------------------------------------
    def eventFilter(self, watched: QObject, event: QEvent) -> bool:
        if watched is self.window and event.type() in (QEvent.Type.DragEnter, QEvent.Type.DragMove):
            if _dropped_file(event) is not None:
                event.acceptProposedAction()
                return True
        elif watched is self.window and event.type() == QEvent.Type.Drop:
            path = _dropped_file(event)
            if path is not None:
                event.acceptProposedAction()
                if path.endswith(SUFFIX):
                    self.window.sessions.open_path(path, confirmed=False)
                else:
                    self.import_path(path)
                return True
        return False

    # -- drawing ---------------------------------------------------------------------
    def _points_ready(self, result: Result) -> None:
        self.layer.show(result.value)
        self._draw_fit()

    def show_fit(self, result: Fit | None) -> None:
        """The Fit panel's newest fit: dashed through the points over x(t), its residuals in a strip below."""
        self.result = result
        self._draw_fit()

    def _draw_fit(self) -> None:
        """The fitted curve through the points and the residuals under x(t), at the times the points are drawn."""
        points, result = self.layer.points, self.result
        measurement = self.state.session.measurement
        if result is None or measurement is None or len(result.residuals) != len(measurement):
            self.layer.show_fit(None)
            self.strip.show(None, None)
            return
        t = self.state.session.panels.fit.t0 + (measurement.t - measurement.t[0])
        self.strip.show(t, result.residuals, "m" if measurement.quantity == "x" else "m/s²")
        self.layer.show_fit((points.t, result.solution.x - points.x_eq) if points is not None else None)


def _dropped_file(event) -> str | None:
    """The first local file of a drag's data, or ``None``."""
    mime = event.mimeData()
    if mime is None or not mime.hasUrls():
        return None
    for url in mime.urls():
        if url.isLocalFile():
            return url.toLocalFile()
    return None


def _build(engine, theme, fit, parent):
    from springlab.app.views.fit_panel import FitPanel

    panel = FitPanel(engine, theme, parent)
    panel.fitted.connect(fit.show_fit)
    return panel


PANELS = (Panel("fit", "Fit", _build, "F&it to measurement", "Ctrl+Shift+M",
                "Fit the model to an imported measurement; the values with errors, the residuals, Apply"),)

ACTIONS = (
    Action("import_measurement", "&Import measurement…", lambda fit: fit.import_dialog(), "file", "Ctrl+Shift+I",
           "Read a recorded motion (CSV or text of a motion sensor, phyphox or Tracker) to see and fit",
           before=("export_image", "quit"), separator_after=True),
)


def install(parent, state, engine, frames, theme) -> FitController:
    return FitController(parent, state, engine, frames, theme)
