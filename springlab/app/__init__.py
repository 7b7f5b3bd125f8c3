"""springlab.app: the Qt views over ``springlab.model``.

``MainWindow`` and ``SimulationState`` load Qt when first used, so plain-data
modules here (``presets``, ``specs``) import without a display.
"""

from __future__ import annotations

__all__ = ["MainWindow", "SimulationState"]


def __getattr__(name: str):
    if name == "MainWindow":
        from .main_window import MainWindow

        return MainWindow
    if name == "SimulationState":
        from .state import SimulationState

        return SimulationState
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
