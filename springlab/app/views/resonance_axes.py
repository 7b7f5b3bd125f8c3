"""The phase-lag plot under the resonance explorer's amplitude plot: its axes, ticks and fonts.

The two plots share one view and a linked ω axis; this keeps the lag
plot's left axis as wide as the amplitude plot's (so the ω axes line up on
screen), its ticks readable at any height and its fonts and pens those the
window's zoom gives the amplitude plot.
"""

from __future__ import annotations

import pyqtgraph as pg
from PySide6.QtCore import QEvent, QTimer
from PySide6.QtGui import QFontMetrics

from springlab.app.drawing.marked_curve import MarkedCurve

__all__ = ["LagAxes", "ANALYTIC_WIDTH", "SWEEP_WIDTH"]

#: Heights of the amplitude and the phase plot in the panel's view: the amplitude is the main curve.
PLOT_STRETCH = (2, 1)
#: Ticks of the phase axis [°]: in step, at resonance, in opposition, and halfway between (a short plot: not).
PHASE_TICKS = (0, 45, 90, 135, 180)
SHORT_PHASE_TICKS = (0, 90, 180)
#: Least height of the phase plot [lines of tick text] that shows every tick of PHASE_TICKS apart.
PHASE_TICK_LINES = 7
#: Least room above 180° and below 0° on the phase axis, as a fraction of its span.
PHASE_PADDING = 0.1
#: Pen widths of the closed-form curve and of the sweeps at zoom 1 [px].
ANALYTIC_WIDTH = 3
SWEEP_WIDTH = 2


class LagAxes:
    """Mixed into the resonance panel (a ``QWidget`` with ``plot`` and the amplitude curves)."""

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
