"""Basins of attraction: which attractor each start (x, v) of a grid ends on, as a coloured picture.

The student sets the grid (its resolution and the region, typed or taken
from the phase plane's view) and presses Compute: the picture is computed
in the background with progress and Cancel. Each attractor has a colour
(undecided starts are grey) and is marked where it lies; a legend names
them. A click on the picture starts a seed there in the phase plane,
through the ``seed(x, v)`` callable the window passes in (this panel
knows no window), which returns something false when the seed is
refused. The grid and the region are ``panels.basins`` in the state (a
session keeps them; a region of ``None`` follows the phase plane) and the
picture is the engine's ``basins`` product. When the oscillator changes,
the picture is faded.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable

import numpy as np
import pyqtgraph as pg
from PySide6.QtCore import QRectF, Qt
from PySide6.QtWidgets import QGridLayout, QLabel, QLineEdit, QPushButton, QSpinBox, QWidget

from springlab.app.compute.engine import Engine
from springlab.app.compute.maps import angle_wrap
from springlab.app.compute.products import Result
from springlab.app.drawing.grid_image import GridImage
from springlab.app.drawing.scatter import Scatter
from springlab.app.drawing.theme import Theme
from springlab.app.views.binding import autoconnect
from springlab.app.views.compute_row import error_text, read_range, short_number
from springlab.app.views.plot_clicks import ClickThrough, plot_clicks
from springlab.app.views.side_panel import PENDING_OPACITY, SidePanel

__all__ = ["BasinsPanel", "attractor_colours", "undecided_colour", "attractor_name", "colour_table"]

#: Most starts per side: the model's work bound (``MAX_WORK_STEPS``) at its default 100 periods of 64 steps
#: takes at most 559 (a session may hold up to the document's 1000; Compute uses what the box shows).
MAX_GRID = 500
#: The panel's controls and the state fields they edit (the region is written when Compute is pressed).
BINDINGS = {"basins_grid": "panels.basins.grid"}

Range = tuple[tuple[float, float], tuple[float, float]]


def attractor_colours(theme: Theme) -> tuple[str, ...]:
    """One colour per attractor: the theme's main colour, then its seed colours (colour-blind safe, see theme)."""
    return (theme.main_curve, *theme.seed_colours)


def undecided_colour(theme: Theme) -> str:
    """Grey, lighter than the background on dark themes and darker on light ones, but far from the foreground."""
    return "#5F5F5F" if theme.name == "dark" else "#C4C4C4"


def colour_table(theme: Theme, count: int) -> np.ndarray:
    """RGBA rows: undecided first, then attractor 0, 1, ... (colours repeat past the palette)."""
    colours = attractor_colours(theme)
    names = [undecided_colour(theme), *(colours[a % len(colours)] for a in range(count))]
    return np.array([pg.mkColor(name).getRgb() for name in names], dtype=np.ubyte)


def attractor_name(period: int, driven: bool) -> str:
    """What an attractor is, in words: by its number of stroboscopic points."""
    if not driven:
        return "equilibrium (rest)" if period == 1 else "limit cycle"
    if period == 1:
        return "period-1 orbit (1 point per driving period)"
    if period > 1:
        return f"period-{period} orbit ({period} points)"
    return "chaotic or quasi-periodic attractor"


class BasinPicture(ClickThrough, GridImage):
    """The picture; a click on it goes to the panel (it seeds an orbit)."""


class AttractorPoints(ClickThrough, Scatter):
    """The attractors' marks; a click on them seeds an orbit, as on the picture."""


class BasinsPanel(SidePanel):
    """Colour per attractor over a grid of starts; a click seeds the phase plane."""

    def __init__(self, engine: Engine, theme: Theme, parent: QWidget | None = None, *,
                 view_range: Callable[[], Range] | None = None,
                 seed: Callable[[float, float], object] | None = None) -> None:
        super().__init__(engine, theme, "basins", ("Position x₀ [m]", "Velocity v₀ [m/s]"),
                         "Basins of attraction: each start (x₀, v₀) coloured by the attractor it ends on; "
                         "grey: undecided. Click to start a seed there in the phase plane.", parent)
        self._view_range = view_range
        self._seed = seed
        self.result = None  # the Basins on screen
        self.image = BasinPicture()
        self.image.setObjectName("basins_image")
        self.plot.addItem(self.image)
        self.markers = AttractorPoints(size=11, symbol="o")
        self.markers.setObjectName("basins_attractors")
        self.markers.setZValue(10)
        self.plot.addItem(self.markers)
        plot_clicks(self.plot, lambda x, v: self.seed_at(float(f"{x:.4g}"), float(f"{v:.4g}")))

        self.grid = QSpinBox(self)
        self.grid.setObjectName("basins_grid")
        self.grid.setRange(10, MAX_GRID)
        self.grid.setSuffix(" per side")
        self.grid.setToolTip("Starts along each side of the grid: 200 means 200 × 200 starts")
        self.edits = {}
        for key, tip in (("x_from", "Smallest x₀ of the grid"), ("x_to", "Largest x₀ of the grid"),
                         ("v_from", "Smallest v₀ of the grid"), ("v_to", "Largest v₀ of the grid")):
            edit = QLineEdit(self)
            edit.setObjectName(f"basins_{key}")
            edit.setToolTip(tip)
            self.edits[key] = edit
        self.use_view = QPushButton("Phase-plane view", self)
        self.use_view.setObjectName("basins_use_view")
        self.use_view.setToolTip("Take the region the phase plane shows now")
        self.use_view.setVisible(view_range is not None)
        self.use_view.clicked.connect(self.take_view)
        self.product = self.subscribe("basins", self._done, self._failed)
        self.compute_row(self.product, "Compute", "Compute the basins (it runs in the background)", self.compute,
                         self._cancelled)
        self.legend = QLabel(self)
        self.legend.setObjectName("basins_legend")
        self.legend.setWordWrap(True)
        self.legend.setTextFormat(Qt.TextFormat.RichText)
        self.status.setText("Set the grid and the region, then press Compute.")

        grid = QGridLayout()
        for row, column, text in ((0, 0, "x₀ from"), (0, 2, "to"), (1, 0, "v₀ from"), (1, 2, "to"),
                                  (2, 0, "Grid")):
            grid.addWidget(QLabel(text, self), row, column)
        grid.addWidget(self.edits["x_from"], 0, 1)
        grid.addWidget(self.edits["x_to"], 0, 3)
        grid.addWidget(self.edits["v_from"], 1, 1)
        grid.addWidget(self.edits["v_to"], 1, 3)
        grid.addWidget(self.grid, 2, 1)
        grid.addWidget(self.use_view, 2, 2, 1, 2)
        grid.setColumnStretch(1, 1)
        grid.setColumnStretch(3, 1)
        self.body.addWidget(self.legend)
        self.body.addLayout(grid)
        self.body.addWidget(self.row)
        self.body.addWidget(self.status)

        self.bindings = autoconnect(self, self._state, BINDINGS)
        self._state.edited.connect(self._edited)
        settings = self._state.session.panels.basins
        region = (settings.x_range, settings.v_range)
        self.set_region(region if None not in region else self.default_region())
        self.set_theme(theme)

    # -- look ---------------------------------------------------------------
    def restyle(self) -> None:
        self._draw()

    # -- the region -------------------------------------------------------------
    def default_region(self) -> Range:
        """The phase plane's view when known, else a box around the start (folded to ±π for a pendulum)."""
        if self._view_range is not None:
            try:
                (x0, x1), (v0, v1) = self._view_range()
                if x1 - x0 > 1e-6 * max(1.0, abs(x0)) and v1 - v0 > 1e-6 * max(1.0, abs(v0)):
                    return (float(x0), float(x1)), (float(v0), float(v1))
            except (TypeError, ValueError):
                pass
        run = self._state.run
        x_half = max(2.0, 1.5 * abs(run.x0))
        v_half = max(2.0, 1.5 * abs(run.v0))
        if angle_wrap(self._state.oscillator) is not None:
            return (-np.pi, np.pi), (-v_half, v_half)
        return (-x_half, x_half), (-v_half, v_half)

    def set_region(self, region: Range) -> None:
        (x0, x1), (v0, v1) = region
        for key, value in (("x_from", x0), ("x_to", x1), ("v_from", v0), ("v_to", v1)):
            self.edits[key].setText(f"{value:.4g}")

    def take_view(self) -> None:
        if self._view_range is not None:
            self.set_region(self.default_region())

    # -- computing ------------------------------------------------------------
    def compute(self) -> bool:
        """Start the basins for the inputs shown; False (with the reason in the status) if they are not valid."""
        try:
            xlim = read_range(self.edits["x_from"], self.edits["x_to"], "Range of x₀")
            ylim = read_range(self.edits["v_from"], self.edits["v_to"], "Range of v₀")
        except ValueError as error:
            self.status.setText(f"{error}.")
            return False
        osc = self._state.oscillator
        if osc.is_driven and not osc.omega > 0:
            self.status.setText("A driven system's basins are those of the map once per driving period 2π/ω: "
                                "set ω > 0 first.")
            return False
        try:  # the state's own check, so the reason shows here and not only in the window's banner
            dataclasses.replace(self._state.session.panels.basins, x_range=xlim, v_range=ylim)
        except ValueError as error:
            self.status.setText(f"Not computed: {error}.")
            return False
        if not self._state.set_panel("basins", x_range=xlim, v_range=ylim, grid=self.grid.value()):
            return False
        n = self._state.session.panels.basins.grid
        self.engine.compute_once("basins", (xlim, ylim))
        self.image.setOpacity(PENDING_OPACITY if self.result is not None else 1.0)
        self.status.setText(f"Computing {n} × {n} starts…"
                            + (" (faded: the previous picture)" if self.result is not None else ""))
        return True

    def close_down(self) -> None:
        """Closed: the picture and its grid of labels go (a 500 × 500 one holds several MB)."""
        self.engine.drop("basins", forget=True)
        self.result = None
        self.image.clear()
        self.markers.setData([])
        self._draw()
        self.status.setText("Set the grid and the region, then press Compute.")

    def _cancelled(self) -> None:
        self._fade()
        self.status.setText("Cancelled: the picture on screen (if any) is the previous one.")

    def _done(self, result: Result) -> None:
        self.result = result.value
        self._draw()
        labels = self.result.labels
        found = len(self.result.attractors)
        undecided = float(np.mean(labels < 0)) * 100
        self.status.setText(f"{labels.shape[0]} × {labels.shape[1]} starts: {found} attractor(s), "
                            f"{undecided:.0f} % undecided. Click the picture to seed that start in the phase plane.")
        self._edited(frozenset({"oscillator"}))

    def _failed(self, message: str) -> None:
        self._fade()
        self.status.setText(f"Could not compute the basins: {error_text(message)}")

    def _edited(self, fields: frozenset[str]) -> None:
        if "oscillator" not in fields:
            return
        self._fade()
        if self.result is not None and not self.engine.is_current("basins") and not self.row.busy:
            self.status.setText("Faded: the oscillator changed since this picture was computed. "
                                "Press Compute to redo it.")

    def _fade(self) -> None:
        current = self.result is None or self.engine.is_current("basins")
        opacity = 1.0 if current else PENDING_OPACITY
        self.image.setOpacity(opacity)
        self.markers.setOpacity(opacity)

    # -- drawing ----------------------------------------------------------------
    def _draw(self) -> None:
        result = self.result
        if result is None:
            self.legend.setText("")
            self.legend.setVisible(False)
            return
        count = len(result.attractors)
        table = colour_table(self.theme, count)
        # Column-major image: index [j, i] is x[j], v[i]; label −1 (undecided) is row 0 of the table.
        self.image.setImage((result.labels + 1).T.astype(np.int32), lut=table, levels=(0, len(table)),
                            autoLevels=False)
        xs, vs = result.x, result.v
        dx = (xs[-1] - xs[0]) / max(len(xs) - 1, 1)
        dv = (vs[-1] - vs[0]) / max(len(vs) - 1, 1)
        self.image.setRect(QRectF(xs[0] - dx / 2, vs[0] - dv / 2, dx * len(xs), dv * len(vs)))
        self._draw_markers()
        self._draw_legend()
        self.plot.setRange(xRange=(xs[0] - dx / 2, xs[-1] + dx / 2), yRange=(vs[0] - dv / 2, vs[-1] + dv / 2),
                           padding=0)
        self._fade()

    def _draw_markers(self) -> None:
        """Each periodic attractor's points as rings in its colour; a chaotic one's sample as small dots."""
        result = self.result
        colours = attractor_colours(self.theme)
        spots = []
        for number, orbit in enumerate(result.orbits):
            colour = colours[number % len(colours)]
            periodic = result.periods[number] > 0
            for x, v in np.asarray(orbit).reshape(-1, 2)[:400]:
                if np.isfinite(x) and np.isfinite(v):
                    spots.append({"pos": (float(x), float(v)), "size": 12 if periodic else 3,
                                  "brush": pg.mkBrush(colour if periodic else self.theme.foreground),
                                  "pen": pg.mkPen(self.theme.foreground if periodic else None, width=2),
                                  "symbol": "o"})
        self.markers.setData(spots)

    def _draw_legend(self) -> None:
        result = self.result
        colours = attractor_colours(self.theme)
        total = result.labels.size
        lines = []
        for number, period in enumerate(result.periods):
            share = 100.0 * np.count_nonzero(result.labels == number) / total
            x, v = result.attractors[number]
            lines.append(f"<span style='color:{colours[number % len(colours)]}'>■</span> "
                         f"{attractor_name(int(period), result.driven)} near ({x:.3g}, {v:.3g}): {share:.0f} %")
        undecided = 100.0 * np.count_nonzero(result.labels < 0) / total
        if undecided > 0 or not lines:
            lines.append(f"<span style='color:{undecided_colour(self.theme)}'>■</span> undecided (ran away or not "
                         f"settled by t = {result.t_end:.4g} s): {undecided:.0f} %")
        self.legend.setText("<br>".join(lines))
        self.legend.setVisible(True)

    # -- a click seeds the phase plane ------------------------------------------
    def seed_at(self, x: float, v: float) -> bool:
        """Start a seed at (x, v) in the phase plane; False when there is no phase plane to seed."""
        if self._seed is None:
            return False
        if not self._seed(x, v):
            self.status.setText(f"The seed at ({short_number(x)}, {short_number(v)}) was refused: see the message "
                                "above the plots.")
            return False
        self.status.setText(f"Seed at (x₀, v₀) = ({short_number(x)}, {short_number(v)}) added to the phase plane.")
        return True
