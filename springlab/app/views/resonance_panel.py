"""The resonance explorer: steady-state amplitude and phase lag against driving frequency.

Both plots are in one view (the amplitude above, the phase lag φ in degrees
below, their ω axes linked), so the explorer stays one large plot on screen.
Linear laws get the closed-form curves at once. Nonlinear laws get an up- and
a down-sweep simulated in the background (in chunks, so progress shows and a
newer parameter set cancels the old sweep); the previous sweeps are faded
meanwhile, and results for stale parameters are dropped. The current ω is a
draggable line in both plots that moves the ω slider, and back. The legend
lists only the curves drawn (each phase curve has its amplitude curve's
colour), and without driving the plot says so instead of drawing zeros.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pyqtgraph as pg
from PySide6.QtCore import QEvent, QSignalBlocker, Qt, QTimer
from PySide6.QtGui import QFont, QFontMetrics, QTextOption
from PySide6.QtWidgets import QHBoxLayout, QLabel, QProgressBar, QPushButton, QVBoxLayout, QWidget

from springlab.app.compute.background import BackgroundRunner, JobContext
from springlab.app.compute.panel_jobs import PENDING_OPACITY
from springlab.app.drawing.marked_curve import MarkedCurve
from springlab.app.drawing.plot_style import apply_theme, configure_plot, top_above_legend
from springlab.app.drawing.theme import Theme
from springlab.app.state.simulation import SimulationState
from springlab.app.state.specs import SPECS
from springlab.model import Oscillator, frequency_response

__all__ = ["ResonancePanel", "Sweeps", "sweeps", "sweep_both_ways", "has_driving", "SWEEP_POINTS", "NO_DRIVING"]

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
#: Heights of the amplitude and the phase plot in the panel's view: the amplitude is the main curve.
PLOT_STRETCH = (2, 1)
#: Ticks of the phase axis [°]: in step, at resonance, in opposition, and halfway between (a short plot: not).
PHASE_TICKS = (0, 45, 90, 135, 180)
SHORT_PHASE_TICKS = (0, 90, 180)
#: Least height of the phase plot [lines of tick text] that shows every tick of PHASE_TICKS apart.
PHASE_TICK_LINES = 7
#: Least room above 180° and below 0° on the phase axis, as a fraction of its span.
PHASE_PADDING = 0.1
#: Room between the legend's bottom and the highest point of the curves [px].
LEGEND_GAP_PX = 8
#: Least and most of the amplitude plot's height kept above the curves for the legend.
LEGEND_SHARE = (0.1, 0.45)
#: Pen widths of the closed-form curve and of the sweeps at zoom 1 [px].
ANALYTIC_WIDTH = 3
SWEEP_WIDTH = 2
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


@dataclasses.dataclass(frozen=True, eq=False)
class Sweeps:
    """Amplitudes [m] and phase lags [rad] of the up- and down-sweeps, in the order of the frequencies."""

    up: np.ndarray
    down: np.ndarray
    up_phase: np.ndarray | None = None
    down_phase: np.ndarray | None = None


def sweeps(osc: Oscillator, omegas: np.ndarray, context: JobContext | None = None, *,
           with_phase: bool = True) -> Sweeps:
    """Up- and down-sweeps, continued chunk by chunk (checking for cancellation), with their phase lags.

    The phase is measured after each chunk's amplitudes, so the amplitudes
    are the same with or without it.
    """
    results: dict[str, np.ndarray] = {}
    for direction in ("up", "down"):
        order = omegas if direction == "up" else omegas[::-1]
        amplitudes, phases = [], []
        state = (0.0, 0.0)
        for start in range(0, len(order), CHUNK):
            chunk = order[start:start + CHUNK]
            response = frequency_response(osc, chunk, direction, method="simulate", x0=state[0], v0=state[1],
                                          return_final=True, with_phase=with_phase)
            amplitudes.append(response.amplitude)
            if response.phase is not None:
                phases.append(response.phase)
            state = response.final
            if context is not None:
                done = (start + len(chunk)) / len(order)
                context.progress(0.5 * done + (0.5 if direction == "down" else 0.0))
        flip = slice(None) if direction == "up" else slice(None, None, -1)
        results[direction] = np.concatenate(amplitudes)[flip]
        if phases:
            results[f"{direction}_phase"] = np.concatenate(phases)[flip]
    return Sweeps(**results)


def sweep_both_ways(osc: Oscillator, omegas: np.ndarray,
                    context: JobContext | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Up- and down-sweep amplitudes alone (no phase measured): the same as ``sweeps`` gives."""
    result = sweeps(osc, omegas, context, with_phase=False)
    return result.up, result.down


def degrees(phase: np.ndarray) -> np.ndarray:
    """A phase lag [rad] in degrees, as the phase plot draws it."""
    return np.degrees(np.asarray(phase, dtype=float))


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
        self.plot.setToolTip("Steady-state amplitude (above) and phase lag (below) against driving frequency. "
                             "Drag the line to change ω.")
        self.legend = self.plot.getPlotItem().addLegend(offset=(-10, 10))
        self.analytic = MarkedCurve()
        self.up = MarkedCurve(symbol="t1", symbolSize=6)
        self.down = MarkedCurve(symbol="t", symbolSize=6)
        for curve in (self.analytic, self.up, self.down):
            self.plot.addItem(curve)
        self._names = {self.analytic: "closed form (linear)", self.up: "sweep up", self.down: "sweep down"}
        self._build_phase_plot()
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
        # The ω range and peak amplitude last fitted, shown again at a new size until the user pans or zooms.
        self._fitted: tuple[float, float, float] | None = None
        view = self.plot.getPlotItem().getViewBox()
        view.sigResized.connect(self._show_fitted)
        view.sigRangeChangedManually.connect(self._forget_fit)
        self.marker = pg.InfiniteLine(angle=90, movable=True, label="ω", labelOpts={"position": 0.92})
        self.marker.setObjectName("resonance_marker")
        self.marker.setZValue(20)
        self.plot.addItem(self.marker)
        self.marker.sigPositionChanged.connect(self._marker_moved)
        self.phase_marker = pg.InfiniteLine(angle=90, movable=True)
        self.phase_marker.setObjectName("resonance_phase_marker")
        self.phase_marker.setZValue(20)
        self.phase_plot.addItem(self.phase_marker)
        self.phase_marker.sigPositionChanged.connect(lambda: self.marker.setValue(self.phase_marker.value()))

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

    def _build_phase_plot(self) -> None:
        """The phase-lag plot below the amplitude plot, in the same view, its ω axis linked to the amplitude's."""
        amplitude = self.plot.getPlotItem()
        self.phase_plot = pg.PlotItem(enableMenu=False)
        self.phase_plot.setObjectName("resonance_phase_plot")
        self.phase_plot.setLabel("bottom", "Driving frequency ω [rad/s]")
        self.phase_plot.setLabel("left", "Lag φ [°]")  # short: the plot is a third of the height
        self.phase_plot.showGrid(x=True, y=True, alpha=0.25)
        self.phase_plot.hideButtons()
        self.phase_plot.setMouseEnabled(x=True, y=False)
        view = self.phase_plot.getViewBox()
        view.disableAutoRange()
        self._lags = (0.0, 180.0)  # the phase axis's span before padding [°]
        view.setXLink(amplitude.getViewBox())
        amplitude.getAxis("left").geometryChanged.connect(self._align_axes)
        for axis in ("bottom", "left"):
            self.phase_plot.getAxis(axis).enableAutoSIPrefix(False)
        view.sigResized.connect(self._phase_ticks)
        self._phase_ticks()
        layout = pg.GraphicsLayout()
        layout.setContentsMargins(0, 0, 0, 0)
        self.plot.setCentralItem(layout)  # takes the amplitude plot out of the scene, to come back in the layout
        layout.addItem(amplitude, row=0, col=0)
        layout.addItem(self.phase_plot, row=1, col=0)
        for row, stretch in enumerate(PLOT_STRETCH):
            layout.layout.setRowStretchFactor(row, stretch)
        self.plot_layout = layout
        self.analytic_phase = MarkedCurve()
        self.up_phase = MarkedCurve(symbol="t1", symbolSize=6)
        self.down_phase = MarkedCurve(symbol="t", symbolSize=6)
        for curve in (self.analytic_phase, self.up_phase, self.down_phase):
            self.phase_plot.addItem(curve)
        #: Each amplitude curve's phase curve, drawn in its colour.
        self.phase_of = {self.analytic: self.analytic_phase, self.up: self.up_phase, self.down: self.down_phase}

    # -- look ---------------------------------------------------------------
    def set_theme(self, theme: Theme) -> None:
        apply_theme(self.plot, theme)
        self._theme = theme
        self._restyle()
        self.marker.setHoverPen(pg.mkPen(theme.banner, width=3))
        self.phase_marker.setHoverPen(pg.mkPen(theme.banner, width=3))
        self.hint.setColor(theme.foreground)
        self.legend.setLabelTextColor(theme.foreground)
        for name in ("bottom", "left"):
            axis = self.phase_plot.getAxis(name)
            axis.setPen(theme.foreground)
            axis.setTextPen(theme.foreground)
            axis.setLabel(axis.labelText, color=theme.foreground)
        self._match_amplitude_plot()

    def _restyle(self, zoom: float = 1.0) -> None:
        """The curves' and ω lines' pens at ``zoom`` times their widths at zoom 1."""
        theme = self._theme
        for curve in (self.analytic, self.analytic_phase):
            curve.setPen(pg.mkPen(theme.main_curve, width=ANALYTIC_WIDTH * zoom))
        for curves, colour in (((self.up, self.up_phase), theme.seed_colours[0]),
                               ((self.down, self.down_phase), theme.seed_colours[1])):
            for curve in curves:
                curve.setPen(pg.mkPen(colour, width=SWEEP_WIDTH * zoom))
                curve.setSymbolBrush(pg.mkBrush(colour))
                curve.setSymbolPen(pg.mkPen(colour))
        for marker in (self.marker, self.phase_marker):
            marker.setPen(pg.mkPen(theme.foreground, width=2 * zoom, style=Qt.PenStyle.DashLine))

    def changeEvent(self, event) -> None:
        super().changeEvent(event)
        if event.type() == QEvent.Type.FontChange:
            QTimer.singleShot(0, self._match_amplitude_plot)  # after the window has set the amplitude plot's

    def _phase_ticks(self, *_args) -> None:
        """Ticks every 45° when the phase plot is tall enough to keep their labels apart, else every 90°.

        The span gets room for half a line of text beyond 0° and 180°, so their labels show.
        """
        axis = self.phase_plot.getAxis("left")
        font = axis.style["tickFont"] or self.font()
        view = self.phase_plot.getViewBox()
        lines = view.height() / max(1, QFontMetrics(font).height())
        ticks = PHASE_TICKS if lines >= PHASE_TICK_LINES else SHORT_PHASE_TICKS
        axis.setTicks([[(t, f"{t}") for t in ticks], []])
        padding = max(PHASE_PADDING, 0.6 / max(lines, 1.0))
        view.setYRange(*self._lags, padding=min(padding, 0.45))

    def _align_axes(self) -> None:
        """The phase plot's left axis as wide as the amplitude plot's, so the linked ω axes line up on screen.

        pyqtgraph links the two views pixel by pixel; with equal axes that is the same ω range.
        """
        amplitude = self.plot.getPlotItem()
        width = round(amplitude.getAxis("left").width())
        axis = self.phase_plot.getAxis("left")
        if axis.fixedWidth != width:
            axis.setWidth(width)
            self.phase_plot.getViewBox().linkedViewChanged(amplitude.getViewBox(), pg.ViewBox.XAxis)

    def _match_amplitude_plot(self) -> None:
        """The phase plot's fonts, axis width and pens as the amplitude plot's (which the window's zoom sets).

        The left axes get one width, so the two ω axes line up; the ω label is
        the phase plot's alone.
        """
        amplitude = self.plot.getPlotItem()
        for name in ("bottom", "left"):
            source, target = amplitude.getAxis(name), self.phase_plot.getAxis(name)
            offset = source.style["tickTextOffset"][0 if name == "left" else 1]
            target.setStyle(tickFont=source.style["tickFont"], tickTextOffset=int(offset))
            target.label.setFont(source.label.font())
            target.setLabel(target.labelText)
        self._phase_ticks()
        self._align_axes()
        ticks = amplitude.getAxis("bottom")
        ticks.showLabel(False)
        font = ticks.style["tickFont"]
        if font is not None:  # sized by apply_font_size: 4 points per point of text with the label, 2.2 without
            ticks.setHeight(round(2.2 * font.pointSizeF()))
            self.phase_plot.getAxis("bottom").setHeight(round(4.0 * font.pointSizeF()))
        pen = self.analytic.opts.get("pen")
        if pen is not None and hasattr(self, "_theme"):
            zoom = pg.mkPen(pen).widthF() / ANALYTIC_WIDTH
            if abs(zoom - 1.0) > 1e-6:  # the window scaled the amplitude plot's pens: the phase plot's follow
                for curve in (self.analytic_phase, self.up_phase, self.down_phase):
                    width = (ANALYTIC_WIDTH if curve is self.analytic_phase else SWEEP_WIDTH) * zoom
                    curve.setPen(pg.mkPen(pg.mkPen(curve.opts["pen"]).color(), width=width))

    # -- following the state ---------------------------------------------------
    def showEvent(self, event) -> None:
        super().showEvent(event)
        QTimer.singleShot(0, self._match_amplitude_plot)  # the window sizes the amplitude plot's fonts once built
        self.refresh()

    def refresh(self) -> None:
        if not self.isVisible():
            return  # a hidden panel costs nothing; it catches up when shown
        osc = self._state.oscillator
        with QSignalBlocker(self.marker), QSignalBlocker(self.phase_marker):
            self.marker.setValue(osc.omega)
            self.phase_marker.setValue(osc.omega)
        key = dataclasses.replace(osc, omega=1.0)  # the curve does not depend on the current ω
        if key == self._key:
            return
        self._key = key
        if not has_driving(osc):
            self.runner.cancel()
            self._timer.stop()
            self._busy(False)
            for curve in (self.analytic, self.up, self.down, *self.phase_of.values()):
                curve.setData([], [])
            self._fade(False)
            self._sync_legend()
            self.status.setText(f"{NO_DRIVING}.")
            self._fitted = None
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
            self.analytic_phase.setData(omegas, degrees(response.phase))
            for curve in (self.up, self.down, self.up_phase, self.down_phase):
                curve.setData([], [])
            self._fade(False)
            self._sync_legend()
            self.status.setText("Linear laws: the closed-form amplitude A/√((k − mω²)² + (bω)²) "
                                "and phase lag φ = atan2(bω, k − mω²).")
            self._fit(omegas, amplitude)
        else:
            self.analytic.setData([], [])
            self.analytic_phase.setData([], [])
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
        self.runner.submit(lambda context: (osc, omegas, sweeps(osc, omegas, context)))

    def _sweep_done(self, generation: int, result) -> None:
        osc, omegas, swept = result
        up, down = swept.up, swept.down
        if not self.runner.is_current(generation) or dataclasses.replace(osc, omega=1.0) != self._key:
            return  # stale parameters
        self._busy(False)
        self._fade(False)
        if not (np.isfinite(up).any() or np.isfinite(down).any()):
            for curve in (self.up, self.down, self.up_phase, self.down_phase):
                curve.setData([], [])
            self._sync_legend()
            self.status.setText("Nonlinear laws: simulated sweeps diverged at every frequency; nothing to draw.")
            return
        lows, highs = [0.0], [180.0]  # the phase axis spans 0-180°, and more if a measured lag lies outside
        for curve, amplitude, phase in ((self.up, up, swept.up_phase), (self.down, down, swept.down_phase)):
            finite = np.isfinite(amplitude)  # diverged frequencies are left out, not drawn as NaN
            curve.setData(omegas[finite], amplitude[finite])
            lag = degrees(phase) if phase is not None else np.full_like(amplitude, np.nan)
            measured = np.isfinite(lag)
            self.phase_of[curve].setData(omegas[measured], lag[measured])
            if measured.any():
                lows.append(float(np.min(lag[measured])))
                highs.append(float(np.max(lag[measured])))
        self._sync_legend()
        both = np.isfinite(up) & np.isfinite(down)
        gap = float(np.max(np.abs(up[both] - down[both]))) if both.any() else 0.0
        self.status.setText(f"Nonlinear laws: simulated sweeps ({len(omegas)} frequencies each way)"
                            + (f"; they differ by up to {gap:.3g} m: hysteresis" if gap > 1e-3 else ""))
        self._fit(omegas, np.concatenate([up, down]), (min(lows), max(highs)))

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
        for curve in (self.up, self.down, self.up_phase, self.down_phase):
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

    def _fit(self, omegas: np.ndarray, amplitude: np.ndarray, lags: tuple[float, float] = (0.0, 180.0)) -> None:
        finite = amplitude[np.isfinite(amplitude)]
        top = float(np.max(finite)) if finite.size else 1.0
        self._fitted = (float(omegas[0]), float(omegas[-1]), max(top, 1e-9))
        self._show_fitted()
        self._lags = lags
        self._phase_ticks()

    def _forget_fit(self, *_args) -> None:
        self._fitted = None

    def _show_fitted(self, *_args) -> None:
        """The fitted ω range, and the amplitude up to its peak with room above it for the legend.

        The legend takes the plot's top rows (at most ``LEGEND_SHARE``'s upper share of a short plot):
        the curves stay below it, until the user pans or zooms.
        """
        if self._fitted is None:
            return
        low, high, top = self._fitted
        top = top_above_legend(self.plot, 0.0, top, LEGEND_GAP_PX, LEGEND_SHARE)
        self.plot.setRange(xRange=(low, high), yRange=(0.0, top), padding=0)

    # -- the marker moves ω ------------------------------------------------------
    def _marker_moved(self) -> None:
        spec = SPECS["omega"]
        value = round(min(max(self.marker.value(), spec.limits[0]), spec.limits[1]), spec.decimals)
        if value != self._state.oscillator.omega:
            self._state.set_value("omega", value)

    def shutdown(self) -> None:
        self._timer.stop()
        self.runner.shutdown()
