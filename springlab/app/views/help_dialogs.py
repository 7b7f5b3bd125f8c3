"""The in-app guide and the About box, and the app icon.

The guide is written from the window itself wherever it can be: the controls'
help comes from the parameter specs and the widgets' tooltips, the keyboard
shortcuts are read from the window's actions, and the workspaces' layouts come
from their definitions (the window passes them in, as rows), so the guide
stays true when a feature adds a command, a shortcut changes or a workspace
is laid out anew.
"""

from __future__ import annotations

import html
import platform
from collections.abc import Sequence

from PySide6.QtGui import QAction, QGuiApplication, QKeySequence
from PySide6.QtWidgets import QDialog, QDialogButtonBox, QMenu, QMessageBox, QTextBrowser, QVBoxLayout, QWidget

import springlab
from springlab.app.drawing.icon import app_icon
from springlab.app.state.specs import OSCILLATOR_SPECS, RUN_SPECS
from springlab.model.schemes import SCHEMES

__all__ = ["app_icon", "shortcut_table", "guide_html", "about_html", "GuideDialog", "show_guide", "show_about"]


def _plain(text: str) -> str:
    """Menu text without mnemonics or the trailing ellipsis' ambiguity."""
    return text.replace("&&", "\0").replace("&", "").replace("\0", "&")


def _keys(action: QAction) -> str:
    return ", ".join(s.toString(QKeySequence.SequenceFormat.NativeText) for s in action.shortcuts() if not s.isEmpty())


def _walk(menu: QMenu, path: str, seen: set[int], rows: list[tuple[str, str, str]]) -> None:
    for action in menu.actions():
        if action.isSeparator():
            continue
        if action.menu() is not None:
            _walk(action.menu(), f"{path} ▸ {_plain(action.text())}", seen, rows)
            continue
        keys = _keys(action)
        if keys and id(action) not in seen:
            seen.add(id(action))
            rows.append((path, _plain(action.text()), keys))


def shortcut_table(window) -> list[tuple[str, str, str]]:
    """(menu, command, keys) of every action of ``window`` that has a shortcut, in menu order."""
    rows: list[tuple[str, str, str]] = []
    seen: set[int] = set()
    for top in window.menuBar().actions():
        if top.menu() is not None:
            _walk(top.menu(), _plain(top.text()), seen, rows)
    for action in window.actions():
        keys = _keys(action)
        if keys and id(action) not in seen and action.text():
            seen.add(id(action))
            rows.append(("Window", _plain(action.text()), keys))
    return rows


def _row(*cells: str, header: bool = False) -> str:
    tag = "th" if header else "td"
    return "<tr>" + "".join(f"<{tag} align='left'>{cell}</{tag}>" for cell in cells) + "</tr>"


def _key_of(window, name: str) -> str:
    """The first shortcut of the window's action ``name`` as its menu shows it, or "" if it has none."""
    action = window.findChild(QAction, name)
    keys = _keys(action).split(", ")[0] if action is not None else ""
    return f" ({html.escape(keys)})" if keys else ""


def guide_html(window, workspaces: Sequence[tuple[str, str, str]] = ()) -> str:
    """The guide as HTML: workspaces, controls, seeding, sessions and exports, and the current shortcuts.

    ``workspaces``: (title, keys, layout as HTML) of each workspace, in the order of the View menu.
    """
    e = html.escape
    parts = [
        "<h2>SpringLab guide</h2>",
        "<p>SpringLab integrates <i>m·x″ = F(t) − b(v) − k(x)</i> in time and shows the motion twice: "
        "as <b>x(t)</b> and in the <b>phase plane</b> (velocity v against position x) with its direction "
        "field. Every change redraws at once. Where each view goes is the workspace's choice.</p>",
    ]
    if workspaces:
        parts += ["<h3>Workspaces</h3><p>The toolbar and View ▸ Workspace arrange the window for a lesson; "
                  "each fits a 1024 × 768 projector.</p><table cellspacing='6'>",
                  _row("Workspace", "Keys", "Layout", header=True)]
        parts += [_row(f"<b>{e(title)}</b>", e(keys), layout) for title, keys, layout in workspaces]
        parts.append("</table>")
    parts += [
        "<h3>Parameters</h3><table cellspacing='6'>",
        _row("Control", "What it does", header=True),
    ]
    shown = getattr(getattr(window, "parameter_panel", None), "specs", {})  # the ω slider's scale follows ω₀
    for spec in OSCILLATOR_SPECS + RUN_SPECS:
        parts.append(_row(f"<b>{e(spec.label)}</b>", e(shown.get(spec.name, spec).tooltip)))
    schemes = "; ".join(f"<b>{e(s.label)}</b> (order {s.order}): {e(s.description)}" for s in SCHEMES.values())
    parts.append(_row("<b>Scheme</b>", schemes))
    parts.append("</table><p>Drag a slider or type in a box; the slider covers the usual range, "
                 "the box accepts more.</p>")
    parts += ["<h3>Phase-plane options</h3><table cellspacing='6'>"]
    controls = window.phase_controls
    for widget in controls.findChildren(QWidget):
        tip = widget.toolTip()
        name = getattr(widget, "text", None)
        label = name() if callable(name) and name() else widget.objectName().replace("_", " ")
        if tip and label:
            parts.append(_row(f"<b>{e(_plain(label))}</b>", e(tip)))
    parts.append("</table>")
    parts += [
        "<h3>Seeding trajectories</h3><ul>",
        "<li><b>Click</b> in the phase plane: a new trajectory starts exactly there, in its own colour, "
        "forward in time (the Seeds panel chooses forward, backward or both).</li>",
        "<li><b>Shift+click</b>: integrate both forward and backward.</li>",
        "<li><b>Drag</b> pans, the <b>wheel</b> zooms; View ▸ Reset view returns to automatic ranges.</li>",
        "<li>The <b>Seeds</b> panel lists every seed: tick to show or hide, double-click x₀ or v₀ to edit, "
        "Delete removes the selected one; type (x₀, v₀) and press Add for an exact start. "
        "Undo and redo cover additions, edits and removals.</li>",
        "<li>Seeds follow the sliders: change a parameter and every trajectory is recomputed.</li>",
        "</ul>",
        "<h3>Undo, workspaces and instruments</h3><ul>",
        f"<li><b>Edit ▸ Undo</b>{_key_of(window, 'action_undo')} and <b>Redo</b>{_key_of(window, 'action_redo')} "
        "cover every parameter, law, run setting, preset and seed, in one history; a slider drag is one step "
        "and a formula is one step when it is applied (Enter, leaving its field, or a named law). "
        "The look (theme, zoom, ranges) is not undone.</li>",
        "<li>In the <b>animation</b>, drag the mass (or the pendulum's bob) to set x₀; Shift+drag sets v₀. "
        "<b>File ▸ Record animation</b> saves it (with the plots, if chosen) as MP4 or GIF.</li>",
        "<li><b>Measure</b> on x(t): click peaks to read the period, amplitude, logarithmic decrement and "
        "damping ratio. The resonance explorer shows the phase lag under the amplitude.</li>",
        "<li>View ▸ <b>Orbit diagram</b>, <b>Basins of attraction</b> and <b>Spectrum and Lyapunov exponent</b>: "
        "the route to chaos, which start ends where (click to seed it), and the frequencies in x(t).</li>",
        "</ul>",
        "<h3>Sessions and figures</h3><ul>",
        "<li><b>File ▸ Save</b> writes a <code>.springlab.json</code> session: parameters, laws, run settings, "
        "seeds with their colours, view ranges and panel choices. <b>Open</b> checks every field and refuses "
        "a damaged file without changing what you have. Unsaved work is autosaved every few seconds and "
        "offered back after a crash.</li>",
        "<li><b>File ▸ Export image</b> saves the window or one plot as PNG at a chosen size "
        "(1920 × 1080 for slides) or SVG; <b>Export data</b> saves t, x, v of every trajectory as CSV. "
        "<b>Edit ▸ Copy</b> puts a plot on the clipboard.</li>",
        "<li>From a terminal: <code>springlab --help</code>; "
        "<code>springlab export --preset resonance --png fig.png --size 1920x1080</code> draws a figure "
        "without opening a window.</li></ul>",
        "<h3>Keyboard shortcuts</h3><table cellspacing='6'>",
        _row("Keys", "Command", "Menu", header=True),
    ]
    for menu, command, keys in shortcut_table(window):
        parts.append(_row(f"<b>{e(keys)}</b>", e(command), e(menu)))
    parts.append("</table>")
    return "\n".join(parts)


def about_html() -> str:
    """Version and credits, with the versions of the libraries underneath (for bug reports)."""
    import numba
    import numpy
    import pyqtgraph
    import PySide6
    from PySide6.QtCore import qVersion

    return (
        f"<h3>SpringLab {springlab.__version__}</h3>"
        "<p>Explore the spring-mass-damper: damping, driving, resonance and the phase plane.</p>"
        "<p>After Engineering Computations, module 3, lesson 4. MIT licence.</p>"
        f"<p><small>Python {platform.python_version()} · Qt {qVersion()} · PySide6 {PySide6.__version__} · "
        f"pyqtgraph {pyqtgraph.__version__} · NumPy {numpy.__version__} · Numba {numba.__version__}</small></p>"
    )


class GuideDialog(QDialog):
    """A non-modal window with the guide, rebuilt each time it is shown so the shortcuts are current."""

    def __init__(self, window) -> None:
        super().__init__(window)
        #: (title, keys, layout) of each workspace, as ``guide_html`` takes them.
        self.workspaces: Sequence[tuple[str, str, str]] = ()
        self.setObjectName("guide_dialog")
        self.setWindowTitle("SpringLab guide")
        self._window = window
        self.browser = QTextBrowser(self)
        self.browser.setObjectName("guide_text")
        self.browser.setOpenExternalLinks(False)
        buttons = QDialogButtonBox(QDialogButtonBox.StandardButton.Close, self)
        buttons.rejected.connect(self.reject)  # Close and Escape both reject: the dialog hides, kept for next time
        layout = QVBoxLayout(self)
        layout.addWidget(self.browser)
        layout.addWidget(buttons)
        self.resize(760, 640)

    def refresh(self) -> None:
        self.browser.setHtml(guide_html(self._window, self.workspaces))


def show_guide(window, workspaces: Sequence[tuple[str, str, str]] | None = None) -> GuideDialog:
    """Show the guide (one per window, rebuilt so its shortcut table is current) without blocking the window.

    ``workspaces`` as for ``guide_html``; without them the dialog keeps those it was last given.
    """
    dialog = window.findChild(GuideDialog, "guide_dialog")
    if dialog is None:
        dialog = GuideDialog(window)
    if workspaces is not None:
        dialog.workspaces = tuple(workspaces)
    dialog.refresh()
    dialog.show()
    if QGuiApplication.platformName() not in ("offscreen", "minimal"):  # no window stack: raise_() only warns
        dialog.raise_()
    return dialog


def show_about(window) -> None:
    """The About box with the library versions, for bug reports."""
    box = QMessageBox(window)
    box.setWindowTitle("About SpringLab")
    box.setText(about_html())
    box.setIconPixmap(app_icon().pixmap(96, 96))
    box.setStandardButtons(QMessageBox.StandardButton.Ok)
    box.setEscapeButton(QMessageBox.StandardButton.Ok)  # Escape closes it like OK
    box.exec()
