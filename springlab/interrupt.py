"""Ctrl-C (SIGINT) and SIGTERM stop a Qt program within a second and leave no temporary file.

Python runs a signal handler only between two bytecodes of the main thread, so
while Qt's event loop waits, or a long C++ call (a 16k image, an encoder)
runs, Ctrl-C would wait too. ``install`` therefore has the C-level handler
write to a wake-up pipe (``signal.set_wakeup_fd``) read by a watcher thread,
which wakes the event loop (a queued Qt signal) so that the Python handler
runs at once and calls ``on_interrupt`` (quit the loop, cancel a job). If the
program has not ended ``GRACE_S`` after the signal (a C++ call that holds on),
the watcher removes every temporary file still registered (``temporary``) and
ends the process with the signal's exit status, 128 + its number.
"""

from __future__ import annotations

import contextlib
import os
import signal
import threading
import time
from collections.abc import Callable, Iterator

__all__ = ["GRACE_S", "Interrupts", "install", "install_for_commands", "temporary", "hold_temporary",
           "release_temporary", "interrupted", "stop_if_interrupted", "exit_now_if_interrupted"]

#: How long the program has to end by itself after a signal before the watcher ends it [s].
GRACE_S = 0.4
#: The signals handled: Ctrl-C, and the polite request to stop that ``kill`` sends.
SIGNALS = (signal.SIGINT, signal.SIGTERM)

_temporaries: set[str] = set()
_lock = threading.Lock()
_active: Interrupts | None = None
#: The signal that asked the program to stop (0: none), kept after the handlers are removed.
_received = 0


def hold_temporary(path: str | os.PathLike) -> None:
    """``path`` is a temporary file being written: an interrupt that ends the process removes it."""
    with _lock:
        _temporaries.add(os.fspath(path))


def release_temporary(path: str | os.PathLike) -> None:
    """``path`` is renamed into place or removed: no longer the interrupt's to remove."""
    with _lock:
        _temporaries.discard(os.fspath(path))


@contextlib.contextmanager
def temporary(path: str | os.PathLike) -> Iterator[None]:
    """Within the block, ``path`` is a temporary file that an interrupt which ends the process removes."""
    hold_temporary(path)
    try:
        yield
    finally:
        release_temporary(path)


def _remove_temporaries() -> None:
    with _lock:
        names = list(_temporaries)
    for name in names:
        with contextlib.suppress(OSError):
            os.unlink(name)


def interrupted() -> int:
    """The number of the signal that asked the program to stop, or 0."""
    return _received


def stop_if_interrupted() -> None:
    """Raise ``KeyboardInterrupt`` if a signal asked the program to stop: for long loops outside Qt's slots.

    The Python handler itself raises nothing, because it often runs inside a slot or a paint
    (pyqtgraph's items paint in Python), where Qt would swallow the exception.
    """
    if _received:
        raise KeyboardInterrupt


class Interrupts:
    """The installed handlers; ``uninstall`` puts back what was there (tests install and remove them)."""

    def __init__(self, on_interrupt: Callable[[int], None]) -> None:
        from PySide6.QtCore import QObject, Qt, Signal

        class _Waker(QObject):
            """Lives in the GUI thread: a queued emit from the watcher runs Python there, and so the handler."""

            woken = Signal()

        self.on_interrupt = on_interrupt
        self.signal = 0
        self._since: float | None = None
        self._finished = threading.Event()
        self._waker = _Waker()
        self._waker.woken.connect(lambda: None, Qt.ConnectionType.QueuedConnection)
        self._read, self._write = os.pipe()
        os.set_blocking(self._write, False)
        self._previous = {number: signal.getsignal(number) for number in SIGNALS}
        self._previous_fd = signal.set_wakeup_fd(self._write, warn_on_full_buffer=False)
        for number in SIGNALS:
            signal.signal(number, self._handle)
        self._watcher = threading.Thread(target=self._watch, name="springlab-interrupts", daemon=True)
        self._watcher.start()

    def _handle(self, number: int, _frame) -> None:
        """The Python handler, in the main thread: the first signal asks the program to stop."""
        global _received
        if self.signal:
            return
        self.signal = _received = number
        self.on_interrupt(number)

    def _watch(self) -> None:
        while not self._finished.is_set():
            try:
                data = os.read(self._read, 64)
            except OSError:
                return
            if not data or self._finished.is_set():
                return
            if not any(byte in SIGNALS for byte in data):
                continue
            self._waker.woken.emit()  # the GUI thread wakes and runs the Python handler
            deadline = time.monotonic() + GRACE_S
            while time.monotonic() < deadline and not self._finished.is_set():
                time.sleep(0.02)
            if not self._finished.is_set():
                _remove_temporaries()
                number = next(byte for byte in data if byte in SIGNALS)
                os.write(2, f"springlab: stopped by signal {signal.Signals(number).name}\n".encode())
                os._exit(128 + number)

    def uninstall(self) -> None:
        """Put the previous handlers back; the watcher ends."""
        global _active
        self._finished.set()
        signal.set_wakeup_fd(self._previous_fd)
        for number, handler in self._previous.items():
            signal.signal(number, handler)
        os.write(self._write, b"\0")  # wakes the watcher so that it sees it is finished
        self._watcher.join(timeout=1.0)
        for fd in (self._read, self._write):
            with contextlib.suppress(OSError):
                os.close(fd)
        if _active is self:
            _active = None


def install(on_interrupt: Callable[[int], None]) -> Interrupts:
    """Handle SIGINT and SIGTERM in a Qt program (after its ``QApplication`` exists, in the main thread).

    ``on_interrupt(signal number)`` runs in the main thread on the first signal and should make
    the program end (quit the event loop, cancel a job); a second signal is ignored, and a
    program still running ``GRACE_S`` later is ended after its temporary files are removed.
    """
    global _active
    if _active is not None:
        _active.uninstall()
    _active = Interrupts(on_interrupt)
    return _active


def _raise_interrupt(number: int, _frame) -> None:
    """The handler of a program without an event loop: remember the signal, then stop what runs."""
    global _received
    _received = _received or number
    raise KeyboardInterrupt


def _keep_interrupts_raised_in_callbacks(unraisable) -> None:
    """``sys.unraisablehook``: an interrupt raised inside a C callback is signalled again, not lost.

    ctypes cannot pass an exception out of a callback (llvmlite calls Python back
    while numba loads compiled code), so it reports it here and carries on; signalling
    again lets the handler run at the next line of Python outside the callback.
    """
    if isinstance(unraisable.exc_value, KeyboardInterrupt) and _received:
        if hasattr(signal, "setitimer"):  # a timer's signal, so that the handler runs after this hook, not in it
            signal.setitimer(signal.ITIMER_REAL, 0.001)
        return
    _previous_unraisablehook(unraisable)


_previous_unraisablehook = None


def install_for_commands() -> None:
    """Ctrl-C raises ``KeyboardInterrupt`` in a command without an event loop, even inside a callback.

    The entry point's policy for commands (``--prepare``, ``fit``, an export
    before its ``QApplication``); ``install`` replaces it while an event loop runs.
    """
    import sys

    global _previous_unraisablehook
    signal.signal(signal.SIGINT, _raise_interrupt)
    if hasattr(signal, "SIGALRM"):
        signal.signal(signal.SIGALRM, _raise_interrupt)
    if sys.unraisablehook is not _keep_interrupts_raised_in_callbacks:
        _previous_unraisablehook = sys.unraisablehook
        sys.unraisablehook = _keep_interrupts_raised_in_callbacks


def exit_now_if_interrupted(status: int) -> None:
    """After a signal stopped the program (its files cleaned up), end the process now with ``status``.

    What is left is tearing down Qt's objects and the worker threads, which took over a second
    after a recording; Ctrl-C means now. Returns when no signal asked the program to stop.
    """
    if not _received:
        return
    import sys

    for stream in (sys.stdout, sys.stderr):
        with contextlib.suppress(Exception):
            stream.flush()
    os._exit(status)

