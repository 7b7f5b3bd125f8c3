"""Optional window features: each module here has ``install(window)``.

Every module in this package is installed into each ``MainWindow``, in name
order, after the core panels and menus exist. A feature adds its own docks,
actions (``window.make_action``) and menu entries (``window.menus[...]``,
``window.add_menu``) and may follow ``window.redrawn``; the core window
needs no edit to gain one.
"""

from __future__ import annotations

import importlib
import pkgutil

__all__ = ["install_features"]


def install_features(window) -> None:
    for info in sorted(pkgutil.iter_modules(__path__), key=lambda m: m.name):
        module = importlib.import_module(f"{__name__}.{info.name}")
        module.install(window)
