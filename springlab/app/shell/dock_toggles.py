"""Each dock's View entry reads the state's ``display.docks``; the dock follows it, and it follows the dock.

Qt's own toggle action keeps its truth in the dock. Here the state names the
docks that are open (a dock tabbed behind another is open): an entry's check
mark is read from it, ticking an entry writes it, and a dock opened or closed
any other way (its close button, a workspace, an opened session) is written
back, so what the View menu says, what the state holds and what is on screen
never disagree. Which docks are open is how the window looks, not an undo step,
and the window's layout, which the app's settings keep (not a session file).
"""

from __future__ import annotations

from PySide6.QtCore import QEvent, QObject, QTimer, SignalInstance
from PySide6.QtGui import QAction
from PySide6.QtWidgets import QDockWidget

from springlab.app.state.simulation import SimulationState

__all__ = ["DockToggle", "dock_toggle", "keep_open_docks"]


class DockToggle(QObject):
    """The checkable View entry of one dock (``action``), bound to ``key`` in the state's ``display.docks``."""

    def __init__(self, state: SimulationState, dock: QDockWidget, key: str) -> None:
        super().__init__(dock)
        self._state = state
        self._dock = dock
        self.key = key
        self.action = action = QAction(dock.windowTitle(), dock)
        action.setCheckable(True)
        action.setChecked(not dock.isHidden())
        self._named = key in (state.display.docks or ())  # what the state said of this dock when last read
        action.triggered.connect(self._ticked)
        state.edited.connect(self._state_edited)
        dock.destroyed.connect(lambda: state.edited.disconnect(self._state_edited))
        dock.installEventFilter(self)

    def _ticked(self, checked: bool) -> None:
        """The user ticked the entry: the state says so, and the dock follows (to the front when opened)."""
        self._write(checked)
        if self._dock.isHidden() == checked:
            self._dock.setVisible(checked)
        self._show_check(checked)
        if checked:
            self._dock.raise_()

    def _state_edited(self, fields: frozenset[str]) -> None:
        if "display" in fields:
            self._follow_state()

    def _follow_state(self) -> None:
        """The state opened or closed this dock: the dock follows. Other edits leave it as it is.

        A dock shown or hidden while its window is not on screen gets no event, so the state can lag
        the screen until the window records it again (``keep_open_docks``); only a change of what the
        state says of this dock is an order to follow.
        """
        docks = self._state.display.docks
        if docks is None:  # not recorded yet: the screen is the truth
            return
        wanted, before = self.key in docks, self._named
        self._named = wanted
        if wanted == before:
            return
        if self._dock.isHidden() == wanted:
            self._dock.setVisible(wanted)
        self._show_check(wanted)

    def eventFilter(self, watched: QObject, event: QEvent) -> bool:
        """A dock opened or closed by anything but the entry (its close button, a workspace) tells the state."""
        if watched is self._dock and event.type() in (QEvent.Type.Show, QEvent.Type.Hide):
            if self._state.is_drawing:  # a draw only reads the state: write once it is done
                QTimer.singleShot(0, self, self._record_screen)
            else:
                self._record_screen()
        return False

    def _record_screen(self) -> None:
        opened = not self._dock.isHidden()  # hidden with its window, a dock is still open
        docks = self._state.display.docks
        if docks is not None and (self.key in docks) != opened:
            self._write(opened)
        self._show_check(opened)

    def _write(self, opened: bool) -> None:
        docks = set(self._state.display.docks or ())
        (docks.add if opened else docks.discard)(self.key)
        self._named = opened
        self._state.set_display(docks=tuple(sorted(docks)))

    def _show_check(self, opened: bool) -> None:
        if self.action.isChecked() != opened:
            self.action.setChecked(opened)


def dock_toggle(state: SimulationState, dock: QDockWidget, key: str) -> QAction:
    """The View entry of ``dock``, its check mark the state's (``display.docks`` naming ``key``)."""
    return DockToggle(state, dock, key).action


def keep_open_docks(state: SimulationState, docks: dict[str, QDockWidget], arranged: SignalInstance) -> None:
    """Write the docks open on screen into the state now (they all exist), after each ``arranged`` (a
    workspace applied, on screen or not yet), and after a session opens.

    An opened session is arranged as its workspace, which shows that
    workspace's docks. A value restored with docks named (a script's) opens
    those and closes the others; names of docks this window lacks are left out.
    """
    opened: list[tuple[str, ...] | None] = []

    def record_screen() -> None:
        state.set_display(docks=tuple(sorted(key for key, dock in docks.items() if not dock.isHidden())))

    def restored(session) -> None:
        opened[:] = [session.display.docks]

    def replaced() -> None:
        if not opened:
            return
        named = opened.pop()
        if named is None:
            record_screen()
        else:
            state.set_display(docks=tuple(key for key in named if key in docks))

    state.restored.connect(restored)
    state.replaced.connect(replaced)
    arranged.connect(lambda *_: record_screen())
    record_screen()
