"""The resonance explorer: steady-state amplitude against driving frequency.

Linear laws get the closed-form curve at once. Nonlinear laws get an up- and
a down-sweep simulated in the background (in chunks, so progress shows and a
newer parameter set cancels the old sweep); the previous sweeps are faded
meanwhile, and results for stale parameters are dropped. The current ω is a
draggable line that moves the ω slider, and back. The legend lists only the
curves drawn, and without driving the plot says so instead of drawing zeros.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pyqtgraph as pg
from PySide6.QtCore import QSignalBlocker, Qt, QTimer
from PySide6.QtGui import QFont, QTextOption
from PySide6.QtWidgets import QHBoxLayout, QLabel, QProgressBar, QPushButton, QVBoxLayout, QWidget

from springlab.app.compute.background import BackgroundRunner, JobContext
from springlab.app.compute.panel_jobs import PENDING_OPACITY
from springlab.app.drawing.plot_style import apply_theme, configure_plot
from springlab.app.drawing.theme import Theme
from springlab.app.state.simulation import SimulationState
from springlab.app.state.specs import SPECS
from springlab.model import Oscillator, frequency_response

__all__ = ["ResonancePanel", "sweep_both_ways", "has_driving", "SWEEP_POINTS", "NO_DRIVING"]

#: Driving frequencies per sweep.
SWEEP_POINTS = 200
#: Frequencies per chunk between progress reports and cancellation checks.
CHUNK = 20
#: Quiet time after the last parameter change before a sweep starts.
SWEEP_DELAY_MS = 250
#: Least width of the panel [px]: a narrower plot of amplitude against ω is hard to read and its ω line hard to drag.
MIN_WIDTH = 320
#: What the plot says when there is nothing to respond to.
NO_DRIVING = "No driving: set A > 0 to see the response"
#: Times at which a driving law is tried, over a few periods of the frequencies swept.
_PROBE_TIMES = np.linspace(0.0, 20.0, 201)


def has_driving(osc: Oscillator) -> bool:
    """True when the driving force is not zero at every time tried, at two frequencies (a sweep changes ω).

    ``Oscillator.is_driven`` is False for ω = 0, yet a sweep drives at other
    frequencies; what leaves nothing to sweep is a force that is always 0 (A = 0).
    """
    for omega in (1.0, 2.3):
        with np.errstate(all="ignore"):
            force = np.asarray(dataclasses.replace(osc, omega=omega).driving_force(_PROBE_TIMES), dtype=float)
        if np.any(force != 0.0):
            return True
    return False


def sweep_omegas(osc: Oscillator) -> np.ndarray:
    """The frequencies swept: the ω slider's range, and past 2.5·ω₀ when that is higher."""
    low, high = SPECS["omega"].slider_range
    w0 = osc.natural_frequency or 0.0
    return np.linspace(max(low, 0.02), max(high, 2.5 * w0), SWEEP_POINTS)


def sweep_both_ways(osc: Oscillator, omegas: np.ndarray, context: JobContext | None = None):
    """Up- and down-sweep amplitudes, continued chunk by chunk (checking for cancellation)."""
    results = {}
    for direction in ("up", "down"):
        order = omegas if direction == "up" else omegas[::-1]
        amplitudes = []
        state = (0.0, 0.0)
        for start in range(0, len(order), CHUNK):
            chunk = order[start:start + CHUNK]
            response = frequency_response(osc, chunk, direction, method="simulate", x0=state[0], v0=state[1],
                                          return_final=True)
            amplitudes.append(response.amplitude)
            state = response.final
            if context is not None:
                done = (start + len(chunk)) / len(order)
                context.progress(0.5 * done + (0.5 if direction == "down" else 0.0))
        values = np.concatenate(amplitudes)
        results[direction] = values if direction == "up" else values[::-1]
    return results["up"], results["down"]


def points(curve: pg.PlotDataItem) -> int:
    """How many points ``curve`` draws."""
    x, _ = curve.getData()
    return 0 if x is None else len(x)


class ResonancePanel(QWidget):
    """Amplitude against ω with a draggable marker at the current ω."""

    def __init__(self, state: SimulationState, theme: Theme, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.setObjectName("resonance_panel")
        self._state = state
        self._key: Oscillator | None = None
        self._sweeping = False
        self.plot = pg.PlotWidget(self)
        configure_plot(self.plot, "resonance_plot", "Driving frequency ω [rad/s]", "Amplitude X [m]")
        self.plot.setToolTip("Steady-state amplitude against driving frequency. Drag the line to change ω.")
        self.legend = self.plot.getPlotItem().addLegend(offset=(-10, 10))
        self.analytic = self.plot.plot()
        self.up = self.plot.plot(symbol="t1", symbolSize=6)
        self.down = self.plot.plot(symbol="t", symbolSize=6)
        self._names = {self.analytic: "closed form (linear)", self.up: "sweep up", self.down: "sweep down"}
        self._listed: tuple = ()  # the curves the legend lists now
        # No-break spaces: "A > 0" never splits across lines.
        self.hint = pg.TextItem(NO_DRIVING.replace("A > 0", "A\u00a0>\u00a00"), anchor=(0.5, 0.5))
        self.hint.setObjectName("resonance_hint")
        font = QFont(self.font())
        font.setPointSizeF(1.3 * font.pointSizeF())
        font.setBold(True)
        self.hint.setFont(font)
        self.hint.textItem.document().setDefaultTextOption(QTextOption(Qt.AlignmentFlag.AlignCenter))
        self.hint.setParentItem(self.plot.getPlotItem().getViewBox())
        self.hint.setVisible(False)
        self.plot.getPlotItem().getViewBox().sigResized.connect(self._place_hint)
        self.marker = pg.InfiniteLine(angle=90, movable=True, label="ω", labelOpts={"position": 0.92})
        self.marker.setObjectName("resonance_marker")
        self.marker.setZValue(20)
        self.plot.addItem(self.marker)
        self.marker.sigPositionChanged.connect(self._marker_moved)

        self.progress = QProgressBar(self)
        self.progress.setObjectName("resonance_progress")
        self.progress.setRange(0, 100)
        self.progress.setVisible(False)
        self.cancel_button = QPushButton("Cancel", self)
        self.cancel_button.setObjectName("resonance_cancel")
        self.cancel_button.setToolTip("Stop the running sweep")
        self.cancel_button.setVisible(False)
        self.cancel_button.clicked.connect(self.cancel)
        self.status = QLabel(self)
        self.status.setObjectName("resonance_status")
        # The status has a line of its own, the full width, so it wraps into a few lines rather than a
        # column of single words. Nothing below may resize the plot while a sweep starts or ends (a
        # resize re-lays out and repaints every dock beside it): the progress row keeps its room.
        self.status.setWordWrap(True)
        for widget in (self.progress, self.cancel_button):
            policy = widget.sizePolicy()
            policy.setRetainSizeWhenHidden(True)
            widget.setSizePolicy(policy)
        row = QHBoxLayout()
        row.addWidget(self.progress, 1)
        row.addWidget(self.cancel_button)
        layout = QVBoxLayout(self)
        layout.setContentsMargins(0, 0, 0, 0)
        layout.addWidget(self.plot, 1)
        layout.addWidget(self.status)
        layout.addLayout(row)
        self.setMinimumWidth(MIN_WIDTH)

        self.runner = BackgroundRunner("sweeps", self)
        self.runner.finished.connect(self._sweep_done)
        self.runner.failed.connect(self._sweep_failed)
        self.runner.progressed.connect(self._sweep_progress)
        self._timer = QTimer(self)
        self._timer.setSingleShot(True)
        self._timer.setInterval(SWEEP_DELAY_MS)
        self._timer.timeout.connect(self._start_sweep)
        self.set_theme(theme)
        state.changed.connect(self.refresh)
        self.refresh()

    # -- look ---------------------------------------------------------------
    def set_theme(self, theme: Theme) -> None:
        apply_theme(self.plot, theme)
        self.analytic.setPen(pg.mkPen(theme.main_curve, width=3))
        for curve, colour in ((self.up, theme.seed_colours[0]), (self.down, theme.seed_colours[1])):
            curve.setPen(pg.mkPen(colour, width=2))
            curve.setSymbolBrush(pg.mkBrush(colour))
            curve.setSymbolPen(pg.mkPen(colour))
        self.marker.setPen(pg.mkPen(theme.foreground, width=2, style=Qt.PenStyle.DashLine))
        self.marker.setHoverPen(pg.mkPen(theme.banner, width=3))
        self.hint.setColor(theme.foreground)
        self.legend.setLabelTextColor(theme.foreground)

    # -- following the state ---------------------------------------------------
    def showEvent(self, event) -> None:
        super().showEvent(event)
        self.refresh()

    def refresh(self) -> None:
        if not self.isVisible():
            return  # a hidden panel costs nothing; it catches up when shown
        osc = self._state.oscillator
        with QSignalBlocker(self.marker):
            self.marker.setValue(osc.omega)
        key = dataclasses.replace(osc, omega=1.0)  # the curve does not depend on the current ω
        if key == self._key:
            return
        self._key = key
        if not has_driving(osc):
            self.runner.cancel()
            self._timer.stop()
            self._busy(False)
            for curve in (self.analytic, self.up, self.down):
                curve.setData([], [])
            self._fade(False)
            self._sync_legend()
            self.status.setText(f"{NO_DRIVING}.")
            self.hint.setVisible(True)
            self._place_hint()
            self.plot.setRange(xRange=tuple(float(w) for w in sweep_omegas(osc)[[0, -1]]), yRange=(0.0, 1.0),
                               padding=0)
            return
        self.hint.setVisible(False)
        if osc.has_default_laws:
            self.runner.cancel()
            self._timer.stop()
            self._busy(False)
            omegas = sweep_omegas(osc)
            response = frequency_response(osc, omegas, method="analytic")
            amplitude = np.where(response.valid, response.amplitude, np.nan)
            self.analytic.setData(omegas, amplitude, connect="finite")
            self.up.setData([], [])
            self.down.setData([], [])
            self._fade(False)
            self._sync_legend()
            self.status.setText("Linear laws: the closed-form amplitude A/√((k − mω²)² + (bω)²).")
            self._fit(omegas, amplitude)
        else:
            self.analytic.setData([], [])
            self._sync_legend()
            self._fade(True)
            shown = points(self.up) or points(self.down)
            self.status.setText("Nonlinear laws: sweeping up and down…" + (" (faded: the previous parameters)"
                                                                            if shown else ""))
            self._timer.start()

    def _start_sweep(self) -> None:
        osc = self._state.oscillator
        if osc.has_default_laws:
            return
        omegas = sweep_omegas(osc)
        self._busy(True)
        self.runner.submit(lambda context: (osc, omegas, *sweep_both_ways(osc, omegas, context)))

    def _sweep_done(self, generation: int, result) -> None:
        osc, omegas, up, down = result
        if not self.runner.is_current(generation) or dataclasses.replace(osc, omega=1.0) != self._key:
            return  # stale parameters
        self._busy(False)
        self._fade(False)
        if not (np.isfinite(up).any() or np.isfinite(down).any()):
            self.up.setData([], [])
            self.down.setData([], [])
            self._sync_legend()
            self.status.setText("Nonlinear laws: simulated sweeps diverged at every frequency; nothing to draw.")
            return
        for curve, amplitude in ((self.up, up), (self.down, down)):
            finite = np.isfinite(amplitude)  # diverged frequencies are left out, not drawn as NaN
            curve.setData(omegas[finite], amplitude[finite])
        self._sync_legend()
        both = np.isfinite(up) & np.isfinite(down)
        gap = float(np.max(np.abs(up[both] - down[both]))) if both.any() else 0.0
        self.status.setText(f"Nonlinear laws: simulated sweeps ({len(omegas)} frequencies each way)"
                            + (f"; they differ by up to {gap:.3g} m: hysteresis" if gap > 1e-3 else ""))
        self._fit(omegas, np.concatenate([up, down]))

    def _sweep_failed(self, generation: int, message: str) -> None:
        self._busy(False)
        self.status.setText(f"Sweep failed: {message}")

    def _sweep_progress(self, generation: int, fraction: float) -> None:
        if self.runner.is_current(generation):
            self.progress.setValue(round(100 * fraction))

    def _sync_legend(self) -> None:
        """List in the legend exactly the curves that draw something, in a fixed order."""
        drawn = tuple(curve for curve in (self.analytic, self.up, self.down) if points(curve))
        if drawn == self._listed:
            return
        self._listed = drawn
        self.legend.clear()
        for curve in drawn:
            self.legend.addItem(curve, self._names[curve])
        self.legend.setVisible(bool(drawn))

    def _place_hint(self, *_args) -> None:
        """Keep the no-driving hint in the middle of the plot area, wrapped to its width."""
        rect = self.plot.getPlotItem().getViewBox().boundingRect()
        self.hint.setTextWidth(max(80.0, 0.9 * rect.width()))
        self.hint.setPos(rect.center())

    def _fade(self, faded: bool) -> None:
        for curve in (self.up, self.down):
            curve.setOpacity(PENDING_OPACITY if faded else 1.0)

    @property
    def pending(self) -> bool:
        """True while a sweep is scheduled or running: the sweeps on screen are not the current ones."""
        return self._timer.isActive() or self._sweeping

    def _busy(self, busy: bool) -> None:
        self._sweeping = busy
        self.progress.setVisible(busy)
        self.cancel_button.setVisible(busy)
        if busy:
            self.progress.setValue(0)

    def cancel(self) -> None:
        self.runner.cancel()
        self._timer.stop()
        self._busy(False)
        self._key = None  # a later change sweeps again
        self.status.setText("Sweep cancelled.")

    def _fit(self, omegas: np.ndarray, amplitude: np.ndarray) -> None:
        finite = amplitude[np.isfinite(amplitude)]
        top = float(np.max(finite)) if finite.size else 1.0
        self.plot.setRange(xRange=(float(omegas[0]), float(omegas[-1])), yRange=(0.0, 1.1 * max(top, 1e-9)),
                           padding=0)

    # -- the marker moves ω ------------------------------------------------------
    def _marker_moved(self) -> None:
        spec = SPECS["omega"]
        value = round(min(max(self.marker.value(), spec.limits[0]), spec.limits[1]), spec.decimals)
        if value != self._state.oscillator.omega:
            self._state.set_value("omega", value)

    def shutdown(self) -> None:
        self._timer.stop()
        self.runner.shutdown()
