"""The resonance explorer: steady-state amplitude and phase lag against driving frequency.

Both plots are in one view (the amplitude above, the phase lag φ in degrees
below, their ω axes linked), so the explorer stays one large plot on screen.
The curves are the engine's ``resonance`` product: linear laws get the
closed form at once, nonlinear laws an up- and a down-sweep simulated in the
pool (progress after each chunk; a newer parameter set cancels the old
sweep); the previous sweeps are faded meanwhile. The current ω is a
draggable line in both plots that moves the ω slider, and back. The legend
lists only the curves drawn (each phase curve has its amplitude curve's
colour), and without driving the plot says so instead of drawing zeros.
"""

from __future__ import annotations

import numpy as np
import pyqtgraph as pg
from PySide6.QtCore import QSignalBlocker, Qt, QTimer
from PySide6.QtGui import QFont, QTextOption
from PySide6.QtWidgets import QHBoxLayout, QProgressBar, QPushButton, QWidget

from springlab.app.compute.engine import Engine
from springlab.app.compute.products import Result
from springlab.app.compute.resonance import (
    SWEEP_POINTS,
    Resonance,
    Sweeps,
    has_driving,
    sweep_both_ways,
    sweep_omegas,
    sweeps,
)
from springlab.app.drawing.marked_curve import MarkedCurve
from springlab.app.drawing.plot_style import top_above_legend
from springlab.app.drawing.theme import Theme
from springlab.app.state.specs import SPECS
from springlab.app.views.phase_legend import LegendEntry, PhaseLegend
from springlab.app.views.resonance_axes import ANALYTIC_WIDTH, PLOT_STRETCH, SWEEP_WIDTH, LagAxes
from springlab.app.views.side_panel import PENDING_OPACITY, SidePanel

__all__ = ["ResonancePanel", "Sweeps", "sweeps", "sweep_both_ways", "sweep_omegas", "has_driving", "SWEEP_POINTS",
           "NO_DRIVING"]

#: Least width of the panel [px]: a narrower plot of amplitude against ω is hard to read and its ω line hard to drag.
MIN_WIDTH = 320
#: What the plot says when there is nothing to respond to.
NO_DRIVING = "No driving: set A > 0 to see the response"
#: Room between the legend's bottom and the highest point of the curves [px].
LEGEND_GAP_PX = 8
#: Least and most of the amplitude plot's height kept above the curves (the legend is above the plot).
LEGEND_SHARE = (0.05, 0.05)
#: Share of the ω range shown left of ω = 0: the ω line there is inside the plot, seen and grabbed.
OMEGA_MARGIN = 0.03


def omega_range(omegas: np.ndarray) -> tuple[float, float]:
    """The ω axis for ``omegas``: from a little below 0 (or below the first, if lower) to the last."""
    low, high = min(float(omegas[0]), 0.0), float(omegas[-1])
    return low - OMEGA_MARGIN * (high - low), high


def degrees(phase: np.ndarray) -> np.ndarray:
    """A phase lag [rad] in degrees, as the phase plot draws it."""
    return np.degrees(np.asarray(phase, dtype=float))


def points(curve: pg.PlotDataItem) -> int:
    """How many points ``curve`` draws."""
    x, _ = curve.getData()
    return 0 if x is None else len(x)


class ResonancePanel(LagAxes, SidePanel):
    """Amplitude against ω with a draggable marker at the current ω."""

    #: The amplitude plot's share of the plot widget's height (the lag plot is under it).
    main_plot_share = PLOT_STRETCH[0] / sum(PLOT_STRETCH)

    def __init__(self, engine: Engine, theme: Theme, parent: QWidget | None = None) -> None:
        super().__init__(engine, theme, "resonance", ("Driving frequency ω [rad/s]", "Amplitude X [m]"),
                         "Steady-state amplitude (above) and phase lag (below) against driving frequency. "
                         "Drag the line to change ω.", parent)
        # In the amplitude plot's title row: it never covers a curve or the ω line, and grows with the zoom.
        self.legend = self.plot.overlay_legend = PhaseLegend(self.plot.getPlotItem())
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
        self._hint_wanted = False  # nothing to respond to: the hint is shown where it fits
        self.plot.getPlotItem().getViewBox().sigResized.connect(self._place_hint)
        # The ω range and peak amplitude last fitted, shown again at a new size until the user pans or zooms.
        self._fitted: tuple[float, float, float] | None = None
        view = self.plot.getPlotItem().getViewBox()
        view.sigResized.connect(self._show_fitted)
        view.sigRangeChangedManually.connect(self._forget_fit)
        # The label names the value, in the theme's text colour on its background, in the panel's bold font.
        self.marker = pg.InfiniteLine(angle=90, movable=True, label="ω = {value:.3g}", labelOpts={"position": 0.92})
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
        # The status has a line of its own, the full width, so it wraps into a few lines rather than a
        # column of single words. Nothing below may resize the plot while a sweep starts or ends (a
        # resize re-lays out and repaints every dock beside it): the progress row keeps its room.
        for widget in (self.progress, self.cancel_button):
            policy = widget.sizePolicy()
            policy.setRetainSizeWhenHidden(True)
            widget.setSizePolicy(policy)
        row = QHBoxLayout()
        row.addWidget(self.progress, 1)
        row.addWidget(self.cancel_button)
        self.body.addWidget(self.status)
        self.body.addLayout(row)
        self.setMinimumWidth(MIN_WIDTH)

        self.product = self.subscribe("resonance", self._show, self._sweep_failed, follow=True)
        self.product.pending_changed.connect(self._pending)
        self.product.progressed.connect(lambda fraction: self.progress.setValue(round(100 * fraction)))
        self._state.edited.connect(self._edited)
        self.set_theme(theme)
        self._show_omega()

    # -- look ---------------------------------------------------------------
    def set_theme(self, theme: Theme) -> None:
        self._theme = theme
        super().set_theme(theme)
        self.marker.setHoverPen(pg.mkPen(theme.banner, width=3))
        self.phase_marker.setHoverPen(pg.mkPen(theme.banner, width=3))
        self.hint.setColor(theme.foreground)
        self.marker.label.setColor(theme.foreground)
        self.marker.label.fill = pg.mkBrush(theme.background)
        self.legend.set_theme(theme)
        for name in ("bottom", "left"):
            axis = self.phase_plot.getAxis(name)
            axis.setPen(theme.foreground)
            axis.setTextPen(theme.foreground)
            axis.setLabel(axis.labelText, color=theme.foreground)
        self._match_amplitude_plot()

    def restyle(self, zoom: float = 1.0) -> None:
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
        self._listed = None  # the legend's samples take the new pens
        self._sync_legend()
        font = QFont(self.font())
        font.setBold(True)
        self.marker.label.setFont(font)

    # -- following the state ---------------------------------------------------
    def showEvent(self, event) -> None:
        super().showEvent(event)
        QTimer.singleShot(0, self._match_amplitude_plot)  # the window sizes the amplitude plot's fonts once built
        self._show_omega()

    def _edited(self, fields: frozenset[str]) -> None:
        if "oscillator" in fields and self.active:
            self._show_omega()

    def _show_omega(self) -> None:
        omega = self._state.oscillator.omega
        with QSignalBlocker(self.marker), QSignalBlocker(self.phase_marker):
            self.marker.setValue(omega)
            self.phase_marker.setValue(omega)
        self.marker.label.valueChanged()  # the label follows the line's signal, blocked above

    def _clear(self, curves) -> None:
        for curve in curves:
            curve.setData([], [])

    def _pending(self, waiting: bool) -> None:
        """A sweep for the current laws runs: the analytic curve goes, the old sweeps are faded."""
        self._busy(waiting)
        if not waiting:
            return
        self._hint_wanted = False
        self.hint.setVisible(False)
        self._clear((self.analytic, self.analytic_phase))
        self._sync_legend()
        self._fade(True)
        shown = points(self.up) or points(self.down)
        self.status.setText("Nonlinear laws: sweeping up and down…" + (" (faded: the previous parameters)"
                                                                        if shown else ""))

    def _show(self, result: Result) -> None:
        curves: Resonance = result.value
        self._busy(False)
        self._fade(False)
        self._hint_wanted = curves.kind == "none"
        self.hint.setVisible(False)
        if curves.kind == "none":
            self._clear((self.analytic, self.up, self.down, *self.phase_of.values()))
            self._sync_legend()
            self.status.setText(f"{NO_DRIVING}.")
            self._fitted = None
            self._place_hint()
            self.plot.setRange(xRange=omega_range(curves.omegas), yRange=(0.0, 1.0), padding=0)
        elif curves.kind == "analytic":
            self.analytic.setData(curves.omegas, curves.amplitude, connect="finite")
            self.analytic_phase.setData(curves.omegas, degrees(curves.phase))
            self._clear((self.up, self.down, self.up_phase, self.down_phase))
            self._sync_legend()
            self.status.setText("Linear laws: the closed-form amplitude A/√((k − mω²)² + (bω)²) "
                                "and phase lag φ = atan2(bω, k − mω²).")
            self._fit(curves.omegas, curves.amplitude)
        else:
            self._clear((self.analytic, self.analytic_phase))
            self._show_sweeps(curves.omegas, curves.sweeps)

    def _show_sweeps(self, omegas: np.ndarray, swept: Sweeps) -> None:
        up, down = swept.up, swept.down
        if not (np.isfinite(up).any() or np.isfinite(down).any()):
            self._clear((self.up, self.down, self.up_phase, self.down_phase))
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

    def _sweep_failed(self, message: str) -> None:
        self._busy(False)
        self.status.setText(f"Sweep failed: {message}")

    def _sync_legend(self) -> None:
        """List in the legend exactly the curves that draw something, in a fixed order."""
        drawn = tuple(curve for curve in (self.analytic, self.up, self.down) if points(curve))
        if drawn == self._listed:
            return
        self._listed = drawn
        self.legend.set_entries([LegendEntry(self._names[curve], pg.mkPen(curve.opts["pen"])) for curve in drawn])

    def _place_hint(self, *_args) -> None:
        """Keep the no-driving hint in the middle of the plot area, wrapped to its width.

        Where its lines are taller than the plot area it is hidden rather than drawn over the axes:
        the status line under the plot says the same.
        """
        rect = self.plot.getPlotItem().getViewBox().boundingRect()
        self.hint.setTextWidth(max(80.0, 0.9 * rect.width()))
        self.hint.setPos(rect.center())
        fits = self.hint.textItem.boundingRect().height() <= rect.height()
        self.hint.setVisible(self._hint_wanted and fits)

    def _fade(self, faded: bool) -> None:
        for curve in (self.up, self.down, self.up_phase, self.down_phase):
            curve.setOpacity(PENDING_OPACITY if faded else 1.0)

    def _busy(self, busy: bool) -> None:
        self.progress.setVisible(busy)
        self.cancel_button.setVisible(busy)
        if busy:
            self.progress.setValue(0)

    def cancel(self) -> None:
        """Stop the running sweep; a later change sweeps again."""
        self.product.cancel()
        self._busy(False)
        self.status.setText("Sweep cancelled.")

    def _fit(self, omegas: np.ndarray, amplitude: np.ndarray, lags: tuple[float, float] = (0.0, 180.0)) -> None:
        finite = amplitude[np.isfinite(amplitude)]
        top = float(np.max(finite)) if finite.size else 1.0
        self._fitted = (*omega_range(omegas), max(top, 1e-9))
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
