"""Where the spring-mass-damper's parts stand in the animation's scene, and the paths that draw them.

Scene units; y grows downward and the floor is y = 0. The block centre is
at ``X_EQUILIBRIUM`` for x = 0 and ``REACH`` units stand for the largest
|x| of the trajectory.
"""

from __future__ import annotations

import math

from PySide6.QtCore import QPointF, QRectF
from PySide6.QtGui import QPainterPath

__all__ = ["block_side", "damper_paths", "format_metres", "spring_path", "force_arrow_path", "COILS", "REACH", "WALL_X",
           "X_EQUILIBRIUM", "BLOCK_SIDE_LIMITS", "SCENE_RECT"]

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
TOOLTIPS = {
    "spring": "The spring-mass-damper moving with the main trajectory: Space plays and pauses",
    "pendulum": "The pendulum (the spring law is k·sin(x): x is the angle in radians): Space plays and pauses",
}
DRAG_TIP = ". Drag the mass to set x₀; Shift+drag sets v₀"
#: Space around text in the view's corner [px].
LABEL_MARGIN = 6.0


def block_side(m: float) -> float:
    """Side of the drawn block for mass ``m`` [kg]: ∝ m^(1/3), so its area reads as mass."""
    return float(min(max(BLOCK_SIDE_AT_1KG * m ** (1.0 / 3.0), BLOCK_SIDE_LIMITS[0]), BLOCK_SIDE_LIMITS[1]))


def format_metres(value: float) -> str:
    if value == 0:
        return "0"
    text = f"{value:.3g}".replace("-", "−")
    return f"{text} m"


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
    """A horizontal arrow from (x, y), ``length`` long (none under a unit): the driving force."""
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


def damper_paths(height: float, side: float) -> tuple[QPainterPath, QRectF, QPainterPath]:
    """The dashpot ``height`` high beside a block of ``side``: its cylinder, its fluid, and its piston
    (in the block's coordinates, the block's face at −side/2), inside the cylinder over the whole stroke."""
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
