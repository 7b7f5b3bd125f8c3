"""A live, large readout of what the parameters mean, above the plots.

The numbers come from the model (``Oscillator`` properties and
``steady_state_amplitude``); this widget only formats them.
"""

from __future__ import annotations

import dataclasses
import math

from PySide6.QtCore import QEvent, Qt
from PySide6.QtWidgets import QGridLayout, QLabel, QSizePolicy, QWidget

from springlab.model import Oscillator, find_equilibria, jacobian, steady_state_amplitude

__all__ = ["Readout", "describe", "is_at_resonance"]

#: ω within this fraction of the resonance frequency counts as "at resonance".
RESONANCE_BAND = 0.05
#: Damping ratio below which a resonance peak is sharp enough to call out.
LIGHT_DAMPING = 0.25


def _number(value: float | None, unit: str = "", digits: int = 3) -> str:
    if value is None:
        return "—"
    if math.isinf(value):
        return "∞"
    text = f"{value:.{digits}f}"
    return f"{text} {unit}".rstrip()


def is_at_resonance(osc: Oscillator) -> bool:
    """Driven near the resonance frequency with light damping."""
    zeta = osc.damping_ratio
    w_r = osc.resonance_frequency
    if not osc.is_driven or zeta is None or w_r is None or zeta >= LIGHT_DAMPING or w_r == 0:
        return False
    return abs(osc.omega - w_r) <= RESONANCE_BAND * w_r


def linearised(osc: Oscillator) -> tuple[Oscillator, float] | None:
    """The linear oscillator that matches ``osc`` near its equilibrium closest to x = 0.

    From the numerical Jacobian there: k_eff = −m·∂a/∂x, b_eff = −m·∂a/∂v.
    Returns it with the equilibrium's x, or ``None`` when there is none nearby.
    """
    osc = dataclasses.replace(osc, forcing="0")  # about the rest state of the free oscillator
    equilibria = find_equilibria(osc, (-10.0, 10.0), max_count=1)  # the one nearest x = 0
    if not equilibria:
        return None
    eq = equilibria[0]
    J = jacobian(osc, eq.x, 0.0)
    k_eff, b_eff = -osc.m * J[1, 0], -osc.m * J[1, 1]
    if not (math.isfinite(k_eff) and math.isfinite(b_eff)):
        return None
    return Oscillator(m=osc.m, k=float(k_eff), b=float(b_eff)), eq.x


def describe(osc: Oscillator) -> dict[str, str]:
    """The readout's entries as text, keyed by the objectName suffix of each label.

    For nonlinear laws ω₀, ζ, Q and ω_r are those of the linearisation at the
    equilibrium nearest 0 (the "note" entry says so), and the steady-state
    amplitude is left to the resonance panel's simulated sweeps.
    """
    note = ""
    amplitude = None
    driven = osc.is_driven
    constants = ", ".join(f"{name} = {value:.4g}" for name, value in osc.constants.items())
    if osc.has_default_laws:
        amplitude = steady_state_amplitude(osc) if osc.is_driven else None
    if not osc.is_linear:
        linear = linearised(osc)
        if linear is None:
            note = "nonlinear laws: no equilibrium near 0 to linearise at"
        else:
            osc, x_eq = linear
            note = f"nonlinear laws: linearised at x = {x_eq:.3g} m"
    if constants:
        note = f"{note} · {constants}" if note else constants
    zeta = osc.damping_ratio
    if amplitude is None:
        amplitude_text = "X(ω) = — (no driving)" if not driven else "X(ω): see Resonance"
    else:
        amplitude_text = f"X(ω) = {_number(amplitude, 'm')}"
    return {
        "omega0": f"ω₀ = {_number(osc.natural_frequency, 'rad/s')}",
        "period": f"T₀ = {_number(osc.period, 's', 2)}",
        "zeta": f"ζ = {_number(zeta)}  ({osc.regime})",
        "quality": f"Q = {_number(osc.quality_factor, digits=2)}",
        "amplitude": amplitude_text,
        "resonance": f"ω_r = {_number(osc.resonance_frequency, 'rad/s')}",
        "note": note,
    }


class Readout(QWidget):
    """A row of labels: ω₀, T₀, ζ and regime, Q, steady-state amplitude, ω_r, and a resonance badge."""

    def __init__(self, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.setObjectName("readout")
        grid = QGridLayout(self)
        grid.setContentsMargins(8, 4, 8, 4)
        grid.setHorizontalSpacing(18)
        grid.setVerticalSpacing(2)
        tips = {
            "omega0": "Natural frequency ω₀ = √(k/m) of the undamped spring.",
            "period": "Natural period T₀ = 2π/ω₀.",
            "zeta": "Damping ratio ζ = b / (2√(k·m)): below 1 it oscillates, above 1 it creeps back.",
            "quality": "Quality factor Q = 1/(2ζ): how sharp the resonance is.",
            "amplitude": "Steady-state amplitude X = A / √((k − mω²)² + (bω)²) at the current ω.",
            "resonance": "Resonance frequency ω_r = ω₀√(1 − 2ζ²), where X is largest.",
            "note": "These readouts use the linear theory; for nonlinear laws, its linearisation.",
        }
        self.labels: dict[str, QLabel] = {}
        self._pads: dict[str, int] = {}  # per label: its size hint's width beyond the text's advance
        places = {"omega0": (0, 0), "period": (0, 1), "zeta": (0, 2), "quality": (0, 3),
                  "amplitude": (1, 0), "resonance": (1, 1), "note": (1, 2)}
        for key, tip in tips.items():
            label = QLabel(self)
            label.setObjectName(f"readout_{key}")
            label.setToolTip(tip)
            label.setTextInteractionFlags(Qt.TextInteractionFlag.TextSelectableByMouse)
            grid.addWidget(label, *places[key])
            self.labels[key] = label
        self.badge = QLabel("RESONANCE", self)
        self.badge.setObjectName("readout_badge")
        self.badge.setToolTip("ω is within 5 % of the resonance frequency and damping is light.")
        self.badge.setStyleSheet(
            "QLabel { background: #D55E00; color: white; font-weight: bold; padding: 2px 10px; border-radius: 4px; }"
        )
        self.badge.setVisible(False)
        grid.addWidget(self.badge, 1, 3)
        grid.setColumnStretch(4, 1)
        self.setSizePolicy(QSizePolicy.Policy.Preferred, QSizePolicy.Policy.Fixed)

    def show_oscillator(self, osc: Oscillator) -> None:
        for key, text in describe(osc).items():
            label = self.labels[key]
            if label.text() != text:
                label.setText(text)
                self._hold_size(label)
        self.labels["note"].setVisible(bool(self.labels["note"].text()))
        self.badge.setVisible(osc.has_default_laws and is_at_resonance(osc))

    def _hold_size(self, label: QLabel, shrink: bool = False) -> None:
        """Fix ``label``'s size, growing it (never shrinking, unless asked) to fit its text.

        A label of fixed size that gets a new text only repaints itself; one that may
        resize makes the window lay out again and paint a second time. The numbers
        change on every parameter edit, so the readout neither jitters nor costs that
        second paint. Whether a text fits is judged from its advance plus the padding
        the label's size hint added last time (the hint itself lays the text out: slow).
        """
        advance = label.fontMetrics().horizontalAdvance(label.text())
        pad = self._pads.get(label.objectName())
        if not shrink and pad is not None and advance + pad <= label.maximumWidth():
            return
        hint = label.sizeHint()
        self._pads[label.objectName()] = hint.width() - advance
        width = hint.width() if shrink else max(hint.width(), label.minimumWidth())
        label.setFixedSize(width, hint.height())

    def changeEvent(self, event) -> None:
        super().changeEvent(event)
        if event.type() == QEvent.Type.FontChange:  # the presentation zoom: sizes start again from the text
            for label in self.labels.values():
                self._hold_size(label, shrink=True)
