"""The window's limits on what it shows: the views enforce them and session files must respect them."""

from __future__ import annotations

__all__ = ["ZOOM_LIMITS", "TIME_STEPS", "FIELD_DENSITY_RANGE", "LONGEST_RECORDING"]

#: Smallest and largest presentation zoom.
ZOOM_LIMITS = (0.6, 3.0)
#: Positions of the slider that picks the time at which a driven system's field is frozen.
TIME_STEPS = 1000
#: Fewest and most arrows across the direction field.
FIELD_DENSITY_RANGE = (10, 60)
#: Longest recording of the animation [s]: the dialog offers it and the encoder refuses past it.
LONGEST_RECORDING = 600.0
