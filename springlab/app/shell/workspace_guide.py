"""The guide's words for each workspace, written from its definition so they cannot disagree with the layout.

A workspace (``workspaces.WORKSPACES``) says which views go in the left
column, the central splitter, the right column and the bottom area, in
order; the sentence here walks them in that order, left to right and top to
bottom, with the docks' own titles and the keys of the workspace's action.
"""

from __future__ import annotations

from collections.abc import Callable

from PySide6.QtCore import Qt
from PySide6.QtGui import QKeySequence
from PySide6.QtWidgets import QDockWidget, QWidget

from springlab.app.shell.workspaces import WORKSPACES, Workspace, dock_widgets

__all__ = ["CENTRAL_NAMES", "panel_names", "layout_sentence", "workspace_rows"]

#: What the guide calls the plots of the central splitter.
CENTRAL_NAMES = {"phase": "the phase plane", "time": "x(t)"}


def panel_names(window) -> dict[str, str]:
    """The guide's name of every view a workspace can place, by its key: docks by their titles."""
    names = dict(CENTRAL_NAMES)
    for key, dock in dock_widgets(window).items():
        names[key] = dock.windowTitle().replace("&", "")
    return names


def _listed(names: list[str]) -> str:
    return names[0] if len(names) == 1 else f"{', '.join(names[:-1])} and {names[-1]}"


def _column(names: list[str]) -> str:
    """Views stacked top to bottom."""
    return " above ".join(names)


def _owner(window, object_name: str, names: dict[str, str]) -> str:
    """The name of the view or dock that holds the widget called ``object_name``."""
    widget = window.findChild(QWidget, object_name)
    central = {window.time_plot: "time", window.phase_area: "phase"}
    docks = {dock: key for key, dock in dock_widgets(window).items()}
    while widget is not None:
        if widget in central:
            return names[central[widget]]
        if isinstance(widget, QDockWidget) and widget in docks:
            return names[docks[widget]]
        widget = widget.parentWidget()
    # A panel not built yet (its dock is lazy): its views are named after their dock's key, ``resonance_plot``.
    return names.get(object_name.rsplit("_", 1)[0], object_name)


def layout_sentence(workspace: Workspace, names: dict[str, str], main: str = "",
                    mark: Callable[[str], str] = str) -> str:
    """Where ``workspace`` puts each of its views, in the order it lays them out; ``main``: the largest view.

    ``mark`` writes a view's name (bold in the guide's HTML, so that a title with a comma reads as one).
    """

    def named(keys: tuple[str, ...]) -> list[str]:
        return [mark(names[key]) for key in keys if key in names]

    central = named(workspace.central)
    across = workspace.central_orientation == Qt.Orientation.Horizontal
    columns = []
    if named(workspace.left):
        columns.append(_column(named(workspace.left)))
    columns += central if across else [_column(central)]
    right = named(workspace.right)
    if right:
        tabs = named(workspace.right_tabs)
        behind = f", with {_listed(tabs)} in tabs behind it" if tabs else ""
        columns.append(_column(right) + behind)
    sentence = f"Left to right: {'; '.join(columns)}."
    bottom = named(workspace.bottom)
    if bottom:
        where = "Along the whole bottom" if workspace.bottom_full_width else "Below the plots"
        sentence += f" {where}, left to right: {'; '.join(bottom)}."
    if main:
        sentence += f" The largest is {mark(main)}."
    return sentence


def _keys(window, workspace: Workspace) -> str:
    action = getattr(window, "workspace_actions", {}).get(workspace.key)
    sequences = action.shortcuts() if action is not None else [QKeySequence(s) for s in workspace.shortcuts]
    return " or ".join(s.toString(QKeySequence.SequenceFormat.NativeText) for s in sequences if not s.isEmpty())


def workspace_rows(window, mark: Callable[[str], str] = str) -> list[tuple[str, str, str]]:
    """(title, keys, layout) of every workspace, for the guide; ``mark`` as for ``layout_sentence``."""
    names = panel_names(window)
    return [(w.title, _keys(window, w), layout_sentence(w, names, _owner(window, w.main, names), mark))
            for w in WORKSPACES]
