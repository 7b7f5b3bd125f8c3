"""Themes: distinct seed colours (ΔE), colour families kept across themes, the whole window themed, the legend."""

from __future__ import annotations

import itertools

import numpy as np
import pytest
from gui import settle
from PySide6.QtGui import QColor, QPalette
from PySide6.QtWidgets import QApplication, QLineEdit

from springlab.app.drawing.plot_style import apply_font_size
from springlab.app.drawing.theme import SEED_FAMILIES, THEMES
from springlab.app.files.session_file import APP_LIMITS
from springlab.app.views.phase_legend import MAX_HEIGHT_SHARE
from springlab.app.views.phase_panel import PhasePlot
from springlab.app.views.seed_layer import seed_colour, seed_dash

MIN_DELTA_E = 20.0
MAX_HUE_SPREAD = 40.0


def srgb_to_lab(colours: list[str]) -> np.ndarray:
    """CIELAB (D65) of hex sRGB colours, one row each."""
    rgb = np.array([[int(c[i:i + 2], 16) for i in (1, 3, 5)] for c in colours], dtype=float) / 255.0
    linear = np.where(rgb <= 0.04045, rgb / 12.92, ((rgb + 0.055) / 1.055) ** 2.4)
    to_xyz = np.array([[0.4124564, 0.3575761, 0.1804375],
                       [0.2126729, 0.7151522, 0.0721750],
                       [0.0193339, 0.1191920, 0.9503041]])
    xyz = linear @ to_xyz.T / np.array([0.95047, 1.0, 1.08883])
    delta = 6 / 29
    f = np.where(xyz > delta ** 3, np.cbrt(xyz), xyz / (3 * delta ** 2) + 4 / 29)
    return np.stack([116 * f[:, 1] - 16, 500 * (f[:, 0] - f[:, 1]), 200 * (f[:, 1] - f[:, 2])], axis=1)


def delta_e(first: list[str], second: list[str]) -> np.ndarray:
    """CIE76 colour differences, ``first`` by ``second``."""
    return np.linalg.norm(srgb_to_lab(first)[:, None, :] - srgb_to_lab(second)[None, :, :], axis=2)


def hue_angle(colour: str) -> float:
    _, a, b = srgb_to_lab([colour])[0]
    return float(np.degrees(np.arctan2(b, a)) % 360)


@pytest.fixture
def themed_window(window):
    yield window
    window.set_theme("light")  # the palette belongs to the application: leave it as the next test expects


def test_the_lab_conversion_matches_published_values():
    # sRGB white, black and primaries (D65), as tabulated by Lindbloom.
    lab = srgb_to_lab(["#FFFFFF", "#000000", "#FF0000", "#0000FF"])
    np.testing.assert_allclose(lab[0], [100.0, 0.0, 0.0], atol=0.01)
    np.testing.assert_allclose(lab[1], [0.0, 0.0, 0.0], atol=0.01)
    np.testing.assert_allclose(lab[2], [53.24, 80.09, 67.20], atol=0.05)
    np.testing.assert_allclose(lab[3], [32.30, 79.19, -107.86], atol=0.05)


@pytest.mark.parametrize("name", list(THEMES))
def test_every_seed_colour_is_far_from_everything_else(name):
    theme = THEMES[name]
    seeds = list(theme.seed_colours)
    assert len(seeds) >= 8 and len(set(seeds)) == len(seeds)
    between = delta_e(seeds, seeds)
    for i, j in itertools.combinations(range(len(seeds)), 2):
        assert between[i, j] >= MIN_DELTA_E, (name, seeds[i], seeds[j], between[i, j])
    # The equilibrium markers are drawn in the foreground colour (filled, or outlined on the background).
    others = {"main curve": theme.main_curve, "equilibria": theme.foreground, "background": theme.background}
    against = delta_e(seeds, list(others.values()))
    for i, seed in enumerate(seeds):
        for j, what in enumerate(others):
            assert against[i, j] >= MIN_DELTA_E, (name, seed, what, against[i, j])
    assert delta_e([theme.main_curve], [theme.foreground, theme.background]).min() >= MIN_DELTA_E


def test_a_slot_keeps_its_colour_family_in_every_theme():
    assert all(len(theme.seed_colours) == len(SEED_FAMILIES) for theme in THEMES.values())
    for slot in range(len(SEED_FAMILIES)):
        hues = [hue_angle(theme.seed_colours[slot]) for theme in THEMES.values()]
        for first, second in itertools.combinations(hues, 2):
            spread = abs((first - second + 180) % 360 - 180)
            assert spread < MAX_HUE_SPREAD, (SEED_FAMILIES[slot], hues)
    main_hues = [hue_angle(theme.main_curve) for theme in THEMES.values()]
    assert max(main_hues) - min(main_hues) < MAX_HUE_SPREAD


@pytest.mark.parametrize("name", list(THEMES))
def test_eight_seeds_get_eight_solid_colours_then_dashes(name):
    theme = THEMES[name]
    colours = [seed_colour(theme, style).name().upper() for style in range(8)]
    assert colours == [c.upper() for c in theme.seed_colours]
    assert {seed_dash(theme, style) for style in range(8)} == {seed_dash(theme, 0)}
    assert seed_colour(theme, 8) == seed_colour(theme, 0) and seed_dash(theme, 8) != seed_dash(theme, 0)


def test_the_theme_colours_the_whole_window(themed_window):
    window = themed_window
    editor = window.findChild(QLineEdit)
    assert editor is not None
    seen = {}
    for name in THEMES:
        window.set_theme(name)
        palette = QApplication.palette()
        assert QApplication.style().name().lower() == "fusion"
        assert palette.color(QPalette.ColorRole.Window) == QColor(THEMES[name].window.window)
        assert palette.color(QPalette.ColorRole.ToolTipBase) == QColor(THEMES[name].window.tooltip_base)
        disabled = palette.color(QPalette.ColorGroup.Disabled, QPalette.ColorRole.Text)
        assert disabled == QColor(THEMES[name].window.disabled_text)
        seen[name] = (palette.color(QPalette.ColorRole.Window), editor.palette().color(QPalette.ColorRole.Base))
        assert window.findChild(type(window.phase_plot), "phase_plot").backgroundBrush().color() == \
            QColor(THEMES[name].background)
    assert seen["light"][0] != seen["dark"][0]
    assert seen["light"][1] != seen["dark"][1]
    assert seen["dark"][0].lightnessF() < 0.2 and seen["light"][0].lightnessF() > 0.8


def test_the_theme_menu_offers_every_theme_and_checks_the_current_one(themed_window):
    window = themed_window
    actions = {action.objectName(): action for action in window.actions()}
    for name in THEMES:
        assert f"theme_{name}" in actions
    actions["theme_projector"].trigger()
    assert window.theme is THEMES["projector"] and actions["theme_projector"].isChecked()
    assert not actions["theme_light"].isChecked()


def _median_lightness(image, widget, window) -> float:
    """Median lightness of a grid of pixels across the visible part of ``widget`` in a grab of ``window``."""
    shown = widget.visibleRegion().boundingRect()
    assert shown.width() > 50 and shown.height() > 50
    origin = widget.mapTo(window, shown.topLeft())
    values = []
    for fx, fy in itertools.product(np.linspace(0.05, 0.95, 7), np.linspace(0.05, 0.95, 9)):
        x, y = int(origin.x() + fx * shown.width()), int(origin.y() + fy * shown.height())
        values.append(QColor(image.pixel(x, y)).lightnessF())
    return float(np.median(values))


def test_a_screenshot_in_the_dark_theme_has_a_dark_parameter_panel(qtbot, themed_window):
    window = themed_window
    window.set_theme("dark")
    settle(qtbot, window)
    dark = window.grab().toImage()
    assert _median_lightness(dark, window.parameter_panel, window) < 0.25
    assert _median_lightness(dark, window.seed_panel, window) < 0.25
    window.set_theme("light")
    settle(qtbot, window)
    light = window.grab().toImage()
    assert _median_lightness(light, window.parameter_panel, window) > 0.75


def test_the_legend_lists_exactly_what_is_drawn(qtbot, themed_window):
    window = themed_window
    legend, controls = window.phase_plot.overlay_legend, window.phase_controls
    window.state.update(k=-1.0, b=0.0)  # one saddle at the origin, with its manifolds
    for box, value in ((controls.nullcline_box, False), (controls.equilibria_box, False),
                       (controls.manifold_box, False)):
        box.setChecked(value)
    settle(qtbot, window)
    assert legend.names() == [] and not legend.isVisible()
    controls.nullcline_box.setChecked(True)
    settle(qtbot, window)
    assert legend.names() == ["x-nullcline", "v-nullcline"] and legend.isVisible()
    controls.equilibria_box.setChecked(True)
    settle(qtbot, window)
    assert legend.names() == ["x-nullcline", "v-nullcline", "saddle"]
    controls.manifold_box.setChecked(True)
    settle(qtbot, window)
    assert legend.names() == ["x-nullcline", "v-nullcline", "stable manifold", "unstable manifold", "saddle"]
    controls.nullcline_box.setChecked(False)
    settle(qtbot, window)
    assert legend.names() == ["stable manifold", "unstable manifold", "saddle"]
    window.state.update(k=1.0, b=0.3)  # a stable spiral: no saddle, so no manifolds to draw
    settle(qtbot, window)
    assert legend.names() == ["stable equilibrium"]
    window.state.update(b=0.0)
    settle(qtbot, window)
    assert legend.names() == ["centre"]


def test_the_legend_sits_above_the_data_and_follows_theme_and_zoom(qtbot, themed_window):
    window = themed_window
    plot = window.phase_plot
    window.state.update(k=-1.0, b=0.0)  # a saddle: all five kinds of entry at once
    for box in (window.phase_controls.nullcline_box, window.phase_controls.equilibria_box,
                window.phase_controls.manifold_box):
        box.setChecked(True)
    settle(qtbot, window)
    assert len(plot.overlay_legend.names()) == 5
    view, item = plot.getPlotItem().getViewBox(), plot.getPlotItem()

    def assert_outside_the_data() -> None:
        legend_box = plot.overlay_legend.sceneBoundingRect()
        assert legend_box.height() > 0
        assert legend_box.bottom() <= view.sceneBoundingRect().top() + 1  # above the data area
        assert legend_box.right() <= item.sceneBoundingRect().right() + 1  # wrapped, not cut off
        assert item.sceneBoundingRect().right() <= plot.width() + 1

    assert_outside_the_data()
    apply_font_size(plot, 22.0)  # what the presentation zoom asks of every plot at 2×
    assert_outside_the_data()
    share = plot.overlay_legend.sceneBoundingRect().height() / item.sceneBoundingRect().height()
    assert share <= MAX_HEIGHT_SHARE + 0.01  # in a small plot the text gives way to the data
    apply_font_size(plot, 11.0)

    roomy = PhasePlot(THEMES["light"])  # a plot with room: the legend follows the zoom in full
    qtbot.addWidget(roomy)
    roomy.resize(760, 700)
    roomy.show()
    qtbot.waitExposed(roomy)
    apply_font_size(roomy, 11.0)
    roomy.overlay_legend.set_entries(plot.legend_entries())
    before = roomy.overlay_legend.point_size, roomy.overlay_legend.sceneBoundingRect().height()
    apply_font_size(roomy, 22.0)
    assert roomy.overlay_legend.point_size == pytest.approx(2 * before[0], rel=0.05)
    assert roomy.overlay_legend.sceneBoundingRect().height() > 1.5 * before[1]
    for name in THEMES:
        window.set_theme(name)
        assert plot.overlay_legend.text_colour == QColor(THEMES[name].foreground)


def test_sessions_accept_every_theme():
    assert APP_LIMITS.themes == tuple(THEMES)
    assert "projector" in APP_LIMITS.themes
