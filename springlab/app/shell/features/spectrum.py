"""Feature: the spectrum and Lyapunov exponent dock (its panel is built when the dock is first shown).

The panel follows the engine's spectrum of the current run while on screen: a tab behind another lets
go of its spectrum and draws the current one when it comes to the front.
"""

from __future__ import annotations

from springlab.app.shell.declared import Panel


def _build(engine, theme, parent):
    from springlab.app.views.spectrum_panel import SpectrumPanel

    return SpectrumPanel(engine, theme, parent)


PANELS = (Panel("spectrum", "Spectrum, λ", _build, "&Spectrum and Lyapunov exponent", "Ctrl+Shift+F",
                "Frequencies in x(t) with ω and ω₀ marked; the Lyapunov exponent: chaos or not"),)
