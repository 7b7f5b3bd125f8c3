"""Feature: the Poincaré section dock (its panel is built when the dock is first shown)."""

from __future__ import annotations

from PySide6.QtWidgets import QBoxLayout

from springlab.app.shell.declared import Panel
from springlab.app.shell.window_menus import apply_preset
from springlab.app.state.presets import find_preset


def _status_on_its_own_line(panel) -> None:
    """The status under the controls, across the panel: beside them it wrapped a word or two per line."""
    layout, status = panel.layout(), getattr(panel, "status", None)
    if not isinstance(layout, QBoxLayout) or status is None:
        return
    for index in range(layout.count()):
        row = layout.itemAt(index).layout()
        if row is not None and row.indexOf(status) >= 0:
            row.removeWidget(status)
            layout.addWidget(status)
            return


def _build(engine, theme, state, frames, parent):
    from springlab.app.views.poincare_panel import PoincarePanel

    panel = PoincarePanel(engine, theme, parent)
    panel.example_requested.connect(lambda: apply_preset(state, frames, find_preset("Ueda, chaotic")))
    _status_on_its_own_line(panel)
    return panel


PANELS = (Panel("poincare", "Poincaré section", _build, "&Poincaré section", "Ctrl+Shift+P",
                "Stroboscopic section of a driven system; click to seed orbits"),)
