"""The in-app guide says where each workspace puts its views, and the docs name the keys the menus show.

The guide's layout sentences are checked against the window itself: each
workspace is applied, its views are read off the screen in reading order
(the top band left to right, each column top to bottom, then the bottom
area), and the guide must name them in that order and call the largest the
largest. Every key README.md and docs/ write is one the window's action has,
and the key that action's menu entry shows is among those the file writes;
the guide's keys table has a row for every command whose menu entry shows a
key, with that key, and no row the menus lack.
"""

from __future__ import annotations

import html
import re
from pathlib import Path

import pytest
from gui import settle
from PySide6.QtCore import QPoint, QRect, Qt
from PySide6.QtGui import QAction, QKeySequence
from PySide6.QtWidgets import QGraphicsView, QTabBar

from springlab.app.shell.workspace_guide import CENTRAL_NAMES
from springlab.app.shell.workspaces import WORKSPACES, dock_widgets
from springlab.app.views.help_dialogs import GuideDialog, shortcut_table

ROOT = Path(__file__).resolve().parents[1]
DOCS = [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]
KEY = re.compile(r"(?<![\w+])((?:(?:Ctrl|Alt|Shift|Meta)\+)+(?:F\d{1,2}|[A-Za-z0-9=+\-])|F\d{1,2})(?![\w+])")
RANGE = re.compile(r"(?<![\w+])((?:Ctrl\+|Alt\+)F?|F)(\d{1,2}) ?(?:to|–) ?\1(\d{1,2})(?![\w+])")
#: A command in bold (after its menu, if any) and the keys in parentheses after it.
BOLD_WITH_KEYS = re.compile(r"\*\*(?:[^*]*▸ )?([^*]+?)\*\* \(([^)]+)\)")
NATIVE = QKeySequence.SequenceFormat.NativeText


def open_guide(window) -> GuideDialog:
    """The guide as Help ▸ SpringLab guide opens it."""
    window.findChild(QAction, "action_guide").trigger()
    return window.findChild(GuideDialog, "guide_dialog")


def rect_in(window, widget) -> QRect:
    return QRect(widget.mapTo(window, QPoint(0, 0)), widget.size())


def on_screen_order(window, workspace) -> list[str]:
    """The names of the workspace's views that are on screen, in reading order, from their geometry."""
    docks = dock_widgets(window)
    views = {"time": window.time_plot, "phase": window.phase_area}
    placed = []
    for key in (*workspace.left, *workspace.central, *workspace.right, *workspace.bottom):
        widget = views.get(key) or docks.get(key)
        if widget is None:
            continue
        assert widget.isVisible(), f"{workspace.key}: {key} is not shown"
        bottom = key in docks and window.dockWidgetArea(docks[key]) == Qt.DockWidgetArea.BottomDockWidgetArea
        rect = rect_in(window, widget)
        name = CENTRAL_NAMES[key] if key in views else docks[key].windowTitle()
        placed.append(((bottom, rect.left(), rect.top()), name))
    return [name for _place, name in sorted(placed)]


def largest_view(window) -> str:
    """The name of the dock or central view that holds the largest plot on screen."""
    docks = {dock: dock.windowTitle() for dock in dock_widgets(window).values()}
    central = {window.time_plot: CENTRAL_NAMES["time"], window.phase_area: CENTRAL_NAMES["phase"]}
    # A dock in a tab behind another stays "visible" to Qt, moved out of the window: such a plot is not on screen.
    views = [v for v in window.findChildren(QGraphicsView)
             if v.isVisible() and rect_in(window, v).intersects(window.rect())]
    widget = max(views, key=lambda v: v.width() * v.height())
    while widget not in docks and widget not in central:
        widget = widget.parentWidget()
    return docks.get(widget) or central[widget]


def tab_order(window, front) -> list[str]:
    """The titles of the tabs in the tab bar that holds ``front``, in order."""
    for bar in window.findChildren(QTabBar):
        titles = [bar.tabText(i) for i in range(bar.count())]
        if front.windowTitle() in titles and bar.isVisible():
            return titles
    return []


def positions(text: str, names: list[str]) -> list[int]:
    return [text.find(name) for name in names]


@pytest.mark.parametrize("workspace", WORKSPACES, ids=[w.key for w in WORKSPACES])
def test_the_guide_names_each_workspaces_views_in_the_order_it_lays_them_out(qtbot, window, workspace):
    window.workspace_actions[workspace.key].trigger()
    settle(qtbot, window)
    qtbot.wait(20)  # the workspace's second sizing pass
    order, largest_on_screen = on_screen_order(window, workspace), largest_view(window)
    dialog = open_guide(window)
    qtbot.addWidget(dialog)
    text = dialog.browser.toPlainText()
    row = next(r for r in dialog.workspaces if r[0] == workspace.title)
    sentence = html.unescape(re.sub(r"<[^>]+>", "", row[2]))
    assert sentence in text
    layout, _, largest = sentence.partition(" The largest is ")
    found = positions(layout, order)
    assert -1 not in found and found == sorted(found), (sentence, order)
    assert largest.rstrip(".") == largest_on_screen, (sentence, largest_on_screen)
    if workspace.right_tabs:
        front = dock_widgets(window)[workspace.right[0]]
        tabs = tab_order(window, front)
        behind = [t for t in tabs if t != front.windowTitle()]
        assert behind and positions(layout, behind) == sorted(positions(layout, behind)), (sentence, tabs)
        assert layout.find(front.windowTitle()) < min(positions(layout, behind))
    keys = [s.toString(NATIVE) for s in window.workspace_actions[workspace.key].shortcuts()]
    assert row[1] == " or ".join(keys) and all(k in text for k in keys)


def test_the_guide_puts_the_phase_plane_before_x_t_as_the_default_workspace_does(qtbot, window):
    window.workspace_actions["phase_plane"].trigger()
    dialog = open_guide(window)
    qtbot.addWidget(dialog)
    text = dialog.browser.toPlainText()
    assert "on the left" not in text.lower() and "on the right" not in text.lower()
    assert "Left to right: Parameters above Seeds; the phase plane; x(t)." in text


def actions_by_key(window) -> dict[str, list[QAction]]:
    found: dict[str, list[QAction]] = {}
    for action in window.findChildren(QAction):
        for sequence in action.shortcuts():
            found.setdefault(sequence.toString(NATIVE), []).append(action)
    return found


def keys_written(text: str) -> list[str]:
    """Every key a doc names, ranges ("F5 to F8", "Alt+1 to Alt+4") spelled out, mouse gestures left out."""
    keys = []
    for prefix, first, last in RANGE.findall(text):
        keys += [f"{prefix}{n}" for n in range(int(first), int(last) + 1)]
    keys += KEY.findall(text)
    return [QKeySequence(k).toString(NATIVE) for k in keys]


@pytest.mark.parametrize("doc", DOCS, ids=[p.name for p in DOCS])
def test_every_key_the_docs_name_is_the_actions_and_the_menus(window, doc):
    text = doc.read_text(encoding="utf-8")
    written = keys_written(text)
    by_key = actions_by_key(window)
    for key in written:
        assert key in by_key, f"{doc.name} names {key}, which no command has"
        for action in by_key[key]:
            shown = action.shortcut().toString(NATIVE)  # what its menu entry shows
            assert shown in written, f"{doc.name} names {key} for {action.text()!r}, whose menu shows {shown}"


def test_the_docs_tie_each_key_to_its_command(window):
    """A key written beside a command ("**Orbit diagram** (Ctrl+Shift+O)", a table row) is that command's."""
    commands = {}
    for action in window.findChildren(QAction):
        if action.shortcuts():
            commands[action.text().replace("&", "").rstrip("…").strip()] = action
    pairs = []
    for doc in DOCS:
        text = doc.read_text(encoding="utf-8")
        pairs += [(doc.name, name, keys) for name, keys in BOLD_WITH_KEYS.findall(text)]
        for line in text.splitlines():
            cells = [c.strip().strip("*") for c in line.strip().strip("|").split("|")]
            if line.startswith("|") and len(cells) > 1 and keys_written(cells[1]):
                pairs.append((doc.name, cells[0], cells[1]))
    tied = 0
    for name, command, keys in pairs:
        action = commands.get(command.rstrip("…").strip())
        if action is None or not keys_written(keys):
            continue
        has = {s.toString(NATIVE) for s in action.shortcuts()}
        assert set(keys_written(keys)) <= has, f"{name}: {command} ({keys}) but the command has {sorted(has)}"
        tied += 1
    assert tied >= 8  # the workspace tables and the panels' entries, at least


def test_the_view_menu_shows_ctrl_equals_for_zoom_in_as_the_docs_write_it(window):
    zoom_in = window.findChild(QAction, "action_zoom_in")
    assert zoom_in in window.menus["view"].actions()
    assert zoom_in.shortcut().toString(NATIVE) == QKeySequence("Ctrl+=").toString(NATIVE)
    assert QKeySequence(QKeySequence.StandardKey.ZoomIn) in zoom_in.shortcuts()  # Ctrl++ (the keypad) still zooms
    guide = (ROOT / "docs" / "guide.md").read_text(encoding="utf-8")
    assert "Ctrl+=" in guide and "Ctrl++" not in guide


def keys_table(text: str) -> dict[tuple[str, str], list[str]]:
    """The rows of a doc's ``## Keys`` table: (menu, command) to the keys written in backticks."""
    section = text.partition("\n## Keys\n")[2].split("\n## ")[0]
    rows = {}
    for line in section.splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if line.startswith("|") and len(cells) == 3 and "`" in cells[2]:
            keys = re.findall(r"`([^`]+)`", cells[2])
            rows[(cells[0], cells[1])] = [QKeySequence(k).toString(NATIVE) for k in keys]
    return rows


def test_the_guides_keys_table_names_the_key_each_menu_entry_shows_and_no_other(window):
    table = keys_table((ROOT / "docs" / "guide.md").read_text(encoding="utf-8"))
    assert len(table) >= 30
    menus = {(menu, command.rstrip("…")): keys.split(", ") for menu, command, keys in shortcut_table(window)}
    for (menu, command), keys in menus.items():
        written = table.get((menu, command))
        assert written, f"docs/guide.md's keys table has no row for {menu} ▸ {command} ({keys[0]})"
        assert written[0] == keys[0], f"{menu} ▸ {command}: the table writes {written}, the menu shows {keys[0]}"
        assert set(written) <= set(keys), f"{menu} ▸ {command}: the table writes {written}, the command has {keys}"
    assert set(table) <= set(menus), f"rows for commands no menu has: {sorted(set(table) - set(menus))}"
