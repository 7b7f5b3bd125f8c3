"""Feature: the spectrum and Lyapunov exponent dock (its panel is built when the dock is first shown).

The panel gets the run of every frame the window computes, and draws it when on
screen: a tab behind another lets go of its spectrum and draws the current one when it comes to the
front.
"""

from __future__ import annotations

from springlab.app.shell.declared import Panel


def _build(window):
    from springlab.app.views.spectrum_panel import SpectrumPanel

    panel = SpectrumPanel(window.state, window.theme, window)
    window.engine.ready.connect(lambda name, result: panel.set_solution(result.value.solution)
                                if name == "frame" else None)
    panel.set_solution(window.solution)
    window.docks["spectrum"].visibilityChanged.connect(lambda shown: panel.refresh() if shown else panel.release())
    return panel


PANELS = (Panel("spectrum", "Spectrum, λ", _build, "&Spectrum and Lyapunov exponent", "Ctrl+Shift+F",
                "Frequencies in x(t) with ω and ω₀ marked; the Lyapunov exponent: chaos or not"),)
