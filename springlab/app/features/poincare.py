"""Feature: the Poincaré section dock."""

from __future__ import annotations

from ..poincare_panel import PoincarePanel
from ..side_dock import add_side_dock


def install(window) -> None:
    window.poincare_panel = PoincarePanel(window.state, window.theme, window)
    window.poincare_dock = add_side_dock(
        window, window.poincare_panel, title="Poincaré section", name="poincare", action_text="&Poincaré section",
        shortcut="Ctrl+Shift+P", tip="Stroboscopic section of a driven system; click to seed orbits")
