"""Themes for the whole window and its plots: light, dark and a high-contrast projector theme.

A theme holds the plot colours and the window colours (applied as a QPalette
by ``springlab.app.drawing.palette``); this module is plain data and needs no Qt.

Seed colours come in eight colour families, one per palette slot, in the
same order in every theme, so a seed keeps its family when the theme changes;
each theme takes the variant of a family that reads on its background. The
hues are those of Okabe & Ito ("Color Universal Design", 2008) and of Paul
Tol's qualitative schemes (bright, vibrant, muted, high-contrast; "Colour
Schemes", SRON/EPS/TN/09-002), with lightness adjusted per theme where the
published colour is too close to the background, the main curve or another
seed. In every theme each seed colour is at least ΔE*ab 20 (CIE76) from every
other seed colour, the main curve, the equilibrium markers (the foreground)
and the background, and stays at least ΔE 10 from the others under simulated
protanopia, deuteranopia and tritanopia (Machado et al. 2009). A recorded
measurement is drawn in a magenta of its own, no seed's family, a
different one in each theme, at least ΔE 40 from every colour above in it.
"""

from __future__ import annotations

from dataclasses import dataclass

__all__ = ["Theme", "WindowColours", "THEMES", "LIGHT", "DARK", "PROJECTOR", "SEED_FAMILIES"]

#: The colour family of each seed palette slot, the same in every theme.
SEED_FAMILIES = ("vermilion", "bluish green", "reddish purple", "orange", "sky blue", "yellow", "violet", "green")


@dataclass(frozen=True)
class WindowColours:
    """The colours of the window's widgets (QPalette roles), hex strings."""

    window: str
    window_text: str
    base: str
    alternate_base: str
    text: str
    button: str
    button_text: str
    highlight: str
    highlighted_text: str
    tooltip_base: str
    tooltip_text: str
    disabled_text: str
    link: str
    placeholder: str


@dataclass(frozen=True)
class Theme:
    """Colours of one theme (hex strings): the plots' and, in ``window``, the widgets'."""

    name: str
    background: str
    foreground: str
    field: str
    field_alpha: int
    main_curve: str
    seed_colours: tuple[str, ...]
    banner: str
    window: WindowColours
    #: The points of a recorded measurement, the fit drawn through them and its residuals.
    measurement: str

    def __post_init__(self) -> None:
        if len(self.seed_colours) != len(SEED_FAMILIES):
            raise ValueError(f"theme {self.name!r}: one seed colour per family, {len(SEED_FAMILIES)} in all")


LIGHT = Theme(
    name="light",
    background="#FFFFFF",
    foreground="#202020",
    field="#404040",
    field_alpha=150,
    main_curve="#0072B2",  # Okabe-Ito blue
    # Okabe-Ito vermilion, bluish green, reddish purple, orange; sky blue darkened for white;
    # Tol muted olive (yellow on white), muted indigo; Tol green darkened.
    seed_colours=("#D55E00", "#009E73", "#CC79A7", "#E69F00", "#01BAE3", "#999933", "#332288", "#0D6600"),
    banner="#B00020",
    window=WindowColours(
        window="#F0F0F0", window_text="#202020", base="#FFFFFF", alternate_base="#F5F5F5", text="#202020",
        button="#E6E6E6", button_text="#202020", highlight="#0072B2", highlighted_text="#FFFFFF",
        tooltip_base="#FFFFF0", tooltip_text="#202020", disabled_text="#8C8C8C", link="#0072B2",
        placeholder="#6E6E6E",
    ),
    measurement="#CC00CC",
)

DARK = Theme(
    name="dark",
    background="#111417",
    foreground="#E8E8E8",
    field="#C8C8C8",
    field_alpha=140,
    main_curve="#77AADD",  # Tol light blue
    # Tol vibrant orange (a vermilion), Okabe-Ito bluish green, reddish purple, orange and yellow;
    # sky blue, violet and green lightened for the dark background.
    seed_colours=("#EE7733", "#009E73", "#CC79A7", "#E69F00", "#3AD4FF", "#F0E442", "#786DDD", "#62B64B"),
    banner="#FF6E6E",
    window=WindowColours(
        window="#1E2226", window_text="#E8E8E8", base="#15181B", alternate_base="#1B1F23", text="#E8E8E8",
        button="#2A2F35", button_text="#E8E8E8", highlight="#2F6FA8", highlighted_text="#FFFFFF",
        tooltip_base="#2A2F35", tooltip_text="#E8E8E8", disabled_text="#7D838A", link="#77AADD",
        placeholder="#8E949B",
    ),
    measurement="#FF40FF",  # lightened for the dark background
)

# A projector in a lit room washes out dark backgrounds and pale colours, so the projector theme
# is black on white, with every seed colour at least 3:1 in contrast against the white.
PROJECTOR = Theme(
    name="projector",
    background="#FFFFFF",
    foreground="#000000",
    field="#303030",
    field_alpha=170,
    main_curve="#004488",  # Tol high-contrast blue
    # Tol vibrant red (a vermilion), Okabe-Ito bluish green, Tol bright purple; orange darkened to a
    # brown; sky blue darkened; Tol muted olive and indigo; Tol green darkened.
    seed_colours=("#CC3311", "#009E73", "#AA3377", "#694000", "#057F9C", "#999933", "#332288", "#237E12"),
    banner="#B00020",
    window=WindowColours(
        window="#FFFFFF", window_text="#000000", base="#FFFFFF", alternate_base="#F0F0F0", text="#000000",
        button="#F0F0F0", button_text="#000000", highlight="#004488", highlighted_text="#FFFFFF",
        tooltip_base="#FFFFFF", tooltip_text="#000000", disabled_text="#5E5E5E", link="#004488",
        placeholder="#5E5E5E",
    ),
    measurement="#B800B8",  # darker for the projector's white: over 5:1 against it
)

THEMES: dict[str, Theme] = {LIGHT.name: LIGHT, DARK.name: DARK, PROJECTOR.name: PROJECTOR}
