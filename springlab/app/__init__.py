"""springlab.app: the Qt views over ``springlab.model``."""

from .main_window import MainWindow
from .state import SimulationState

__all__ = ["MainWindow", "SimulationState"]
