"""Keep a lesson running when a slot raises: log the error, tell the user once, carry on.

PySide6 hands an exception raised inside a slot (or a Qt virtual method) to
``sys.excepthook`` and then returns to the event loop, so the window already
survives; what the default hook does not do is tell anyone but the terminal.
``ErrorGuard`` replaces the hook: every error is logged with its traceback
(``logging``, logger ``springlab``), the window's status bar says so, and the
first occurrence of each distinct error (same type, same place in the code)
opens a non-modal message box with the details for a bug report. Errors from
worker threads are routed to the GUI thread by a queued signal.
"""

from __future__ import annotations

import logging
import sys
import threading
import traceback
from collections import Counter
from types import TracebackType

from PySide6.QtCore import QObject, Qt, QThread, QTimer, Signal
from PySide6.QtWidgets import QApplication, QMainWindow, QMessageBox, QWidget

__all__ = ["ErrorGuard", "install_error_guard", "stop_application"]

logger = logging.getLogger("springlab")

#: At most this many error boxes are open at once; further errors go to the log and status bar only.
MAX_OPEN_BOXES = 3

#: Longest error summary in the status bar and the box (the details hold the full traceback).
MAX_SUMMARY = 300

ErrorKey = tuple[str, tuple[tuple[str, int], ...]]


def error_key(exc_type: type[BaseException], tb: TracebackType | None) -> ErrorKey:
    """What makes two errors "the same": their type and the code locations they passed through.

    The message is left out on purpose: one bug raising with different
    numbers in its message (a count, a time) is still one bug, shown once.
    """
    places = tuple((frame.filename, frame.lineno or 0) for frame in traceback.extract_tb(tb))
    return f"{exc_type.__module__}.{exc_type.__qualname__}", places


def _open(box: QMessageBox) -> bool:
    """Whether a box is still on screen (a closed one deletes itself)."""
    try:
        return box.isVisible()
    except RuntimeError:  # its C++ side is gone
        return False


class ErrorGuard(QObject):
    """An exception hook that logs, tells the user once per distinct error, and lets the session go on."""

    #: (summary, details, key, first time) of an error, delivered in the GUI thread.
    reported = Signal(str, str, object, bool)

    def __init__(self, window: QWidget | None = None, parent: QObject | None = None) -> None:
        super().__init__(parent if parent is not None else window)
        self.setObjectName("error_guard")
        self.window = window
        self.counts: Counter[ErrorKey] = Counter()
        self.boxes: list[QMessageBox] = []
        self._previous_hook = None
        self._previous_thread_hook = None
        self._showing = False
        self.reported.connect(self._show, Qt.ConnectionType.QueuedConnection)

    # -- installing ---------------------------------------------------------
    def install(self) -> ErrorGuard:
        """Become ``sys.excepthook`` (and ``threading.excepthook``) until ``uninstall``."""
        if self._previous_hook is None:
            self._previous_hook, sys.excepthook = sys.excepthook, self.handle
            self._previous_thread_hook, threading.excepthook = threading.excepthook, self._handle_thread
        return self

    def uninstall(self) -> None:
        """Put the hooks back as they were."""
        if self._previous_hook is not None:
            sys.excepthook, threading.excepthook = self._previous_hook, self._previous_thread_hook
            self._previous_hook = self._previous_thread_hook = None

    @property
    def installed(self) -> bool:
        return sys.excepthook == self.handle

    # -- handling -------------------------------------------------------------
    def handle(self, exc_type: type[BaseException], exc: BaseException, tb: TracebackType | None) -> None:
        """The hook: log the error, count it, and queue the user's notice for the GUI thread."""
        if issubclass(exc_type, (KeyboardInterrupt, SystemExit)):
            stop_application(exc_type, exc, tb)
            return
        try:
            logger.error("Unhandled error (the session continues): %s: %s", exc_type.__name__, exc,
                         exc_info=(exc_type, exc, tb))
            key = error_key(exc_type, tb)
            self.counts[key] += 1
            summary = f"{exc_type.__name__}: {exc}" if str(exc) else exc_type.__name__
            if len(summary) > MAX_SUMMARY:  # a message can hold a whole array; the details keep all of it
                summary = summary[:MAX_SUMMARY - 1] + "…"
            details = "".join(traceback.format_exception(exc_type, exc, tb))
            self.reported.emit(summary, details, key, self.counts[key] == 1)
        except Exception:  # the hook itself must never raise: fall back to the default printout
            sys.__excepthook__(exc_type, exc, tb)

    def _handle_thread(self, args: threading.ExceptHookArgs) -> None:
        if args.exc_value is None:
            return
        self.handle(args.exc_type, args.exc_value, args.exc_traceback)

    def _show(self, summary: str, details: str, key: ErrorKey, first: bool) -> None:
        if self._showing:  # an error while showing an error: the log has it
            return
        self._showing = True
        try:
            count = self.counts[key]
            window = self._target_window()
            if isinstance(window, QMainWindow):
                again = f" (×{count})" if count > 1 else ""
                window.statusBar().showMessage(f"Internal error{again}: {summary} — details in the log", 10000)
            self.boxes = [box for box in self.boxes if _open(box)]
            if first and len(self.boxes) < MAX_OPEN_BOXES:
                self.boxes.append(self._box(summary, details, window))
        finally:
            self._showing = False

    def _target_window(self) -> QWidget | None:
        """The guarded window, or (installed before any window existed) the main window on screen."""
        if self.window is not None:
            return self.window
        app = QApplication.instance()
        candidates = [app.activeWindow()] if app is not None else []
        candidates += QApplication.topLevelWidgets() if app is not None else []
        return next((w for w in candidates if isinstance(w, QMainWindow) and w.isVisible()), None)

    def _box(self, summary: str, details: str, window: QWidget | None) -> QMessageBox:
        box = QMessageBox(QMessageBox.Icon.Warning, "SpringLab: internal error",
                          f"Something went wrong inside SpringLab:\n{summary}",
                          QMessageBox.StandardButton.Close, window)
        box.setObjectName("error_box")
        box.setInformativeText("Your work is kept and SpringLab carries on. If this happens again it is "
                               "shown in the status bar only. For a bug report, copy the details below "
                               "and Help ▸ Diagnostics.")
        box.setDetailedText(details)
        box.setWindowModality(Qt.WindowModality.NonModal)
        box.setAttribute(Qt.WidgetAttribute.WA_DeleteOnClose)
        box.show()
        return box


def stop_application(exc_type: type[BaseException], exc: BaseException, tb: TracebackType | None) -> None:
    """A ``KeyboardInterrupt`` (Ctrl-C) or ``SystemExit`` raised in a slot: the application quits.

    Qt would otherwise return to its event loop as if nothing had happened; every running
    event loop ends and ``exec`` returns 130 for Ctrl-C or the exit's own status.
    """
    app = QApplication.instance()
    if app is None:
        sys.__excepthook__(exc_type, exc, tb)
        return
    if issubclass(exc_type, KeyboardInterrupt):
        status = 130
    else:
        code = exc.code if isinstance(exc, SystemExit) else 1
        status = code if isinstance(code, int) else (0 if code is None else 1)
    logger.info("%s in an event handler: quitting with status %d", exc_type.__name__, status)
    exit_when_looping(app, status)


def exit_when_looping(app: QApplication, status: int) -> None:
    """``app.exit(status)`` now if an event loop runs, else as soon as one does.

    ``exit`` does nothing outside ``exec``, and a slot can run there too: in
    ``processEvents`` while the window is built, before the app's loop starts.
    """
    if QThread.currentThread().loopLevel() > 0:
        app.exit(status)
    else:
        QTimer.singleShot(0, app, lambda: exit_when_looping(app, status))


def install_error_guard(window: QWidget | None = None) -> ErrorGuard:
    """Install a guard and return it; without ``window`` it reports to whichever main window is shown."""
    return ErrorGuard(window).install()
