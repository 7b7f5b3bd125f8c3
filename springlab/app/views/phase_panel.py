"""The phase plane: direction field, nullclines, equilibria and trajectories.

The plane wants its layers (``field``, ``nullclines``, ``equilibria``,
``manifolds``) from the engine for the region it shows (``PlaneView``), and
draws what comes back: the field as one item of segment pairs, centred on
grid points and of equal length on screen whatever the axis aspect (or
scaled by speed). It never calls the model. Clicks become plain floats and
leave through the ``clicked`` signal; this panel never changes the seeds itself.
A legend above the plot names the nullclines, manifolds and equilibrium kinds
drawn at the moment, and only those.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np
import pyqtgraph as pg
from PySide6.QtCore import Qt, Signal
from PySide6.QtGui import QColor

from springlab.app.compute.frame import Frame
from springlab.app.compute.plane import MAX_EQUILIBRIA_SHOWN, Equilibria, FieldLines, PlaneView
from springlab.app.compute.products import Result
from springlab.app.compute.seed_runs import SeedRun, escape_box
from springlab.app.drawing.bounded_curve import BoundedCurve
from springlab.app.drawing.plot_style import (
    ANGLE_AXES,
    PHASE_AXES,
    RangeKeeper,
    apply_theme,
    configure_plot,
    label_axes,
)
from springlab.app.drawing.scatter import Scatter
from springlab.app.drawing.screen_curve import ScreenCurve
from springlab.app.drawing.theme import Theme
from springlab.app.drawing.view_scale import scale_watch
from springlab.app.state.limits import FIELD_DENSITY_RANGE
from springlab.app.views.manifold_layer import ManifoldLayer
from springlab.app.views.pendulum_drawing import is_pendulum
from springlab.app.views.phase_legend import EQUILIBRIUM_SYMBOLS, LegendEntry, PhaseLegend, equilibrium_entries
from springlab.app.views.seed_layer import SeedLayer

if TYPE_CHECKING:
    from springlab.model.oscillator import Oscillator
    from springlab.model.simulate import Solution

__all__ = ["PhasePlot", "FIELD_DENSITY_RANGE", "MAX_EQUILIBRIA_SHOWN", "LAYERS"]

#: The engine's products the plane draws, each for the region it shows.
LAYERS = ("field", "nullclines", "equilibria", "manifolds")

def _count(data: np.ndarray | None) -> int:
    return 0 if data is None else len(data)


class PhasePlot(pg.PlotWidget):
    """Velocity against position: field, nullclines, equilibria, main and seeded trajectories."""

    #: A left click (not a drag) at data point (x, v); the bool is True with Shift held.
    clicked = Signal(float, float, bool)

    def __init__(self, theme: Theme, density: int = 25, parent=None) -> None:
        super().__init__(parent=parent, enableMenu=False)  # configure_plot turns the menus off: build none
        configure_plot(self, "phase_plot", *PHASE_AXES)
        self.setToolTip("Phase plane: click to seed a trajectory (Shift+click: both directions). "
                        "Drag to pan, wheel to zoom.")
        self.theme = theme
        self.density = density
        self.field_visible = True
        self.field_scaled = False
        self.show_nullclines = False
        self.show_equilibria = True
        self.show_manifolds = False
        self.field_time = 0.0
        self.equilibria: list = []
        self.equilibria_capped = False
        self._engine = None
        self._plane: PlaneView | None = None  # the region the layers were last wanted for
        self._note_for: tuple | None = None  # the note's text, and the width and font it was wrapped in
        self._legend_for: tuple | None = None  # what the legend's entries were made from
        self._oscillator: Oscillator | None = None
        self._solution: Solution | None = None
        self._runs: dict[int, SeedRun] = {}
        self._run_settings = None
        self._start: tuple[float, float] | None = None  # what start_marker shows
        self._equilibria_key: tuple | None = None  # what equilibrium_markers show, and how
        view = self.getPlotItem().getViewBox()
        self._scale = scale_watch(view)  # held while a frame is drawn

        self.field = BoundedCurve(connect="pairs")
        self.field.setZValue(-10)
        self.nullcline_x = BoundedCurve(connect="pairs")
        self.nullcline_v = BoundedCurve(connect="pairs")
        self.trajectory = ScreenCurve(name="trajectory")
        self.start_marker = Scatter(size=14, symbol="o")
        self.equilibrium_markers = Scatter(size=16, hoverable=True, tip=self._equilibrium_tip)
        self.time_dots = Scatter(size=10, symbol="o")
        for item, z in ((self.nullcline_x, -5), (self.nullcline_v, -5),
                        (self.equilibrium_markers, 18), (self.time_dots, 19), (self.start_marker, 16)):
            item.setZValue(z)
        for item in (self.field, self.nullcline_x, self.nullcline_v, self.trajectory,
                     self.start_marker, self.equilibrium_markers, self.time_dots):
            self.addItem(item)
        self.trajectory.attach(view)
        self.manifolds = ManifoldLayer(self)
        self.seed_layer = SeedLayer(self, "phase", theme)

        self.overlay_legend = PhaseLegend(self.getPlotItem())
        self.field_note = pg.TextItem(anchor=(0, 0))
        self.field_note.setZValue(20)
        self.field_note.setParentItem(view)
        self.field_note.setPos(6, 4)
        self.ranges = RangeKeeper(self)
        view.sigRangeChanged.connect(self._refresh_view_dependent)
        view.sigResized.connect(self._refresh_view_dependent)
        self.scene().sigMouseClicked.connect(self._scene_clicked)
        self.set_theme(theme)

    # -- look -------------------------------------------------------------
    def set_theme(self, theme: Theme) -> None:
        self.theme = theme
        apply_theme(self, theme)
        colour = QColor(theme.field)
        colour.setAlpha(theme.field_alpha)
        self.field.setPen(pg.mkPen(colour, width=1))  # width 1 strokes ~8x faster than 1.5
        # In the foreground colour, told apart by dash pattern and width (nullclines 2 px, manifolds 1 px)
        # and named in the legend: curve colours belong to trajectories.
        self.nullcline_x.setPen(pg.mkPen(theme.foreground, width=2, style=Qt.PenStyle.DashLine))
        self.nullcline_v.setPen(pg.mkPen(theme.foreground, width=2, style=Qt.PenStyle.DotLine))
        self.manifolds.set_theme(theme)
        self.overlay_legend.set_theme(theme)
        self.trajectory.setPen(pg.mkPen(theme.main_curve, width=1))
        self.start_marker.setBrush(pg.mkBrush(theme.main_curve))
        self.start_marker.setPen(pg.mkPen(theme.foreground, width=1.5))
        self.time_dots.setPen(pg.mkPen(theme.foreground, width=1.5))
        self.time_dots.setBrush(pg.mkBrush(theme.background))
        self.field_note.setColor(theme.foreground)
        backdrop = QColor(theme.background)
        backdrop.setAlpha(210)
        self.field_note.fill = pg.mkBrush(backdrop)
        self.seed_layer.restyle(theme)
        self._draw_equilibria()
        self._update_legend()

    # -- data in ------------------------------------------------------------
    def show_solution(self, oscillator: Oscillator, solution: Solution, run_settings=None,
                      cap: float | None = None) -> None:
        """Draw the main trajectory and its start, and the field of ``oscillator``.

        ``cap`` limits how far the automatic range follows a growing run.
        """
        self._oscillator = oscillator
        self._solution = solution
        self._run_settings = run_settings
        start = (float(solution.x[0]), float(solution.v[0]))
        if start != self._start:  # a parameter change keeps the start; setData would rebuild the item
            self._start = start
            self.start_marker.setData([start[0]], [start[1]])
        x_low, x_high, v_low, v_high = solution.extent
        x_bounds, v_bounds = (min(x_low, 0.0), max(x_high, 0.0)), (min(v_low, 0.0), max(v_high, 0.0))
        self.ranges.fit(x_bounds, v_bounds, cap=cap)
        self.trajectory.set_samples(solution.x, solution.v)
        self._refresh_view_dependent()

    def show_frame(self, frame: Frame) -> None:
        """Draw a computed frame: its options, the main trajectory, the field and the seeds."""
        state = frame.state
        with self._scale:  # the range follows the new run before the curves get it: thin them once, after
            label_axes(self, *(ANGLE_AXES if is_pendulum(state.oscillator) else PHASE_AXES))
            self.set_options(state.phase, frame.field_time)
            self.show_solution(state.oscillator, frame.solution, state.run, frame.cap)
            self.show_seeds(state.seeds, frame.seed_runs)

    def show_seeds(self, seeds, runs: dict[int, SeedRun]) -> None:
        self._runs = runs
        self.seed_layer.show(seeds, runs)
        self._draw_time_dots()

    def escape_box(self) -> tuple[float, float, float, float]:
        """The region beyond which seeded trajectories stop (10× the view)."""
        return escape_box(*self.view_limits())

    def view_limits(self) -> tuple[tuple[float, float], tuple[float, float]]:
        (x0, x1), (y0, y1) = self.getPlotItem().getViewBox().viewRange()
        return (x0, x1), (y0, y1)

    # -- options ------------------------------------------------------------
    def set_options(self, phase, field_time: float) -> None:
        """Show the phase-plane options of a ``PhaseOptions`` value, the field drawn at ``field_time``; draw once."""
        options = (bool(phase.field), bool(phase.scaled),
                   int(min(max(phase.density, FIELD_DENSITY_RANGE[0]), FIELD_DENSITY_RANGE[1])),
                   bool(phase.nullclines), bool(phase.equilibria), bool(phase.manifolds), float(field_time))
        if options == self._options():
            return  # a parameter change keeps them: the new solution redraws what depends on the view
        (self.field_visible, self.field_scaled, self.density, self.show_nullclines, self.show_equilibria,
         self.show_manifolds, self.field_time) = options
        self._refresh_view_dependent()

    def _options(self) -> tuple:
        return (self.field_visible, self.field_scaled, self.density, self.show_nullclines, self.show_equilibria,
                self.show_manifolds, self.field_time)

    # -- drawing --------------------------------------------------------------
    def use_engine(self, engine) -> None:
        """Draw the layers ``engine`` computes; they are wanted for the region shown from now on."""
        self._engine = engine
        engine.ready.connect(self._layer_ready)
        self._plane = None
        self._refresh_view_dependent()

    def plane_view(self) -> PlaneView:
        """The region shown: ranges and the view's size on screen."""
        view = self.getPlotItem().getViewBox()
        (x0, x1), (y0, y1) = view.viewRange()
        return PlaneView((float(x0), float(x1)), (float(y0), float(y1)), float(view.width()), float(view.height()))

    def _refresh_view_dependent(self, *_args) -> None:
        if self._engine is not None:
            plane = self.plane_view()
            if plane != self._plane:  # a range change and the new solution both ask: want once
                self._plane = plane
                for name in LAYERS:
                    self._engine.want(name, plane)
        if self._oscillator is None:
            return
        self._draw_equilibria()
        self._draw_time_dots()
        self._update_note()
        self._update_legend()

    def _layer_ready(self, name: str, result: Result) -> None:
        draw = {"field": self._draw_field, "nullclines": self._draw_nullclines,
                "equilibria": self._show_equilibria, "manifolds": self.manifolds.show}.get(name)
        if draw is None:
            return
        draw(result.value)
        if self._oscillator is not None:
            self._update_note()
            self._update_legend()

    def _update_note(self) -> None:
        osc = self._oscillator
        lines = []
        if osc.is_driven:
            phase = math.fmod(osc.omega * self.field_time, 2 * math.pi)
            lines.append(f"Field at t = {self.field_time:.2f} s, ωt mod 2π = {phase:.2f} rad "
                         "(the driving makes it change with time)")
        if self.equilibria_capped and (self.show_equilibria or self.show_manifolds):
            lines.append(f"Equilibria: the {MAX_EQUILIBRIA_SHOWN} nearest the centre are marked")
        if self.show_manifolds and self.manifolds.note:
            lines.append(self.manifolds.note)
        text = "\n".join(lines)
        if not text and self._note_for is not None and not self._note_for[0]:
            return  # empty and shown empty: nothing to lay out at any width or font
        # Wrapped to the plot's width, so a narrow plane never cuts the note off at its right edge.
        width = self.getPlotItem().getViewBox().width() - 12
        key = (text, width, self.field_note.textItem.font().key())
        if key == self._note_for:
            return
        self._note_for = key
        self.field_note.setText(text)
        self.field_note.setTextWidth(-1)
        if self.field_note.textItem.boundingRect().width() > width:
            self.field_note.setTextWidth(max(width, 80.0))

    def legend_entries(self) -> list[LegendEntry]:
        """What the legend lists: the nullclines, manifolds and equilibrium kinds drawn now, in that order."""
        entries = []
        for curve, name in ((self.nullcline_x, "x-nullcline"), (self.nullcline_v, "v-nullcline")):
            if self.show_nullclines and curve.xData is not None and len(curve.xData):
                entries.append(LegendEntry(name, curve.opts["pen"]))
        if self.show_manifolds:
            for curve, name in ((self.manifolds.stable, "stable manifold"),
                                (self.manifolds.unstable, "unstable manifold")):
                if len(curve.samples[0]):
                    entries.append(LegendEntry(name, curve.opts["pen"]))
        if self.show_equilibria:
            entries += equilibrium_entries([eq.kind for eq in self.equilibria], self.theme)
        return entries

    def _update_legend(self) -> None:
        # What the entries are made of: the same key, the same entries (and no pens made for nothing).
        key = (self.theme, self.show_nullclines and (_count(self.nullcline_x.xData), _count(self.nullcline_v.xData)),
               self.show_manifolds and (len(self.manifolds.stable.samples[0]), len(self.manifolds.unstable.samples[0])),
               self.show_equilibria and frozenset(eq.kind for eq in self.equilibria))
        if key == self._legend_for:
            return
        self._legend_for = key
        self.overlay_legend.set_entries(self.legend_entries())

    def _pixel(self) -> tuple[float, float] | None:
        """Data size of one screen pixel along x and v (None when the view has none to speak of)."""
        return self.plane_view().pixel()

    def _draw_field(self, lines: FieldLines) -> None:
        if not len(lines.x):
            if self.field.xData is not None and len(self.field.xData):
                self.field.setData([], [])
            return
        self.field.setData(lines.x, lines.y, connect="pairs", skipFiniteCheck=True)

    def _draw_nullclines(self, segments: dict[str, FieldLines] | None) -> None:
        if segments is None:
            for curve in (self.nullcline_x, self.nullcline_v):
                if curve.xData is not None and len(curve.xData):
                    curve.setData([], [])
                curve.setVisible(False)  # even empty, a visible curve costs its bounds and a paint each frame
            return
        for curve, axis in ((self.nullcline_x, "x"), (self.nullcline_v, "v")):
            curve.setData(segments[axis].x, segments[axis].y, connect="pairs")
            curve.setVisible(bool(len(segments[axis].x)))
        self.nullcline_x.setToolTip("x-nullcline: x′ = v = 0")
        self.nullcline_v.setToolTip("v-nullcline: v′ = 0 (the acceleration vanishes)")

    def _show_equilibria(self, found: Equilibria) -> None:
        self.equilibria = list(found.found)
        self.equilibria_capped = found.capped
        self._draw_equilibria()

    def _draw_equilibria(self) -> None:
        shown = self.equilibria if self.show_equilibria else []
        key = (self.theme, tuple((eq.x, eq.v, eq.kind) for eq in shown))
        if key == self._equilibria_key:
            # The same markers (most parameter changes move no equilibrium and change no kind):
            # only the tooltips' equilibria are new, which is far cheaper than rebuilding the spots.
            if shown:
                self.equilibrium_markers.setPointData(shown)
            return
        self._equilibria_key = key
        if not shown:
            self.equilibrium_markers.setData([], [])
            return
        spots = []
        for eq in self.equilibria:
            symbol, filled = EQUILIBRIUM_SYMBOLS.get(eq.kind, ("s", False))
            spots.append({
                "pos": (eq.x, eq.v), "symbol": symbol, "data": eq,
                "brush": pg.mkBrush(self.theme.foreground if filled else self.theme.background),
                "pen": pg.mkPen(self.theme.foreground, width=2.5),
            })
        self.equilibrium_markers.setData(spots)

    def _equilibrium_tip(self, x, y, data) -> str:
        if self._oscillator is not None and self._oscillator.is_driven:
            return (f"{data.description}, of the field frozen at t = {self.field_time:.2f} s: "
                    "it moves with the driving, not a fixed point of the motion")
        return data.description

    def _draw_time_dots(self) -> None:
        """A dot on every trajectory at ``field_time`` (driven systems only)."""
        osc, solution = self._oscillator, self._solution
        if osc is None or solution is None or not osc.is_driven:
            if len(self.time_dots.data):
                self.time_dots.setData([], [])
            self.time_dots.setVisible(False)  # even empty, a scatter item costs a paint (~0.15 ms)
            return
        points = []
        dt = float(solution.t[1] - solution.t[0]) if len(solution.t) > 1 else 0.0
        if dt > 0:
            index = round(self.field_time / dt)
            if 0 <= index < len(solution.t):
                points.append((solution.x[index], solution.v[index]))
            for run in self._runs.values():
                index = run.start + round(self.field_time / dt)
                if 0 <= index < len(run.t) and run.t[index] >= 0:
                    points.append((run.x[index], run.v[index]))
        if points or len(self.time_dots.data):
            self.time_dots.setData([p[0] for p in points], [p[1] for p in points])
        self.time_dots.setVisible(bool(points))

    # -- input ----------------------------------------------------------------
    def _scene_clicked(self, event) -> None:
        """A click (pyqtgraph reports drags separately) inside the plot area seeds a trajectory."""
        if event.button() != Qt.MouseButton.LeftButton or event.double():
            return
        view = self.getPlotItem().getViewBox()
        position = event.scenePos()
        if not view.sceneBoundingRect().contains(position):
            return
        point = view.mapSceneToView(position)
        shift = bool(event.modifiers() & Qt.KeyboardModifier.ShiftModifier)
        event.accept()
        self.clicked.emit(float(point.x()), float(point.y()), shift)
