"""The spectrum of the current run's x(t) and, on request, its largest Lyapunov exponent.

The spectrum is the engine's ``spectrum`` product, followed while the panel
is on screen (it reads the run the main plots draw): the amplitude of each
frequency in x(t) after the transient, with the driving
frequency ω and the natural frequency ω₀ = √(k/m) marked, and the highest
peak read out. The Lyapunov exponent takes seconds, so it is computed when
asked, in the background with progress and Cancel, and told in words:
λ > 0 chaos, λ ≈ 0 periodic or quasi-periodic without decay, λ < 0 the
motion settles. A result for parameters that changed since is marked so.
The skipped share and λ's periods are ``panels.spectrum`` in the state.
"""

from __future__ import annotations

import math

import pyqtgraph as pg
from PySide6.QtCore import Qt
from PySide6.QtWidgets import QGridLayout, QLabel, QSpinBox, QWidget

from springlab.app.compute.engine import Engine
from springlab.app.compute.products import Result
from springlab.app.drawing.marked_curve import MarkedCurve
from springlab.app.drawing.scatter import Scatter
from springlab.app.drawing.theme import Theme
from springlab.app.views.binding import autoconnect
from springlab.app.views.compute_row import error_text
from springlab.app.views.side_panel import SidePanel

__all__ = ["SpectrumPanel", "verdict", "frequency_window"]

#: The panel's controls and the state fields they edit.
BINDINGS = {"spectrum_skip": "panels.spectrum.skip_percent",
            "spectrum_lyapunov_periods": "panels.spectrum.lyapunov_periods"}


def frequency_window(marks: list[float], peak: float | None, nyquist: float) -> float:
    """The highest ω shown: 2.5 times the largest marked or peak frequency (at least 2 rad/s), below Nyquist."""
    top = max([2.0 / 2.5, *(m for m in marks if m > 0), *((peak,) if peak else ())]) * 2.5
    return min(top, nyquist)


def verdict(exponent: float, error: float, averaged: float) -> str:
    """What λ means for the motion, in plain words; ``averaged`` is the averaging time [s]."""
    if not math.isfinite(exponent):
        return "The motion ran away (diverged): there is no exponent to give."
    tolerance = max(3.0 * (error if math.isfinite(error) else 0.0), 2.0 / averaged, 1e-3)
    if exponent > tolerance:
        return (f"chaotic: two nearby starts separate by a factor e every {1 / exponent:.3g} s, so the motion "
                "cannot be predicted far ahead.")
    if exponent < -tolerance:
        return (f"the motion settles: nearby starts come together by a factor e every {1 / -exponent:.3g} s "
                "(a stable periodic orbit or rest).")
    return "λ ≈ 0: periodic or quasi-periodic, without decay; nearby starts neither separate nor converge."


class SpectrumPanel(SidePanel):
    """Amplitude spectrum of x(t) with ω and ω₀ marked; the Lyapunov exponent on request."""

    def __init__(self, engine: Engine, theme: Theme, parent: QWidget | None = None) -> None:
        super().__init__(engine, theme, "spectrum", ("Angular frequency ω [rad/s]", "Amplitude [m]"),
                         "Amplitude spectrum of x(t) after the skipped transient: a sinusoid of amplitude X "
                         "shows a peak of height X at its frequency.", parent)
        self.result = None  # the Spectrum on screen
        self.lyapunov = None  # the LyapunovExponent shown
        self.curve = MarkedCurve()
        self.plot.addItem(self.curve)
        self.curve.setObjectName("spectrum_curve")
        self.peak_dot = Scatter(size=9, symbol="o")
        self.peak_dot.setObjectName("spectrum_peak")
        self.peak_dot.setZValue(15)
        self.plot.addItem(self.peak_dot)
        self.omega_line = pg.InfiniteLine(angle=90, movable=False, label="ω (driving)",
                                          labelOpts={"position": 0.9, "anchors": [(0, 0), (0, 0)]})
        self.omega_line.setObjectName("spectrum_omega_line")
        self.natural_line = pg.InfiniteLine(angle=90, movable=False, label="ω₀ = √(k/m)",
                                            labelOpts={"position": 0.75, "anchors": [(0, 0), (0, 0)]})
        self.natural_line.setObjectName("spectrum_natural_line")
        for line in (self.omega_line, self.natural_line):
            line.setZValue(10)
            line.setVisible(False)
            self.plot.addItem(line)

        self.skip = QSpinBox(self)
        self.skip.setObjectName("spectrum_skip")
        self.skip.setRange(0, 90)
        self.skip.setSuffix(" % of the run")
        self.skip.setToolTip("The first part of the run left out (the transient), so the spectrum shows the "
                             "motion that lasts")

        self.periods = QSpinBox(self)
        self.periods.setObjectName("spectrum_lyapunov_periods")
        self.periods.setRange(100, 100_000)
        self.periods.setSingleStep(500)
        self.periods.setSuffix(" T")
        self.periods.setToolTip("Driving periods T = 2π/ω averaged over (after 100 periods of transient): "
                                "longer is more accurate")
        self.subscribe("spectrum", self._draw, self._no_spectrum, follow=True)
        self.lyapunov_product = self.subscribe("lyapunov", self._done, self._failed)
        self.compute_row(self.lyapunov_product, "Compute λ",
                         "Compute the largest Lyapunov exponent of this motion (in the background)",
                         self.compute_lyapunov, self._cancelled)
        self.lyapunov_label = QLabel("Lyapunov exponent λ: press Compute λ.", self)
        self.lyapunov_label.setObjectName("spectrum_lyapunov")
        self.lyapunov_label.setWordWrap(True)
        self.lyapunov_label.setTextInteractionFlags(Qt.TextInteractionFlag.TextSelectableByMouse)

        grid = QGridLayout()
        grid.addWidget(QLabel("Skip", self), 0, 0)
        grid.addWidget(self.skip, 0, 1)
        grid.addWidget(QLabel("λ over", self), 1, 0)
        grid.addWidget(self.periods, 1, 1)
        grid.setColumnStretch(1, 1)
        self.body.addWidget(self.status)
        self.body.addLayout(grid)
        self.body.addWidget(self.row)
        self.body.addWidget(self.lyapunov_label)

        self.bindings = autoconnect(self, self._state, BINDINGS)
        self._state.edited.connect(self._edited)
        self.status.setText("No run yet.")
        self.set_theme(theme)

    # -- look ---------------------------------------------------------------
    def restyle(self) -> None:
        theme = self.theme
        self.curve.setPen(pg.mkPen(theme.main_curve, width=2))
        self.peak_dot.setBrush(pg.mkBrush(theme.seed_colours[0]))
        self.peak_dot.setPen(pg.mkPen(theme.foreground))
        self.omega_line.setPen(pg.mkPen(theme.seed_colours[0], width=2, style=Qt.PenStyle.DashLine))
        self.natural_line.setPen(pg.mkPen(theme.seed_colours[1], width=2, style=Qt.PenStyle.DotLine))
        self.omega_line.label.setColor(theme.seed_colours[0])
        self.natural_line.label.setColor(theme.seed_colours[1])

    # -- the spectrum -------------------------------------------------------------
    def release(self) -> None:
        """Drop the drawn spectrum (hidden, or a tab behind another); the current run's is drawn when shown."""
        self.result = None
        self.curve.setData([], [])
        self.peak_dot.setData([], [])

    def _no_spectrum(self, message: str) -> None:
        self.release()
        self.status.setText(f"No spectrum for this run: {error_text(message)}.")

    def _draw(self, computed: Result) -> None:
        if isinstance(computed.value, str):
            self._no_spectrum(computed.value)
            return
        self.result = computed.value
        osc = self._state.oscillator
        omega = osc.omega if osc.is_driven and osc.omega > 0 else None
        natural = osc.natural_frequency
        self.omega_line.setVisible(omega is not None)
        if omega is not None:
            self.omega_line.setValue(omega)
            self.omega_line.label.setFormat(f"ω = {omega:.3g} (driving)")
        self.natural_line.setVisible(bool(natural))
        if natural:
            self.natural_line.setValue(natural)
            self.natural_line.label.setFormat(f"ω₀ = {natural:.3g} (natural)")
        found = self.result.peak()
        nyquist = float(self.result.omega[-1])
        top = frequency_window([omega or 0.0, natural or 0.0], found[0] if found else None, nyquist)
        shown = self.result.omega <= top
        amplitude = self.result.amplitude[shown]
        self.curve.setData(self.result.omega[shown], amplitude)
        height = float(amplitude.max(initial=0.0))
        self.plot.setRange(xRange=(0.0, top), yRange=(0.0, 1.12 * max(height, 1e-12)), padding=0)
        if found is None:
            self.peak_dot.setData([], [])
            self.status.setText("x(t) is constant after the skipped part: no peak.")
            return
        peak_omega, peak_height = found
        self.peak_dot.setData([peak_omega], [peak_height])
        self.status.setText(self._peak_text(peak_omega, peak_height, omega, natural))

    def _peak_text(self, peak: float, height: float, omega: float | None, natural: float | None) -> str:
        near = 3 * self.result.resolution
        where = ""
        if omega is not None and abs(peak - omega) <= near:
            where = ": the driving frequency"
        elif omega is not None and abs(peak - omega / 2) <= near:
            where = ": half the driving frequency (period 2)"
        elif natural and abs(peak - natural) <= near:
            where = ": near the natural frequency ω₀"
        return (f"Highest peak: ω = {peak:.4g} rad/s{where} (period {2 * math.pi / peak:.4g} s), amplitude "
                f"{height:.4g} m. Frequencies closer than {10 * self.result.resolution:.2g} rad/s merge.")

    # -- the Lyapunov exponent --------------------------------------------------------
    def compute_lyapunov(self) -> bool:
        """Start λ for the current oscillator and start; False (with the reason shown) if it cannot be."""
        osc = self._state.oscillator
        if osc.is_driven and not osc.omega > 0:
            self.lyapunov_label.setText("λ samples once per driving period 2π/ω: set ω > 0 first.")
            return False
        periods = self._state.session.panels.spectrum.lyapunov_periods
        self.engine.compute_once("lyapunov")
        self.lyapunov_label.setText(f"Computing λ over {periods} periods…")
        return True

    def _cancelled(self) -> None:
        self.lyapunov_label.setText("λ cancelled: press Compute λ to start again.")

    def _done(self, result: Result) -> None:
        self.lyapunov = result.value
        self._show_lyapunov()

    def _show_lyapunov(self) -> None:
        result = self.lyapunov
        averaged = float(result.times[-1]) if len(result.times) else 1.0
        words = verdict(result.exponent, result.error, averaged)
        if math.isfinite(result.exponent):
            text = f"Lyapunov exponent λ = {result.exponent:.3g} ± {result.error:.1g} 1/s: {words}"
        else:
            text = f"Lyapunov exponent: {words}"
        if not self.engine.is_current("lyapunov"):
            text = f"For the previous parameters: {text} Press Compute λ for the current ones."
        self.lyapunov_label.setText(text)

    def close_down(self) -> None:
        """Closed: λ and its running estimate go."""
        self.engine.drop("lyapunov", forget=True)
        self.lyapunov = None
        self.lyapunov_label.setText("Lyapunov exponent λ: press Compute λ.")

    def _failed(self, message: str) -> None:
        self.lyapunov_label.setText(f"Could not compute λ: {error_text(message)}")

    def _edited(self, fields: frozenset[str]) -> None:
        if self.lyapunov is not None and not self.row.busy and fields & {"oscillator", "run", "panels"}:
            self._show_lyapunov()
