"""Make sure a law's kernels are compiled before the window switches to it.

A new formula costs numba a compile of a second or two the first time (later
starts load it from the disk cache). ``LawCompiler.prepare`` does that in the
background and only then calls back, so typing or choosing a law never
freezes the window; the last ready law stays in use meanwhile. The compile
itself runs in a helper process (``springlab.model.compile_helper``): its
memory is not kept by the app, and the window keeps its GIL.
"""

from __future__ import annotations

from collections.abc import Callable

from PySide6.QtCore import QEventLoop, QObject, Qt, Signal
from PySide6.QtWidgets import QProgressDialog, QWidget

from springlab.model import Oscillator, compile_helper, simulate

from .background import BackgroundRunner

__all__ = ["LawCompiler"]


def _key(osc: Oscillator) -> tuple[str, str, str]:
    return tuple(osc.law(name).canonical() for name in ("spring", "damping", "forcing"))


class LawCompiler(QObject):
    """Compiles kernels ahead of use; ``busy_changed`` says when it is working."""

    busy_changed = Signal(bool)
    failed = Signal(str)

    def __init__(self, parent: QObject | None = None) -> None:
        super().__init__(parent)
        self._ready: set[tuple[str, str, str]] = set()
        self._pending: dict[int, Callable[[], None]] = {}
        self._runner = BackgroundRunner("laws", self)
        self._runner.finished.connect(self._done)
        self._runner.failed.connect(self._failed)
        compile_helper.set_enabled(True)

    def warm_up(self) -> None:
        """Start the compile helper now (a formula is being typed), so the law need not wait for it."""
        compile_helper.start()

    def is_ready(self, osc: Oscillator) -> bool:
        return osc.has_default_laws or _key(osc) in self._ready

    def prepare(self, osc: Oscillator, then: Callable[[], None]) -> None:
        """Call ``then`` once ``osc``'s kernels are compiled: at once if they are."""
        if self.is_ready(osc):
            self._runner.cancel()  # a newer choice supersedes one still compiling
            self._pending.clear()
            self.busy_changed.emit(False)
            then()
            return

        def compile_laws(context) -> tuple[str, str, str]:
            simulate(osc, 0.0, 0.0, 0.02, 0.01, "rk4")  # compiles the loop for every scheme
            return _key(osc)

        self._pending.clear()
        generation = self._runner.submit(compile_laws)
        self._pending[generation] = then
        self.busy_changed.emit(True)

    def compile_modal(self, osc: Oscillator, parent: QWidget, what: str) -> str | None:
        """Compile ``osc``'s laws while a modal progress dialog keeps the window painting.

        For callers that must finish in one go (opening a session): returns
        None once the laws are ready, else why not ("cancelled", or the error).
        """
        if self.is_ready(osc):
            return None
        outcome: list[str | None] = []
        loop = QEventLoop()
        dialog = QProgressDialog(f"Compiling the force laws of {what} (once; then they are cached)…",
                                 "Cancel", 0, 0, parent)
        dialog.setWindowTitle("SpringLab")
        dialog.setWindowModality(Qt.WindowModality.ApplicationModal)
        dialog.setMinimumDuration(300)

        def failed(message: str) -> None:
            outcome.append(message)
            loop.quit()

        def cancelled() -> None:
            self._runner.cancel()
            self._pending.clear()
            self.busy_changed.emit(False)
            outcome.append("cancelled")
            loop.quit()

        self.failed.connect(failed)
        dialog.canceled.connect(cancelled)
        try:
            self.prepare(osc, lambda: (outcome.append(None), loop.quit()))
            if not outcome:
                loop.exec()
        finally:
            self.failed.disconnect(failed)
            dialog.canceled.disconnect(cancelled)
            dialog.reset()
            dialog.deleteLater()
        return outcome[0]

    def _done(self, generation: int, key) -> None:
        self._ready.add(key)
        then = self._pending.pop(generation, None)
        if then is not None and self._runner.is_current(generation):
            self.busy_changed.emit(False)
            then()

    def _failed(self, generation: int, message: str) -> None:
        self._pending.pop(generation, None)
        self.busy_changed.emit(False)
        self.failed.emit(f"could not compile the law: {message}")

    def shutdown(self) -> None:
        self._runner.shutdown()
        compile_helper.shutdown()
