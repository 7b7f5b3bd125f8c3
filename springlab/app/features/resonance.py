"""Feature: the resonance explorer dock (amplitude against ω)."""

from __future__ import annotations

from ..resonance_panel import ResonancePanel
from ..side_dock import add_side_dock


def install(window) -> None:
    window.resonance_panel = ResonancePanel(window.state, window.theme, window)
    window.resonance_dock = add_side_dock(
        window, window.resonance_panel, title="Resonance", name="resonance", action_text="&Resonance explorer",
        shortcut="Ctrl+Shift+R", tip="Amplitude against driving frequency; sweeps for nonlinear laws")
