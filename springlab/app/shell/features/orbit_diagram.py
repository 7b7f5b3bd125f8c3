"""Feature: the orbit (bifurcation) diagram dock (its panel is built when the dock is first shown)."""

from __future__ import annotations

from springlab.app.shell.declared import Panel


def _build(engine, theme, parent):
    from springlab.app.views.orbit_diagram_panel import OrbitDiagramPanel

    return OrbitDiagramPanel(engine, theme, parent)


PANELS = (Panel("orbit_diagram", "Orbit diagram", _build, "&Orbit diagram", "Ctrl+Shift+O",
                "Poincaré points against one parameter: period doubling and chaos; click to set the parameter"),)
