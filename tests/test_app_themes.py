"""Themes: distinct seed colours (ΔE), colour families kept across themes, the whole window themed, the legend."""

from __future__ import annotations

import itertools

import numpy as np
import pytest
from gui import settle
from PySide6.QtGui import QColor, QPalette
from PySide6.QtWidgets import QApplication, QLineEdit, QStyle, QStyleOptionButton

from springlab.app.drawing.indicator_style import ThemedStyle
from springlab.app.drawing.plot_style import apply_font_size
from springlab.app.drawing.theme import SEED_FAMILIES, THEMES
from springlab.app.files.session_file import APP_LIMITS
from springlab.app.views.phase_legend import MAX_HEIGHT_SHARE
from springlab.app.views.phase_panel import PhasePlot
from springlab.app.views.seed_layer import seed_colour, seed_dash

MIN_DELTA_E = 20.0
#: Most a colour family's hue (CIELAB) may differ between two themes [°]: the orange seed stays orange.
MAX_HUE_SPREAD = 10.0
#: Least colour difference between two seeds as someone with each colour-vision deficiency sees them.
MIN_CVD_DELTA_E = 10.0
#: Least contrast ratio (WCAG 2) of text against its background in the projector theme, and of a check box's
#: outline against the window in every theme.
PROJECTOR_TEXT_CONTRAST = 7.0
OUTLINE_CONTRAST = 3.0
#: Machado, Oliveira & Fernandes (2009), severity 1, applied to linear sRGB.
CVD = {
    "protanopia": [[0.152286, 1.052583, -0.204868], [0.114503, 0.786281, 0.099216], [-0.003882, -0.048116, 1.051998]],
    "deuteranopia": [[0.367322, 0.860646, -0.227968], [0.280085, 0.672501, 0.047413], [-0.011820, 0.042940, 0.968881]],
    "tritanopia": [[1.255528, -0.076749, -0.178779], [-0.078411, 0.930809, 0.147602], [0.004733, 0.691367, 0.303900]],
}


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


def linear_rgb(colours: list[str]) -> np.ndarray:
    rgb = np.array([[int(c[i:i + 2], 16) for i in (1, 3, 5)] for c in colours], dtype=float) / 255.0
    return np.where(rgb <= 0.04045, rgb / 12.92, ((rgb + 0.055) / 1.055) ** 2.4)


def contrast(first: str, second: str) -> float:
    """WCAG 2 contrast ratio of two hex colours (1 to 21)."""
    lum = linear_rgb([first, second]) @ np.array([0.2126, 0.7152, 0.0722])
    high, low = max(lum), min(lum)
    return float((high + 0.05) / (low + 0.05))


def simulated(colours: list[str], matrix) -> list[str]:
    """The colours as seen with a colour-vision deficiency (``matrix`` from ``CVD``), as hex."""
    seen = np.clip(linear_rgb(colours) @ np.array(matrix).T, 0, 1)
    srgb = np.where(seen <= 0.0031308, 12.92 * seen, 1.055 * seen ** (1 / 2.4) - 0.055)
    return ["#" + "".join(f"{round(v * 255):02X}" for v in row) for row in srgb]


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


def hue_spreads() -> dict[str, float]:
    """The largest hue difference between two themes [°], for each seed family and the main curve."""
    colours = {family: [theme.seed_colours[slot] for theme in THEMES.values()]
               for slot, family in enumerate(SEED_FAMILIES)}
    colours["main curve"] = [theme.main_curve for theme in THEMES.values()]
    return {family: max(abs((hue_angle(a) - hue_angle(b) + 180) % 360 - 180)
                        for a, b in itertools.combinations(found, 2)) for family, found in colours.items()}


def test_a_slot_keeps_its_hue_in_every_theme():
    assert all(len(theme.seed_colours) == len(SEED_FAMILIES) for theme in THEMES.values())
    spreads = hue_spreads()
    assert all(spread <= MAX_HUE_SPREAD for spread in spreads.values()), spreads
    # The projector's vermilion was Tol's red (42° against the light theme's 56°): it must not come back.
    assert spreads["vermilion"] < 5.0, spreads


def test_hue_angles_match_published_values():
    # CIELAB hue of sRGB red and blue (Lindbloom): atan2(b*, a*).
    assert hue_angle("#FF0000") == pytest.approx(40.0, abs=0.1)
    assert hue_angle("#0000FF") == pytest.approx(306.3, abs=0.1)


@pytest.mark.parametrize("name", list(THEMES))
def test_the_seeds_stay_apart_with_every_colour_vision_deficiency(name):
    seeds = list(THEMES[name].seed_colours)
    for kind, matrix in CVD.items():
        seen = simulated(seeds, matrix)
        between = delta_e(seen, seen)
        for i, j in itertools.combinations(range(len(seeds)), 2):
            assert between[i, j] >= MIN_CVD_DELTA_E, (name, kind, seeds[i], seeds[j], between[i, j])


def test_contrast_matches_published_values():
    assert contrast("#000000", "#FFFFFF") == pytest.approx(21.0)
    assert contrast("#777777", "#FFFFFF") == pytest.approx(4.48, abs=0.01)  # the WCAG threshold grey


def text_pairs(theme) -> dict[str, tuple[str, str]]:
    """Every text colour of ``theme`` with the background it is drawn on."""
    w = theme.window
    return {"plot text": (theme.foreground, theme.background), "window text": (w.window_text, w.window),
            "editor text": (w.text, w.base), "alternate rows": (w.text, w.alternate_base),
            "button text": (w.button_text, w.button), "selection": (w.highlighted_text, w.highlight),
            "tooltip": (w.tooltip_text, w.tooltip_base), "placeholder": (w.placeholder, w.base),
            "disabled on window": (w.disabled_text, w.window), "disabled on a button": (w.disabled_text, w.button),
            "link": (w.link, w.base), "banner": (theme.banner, w.window), "banner on a plot": (theme.banner,
                                                                                             theme.background)}


def test_projector_text_has_at_least_7_to_1_contrast():
    ratios = {what: contrast(*pair) for what, pair in text_pairs(THEMES["projector"]).items()}
    assert all(ratio >= PROJECTOR_TEXT_CONTRAST for ratio in ratios.values()), ratios
    assert min(contrast(seed, THEMES["projector"].background) for seed in THEMES["projector"].seed_colours) >= 3.0


@pytest.mark.parametrize("name", list(THEMES))
def test_check_box_outlines_stand_out_from_the_window(name):
    theme = THEMES[name]
    assert contrast(theme.indicator_outline, theme.window.window) >= OUTLINE_CONTRAST
    assert contrast(theme.indicator_outline, theme.window.base) >= OUTLINE_CONTRAST


def test_projector_is_visibly_unlike_light():
    light, projector = THEMES["light"], THEMES["projector"]
    assert projector.line_weight >= 2 * light.line_weight and projector.point_scale >= 1.3 * light.point_scale
    assert contrast(projector.foreground, projector.background) > contrast(light.foreground, light.background)
    assert projector.field_alpha > light.field_alpha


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
        style = QApplication.style()
        assert isinstance(style, ThemedStyle) and style.baseStyle().name().lower() == "fusion"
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
    assert legend.names() == ["trajectory"] and legend.isVisible()  # the main curve, listed last
    controls.nullcline_box.setChecked(True)
    settle(qtbot, window)
    assert legend.names() == ["x-nullcline", "v-nullcline", "trajectory"] and legend.isVisible()
    controls.equilibria_box.setChecked(True)
    settle(qtbot, window)
    assert legend.names() == ["x-nullcline", "v-nullcline", "saddle", "trajectory"]
    controls.manifold_box.setChecked(True)
    settle(qtbot, window)
    assert legend.names() == ["x-nullcline", "v-nullcline", "stable manifold", "unstable manifold", "saddle",
                              "trajectory"]
    controls.nullcline_box.setChecked(False)
    settle(qtbot, window)
    assert legend.names() == ["stable manifold", "unstable manifold", "saddle", "trajectory"]
    window.state.update(k=1.0, b=0.3)  # a stable spiral: no saddle, so no manifolds to draw
    settle(qtbot, window)
    assert legend.names() == ["stable equilibrium", "trajectory"]
    window.state.update(b=0.0)
    settle(qtbot, window)
    assert legend.names() == ["centre", "trajectory"]


def test_the_legend_sits_above_the_data_and_follows_theme_and_zoom(qtbot, themed_window):
    window = themed_window
    plot = window.phase_plot
    window.state.update(k=-1.0, b=0.0)  # a saddle: all six kinds of entry at once
    for box in (window.phase_controls.nullcline_box, window.phase_controls.equilibria_box,
                window.phase_controls.manifold_box):
        box.setChecked(True)
    settle(qtbot, window)
    assert len(plot.overlay_legend.names()) == 6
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


def _indicator_contrast(box, colour: str) -> float:
    """The highest contrast against ``colour`` of a pixel in the check box's indicator (a grab of the box)."""
    option = QStyleOptionButton()
    box.initStyleOption(option)
    indicator = box.style().subElementRect(QStyle.SubElement.SE_CheckBoxIndicator, option, box)
    assert indicator.width() >= 8, indicator
    image = box.grab().toImage()
    best = 1.0
    for x in range(indicator.left(), indicator.right() + 1):
        for y in range(indicator.top(), indicator.bottom() + 1):
            best = max(best, contrast(QColor(image.pixel(x, y)).name(), colour))
    return best


@pytest.mark.parametrize("name", list(THEMES))
def test_an_unchecked_check_box_is_visible_in_every_theme(qtbot, themed_window, name):
    window = themed_window
    window.set_theme(name)
    box = window.phase_controls.manifold_box
    box.setChecked(False)
    settle(qtbot, window)
    assert _indicator_contrast(box, THEMES[name].window.window) >= OUTLINE_CONTRAST


def _ink(image, background: QColor) -> int:
    """Pixels of ``image`` that differ clearly from ``background``."""
    count = 0
    for x in range(0, image.width(), 2):
        for y in range(0, image.height(), 2):
            pixel = QColor(image.pixel(x, y))
            if abs(pixel.lightness() - background.lightness()) > 60:
                count += 1
    return count


def test_projector_draws_heavier_curves_and_field_and_larger_points(qtbot, themed_window):
    window = themed_window
    plot = window.phase_plot
    settle(qtbot, window)
    ink = {}
    for name in ("light", "projector"):
        window.set_theme(name)
        settle(qtbot, window)
        qtbot.wait(50)
        weight = THEMES[name].line_weight
        assert plot.trajectory.weight == weight and plot.field.weight == weight
        assert window.time_plot.curve.weight == weight
        ink[name] = (_ink(plot.grab().toImage(), QColor(THEMES[name].background)),
                     float(plot.start_marker.opts["size"]))
    assert ink["projector"][0] > 1.4 * ink["light"][0], ink
    assert ink["projector"][1] == pytest.approx(THEMES["projector"].point_scale * ink["light"][1]), ink
