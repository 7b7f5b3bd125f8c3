"""Panels and actions declared as data; the window assembles them.

A feature module (``springlab.app.shell.features``) says what it adds with
``MENUS``, ``PANELS`` and ``ACTIONS`` and, for behaviour that needs the window, an
``install(window)`` that returns the feature's controller (or ``None``). The
window builds each declared panel in a dock when the dock is first shown,
puts each action in its menu with its shortcut, and keeps the controllers in
``window.features``; no feature sets attributes on the window or replaces
its methods.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from PySide6.QtGui import QKeySequence
from PySide6.QtWidgets import QWidget

__all__ = ["Menu", "Panel", "Action", "MENUS"]

#: The window's top-level menus, by key, in the order of the menu bar.
MENUS = ("file", "edit", "presets", "view", "help")


@dataclass(frozen=True)
class Menu:
    """A top-level menu a feature adds, placed before Help; its actions name it by ``key``."""

    key: str
    title: str


@dataclass(frozen=True)
class Panel:
    """A dock on the right, tabbed with the other side panels and hidden until opened from View.

    ``build(window)`` makes the panel when the dock is first shown or
    ``window.panel(name)`` first asks for it. The dock is ``<name>_dock``,
    its View toggle ``action_<name>``.
    """

    name: str
    title: str
    build: Callable[[Any], QWidget]
    action_text: str
    shortcut: str
    tip: str


@dataclass(frozen=True)
class Action:
    """A menu entry with a shortcut; objectName ``action_<name>``.

    ``trigger(window)`` runs when it is chosen; a ``checkable`` action calls
    ``trigger(window, checked)`` whenever it is toggled, in code or by the user.
    ``before`` names actions (by ``name``) to put this one in front of, the
    first that exists in the menu; without one the entry goes at the end.
    """

    name: str
    text: str
    trigger: Callable[..., object]
    menu: str
    #: A key sequence ("Ctrl+E"), a platform's standard key, or several.
    shortcut: str | QKeySequence.StandardKey | tuple[str | QKeySequence.StandardKey, ...] = ()
    tip: str = ""
    before: tuple[str, ...] = ()
    separator_after: bool = False
    checkable: bool = False
    checked: bool = False
