"""The geometry of the drawn spring-mass-damper: scene sizes and the paths of its parts.

Scene units, y growing downward, the floor at y = 0 and the block's centre at
``X_EQUILIBRIUM`` for x = 0. Pure functions of numbers: ``AnimationView``
puts the paths into its items and moves them.
"""

from __future__ import annotations

import math

import numpy as np
from PySide6.QtCore import QPointF, QRectF
from PySide6.QtGui import QPainterPath

__all__ = ["block_side", "format_metres", "spring_path", "force_arrow_path", "wall_path", "floor_path",
           "equilibrium_path", "ruler_path", "damper_parts", "damper_height"]

WALL_X = 0.0
WALL_WIDTH = 26.0
WALL_HEIGHT = 150.0
X_EQUILIBRIUM = 420.0  # block centre at x = 0
REACH = 100.0  # scene units for the largest |x| of the trajectory
SPRING_Y = -42.0
DAMPER_Y = -16.0
YOKE = (-56.0, -4.0)  # the plate on the block's face that spring and dashpot hold
COILS = 12  # zig-zag peaks of the spring, whatever its length
COIL_AMPLITUDE = 10.0
SPRING_LEAD = 14.0
ARROW_MAX = 100.0  # arrow length at the largest |F|
SCENE_RECT = QRectF(-40.0, -200.0, 660.0, 238.0)
BLOCK_SIDE_AT_1KG = 60.0
BLOCK_SIDE_LIMITS = (24.0, 130.0)


def block_side(m: float) -> float:
    """Side of the drawn block for mass ``m`` [kg]: ∝ m^(1/3), so its area reads as mass."""
    return float(min(max(BLOCK_SIDE_AT_1KG * m ** (1.0 / 3.0), BLOCK_SIDE_LIMITS[0]), BLOCK_SIDE_LIMITS[1]))


def format_metres(value: float) -> str:
    """A tick label of the metre scale: ``0``, or three significant digits and the unit."""
    if value == 0:
        return "0"
    text = f"{value:.3g}".replace("-", "−")
    return f"{text} m"


def wall_path() -> QPainterPath:
    """The fixed support: a hatched block left of ``WALL_X``."""
    wall = QPainterPath()
    wall.addRect(QRectF(WALL_X - WALL_WIDTH, -WALL_HEIGHT, WALL_WIDTH, WALL_HEIGHT))
    for y in np.arange(-WALL_HEIGHT + 14, 0, 18):
        wall.moveTo(WALL_X - WALL_WIDTH, y + 10)
        wall.lineTo(WALL_X, y - 6)
    return wall


def floor_path() -> QPainterPath:
    floor = QPainterPath()
    floor.moveTo(WALL_X - WALL_WIDTH, 0)
    floor.lineTo(SCENE_RECT.right() - 10, 0)
    return floor


def equilibrium_path() -> QPainterPath:
    """The vertical marker at x = 0."""
    marker = QPainterPath()
    marker.moveTo(X_EQUILIBRIUM, 12)
    marker.lineTo(X_EQUILIBRIUM, -WALL_HEIGHT)
    return marker


def ruler_path() -> QPainterPath:
    """Ticks of the metre scale: long at ±``REACH`` (labelled there), short half way."""
    ruler = QPainterPath()
    for k in (-2, -1, 1, 2):
        ruler.moveTo(X_EQUILIBRIUM + k * REACH / 2, 0)
        ruler.lineTo(X_EQUILIBRIUM + k * REACH / 2, 9 if k % 2 == 0 else 5)
    return ruler


def spring_path(start: float, end: float) -> QPainterPath:
    """A zig-zag of ``COILS`` peaks between straight leads: its pitch stretches with the length."""
    path = QPainterPath(QPointF(start, SPRING_Y))
    lead = min(SPRING_LEAD, 0.15 * (end - start))
    a, b = start + lead, end - lead
    path.lineTo(a, SPRING_Y)
    pitch = (b - a) / (2 * COILS)
    for i in range(2 * COILS):
        sign = -1.0 if i % 2 == 0 else 1.0
        path.lineTo(a + (i + 0.5) * pitch, SPRING_Y + sign * COIL_AMPLITUDE)
    path.lineTo(b, SPRING_Y)
    path.lineTo(end, SPRING_Y)
    return path


def force_arrow_path(x: float, y: float, length: float) -> QPainterPath:
    """A horizontal arrow from (x, y), ``length`` long (its sign the direction); empty under a unit."""
    path = QPainterPath()
    if abs(length) < 1.0:
        return path
    head = math.copysign(min(12.0, abs(length)), length)
    tip = x + length
    path.moveTo(x, y)
    path.lineTo(tip - head, y)
    path.moveTo(tip, y)
    path.lineTo(tip - head, y - 6)
    path.lineTo(tip - head, y + 6)
    path.closeSubpath()
    return path


def damper_height(b: float) -> float:
    """The dashpot's height: thicker for a larger |b|, up to |b| = 3."""
    return 8.0 + 14.0 * math.sqrt(min(abs(b) / 3.0, 1.0))


def damper_parts(height: float, side: float) -> tuple[QPainterPath, QRectF, QPainterPath]:
    """The dashpot for a block of ``side``: the cylinder fixed to the wall, its fluid, and the piston.

    The piston is in the block's coordinates (its face at −side/2) and long
    enough to stay inside the cylinder over the whole stroke.
    """
    shortest = X_EQUILIBRIUM - REACH - side / 2 - WALL_X  # spring length at the largest compression
    start = WALL_X + 14.0
    length = shortest - 40.0
    rod = 0.5 * (2 * REACH + 32.0 + shortest - 20.0)
    top, bottom = DAMPER_Y - height / 2, DAMPER_Y + height / 2
    cylinder = QPainterPath()
    cylinder.moveTo(WALL_X, DAMPER_Y)
    cylinder.lineTo(start, DAMPER_Y)
    cylinder.moveTo(start + length, top)
    cylinder.lineTo(start, top)
    cylinder.lineTo(start, bottom)
    cylinder.lineTo(start + length, bottom)
    piston = QPainterPath()
    face = -side / 2
    piston.moveTo(face, DAMPER_Y)
    piston.lineTo(face - rod, DAMPER_Y)
    piston.moveTo(face - rod, top + 3)
    piston.lineTo(face - rod, bottom - 3)
    return cylinder, QRectF(start, top, length, height), piston
