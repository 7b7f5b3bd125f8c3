"""springlab.app: the Qt views over ``springlab.model``, in layers.

``drawing`` (themes, pens, curves) < ``state`` (the session value, specs,
presets) < ``compute`` (state into results) < ``views`` and ``files`` <
``shell`` (the window that assembles them); import-linter checks the order.
``MainWindow`` and ``SimulationState`` load Qt when first used, so plain-data
modules (``state.presets``, ``state.specs``) import without a display.
"""

from __future__ import annotations

__all__ = ["MainWindow", "SimulationState"]


def __getattr__(name: str):
    if name == "MainWindow":
        from .shell.main_window import MainWindow

        return MainWindow
    if name == "SimulationState":
        from .state.simulation import SimulationState

        return SimulationState
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
