"""Feature: the resonance explorer dock (amplitude against ω; its panel is built when the dock is first shown)."""

from __future__ import annotations

from ..side_dock import add_side_dock


def install(window) -> None:
    def build():
        from ..resonance_panel import ResonancePanel

        return ResonancePanel(window.state, window.theme, window)

    window.resonance_dock = add_side_dock(
        window, build, title="Resonance", name="resonance", action_text="&Resonance explorer",
        shortcut="Ctrl+Shift+R", tip="Amplitude against driving frequency; sweeps for nonlinear laws")
