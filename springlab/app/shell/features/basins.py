"""Feature: the basins-of-attraction dock (its panel is built when the dock is first shown).

The panel takes its default region from the phase plane's view and seeds
the phase plane on a click, through callables made here from the window's parts: views know no window.
"""

from __future__ import annotations

from springlab.app.shell.declared import Panel


def _build(engine, theme, seeds, frames, parent):
    from springlab.app.views.basins_panel import BasinsPanel

    def view_range():
        return frames.view_range("phase")

    def seed(x: float, v: float):
        return seeds.add(x, v, "forward")

    return BasinsPanel(engine, theme, parent, view_range=view_range, seed=seed)


PANELS = (Panel("basins", "Basins", _build, "&Basins of attraction", "Ctrl+Shift+B",
                "Which attractor each start ends on; click to seed that start"),)
