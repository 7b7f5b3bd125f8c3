"""Feature: the Poincaré section dock (its panel is built when the dock is first shown)."""

from __future__ import annotations

from ..side_dock import add_side_dock


def install(window) -> None:
    def build():
        from ..poincare_panel import PoincarePanel

        return PoincarePanel(window.state, window.theme, window)

    window.poincare_dock = add_side_dock(
        window, build, title="Poincaré section", name="poincare", action_text="&Poincaré section",
        shortcut="Ctrl+Shift+P", tip="Stroboscopic section of a driven system; click to seed orbits")
