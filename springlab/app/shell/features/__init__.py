"""Optional window features: each module here declares what it adds.

Every module in this package is assembled into each ``MainWindow``, in name
order, after the core panels and menus exist: its ``MENUS`` go before Help,
its ``ACTIONS`` become menu entries with shortcuts, its ``PANELS`` docks
built on first show (see ``springlab.app.shell.declared``), and its
``install``, if any, given what its parameters name (``declared.inject``), returns the
feature's controller, kept in
``window.features[<module name>]``. Once every feature is installed, the
panels declared not ``lazy`` are built. The core window needs no edit to
gain a feature.
"""

from __future__ import annotations

import importlib
import pkgutil

from springlab.app.shell.declared import inject

__all__ = ["install_features"]


def install_features(window) -> None:
    eager = []
    for info in sorted(pkgutil.iter_modules(__path__), key=lambda m: m.name):
        module = importlib.import_module(f"{__name__}.{info.name}")
        for menu in getattr(module, "MENUS", ()):
            window.add_declared_menu(menu)
        for action in getattr(module, "ACTIONS", ()):
            window.add_declared_action(action)
        for panel in getattr(module, "PANELS", ()):
            window.add_panel(panel)
            if not panel.lazy:
                eager.append(panel.name)
        install = getattr(module, "install", None)
        controller = inject(install, window.providers()) if install is not None else None
        if controller is not None:
            window.features[info.name] = controller
    for name in eager:  # their builds may ask for any feature's controller
        window.panel(name)
