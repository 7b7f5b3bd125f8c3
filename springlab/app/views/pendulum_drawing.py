"""The pendulum, for a spring law whose restoring force is K·sin(x): x is then an angle.

A pivot on a wall plate, a rigid rod and a bob whose radius grows as m^(1/3),
at angle θ = x [rad] from the hanging position (θ > 0 to the right, as x > 0
moves the block to the right), with a scale around the circle the bob can
reach marked in radians, the angle drawn as an arc from the vertical, and the
driving force F(t) as an arrow along the bob's path. The items live in the
animation's scene beside the spring drawing; ``AnimationView`` shows one or
the other.
"""

from __future__ import annotations

import functools
import math
from typing import TYPE_CHECKING

import numpy as np
from PySide6.QtCore import QPointF, QRectF, Qt
from PySide6.QtGui import QBrush, QColor, QFont, QPainterPath
from PySide6.QtWidgets import (
    QGraphicsEllipseItem,
    QGraphicsItem,
    QGraphicsLineItem,
    QGraphicsPathItem,
    QGraphicsRectItem,
    QGraphicsScene,
)

from springlab.app.drawing.theme import Theme
from springlab.app.views.scene_items import Label, cosmetic_pen
from springlab.model.formula import parse_formula, pretty

if TYPE_CHECKING:
    from springlab.model.oscillator import Oscillator

__all__ = ["PendulumDrawing", "is_pendulum", "bob_radius", "PENDULUM_RECT", "ROD"]

#: Rod length, in scene units; the pivot is at the scene origin and y grows downward.
ROD = 100.0
#: Radius of the radian scale around the bob's circle.
SCALE_RADIUS = ROD + 38.0
#: The circle, its scale and the scale's labels; the readouts get a band beside it (``AnimationView.fit``).
PENDULUM_RECT = QRectF(-200.0, -170.0, 400.0, 340.0)
BOB_RADIUS_AT_1KG = 15.0
BOB_RADIUS_LIMITS = (7.0, 30.0)
ARROW_MAX = 70.0
#: The laws drawn as a pendulum whatever the sign of k (their text, as the parser prints it back).
PENDULUM_TEXTS = frozenset({"k * sin(x)", "sin(x) * k"})
_TICKS = ((0.0, "0"), (math.pi / 2, "π/2"), (-math.pi / 2, "−π/2"), (math.pi, "±π"))


#: Spring laws whose answers are kept (with the values each reads).
PENDULUM_CACHE_SIZE = 32


def is_pendulum(osc: Oscillator) -> bool:
    """Whether the spring law of ``osc`` is a pendulum's: ``k*sin(x)``, or K·sin(x) for a K > 0.

    The text is compared as parsed (spacing and order of the factors do not
    matter); any other formula is tried on a grid of angles (once per
    spring law and the values it reads: the animation and both plots ask each frame, and most
    edits, such as b, change neither), so ``2*sin(x)``,
    ``g/L*sin(x)`` with constants of its own, or ``m*k*sin(x)`` count too.
    """
    global _last
    if _last[0] is osc:
        return _last[1]
    try:
        names = _names_read(osc.spring)
    except (AttributeError, ValueError):
        return False
    values = {**osc.constants, "m": osc.m, "k": osc.k, "b": osc.b, "A": osc.A, "omega": osc.omega}
    key = (osc.spring, tuple((name, values[name]) for name in names if name in values))
    found = _PENDULUM.get(key)
    if found is None:
        if len(_PENDULUM) >= PENDULUM_CACHE_SIZE:
            _PENDULUM.pop(next(iter(_PENDULUM)))  # the oldest
        found = _PENDULUM[key] = _spring_is_pendulum(osc)
    _last = (osc, found)
    return found


@functools.lru_cache(maxsize=PENDULUM_CACHE_SIZE)
def _names_read(spring: str) -> tuple[str, ...]:
    return tuple(sorted(parse_formula("spring", spring).names()))


#: Answers kept, by spring law and the values it reads.
_PENDULUM: dict[tuple, bool] = {}
#: The last oscillator asked about and its answer: the animation and both plots ask of the same one each redraw.
_last: tuple[Oscillator | None, bool] = (None, False)


def _spring_is_pendulum(osc: Oscillator) -> bool:
    try:
        if osc.law("spring").canonical() in PENDULUM_TEXTS:
            return True
    except (AttributeError, ValueError):
        return False
    xs = np.linspace(-2.5 * math.pi, 2.5 * math.pi, 41) + 0.1234
    with np.errstate(all="ignore"):
        try:
            forces = np.asarray(osc.spring_force(xs), dtype=float)
        except (ValueError, ArithmeticError):
            return False
        sines = np.sin(xs)
        strength = float(np.dot(forces, sines) / np.dot(sines, sines))
        if not (math.isfinite(strength) and strength > 0) or forces.shape != xs.shape:
            return False
        return bool(np.all(np.abs(forces - strength * sines) <= 1e-9 * strength))


def bob_radius(m: float) -> float:
    """Radius of the drawn bob for mass ``m`` [kg]: ∝ m^(1/3), so its area reads as mass."""
    return float(min(max(BOB_RADIUS_AT_1KG * m ** (1.0 / 3.0), BOB_RADIUS_LIMITS[0]), BOB_RADIUS_LIMITS[1]))


def format_angle(theta: float) -> str:
    """``θ = 1.23 rad (70°)``, with a true minus sign."""
    return f"θ = {theta:.2f} rad ({math.degrees(theta):.0f}°)".replace("-", "−")


class PendulumDrawing:
    """The pendulum's items in ``scene``; ``show`` puts the bob at an angle."""

    def __init__(self, scene: QGraphicsScene) -> None:
        self.plate = QGraphicsRectItem(QRectF(-18.0, -18.0, 36.0, 36.0))
        self.hatching = QGraphicsPathItem()
        self.circle = QGraphicsEllipseItem(QRectF(-ROD, -ROD, 2 * ROD, 2 * ROD))
        self.scale = QGraphicsPathItem()
        self.vertical = QGraphicsLineItem(0.0, 0.0, 0.0, SCALE_RADIUS)
        self.arc = QGraphicsPathItem()
        self.rod = QGraphicsLineItem()
        self.bob = QGraphicsEllipseItem()
        self.pivot = QGraphicsEllipseItem(QRectF(-4.5, -4.5, 9.0, 9.0))
        self.arrow = QGraphicsPathItem()
        self.mass_label = Label("", anchor=(0.5, 0.5))
        self.force_label = Label("", anchor=(0.0, 0.0))
        self.angle_label = Label("", anchor=(0.0, 0.0))
        self.law_label = Label("", anchor=(0.0, 0.0))
        self.tick_labels = [Label(text) for _angle, text in _TICKS]
        self.items: list[QGraphicsItem] = [
            self.plate, self.hatching, self.circle, self.scale, self.vertical, self.arc, self.rod, self.bob,
            self.pivot, self.arrow, self.mass_label, self.force_label, self.angle_label, self.law_label,
            *self.tick_labels]
        for z, item in enumerate(self.items):
            item.setZValue(z)
            item.setVisible(False)
            scene.addItem(item)
        self.radius = bob_radius(1.0)
        self.force_scale = 0.0
        self.theta = 0.0
        self._draw_fixed()
        self.plate.setToolTip("The pivot, on a fixed wall plate: the rod turns freely about it")
        self.rod.setToolTip("A rigid, massless rod")
        self.circle.setToolTip("The circle the bob moves on; the scale around it is in radians")
        self.arrow.setToolTip("The driving force F(t), along the bob's path")

    def _draw_fixed(self) -> None:
        hatching = QPainterPath()
        for c in range(-27, 28, 9):  # lines x + y = c inside the plate: a fixed support, as the spring's wall
            x1, x2 = max(-18.0, c - 18.0), min(18.0, c + 18.0)
            hatching.moveTo(x1, c - x1)
            hatching.lineTo(x2, c - x2)
        self.hatching.setPath(hatching)
        scale = QPainterPath()
        for k in range(16):  # a tick every π/8, longer at the labelled quarter turns
            angle = k * math.pi / 8
            inner = SCALE_RADIUS - (9.0 if k % 4 == 0 else 5.0)
            scale.moveTo(self._point(angle, inner))
            scale.lineTo(self._point(angle, SCALE_RADIUS))
        self.scale.setPath(scale)
        for label, (angle, _text) in zip(self.tick_labels, _TICKS, strict=True):
            direction = self._point(angle, 1.0)
            label.set_anchor((0.5 - 0.5 * direction.x(), 0.5 - 0.5 * direction.y()))
            label.setPos(self._point(angle, SCALE_RADIUS + 6.0))

    @staticmethod
    def _point(theta: float, radius: float) -> QPointF:
        """Scene point at angle ``theta`` from the hanging position and distance ``radius`` from the pivot."""
        return QPointF(radius * math.sin(theta), radius * math.cos(theta))

    # -- look -------------------------------------------------------------
    def set_theme(self, theme: Theme) -> None:
        fg, bg = QColor(theme.foreground), QColor(theme.background)
        shade = QColor(fg)
        shade.setAlpha(40)
        faint = QColor(fg)
        faint.setAlpha(150)
        self.plate.setPen(cosmetic_pen(fg, 1.5))
        self.plate.setBrush(QBrush(shade))
        self.hatching.setPen(cosmetic_pen(faint, 1.0))
        self.circle.setPen(cosmetic_pen(faint, 1.0, Qt.PenStyle.DotLine))
        self.circle.setBrush(QBrush(Qt.BrushStyle.NoBrush))
        self.scale.setPen(cosmetic_pen(faint, 1.5))
        self.vertical.setPen(cosmetic_pen(faint, 1.5, Qt.PenStyle.DashLine))
        self.arc.setPen(cosmetic_pen(QColor(theme.seed_colours[1]), 2.0))
        self.rod.setPen(cosmetic_pen(fg, 3.0))
        bob = QColor(theme.main_curve)
        self.bob.setBrush(QBrush(bob))
        self.bob.setPen(cosmetic_pen(fg, 1.5))
        self.pivot.setBrush(QBrush(bg))
        self.pivot.setPen(cosmetic_pen(fg, 2.0))
        self._inside_text = QColor("#111111") if bob.lightnessF() > 0.55 else QColor("#FFFFFF")
        arrow = QColor(theme.seed_colours[0])
        self.arrow.setPen(cosmetic_pen(arrow, 3))
        self.arrow.setBrush(QBrush(arrow))
        self.force_label.setBrush(QBrush(arrow))
        self._foreground = fg
        for label in (self.angle_label, self.law_label, *self.tick_labels):
            label.setBrush(QBrush(fg))
        self._place_mass_label()

    def setFont(self, font: QFont) -> None:
        for label in (self.mass_label, self.force_label, self.angle_label, self.law_label, *self.tick_labels):
            label.setFont(font)

    def set_visible(self, visible: bool) -> None:
        for item in self.items:
            item.setVisible(visible)
        if visible:
            self.arrow.setVisible(self.force_scale > 0)
            self.force_label.setVisible(self.force_scale > 0)

    # -- data in ----------------------------------------------------------
    def set_system(self, osc: Oscillator, force_top: float) -> None:
        """Size the bob for ``osc.m`` and the force arrow for the largest |F| of the run."""
        self.m = osc.m
        self.radius = r = bob_radius(osc.m)
        self.bob.setRect(QRectF(-r, -r, 2 * r, 2 * r))
        self.bob.setToolTip(f"The bob, m = {osc.m:g} kg (its area grows with m): drag it to set θ₀ = x₀, "
                            "Shift+drag to set the angular velocity v₀")
        self.force_scale = ARROW_MAX / force_top if force_top > 0 else 0.0
        self.law_label.setText(f"pendulum: {pretty(osc.law('spring'))}, x = θ [rad]")
        self._place_mass_label()

    @property
    def readouts(self) -> list[Label]:
        """The text the view stands in its corner, below the time."""
        return [self.angle_label, *([self.force_label] if self.force_scale > 0 else []), self.law_label]

    def _place_mass_label(self) -> None:
        m = getattr(self, "m", None)
        if m is None:
            return
        self.mass_label.setText(f"{m:g} kg")
        inside = self.radius >= 22
        self.mass_label.setBrush(QBrush(self._inside_text if inside else self._foreground))
        self._move_mass_label()

    def _move_mass_label(self) -> None:
        """Inside a large bob; beside a small one."""
        if self.radius >= 22:
            self.mass_label.set_anchor((0.5, 0.5))
            self.mass_label.setPos(self.bob_centre)
            return
        # Beside the bob and inward, on the side facing right: outward lie the scale's ticks and labels,
        # which the text would cross, and inside the circle only the rod (which this side keeps clear of).
        side_x, side_y = math.cos(self.theta), -math.sin(self.theta)
        if side_x < 0 or (side_x == 0 and side_y > 0):
            side_x, side_y = -side_x, -side_y
        side_x, side_y = side_x - math.sin(self.theta), side_y - math.cos(self.theta)
        norm = math.hypot(side_x, side_y)
        side_x, side_y = side_x / norm, side_y / norm
        # Centred far enough along that side that its box and the bob's clear each other: the sum of
        # both boxes' half-extents in that direction, and a gap.
        size = self.mass_label.boundingRect()
        reach = (self.radius * (abs(side_x) + abs(side_y)) + 4.0
                 + 0.5 * size.width() * abs(side_x) + 0.5 * size.height() * abs(side_y))
        self.mass_label.set_anchor((0.5, 0.5))
        centre = self.bob_centre
        self.mass_label.setPos(QPointF(centre.x() + reach * side_x, centre.y() + reach * side_y))

    # -- frames -----------------------------------------------------------
    @property
    def bob_centre(self) -> QPointF:
        return self._point(self.theta, ROD)

    def show(self, theta: float, force: float) -> None:
        """The bob at angle ``theta`` [rad], pushed by ``force`` along its path."""
        self.theta = theta if math.isfinite(theta) else 0.0
        centre = self.bob_centre
        self.rod.setLine(0.0, 0.0, centre.x(), centre.y())
        self.bob.setPos(centre)
        self._move_mass_label()
        self.arc.setPath(self._arc_path(self.theta))
        self.angle_label.setText(format_angle(theta))
        if self.force_scale > 0:
            tangent = QPointF(math.cos(self.theta), -math.sin(self.theta))
            self.arrow.setPath(arrow_path(centre, tangent, force * self.force_scale))
            self.force_label.setText(f"F = {force:.2f} N".replace("-", "−"))

    @staticmethod
    def _arc_path(theta: float) -> QPainterPath:
        """The angle from the vertical to the rod (the short way round), radius 34."""
        wrapped = math.remainder(theta, 2 * math.pi)
        path = QPainterPath()
        steps = max(2, int(abs(wrapped) / 0.1) + 1)
        for i in range(steps + 1):
            point = PendulumDrawing._point(wrapped * i / steps, 34.0)
            if i == 0:
                path.moveTo(point)
            else:
                path.lineTo(point)
        return path

    # -- the mouse ----------------------------------------------------------
    def hits_bob(self, point: QPointF, slack: float = 6.0) -> bool:
        """Whether scene ``point`` is on the bob (within ``slack`` scene units)."""
        centre = self.bob_centre
        return math.hypot(point.x() - centre.x(), point.y() - centre.y()) <= self.radius + slack

    @staticmethod
    def angle_at(point: QPointF) -> float:
        """The angle [rad] of the rod pointing at scene ``point``, in (−π, π]."""
        return math.atan2(point.x(), point.y())

    def tangential_offset(self, point: QPointF) -> float:
        """How far scene ``point`` lies from the bob along its path (positive: toward larger θ)."""
        centre = self.bob_centre
        tangent = (math.cos(self.theta), -math.sin(self.theta))
        return (point.x() - centre.x()) * tangent[0] + (point.y() - centre.y()) * tangent[1]

    def tangent(self) -> QPointF:
        return QPointF(math.cos(self.theta), -math.sin(self.theta))


def arrow_path(start: QPointF, direction: QPointF, length: float) -> QPainterPath:
    """An arrow from ``start`` along unit ``direction`` (backward for a negative ``length``)."""
    path = QPainterPath()
    if abs(length) < 1.0:
        return path
    sign = 1.0 if length > 0 else -1.0
    ux, uy = direction.x() * sign, direction.y() * sign
    head = min(12.0, abs(length))
    tip = QPointF(start.x() + ux * abs(length), start.y() + uy * abs(length))
    base = QPointF(tip.x() - ux * head, tip.y() - uy * head)
    normal = QPointF(-uy * 6.0, ux * 6.0)
    path.moveTo(start)
    path.lineTo(base)
    path.moveTo(tip)
    path.lineTo(base + normal)
    path.lineTo(base - normal)
    path.closeSubpath()
    return path

