"""Feature: the resonance explorer dock (amplitude against ω; its panel is built when the dock is first shown)."""

from __future__ import annotations

from springlab.app.shell.declared import Panel


def _legend_top_left(panel) -> None:
    """The legend in the top-left corner: the jump of a hardening spring, past the peak on the right, stays clear.

    Left of resonance the amplitude stays near its static value A/k, far below the peak.
    """
    legend = panel.plot.getPlotItem().legend
    if legend is not None:
        legend.anchor(itemPos=(0, 0), parentPos=(0, 0), offset=(10, 10))


def _build(engine, theme, parent):
    from springlab.app.views.resonance_panel import ResonancePanel

    panel = ResonancePanel(engine, theme, parent)
    _legend_top_left(panel)
    return panel


PANELS = (Panel("resonance", "Resonance", _build, "&Resonance explorer", "Ctrl+Shift+R",
                "Amplitude against driving frequency; sweeps for nonlinear laws"),)
