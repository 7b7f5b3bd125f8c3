"""Panels and actions declared as data; the window assembles them.

A feature module (``springlab.app.shell.features``) says what it adds with
``MENUS``, ``PANELS`` and ``ACTIONS`` and, for behaviour that needs more, an
``install`` that returns the feature's controller (or ``None``). The window
builds each declared panel in a dock when the dock is first shown, puts each
action in its menu with its shortcut, and keeps the controllers in
``window.features``; no feature sets attributes on the window or replaces
its methods.

Callbacks, panel builds and ``install`` name what they need by their
parameters, and the window passes just that (``inject``): ``state`` (the one
state), ``seeds``, ``engine``, ``theme`` (the current one), the window's
parts ``frames``, ``zoom`` and ``workspaces``, a feature's controller by the
feature's name (``demo``, ``exports``, ``sessions``…), or ``parent`` (the
window as a widget: a dialog's parent, its title and geometry). A checkable
action names a true/false state field (``state_field``): its check is read
from the state and toggling it writes the state, so the action holds no
truth of its own.
"""

from __future__ import annotations

import inspect
from collections.abc import Callable, Mapping
from dataclasses import dataclass

from PySide6.QtGui import QKeySequence
from PySide6.QtWidgets import QWidget

__all__ = ["Menu", "Panel", "Action", "MENUS", "inject"]

#: The window's top-level menus, by key, in the order of the menu bar.
MENUS = ("file", "edit", "presets", "view", "help")
#: Where a declared panel's dock goes.
PANEL_AREAS = ("right", "bottom", "left", "top")


@dataclass(frozen=True)
class Menu:
    """A top-level menu a feature adds, placed before Help; its actions name it by ``key``."""

    key: str
    title: str


@dataclass(frozen=True)
class Panel:
    """A dock the window assembles; the dock is ``<name>_dock``.

    ``area`` says where: ``"right"``, a side panel tabbed with the others and
    hidden until opened from View (its toggle ``action_<name>``, see
    ``side_dock``); ``"bottom"``, a panel tabbed with the other bottom docks
    and shown, the first in front (its toggle ``action_show_<name>_dock`` in
    View and in ``menu``, see ``bottom_dock``). The panel is built when the
    dock is first shown or ``window.panel(name)`` first asks for it, or, if
    not ``lazy``, as soon as every feature is installed. ``build`` is given
    what its parameters name (see ``inject``), never the window. ``"left"``
    and ``"top"`` are the window's own docks (``window_layout.CORE_PANELS``:
    the parameters, the seeds, the readout), built with the window from it.
    """

    name: str
    title: str
    build: Callable[..., QWidget]
    action_text: str = ""
    shortcut: str = ""
    tip: str = ""
    area: str = "right"
    #: A menu (by key) that lists the dock's toggle besides View.
    menu: str | None = None
    lazy: bool = True

    @property
    def toggle(self) -> str:
        """The name of the dock's View toggle, as ``window.action`` takes it (without ``action_``)."""
        return self.name if self.area == "right" else f"show_{self.name}_dock"

    def __post_init__(self) -> None:
        if self.area not in PANEL_AREAS:
            raise ValueError(f"panel {self.name!r}: area {self.area!r} is not one of {', '.join(PANEL_AREAS)}")


@dataclass(frozen=True)
class Action:
    """A menu entry with a shortcut; objectName ``action_<name>``.

    ``trigger`` runs when it is chosen, given what its parameters name (see
    ``inject``). A checkable action has a ``state_field`` instead: the dotted
    path of the flag in the state its check shows and sets. ``before`` names
    actions (by ``name``) to put this one in front of, the first that exists
    in the menu; without one the entry goes at the end.
    """

    name: str
    text: str
    trigger: Callable[..., object] | None
    menu: str
    #: A key sequence ("Ctrl+E"), a platform's standard key, or several.
    shortcut: str | QKeySequence.StandardKey | tuple[str | QKeySequence.StandardKey, ...] = ()
    tip: str = ""
    before: tuple[str, ...] = ()
    separator_after: bool = False
    state_field: str | None = None

    @property
    def checkable(self) -> bool:
        return self.state_field is not None


def inject(callback: Callable[..., object], providers: Mapping[str, object]) -> object:
    """Call ``callback`` with the providers its parameters name; a name no provider has is a ``LookupError``.

    A parameter with a default keeps it (a callback made in a loop binds its item that way).
    """
    parameters = inspect.signature(callback).parameters.values()
    names = [p.name for p in parameters if p.default is inspect.Parameter.empty]
    missing = [name for name in names if name not in providers]
    if missing:
        raise LookupError(f"{getattr(callback, '__qualname__', callback)} asks for {', '.join(missing)}; "
                          f"an action may ask for {', '.join(sorted(providers))}")
    return callback(**{name: providers[name] for name in names})
