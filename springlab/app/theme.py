"""Plot themes readable on a projector, with colour-blind-safe curve colours.

Colours are from the Okabe-Ito palette, split per theme so that every curve
colour keeps contrast against that theme's background.
"""

from __future__ import annotations

from dataclasses import dataclass

__all__ = ["Theme", "THEMES", "LIGHT", "DARK"]


@dataclass(frozen=True)
class Theme:
    """Colours of one plot theme (hex strings)."""

    name: str
    background: str
    foreground: str
    field: str
    field_alpha: int
    main_curve: str
    seed_colours: tuple[str, ...]
    banner: str


LIGHT = Theme(
    name="light",
    background="#FFFFFF",
    foreground="#202020",
    field="#404040",
    field_alpha=150,
    main_curve="#0072B2",
    seed_colours=("#D55E00", "#009E73", "#CC79A7", "#E69F00", "#56B4E9", "#000000"),
    banner="#B00020",
)

DARK = Theme(
    name="dark",
    background="#111417",
    foreground="#E8E8E8",
    field="#C8C8C8",
    field_alpha=140,
    main_curve="#56B4E9",
    seed_colours=("#E69F00", "#009E73", "#F0E442", "#CC79A7", "#D55E00", "#FFFFFF"),
    banner="#FF6E6E",
)

THEMES: dict[str, Theme] = {LIGHT.name: LIGHT, DARK.name: DARK}
