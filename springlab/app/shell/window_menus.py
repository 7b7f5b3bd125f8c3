"""The window's menus: the core entries, and the declared menus and actions features add.

File ▸ Quit, Edit (undo, redo, the seeds), Presets, View (reset, zoom, full
screen, theme, the docks' toggles) and Help ▸ About are the window's own; a
feature's ``Menu`` goes before Help and each ``Action`` into its menu before
the first entry it names (``springlab.app.shell.declared``). Every action is
the window's, so its shortcut works wherever the focus is in the window.
"""

from __future__ import annotations

from collections.abc import Callable

from PySide6.QtGui import QAction, QActionGroup, QKeySequence
from PySide6.QtWidgets import QMainWindow, QMenu

from springlab.app.drawing.theme import THEMES
from springlab.app.shell.declared import Action, Menu, inject
from springlab.app.shell.dock_toggles import dock_toggle
from springlab.app.shell.history_actions import bind_checkable, history_actions
from springlab.app.state.presets import PRESETS, Preset

__all__ = ["CORE_ACTIONS", "make_action", "build_menus", "add_menu", "add_declared_menu", "add_declared_action",
           "declared_action", "injected", "apply_preset"]


def make_action(window: QMainWindow, text: str, slot, shortcut=None, tip: str = "", name: str = "") -> QAction:
    """A window-wide action with shortcut(s), tooltip, status tip and objectName."""
    action = QAction(text, window)
    if shortcut is not None:
        shortcuts = shortcut if isinstance(shortcut, list) else [shortcut]
        action.setShortcuts([QKeySequence(s) for s in shortcuts])
    action.setStatusTip(tip)
    action.setToolTip(tip or text)
    if name:
        action.setObjectName(name)
    action.triggered.connect(slot)
    window.addAction(action)
    return action


#: The window's own entries. Each callback is given what it names (``declared.inject``): the state, the seeds, a
#: window part, or the window as ``parent`` for what only the window does (close, full screen, a dialog).
CORE_ACTIONS = {action.name: action for action in (
    Action("quit", "&Quit", lambda parent: parent.close(), "file", "Ctrl+Q", "Close SpringLab"),
    Action("clear_seeds", "&Clear seeds", lambda seeds: seeds.clear(), "edit", "Ctrl+Shift+Delete",
           "Remove every seeded trajectory (undoable)"),
    Action("delete_seed", "&Delete seed", lambda seeds: seeds.remove_selected(), "edit", (),
           "Delete the selected seed"),
    Action("reset_view", "&Reset view", lambda frames: frames.reset_views(), "view", "Ctrl+R",
           "Return both plots to automatic ranges"),
    # Ctrl+= first: the menu shows the first key, the one pressed without Shift, as the docs write it.
    Action("zoom_in", "Zoom &in", lambda zoom: zoom.step(+1), "view", ("Ctrl+=", QKeySequence.StandardKey.ZoomIn),
           "Larger text for the projector"),
    Action("zoom_out", "Zoom &out", lambda zoom: zoom.step(-1), "view", QKeySequence.StandardKey.ZoomOut,
           "Smaller text"),
    Action("zoom_reset", "&Actual size", lambda zoom: zoom.request(1.0), "view", "Ctrl+0", "Text at its normal size"),
    Action("full_screen", "&Full screen", lambda parent: parent.toggle_full_screen(), "view", "F11",
           "Toggle full screen"),
    Action("about", "&About SpringLab", lambda parent: parent.show_about(), "help", (), "Version and credits"),
)}


def apply_preset(state, frames, preset: Preset) -> None:
    """Switch to a preset: its parameters, laws and run settings (one undo step), and views fitted to it."""
    state.apply_preset(preset)
    frames.reset_views()


def build_menus(window: QMainWindow) -> dict[str, QAction]:
    """The core menus, kept as ``window.menus`` by key; returns the theme actions, by theme name.

    Also keeps ``window.quit_action`` and ``window.panels_separator``, the View
    separator that the side panels' toggles follow (and the bottom panels'
    precede). A theme entry's check mark is the state's ``display.theme``
    (``WindowTheme`` sets it); choosing one writes the state.
    """
    w, bar = window, window.menuBar()
    core = {name: declared_action(w, declared) for name, declared in CORE_ACTIONS.items()}
    file_menu = bar.addMenu("&File")
    w.quit_action = core["quit"]
    file_menu.addAction(w.quit_action)

    edit = bar.addMenu("&Edit")
    for action in history_actions(w.state.history, w):
        w.addAction(action)
        edit.addAction(action)
    edit.addSeparator()
    edit.addActions([core["clear_seeds"], core["delete_seed"]])

    presets = bar.addMenu("&Presets")
    for number, preset in enumerate(PRESETS, start=1):
        presets.addAction(make_action(w, preset.name, injected(w, lambda state, frames, p=preset: apply_preset(
            state, frames, p)), f"Ctrl+{number}", preset.description, f"preset_{number}"))

    view = bar.addMenu("&View")
    view.addAction(core["reset_view"])
    view.addSeparator()
    view.addActions([core["zoom_in"], core["zoom_out"], core["zoom_reset"]])
    view.addSeparator()
    view.addAction(core["full_screen"])
    themes = view.addMenu("&Theme")
    group = QActionGroup(w)
    theme_actions: dict[str, QAction] = {}
    for name in THEMES:
        action = make_action(w, name.capitalize(), injected(w, lambda state, n=name: state.set_display(theme=n)),
                             tip=f"{name.capitalize()} plot background", name=f"theme_{name}")
        action.setCheckable(True)
        action.setChecked(name == w.state.display.theme)
        group.addAction(action)
        themes.addAction(action)
        theme_actions[name] = action
    view.addAction(dock_toggle(w.state, w.parameter_dock, "parameters"))
    view.addAction(dock_toggle(w.state, w.seed_dock, "seeds"))
    w.panels_separator = view.addSeparator()

    help_menu = bar.addMenu("&Help")
    w.menus = {"file": file_menu, "edit": edit, "presets": presets, "view": view, "help": help_menu}
    help_menu.addAction(core["about"])
    return theme_actions


def injected(window: QMainWindow, callback: Callable[..., object]) -> Callable[..., object]:
    """A slot that calls ``callback`` with what its parameters name (``window.providers()``, read when it runs)."""
    return lambda *_: inject(callback, window.providers())


def declared_action(window: QMainWindow, declared: Action) -> QAction:
    """The window-wide ``action_<name>`` of a declared action, not yet in a menu.

    A checkable action's check is the state's flag (``bind_checkable``); the
    others call their callback with what it names (``window.providers()``).
    """
    shortcuts = list(declared.shortcut) if isinstance(declared.shortcut, tuple) else [declared.shortcut]
    shortcuts = [s for s in shortcuts if s] or None
    name = f"action_{declared.name}"
    if declared.checkable:
        action = make_action(window, declared.text, lambda _=False: None, shortcuts, declared.tip, name)
        bind_checkable(action, window.state, declared.state_field)
    else:
        action = make_action(window, declared.text, lambda _=False, d=declared: inject(d.trigger, window.providers()),
                             shortcuts, declared.tip, name)
    return action


def add_menu(window: QMainWindow, title: str) -> QMenu:
    """A new top-level menu, placed before Help."""
    menu = window.menuBar().addMenu(title)
    window.menuBar().insertMenu(window.menus["help"].menuAction(), menu)
    return menu


def add_declared_menu(window: QMainWindow, declared: Menu) -> QMenu:
    """A declared top-level menu, before Help."""
    menu = add_menu(window, declared.title)
    menu.setObjectName(f"menu_{declared.key}")
    window.menus[declared.key] = menu
    return menu


def add_declared_action(window: QMainWindow, declared: Action) -> QAction:
    """Put a declared action in its menu, before the first entry it names that exists, with its shortcut(s)."""
    action = declared_action(window, declared)
    menu = window.menus[declared.menu]
    names = {a.objectName(): a for a in menu.actions()}
    anchor = next((names[f"action_{name}"] for name in declared.before if f"action_{name}" in names), None)
    menu.insertAction(anchor, action)
    if declared.separator_after:
        menu.insertSeparator(anchor)
    return action
