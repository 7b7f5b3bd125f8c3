"""Measuring on the x(t) plot: click peaks to read period, amplitude and damping; split a linear motion.

In measure mode a click near a maximum of x(t) snaps to it (``compute.peak_reading``,
refined between samples) and marks it; with two or more marked,
the first and last give the period and frequency, the amplitude, the
logarithmic decrement δ and the damping ratio ζ it implies (the model's
``decrement``, over the periods between them). Escape, or leaving the mode,
clears the marks. For linear laws a second toggle draws the transient and the
steady state (the model's closed-form ``transient_and_steady``) beside x(t),
with a legend naming the three curves.

The buttons and the readout are small widgets over the plot's top corners,
so the plot keeps its size and its place in the window.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np
import pyqtgraph as pg
from PySide6.QtCore import QObject, QPointF, Qt
from PySide6.QtGui import QColor
from PySide6.QtWidgets import QLabel, QToolButton

from springlab.app.compute.peak_reading import chosen, measure_between, peaks_of, split_of, splits
from springlab.app.drawing.scatter import Scatter
from springlab.app.drawing.screen_curve import ScreenCurve
from springlab.app.drawing.theme import Theme

if TYPE_CHECKING:
    from springlab.model.measurement import PeakMeasurement, Peaks
    from springlab.model.oscillator import Oscillator
    from springlab.model.simulate import Solution

__all__ = ["MeasureTool", "SNAP_PIXELS", "readout_text"]

#: Farthest a click may be from a peak on screen [px at zoom 1] and still snap to it.
SNAP_PIXELS = 40.0
#: Room between the overlay widgets and the plot area's edges [px].
MARGIN = 6
#: Buttons wider than this share of the plot area go in a strip above it rather than over the curve.
COVER_SHARE = 0.4
#: ... unless the plot is less than this many strips tall: a short plot keeps its height for the curve.
TALL_STRIPS = 6
#: The split button's text, and the shorter one for a narrow plot.
SPLIT_TEXT = ("Transient + steady", "Split")
#: Opacity of the readout's background: the curve under it stays visible.
READOUT_ALPHA = 215


def readout_text(picked: Peaks, measurement: PeakMeasurement | None, *, driven: bool = False) -> str:
    """What the readout says about the ``picked`` peaks and what they measure, one figure per line.

    One figure a line, since the plot may be narrow. ``driven``: the motion
    is driven, so the decrement is how the peaks change, not the damping.
    """
    if len(picked) == 0:
        return "Click near a peak of x(t)"
    if measurement is None:
        return f"Peak at t = {float(picked.t[0]):.4g} s,\nx = {float(picked.x[0]):.4g} m\nClick another peak"
    lines = []
    if measurement.period is not None:
        lines.append(f"T = {measurement.period:.4g} s")
        lines.append(f"ω = {measurement.frequency:.4g} rad/s")
    if measurement.amplitude is not None:
        lines.append(f"X = {measurement.amplitude:.4g} m")
    if measurement.decrement is not None:
        lines.append(f"δ = {measurement.decrement:.4g}")
        lines.append(f"ζ = {measurement.damping_ratio:.4g}")
    if measurement.period is not None:
        lines.append(f"over {measurement.cycles} period{'s' if measurement.cycles != 1 else ''}")
    if measurement.decrement is not None and (driven or measurement.decrement < 0.0):
        lines.append("the peaks grow: ζ needs free motion" if measurement.decrement < 0.0
                     else "driven: ζ is the damping only\nonce the driving is off")
    if measurement.message:
        lines.append(measurement.message)
    return "\n".join(lines)


class MeasureTool(QObject):
    """Measure mode and the transient/steady split on one x(t) plot (a ``pg.PlotWidget``)."""

    def __init__(self, plot: pg.PlotWidget, main_curve: pg.GraphicsObject, theme: Theme) -> None:
        """``main_curve`` draws the x(t) measured: the legend names it beside the split."""
        super().__init__(plot)
        self.plot = plot
        self.main_curve = main_curve
        self.view = plot.getPlotItem().getViewBox()
        self.solution: Solution | None = None
        self.oscillator: Oscillator | None = None
        self.buttons_above = False  # the buttons in a strip above the plot area (a narrow plot)
        self._strip = 0  # that strip's height [px]
        self._peaks: Peaks | None = None  # every peak of the solution, found when first needed
        self.picked: list[int] = []  # indices into the peaks, in time order

        self.button = self._tool_button("Measure", "measure_toggle",
                                        "Measure mode: click peaks of x(t) to read the period, amplitude, "
                                        "logarithmic decrement δ and damping ratio ζ. Escape clears the marks.")
        self.button.toggled.connect(self._measure_toggled)
        self.split_button = self._tool_button(SPLIT_TEXT[0], "measure_split",
                                              "Draw the transient and the steady state of the linear motion "
                                              "(closed form) beside x(t)")
        self.split_button.toggled.connect(lambda _on: self._draw_split())
        self.readout = QLabel(plot)
        self.readout.setObjectName("measure_readout")
        self.readout.setVisible(False)
        self.readout.setAttribute(Qt.WidgetAttribute.WA_TransparentForMouseEvents)

        self.marks = Scatter(symbol="o", size=11)
        self.marks.setObjectName("measure_marks")
        self.marks.setZValue(30)
        self.marks.setVisible(False)
        plot.addItem(self.marks)
        self.transient = ScreenCurve(name="transient", increasing=True)
        self.steady = ScreenCurve(name="steady state", increasing=True)
        for curve in (self.transient, self.steady):
            curve.setZValue(5)
            curve.setVisible(False)
            plot.addItem(curve)
            curve.attach(self.view)
        self.legend = pg.LegendItem(offset=(MARGIN, -MARGIN))
        self.legend.setObjectName("measure_legend")
        self.legend.setParentItem(self.view)
        self.legend.anchor(itemPos=(0, 1), parentPos=(0, 1), offset=(MARGIN, -MARGIN))
        for curve, name in ((main_curve, "x(t)"), (self.transient, "transient"), (self.steady, "steady state")):
            self.legend.addItem(curve, name)
        self.legend.setVisible(False)
        plot.scene().sigMouseClicked.connect(self._clicked)
        self.view.sigResized.connect(self.place)
        self.set_theme(theme)
        self._update_split_button()

    def _tool_button(self, text: str, name: str, tip: str) -> QToolButton:
        button = QToolButton(self.plot)
        button.setText(text)
        button.setObjectName(name)
        button.setToolTip(tip)
        button.setCheckable(True)
        button.setAutoRaise(False)
        button.setFocusPolicy(Qt.FocusPolicy.TabFocus)
        return button

    # -- look -------------------------------------------------------------------
    def set_theme(self, theme: Theme) -> None:
        self.theme = theme
        self.marks.setPen(pg.mkPen(theme.foreground, width=2))
        self.marks.setBrush(pg.mkBrush(theme.banner))
        self.transient.setPen(pg.mkPen(theme.seed_colours[1], width=1.5, style=Qt.PenStyle.DashLine))
        self.steady.setPen(pg.mkPen(theme.seed_colours[0], width=1.5))
        background = QColor(theme.background)
        background.setAlpha(READOUT_ALPHA)
        rgba = f"rgba({background.red()}, {background.green()}, {background.blue()}, {background.alpha()})"
        ink = QColor(theme.foreground).name()
        self.readout.setStyleSheet(f"QLabel#measure_readout {{ background: {rgba}; color: {ink};"
                                   f" border: 1px solid {ink}; padding: 3px; }}")
        self.follow_font()
        self.legend.setLabelTextColor(theme.foreground)
        for _sample, label in self.legend.items:  # labels made before take the colour when set again
            label.setText(label.text, color=theme.foreground)
        self.legend.setBrush(pg.mkBrush(background))

    def follow_font(self) -> None:
        """The readout in the plot's font (a style sheet would otherwise give it the application's)."""
        self.readout.setFont(self.plot.font())
        self.place()

    def place(self, *_args) -> None:
        """The buttons in the plot area's top-right corner and the readout under them, inside the plot.

        Top right: where a decaying motion, the one whose decrement is read, has died down. In a
        narrow plot (the Resonance workspace's x(t) on a projector) the buttons would cover much of
        its top, where a growing motion peaks: there they go in a strip above the plot area instead.
        """
        buttons = [b for b in (self.button, self.split_button) if not b.isHidden()]
        self.split_button.setText(SPLIT_TEXT[0])
        for button in buttons:
            button.adjustSize()
        area = self._area()
        if self.split_button.width() > area.width() - 2 * MARGIN:
            self.split_button.setText(SPLIT_TEXT[1])
            self.split_button.adjustSize()
        row_width = sum(b.width() for b in buttons) + MARGIN * (len(buttons) + 1)
        strip = max((b.height() for b in buttons), default=0) + MARGIN
        # Judged on the plot's height with no strip, so placing the strip never changes the choice.
        tall = area.height() + self._strip >= TALL_STRIPS * strip
        above = bool(buttons) and tall and row_width > COVER_SHARE * area.width()
        if above and row_width > area.right() - MARGIN and self.split_button in buttons:
            self.split_button.setText(SPLIT_TEXT[1])  # the strip runs over the axis too, but no further
            self.split_button.adjustSize()
        strip = strip if above else 0
        if strip != self._strip:
            self._strip = strip
            layout = self.plot.getPlotItem().layout
            layout.setRowFixedHeight(0, strip)
            layout.activate()  # the view moves down now, so the buttons are placed against its new top
            area = self._area()
        self.buttons_above = above
        row = above or row_width <= area.width()
        right, top = area.right() - MARGIN, area.top() - strip + MARGIN // 2 if above else area.top() + MARGIN
        for button in buttons:  # side by side, or one under the other in a narrow plot
            button.move(right - button.width(), top)
            if row:
                right -= button.width() + MARGIN
            else:
                top += button.height() + MARGIN
        top = area.top() + MARGIN if above else top + (self.button.height() + MARGIN if row else 0)
        if not self.readout.isHidden():
            self.readout.setMaximumWidth(max(80, area.width() - 2 * MARGIN))
            self.readout.setWordWrap(True)
            self.readout.adjustSize()
            self.readout.move(max(area.left() + MARGIN, area.right() - MARGIN - self.readout.width()), top)

    def _area(self):
        """The plot area (the view box) in the plot widget's pixels."""
        return self.plot.mapFromScene(self.view.sceneBoundingRect()).boundingRect()

    # -- the solution ---------------------------------------------------------------
    def show_solution(self, solution: Solution, osc: Oscillator | None = None) -> None:
        """A new x(t) (of ``osc``, when given): the marks move to its peaks nearest in time, the split is redrawn."""
        old = self._picked_times()
        self.solution = solution
        self._peaks = None
        if self.active and old:
            found = self.all_peaks()
            self.picked = sorted({self._nearest_in_time(found, t) for t in old} - {None})
            self._show_marks()
        if osc is not None:
            self.oscillator = osc
            self._update_split_button()
        self._draw_split()

    def set_oscillator(self, osc: Oscillator | None) -> None:
        """The oscillator of the solution shown: the split needs it (and linear laws)."""
        self.oscillator = osc
        self._update_split_button()
        self._draw_split()

    def _update_split_button(self) -> None:
        osc = self.oscillator
        linear = splits(osc)  # undriven, all is transient
        if not linear and self.split_button.isChecked():
            self.split_button.setChecked(False)
        if self.split_button.isHidden() == linear:  # shown or hidden now: the buttons move
            self.split_button.setVisible(linear)
            self.place()

    def all_peaks(self) -> Peaks:
        """Every maximum of the shown x(t) (none without a solution), found once per solution."""
        if self._peaks is None:
            self._peaks = peaks_of(self.solution)
        return self._peaks

    # -- measuring -----------------------------------------------------------------
    @property
    def active(self) -> bool:
        return self.button.isChecked()

    def _measure_toggled(self, on: bool) -> None:
        self.clear()
        self.readout.setVisible(on)
        self._show_readout()

    def clear(self) -> None:
        """Forget the marked peaks."""
        self.picked = []
        self._show_marks()

    def key_pressed(self, key: int) -> bool:
        """Escape clears the marks in measure mode; True when the key was used."""
        if key == Qt.Key.Key_Escape and self.active and self.picked:
            self.clear()
            return True
        return False

    def _clicked(self, event) -> None:
        if not self.active or event.button() != Qt.MouseButton.LeftButton or event.double():
            return
        position = event.scenePos()
        if not self.view.sceneBoundingRect().contains(position):
            return
        event.accept()
        self.pick_at_scene(position)

    def pick_at_scene(self, position: QPointF) -> int | None:
        """Mark the peak nearest to ``position`` (scene coordinates) on screen, if one is near enough.

        A click on a marked peak unmarks it. Returns the peak's index, or None.
        """
        found = self.all_peaks()
        if not len(found):
            self._show_readout("x(t) has no peak to measure")
            return None
        point = self.view.mapSceneToView(position)
        width, height = self.view.viewPixelSize()  # data units per pixel
        distances = np.hypot((found.t - point.x()) / width, (found.x - point.y()) / height)
        nearest = int(np.argmin(distances))
        if distances[nearest] > SNAP_PIXELS:
            self._show_readout("No peak near the click: click closer to a maximum of x(t)")
            return None
        if nearest in self.picked:
            self.picked.remove(nearest)
        else:
            self.picked = sorted([*self.picked, nearest])
        self._show_marks()
        return nearest

    def measurement(self) -> PeakMeasurement | None:
        """Period, amplitude, δ and ζ from the first and last marked peaks (None with fewer than two)."""
        if len(self.picked) < 2:
            return None
        return measure_between(self.all_peaks(), self.picked[0], self.picked[-1])

    def _show_marks(self) -> None:
        found = self.all_peaks() if self.picked else None
        if found is None:
            self.marks.setData([], [])
        else:
            self.marks.setData(found.t[self.picked], found.x[self.picked])
        self.marks.setVisible(found is not None)  # even empty, a scatter item costs a paint each frame
        self._show_readout()

    def _show_readout(self, note: str = "") -> None:
        if not self.active:
            return
        found = self.all_peaks()
        picked = chosen(found, self.picked)
        driven = self.oscillator is not None and self.oscillator.is_driven
        self.readout.setText(readout_text(picked, self.measurement(), driven=driven) + (f"\n{note}" if note else ""))
        self.place()

    def _picked_times(self) -> list[float]:
        if not self.picked or self._peaks is None:
            return []
        return [float(self._peaks.t[i]) for i in self.picked]

    @staticmethod
    def _nearest_in_time(found: Peaks, t: float) -> int | None:
        if not len(found):
            return None
        nearest = int(np.argmin(np.abs(found.t - t)))
        spacing = float(np.median(np.diff(found.t))) if len(found) > 1 else math.inf
        return nearest if abs(float(found.t[nearest]) - t) <= 0.5 * spacing else None

    # -- transient and steady state -------------------------------------------------
    def split(self) -> tuple[np.ndarray, np.ndarray] | None:
        """(x_transient, x_steady) at the solution's times, or None where the split does not apply."""
        return split_of(self.oscillator, self.solution)

    def _draw_split(self) -> None:
        parts = self.split() if self.split_button.isChecked() else None
        for curve, values in zip((self.transient, self.steady), parts or (None, None), strict=True):
            curve.setVisible(values is not None)
            if values is not None:
                curve.set_samples(self.solution.t, values)
        self._sync_legend(parts is not None)

    def _sync_legend(self, shown: bool) -> None:
        """The legend of x(t), the transient and the steady state, on screen only while the split is drawn."""
        self.legend.setVisible(shown)

    def legend_labels(self) -> list[str]:
        """The names the legend on screen lists (none while it is hidden)."""
        return [label.text for _sample, label in self.legend.items] if self.legend.isVisible() else []
