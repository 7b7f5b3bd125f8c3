"""Feature: the basins-of-attraction dock (its panel is built when the dock is first shown).

The panel takes its default region from the phase plane's view and seeds
the phase plane on a click, through callables made here: views know no window.
"""

from __future__ import annotations

from springlab.app.shell.side_dock import add_side_dock


def install(window) -> None:
    def view_range():
        return window.phase_plot.getPlotItem().getViewBox().viewRange()

    def seed(x: float, v: float):
        return window.seeds.add(x, v, "forward")

    def build():
        from springlab.app.views.basins_panel import BasinsPanel

        return BasinsPanel(window.state, window.theme, window, view_range=view_range, seed=seed)

    window.basins_dock = add_side_dock(
        window, build, title="Basins", name="basins", action_text="&Basins of attraction",
        shortcut="Ctrl+Shift+B", tip="Which attractor each start ends on; click to seed that start")
