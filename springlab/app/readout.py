"""A live, large readout of what the parameters mean, above the plots.

The numbers come from the model (``Oscillator`` properties and
``steady_state_amplitude``); this widget only formats them.
"""

from __future__ import annotations

import math

from PySide6.QtCore import Qt
from PySide6.QtWidgets import QHBoxLayout, QLabel, QSizePolicy, QWidget

from springlab.model import Oscillator, steady_state_amplitude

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


def describe(osc: Oscillator) -> dict[str, str]:
    """The readout's entries as text, keyed by the objectName suffix of each label."""
    zeta = osc.damping_ratio
    amplitude = steady_state_amplitude(osc) if osc.is_driven else None
    return {
        "omega0": f"ω₀ = {_number(osc.natural_frequency, 'rad/s')}",
        "period": f"T₀ = {_number(osc.period, 's', 2)}",
        "zeta": f"ζ = {_number(zeta)}  ({osc.regime})",
        "quality": f"Q = {_number(osc.quality_factor, digits=2)}",
        "amplitude": f"X(ω) = {_number(amplitude, 'm')}" if amplitude is not None else "X(ω) = — (no driving)",
        "resonance": f"ω_r = {_number(osc.resonance_frequency, 'rad/s')}",
    }


class Readout(QWidget):
    """A row of labels: ω₀, T₀, ζ and regime, Q, steady-state amplitude, ω_r, and a resonance badge."""

    def __init__(self, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.setObjectName("readout")
        layout = QHBoxLayout(self)
        layout.setContentsMargins(8, 4, 8, 4)
        layout.setSpacing(18)
        tips = {
            "omega0": "Natural frequency ω₀ = √(k/m) of the undamped spring.",
            "period": "Natural period T₀ = 2π/ω₀.",
            "zeta": "Damping ratio ζ = b / (2√(k·m)): below 1 it oscillates, above 1 it creeps back.",
            "quality": "Quality factor Q = 1/(2ζ): how sharp the resonance is.",
            "amplitude": "Steady-state amplitude X = A / √((k − mω²)² + (bω)²) at the current ω.",
            "resonance": "Resonance frequency ω_r = ω₀√(1 − 2ζ²), where X is largest.",
        }
        self.labels: dict[str, QLabel] = {}
        for key, tip in tips.items():
            label = QLabel(self)
            label.setObjectName(f"readout_{key}")
            label.setToolTip(tip)
            label.setTextInteractionFlags(Qt.TextInteractionFlag.TextSelectableByMouse)
            layout.addWidget(label)
            self.labels[key] = label
        self.badge = QLabel("RESONANCE", self)
        self.badge.setObjectName("readout_badge")
        self.badge.setToolTip("ω is within 5 % of the resonance frequency and damping is light.")
        self.badge.setStyleSheet(
            "QLabel { background: #D55E00; color: white; font-weight: bold; padding: 2px 10px; border-radius: 4px; }"
        )
        self.badge.setVisible(False)
        layout.addWidget(self.badge)
        layout.addStretch(1)
        self.setSizePolicy(QSizePolicy.Policy.Preferred, QSizePolicy.Policy.Fixed)

    def show_oscillator(self, osc: Oscillator) -> None:
        for key, text in describe(osc).items():
            self.labels[key].setText(text)
        self.badge.setVisible(is_at_resonance(osc))
