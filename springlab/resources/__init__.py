"""SpringLab's packaged assets: the app icon as SVG and as PNGs of the usual sizes.

Generated from ``resources/springlab.svg`` by ``packaging/make_icons.py``;
read with ``importlib.resources`` so they are found in a wheel, an editable
install or a PyInstaller bundle alike. Plain bytes here, no Qt.
"""

from __future__ import annotations

from importlib.resources import files

__all__ = ["ICON_SIZES", "icon_png", "icon_svg"]

#: Pixel sizes of the PNG icons shipped.
ICON_SIZES = (16, 32, 48, 64, 128, 256)


def icon_png(size: int) -> bytes:
    """The PNG icon of ``size`` × ``size`` pixels (one of ``ICON_SIZES``)."""
    if size not in ICON_SIZES:
        raise ValueError(f"icon size must be one of {ICON_SIZES}; got {size!r}")
    return files(__name__).joinpath(f"springlab-{size}.png").read_bytes()


def icon_svg() -> bytes:
    return files(__name__).joinpath("springlab.svg").read_bytes()
