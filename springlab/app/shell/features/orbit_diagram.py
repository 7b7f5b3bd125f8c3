"""Feature: the orbit (bifurcation) diagram dock (its panel is built when the dock is first shown)."""

from __future__ import annotations

from springlab.app.shell.side_dock import add_side_dock


def install(window) -> None:
    def build():
        from springlab.app.views.orbit_diagram_panel import OrbitDiagramPanel

        return OrbitDiagramPanel(window.state, window.theme, window)

    window.orbit_diagram_dock = add_side_dock(
        window, build, title="Orbit diagram", name="orbit_diagram", action_text="&Orbit diagram",
        shortcut="Ctrl+Shift+O", tip="Poincaré points against one parameter: period doubling and chaos; "
                                     "click to set the parameter")
