"""Feature: the spectrum and Lyapunov exponent dock (its panel is built when the dock is first shown).

The panel gets the window's run after every redraw, and draws it when on
screen: a tab behind another catches up when it comes to the front.
"""

from __future__ import annotations

from springlab.app.shell.side_dock import add_side_dock


def install(window) -> None:
    def build():
        from springlab.app.views.spectrum_panel import SpectrumPanel

        panel = SpectrumPanel(window.state, window.theme, window)
        window.redrawn.connect(lambda: panel.set_solution(window.solution))
        panel.set_solution(window.solution)
        window.spectrum_dock.visibilityChanged.connect(lambda shown: panel.refresh() if shown else None)
        return panel

    window.spectrum_dock = add_side_dock(
        window, build, title="Spectrum, λ", name="spectrum", action_text="&Spectrum and Lyapunov exponent",
        shortcut="Ctrl+Shift+F", tip="Frequencies in x(t) with ω and ω₀ marked; the Lyapunov exponent: chaos or not")
