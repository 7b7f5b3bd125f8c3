"""The same case with several schemes, over each other and over the exact solution.

The panel runs the current oscillator from the current (x0, v0) over the
current duration T with each chosen scheme at its own time step dt, and
draws x(t) of each beside its error |x − x_exact| on a log scale, so
students see Euler's amplitude (its energy) grow where Euler-Cromer's stays
bounded, and how each error shrinks with dt. The schemes and dt are
``panels.comparison`` in the state; the numbers are the engine's
``comparison`` product, followed while the panel is active. A long
comparison (up to four schemes and the exact solution at 200,000 steps)
runs in the pool, with the previous curves faded under a "computing…" note
until the result for the current case arrives.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np
import pyqtgraph as pg
from PySide6.QtCore import Qt
from PySide6.QtWidgets import QCheckBox, QDoubleSpinBox, QHBoxLayout, QLabel, QSlider, QVBoxLayout, QWidget

from springlab.app.compute.comparison_runs import ERROR_FLOOR, Case, Comparison, case_of
from springlab.app.compute.engine import Engine
from springlab.app.compute.products import Result
from springlab.app.drawing.marked_curve import MarkedCurve
from springlab.app.drawing.overlay_note import OverlayNote
from springlab.app.drawing.plot_style import RangeKeeper, apply_font_size, apply_theme, configure_plot
from springlab.app.drawing.screen_curve import ScreenCurve
from springlab.app.drawing.theme import Theme
from springlab.app.views.binding import autoconnect
from springlab.app.views.energy_panel import style_legend
from springlab.app.views.side_panel import PENDING_OPACITY, SidePanel
from springlab.document import COMPARISON_DT_RANGE, ComparisonSettings
from springlab.model.schemes import SCHEMES

if TYPE_CHECKING:
    from springlab.model.oscillator import Oscillator
    from springlab.model.simulate import Solution

__all__ = ["ComparisonPanel", "DT_RANGE", "ERROR_FLOOR", "DEFAULT_DT", "DEFAULT_SCHEMES"]

#: How far the error plot's time axis may be panned or zoomed out, either way [s] (runs last at most 10,000 s).
ERROR_PLOT_SPAN_S = 1e6

#: Time steps the panel offers [s].
DT_RANGE = COMPARISON_DT_RANGE
#: The panel's own starting time step [s]: big enough for the schemes to differ visibly.
DEFAULT_DT = ComparisonSettings().dt
DEFAULT_SCHEMES = ComparisonSettings().schemes
SLIDER_STEPS = 400


def _dt_from_slider(position: int) -> float:
    low, high = DT_RANGE
    return low * (high / low) ** (position / SLIDER_STEPS)


def _slider_from_dt(dt: float) -> int:
    low, high = DT_RANGE
    return round(SLIDER_STEPS * math.log(dt / low) / math.log(high / low))


def _colours(theme: Theme) -> dict[str, str]:
    palette = theme.seed_colours
    return {"euler": palette[0], "euler-cromer": palette[1], "rk2": palette[2], "rk4": theme.main_curve}


class ComparisonPanel(SidePanel):
    """Checkboxes for the schemes, a dt control, x(t) of each over the exact one, and the errors."""

    def __init__(self, engine: Engine, theme: Theme, parent: QWidget | None = None) -> None:
        super().__init__(engine, theme, "comparison", ("Time t [s]", "Position x [m]"),
                         "x(t) of each chosen scheme over the exact solution (dashed)", parent, status=False,
                         by_visibility=False)
        self.oscillator: Oscillator | None = None  # of the case shown
        self.solutions: dict[str, Solution] = {}
        self.errors: dict[str, np.ndarray] = {}
        self.exact: tuple[np.ndarray, np.ndarray] | None = None
        self.reference_kind = "exact"
        self.shown: Case | None = None  # what it shows

        self.checks: dict[str, QCheckBox] = {}
        # A narrow column beside the plots: the bottom dock is short and must not widen the window.
        controls = QVBoxLayout()
        controls.setContentsMargins(4, 2, 4, 2)
        controls.setSpacing(2)
        controls.addWidget(QLabel("Compare", self))
        for name, scheme in SCHEMES.items():
            box = QCheckBox(scheme.label, self)
            box.setObjectName(f"compare_{name}")
            box.setToolTip(scheme.description)
            box.toggled.connect(self._schemes_chosen)
            controls.addWidget(box)
            self.checks[name] = box
        dt_label = QLabel("Time step dt", self)
        controls.addWidget(dt_label)
        self.dt_slider = QSlider(Qt.Orientation.Horizontal, self)
        self.dt_slider.setObjectName("compare_dt_slider")
        self.dt_slider.setRange(0, SLIDER_STEPS)
        self.dt_slider.setMinimumWidth(120)
        self.dt_slider.setToolTip("Time step of the compared runs (log scale, 0.001 s to 0.5 s)")
        self.dt_spin = QDoubleSpinBox(self)
        self.dt_spin.setObjectName("compare_dt")
        self.dt_spin.setRange(*DT_RANGE)
        self.dt_spin.setDecimals(4)
        self.dt_spin.setStepType(QDoubleSpinBox.StepType.AdaptiveDecimalStepType)
        self.dt_spin.setSuffix(" s")
        self.dt_spin.setToolTip("Time step of the compared runs [s]; the main window's dt is not changed")
        dt_label.setBuddy(self.dt_spin)
        controls.addWidget(self.dt_slider)
        controls.addWidget(self.dt_spin)
        controls.addStretch(1)
        self.dt_slider.valueChanged.connect(self._slider_moved)
        self.dt_spin.valueChanged.connect(self._spin_changed)

        self.note = QLabel(self)
        self.note.setObjectName("compare_note")
        self.note.setWordWrap(True)

        self.legend = self.plot.getPlotItem().addLegend(offset=(60, 4), labelTextSize="9pt", colCount=5)
        self.error_plot = pg.PlotWidget(self)
        configure_plot(self.error_plot, "comparison_error", "Time t [s]", "Error |Δx| [m]")
        self.error_plot.setToolTip("The error |Δx| = |x − x_exact| of each scheme against time, on a log scale")
        self.error_plot.setLogMode(x=False, y=True)
        self.error_plot.getPlotItem().setDownsampling(auto=True, mode="peak")
        self.error_plot.getPlotItem().setClipToView(True)
        # pyqtgraph's automatic downsampling fails ("Maximum allowed dimension exceeded") for a view so wide
        # that its factor outgrows an array dimension: the time axis stays within what a run can span.
        self.error_plot.getPlotItem().getViewBox().setLimits(xMin=-ERROR_PLOT_SPAN_S, xMax=ERROR_PLOT_SPAN_S)
        self.pending_note = OverlayNote(self.plot, "compare_pending")
        self.ranges = RangeKeeper(self.plot)
        view = self.plot.getPlotItem().getViewBox()
        # One-pixel pens throughout (the exact curve made bold by ScreenCurve's passes): a wider or dashed
        # wide pen goes through Qt's path stroker, 50-70 ms per curve for a dense 200,000-step run.
        self.exact_curve = ScreenCurve(name="exact", bold=True, increasing=True)
        self.exact_curve.attach(view)
        self.exact_curve.setZValue(20)
        self.plot.addItem(self.exact_curve)
        self.curves: dict[str, ScreenCurve] = {}
        self.error_curves: dict[str, pg.PlotDataItem] = {}
        for name, scheme in SCHEMES.items():
            curve = ScreenCurve(name=scheme.label, bold=True, increasing=True)
            curve.attach(view)
            self.plot.addItem(curve)
            self.curves[name] = curve
            error = MarkedCurve(name=scheme.label)
            self.error_plot.addItem(error)
            self.error_curves[name] = error

        plots = QHBoxLayout()
        plots.setContentsMargins(0, 0, 0, 0)
        plots.addWidget(self.plot, 1)
        plots.addWidget(self.error_plot, 1)
        right = QVBoxLayout()
        right.setContentsMargins(0, 0, 0, 0)
        right.setSpacing(2)
        right.addWidget(self.note)
        right.addLayout(plots, 1)
        self.body.removeWidget(self.plot)
        columns = QHBoxLayout()
        columns.setSpacing(2)
        columns.addLayout(controls)
        columns.addLayout(right, 1)
        self.body.addLayout(columns, 1)
        self.bindings = autoconnect(self, self._state, {"compare_dt": "panels.comparison.dt"})
        self._state.edited.connect(self._edited)
        self._show_settings()
        self.product = self.subscribe("comparison", self._show, self._failed, follow=True)
        self.product.pending_changed.connect(self._pending)
        self.set_theme(theme)

    # -- options ------------------------------------------------------------
    @property
    def dt(self) -> float:
        return float(self.dt_spin.value())

    @property
    def chosen(self) -> list[str]:
        return [name for name, box in self.checks.items() if box.isChecked()]

    def set_dt(self, dt: float) -> None:
        self.dt_spin.setValue(dt)

    def _slider_moved(self, position: int) -> None:
        self.dt_spin.setValue(_dt_from_slider(position))  # the spin box is bound: it writes the state

    def _spin_changed(self, value: float) -> None:
        self.dt_slider.blockSignals(True)
        self.dt_slider.setValue(_slider_from_dt(value))
        self.dt_slider.blockSignals(False)

    def _schemes_chosen(self, *_args) -> None:
        self._state.set_panel("comparison", schemes=tuple(self.chosen))

    def _edited(self, fields: frozenset[str]) -> None:
        if "panels" in fields:
            self._show_settings()

    def _show_settings(self) -> None:
        """The state's schemes ticked and its dt on the slider (the spin box shows it through its binding)."""
        settings = self._state.session.panels.comparison
        for name, box in self.checks.items():
            if box.isChecked() != (name in settings.schemes):
                box.blockSignals(True)
                box.setChecked(name in settings.schemes)
                box.blockSignals(False)
        self._spin_changed(settings.dt)

    def restyle(self) -> None:
        theme = self.theme
        apply_theme(self.error_plot, theme)
        colours = _colours(theme)
        for name, curve in self.curves.items():
            curve.setPen(pg.mkPen(colours[name], width=1))
            self.error_curves[name].setPen(pg.mkPen(colours[name], width=1))
        self.exact_curve.setPen(pg.mkPen(theme.foreground, width=1, style=Qt.PenStyle.DashLine))
        style_legend(self.legend, theme)
        self.note.setStyleSheet(f"QLabel {{ color: {theme.banner}; }}")
        self.pending_note.set_theme(theme)

    def set_font_size(self, point_size: float) -> None:
        for plot in (self.plot, self.error_plot):
            apply_font_size(plot, point_size)

    # -- computing ------------------------------------------------------------
    def release(self) -> None:
        """Let go of the runs drawn: four runs and their errors for a long case are megabytes, which a tab
        behind another would keep for the rest of the lesson; the case recomputes when the tab comes back."""
        self.pending_note.show_text("")
        self.solutions, self.errors, self.exact = {}, {}, None
        self.shown = self.oscillator = None
        empty = np.empty(0)
        for curve in (self.exact_curve, *self.curves.values()):
            curve.set_samples(empty, empty)
        for curve in self.error_curves.values():
            curve.setData(empty, empty)

    def _pending(self, waiting: bool) -> None:
        if not waiting:
            return
        case = case_of(self._state.session)
        for item in (self.exact_curve, *self.curves.values(), *self.error_curves.values()):
            item.setOpacity(PENDING_OPACITY)
        faded = " (faded: the previous case)" if self.shown is not None else ""
        self.pending_note.show_text(f"Computing {len(case.schemes)} scheme(s) and the reference over "
                                    f"{case.steps:,.0f} steps…{faded}")

    def _failed(self, message: str) -> None:
        self.pending_note.show_text(f"Comparison failed: {message}")

    def _set_note(self, text: str) -> None:
        self.note.setText(text)
        self.note.setVisible(bool(text))

    def _show(self, computed: Result) -> None:
        result: Comparison = computed.value
        self.shown, self.oscillator = result.case, result.case.oscillator
        self.solutions, self.errors = result.solutions, result.errors
        self.exact, self.reference_kind = result.reference, result.reference_kind
        self._set_note(" ".join(result.notes))
        self.pending_note.show_text("")
        for item in (self.exact_curve, *self.curves.values(), *self.error_curves.values()):
            item.setOpacity(1.0)
        self._draw()
        self._fit(result)

    def _draw(self) -> None:
        reference = self.exact
        label = "exact" if self.reference_kind == "exact" else f"reference ({self.reference_kind})"
        if reference is not None:
            self.exact_curve.set_samples(*reference)
        else:
            self.exact_curve.set_samples(np.empty(0), np.empty(0))
        self._rename(self.exact_curve, label)
        for name, curve in self.curves.items():
            solution = self.solutions.get(name)
            shown = solution is not None
            curve.setVisible(shown)
            self.error_curves[name].setVisible(shown and name in self.errors)
            if shown:
                curve.set_samples(solution.t, solution.x)
                if name in self.errors:
                    self.error_curves[name].setData(solution.t[: len(self.errors[name])], self.errors[name])
            self._legend_entry(curve, shown)

    def _rename(self, curve, label: str) -> None:
        if curve.opts.get("name") != label:
            curve.opts["name"] = label
            self.legend.removeItem(curve)
            self.legend.addItem(curve, label)
            style_legend(self.legend, self.theme)

    def _legend_entry(self, curve, shown: bool) -> None:
        present = any(sample.item is curve for sample, _ in self.legend.items)
        if shown and not present:
            self.legend.addItem(curve, curve.name())
            style_legend(self.legend, self.theme)
        elif present and not shown:
            self.legend.removeItem(curve)

    def _fit(self, result: Comparison) -> None:
        t_end = result.case.t_end
        if result.x_range is not None:
            low, high = result.x_range
            cap = 3.0 * max(abs(low), abs(high), 1e-12)
            high += 0.3 * (high - low)  # room for the legend
        else:
            low, high, cap = -1.0, 1.0, None
        self.ranges.fit((0.0, t_end), (low, high), exact_x=True, cap=cap)
        self.error_plot.setXRange(0.0, t_end, padding=0)
        if result.error_range is not None:
            bottom, top = result.error_range
            self.error_plot.setYRange(bottom, top + 0.3, padding=0)
