"""Help ▸ Diagnostics: the versions and platform facts a bug report needs, copyable in one click.

``collect()`` gathers them as plain strings (no Qt widgets needed, so tests
and the command line can use it); ``DiagnosticsDialog`` shows them read-only
with a Copy button that puts the text on the clipboard.
"""

from __future__ import annotations

import importlib.metadata
import platform
import sys

from PySide6.QtCore import QLocale, qVersion
from PySide6.QtGui import QFontDatabase, QGuiApplication
from PySide6.QtWidgets import QDialog, QDialogButtonBox, QLabel, QPlainTextEdit, QPushButton, QVBoxLayout, QWidget

import springlab
from springlab.model import native

__all__ = ["collect", "report_text", "DiagnosticsDialog"]

#: Libraries whose versions matter for a bug report: (label, import name, distribution names).
LIBRARIES = (
    ("PySide6", "PySide6", ("PySide6-Essentials", "PySide6")),
    ("pyqtgraph", "pyqtgraph", ("pyqtgraph",)),
    ("numpy", "numpy", ("numpy",)),
    ("numba", "numba", ("numba",)),
    ("llvmlite", "llvmlite", ("llvmlite",)),
    ("scipy", "scipy", ("scipy",)),
)


def _version(module_name: str, distributions: tuple[str, ...]) -> str:
    """The version of an imported module, else of its installed distribution, else "not installed".

    Read from metadata when the module is not imported yet, so opening the
    dialog never imports a library just to name its version.
    """
    module = sys.modules.get(module_name)
    version = getattr(module, "__version__", None) if module is not None else None
    if isinstance(version, str):
        return version
    for name in distributions:
        try:
            return importlib.metadata.version(name)
        except importlib.metadata.PackageNotFoundError:
            continue
    return "not installed"


def _screens() -> str:
    screens = QGuiApplication.screens() if QGuiApplication.instance() is not None else []
    if not screens:
        return "none"
    return "; ".join(f"{s.size().width()}×{s.size().height()} at {s.devicePixelRatio():g}× "
                     f"({s.logicalDotsPerInch():.0f} dpi)" for s in screens)


def _jit_cache() -> str:
    try:
        from springlab import jit_cache
    except ImportError:  # pragma: no cover - only if the module was removed
        return "unknown"
    return jit_cache.describe()


def collect() -> dict[str, str]:
    """Name → value of every fact in the report, in display order."""
    app = QGuiApplication.instance()
    info = {
        "SpringLab": springlab.__version__,
        "Python": f"{platform.python_version()} ({platform.python_implementation()}, "
                  f"{' '.join(platform.python_build())})",
        "Qt": f"{qVersion()} (runtime)",
    }
    for label, module_name, distributions in LIBRARIES:
        info[label] = _version(module_name, distributions)
    info.update({
        "Platform": platform.platform(),
        "Machine": platform.machine() or "unknown",
        "Qt platform plugin": QGuiApplication.platformName() if app is not None else "no QGuiApplication",
        "Screens": _screens(),
        "Locale": QLocale().name() + f" (decimal point {QLocale().decimalPoint()!r})",
        "JIT cache": _jit_cache(),
        "Force laws": native.describe(),
    })
    return info


def report_text(info: dict[str, str] | None = None) -> str:
    """The report as ``name: value`` lines, for the clipboard and bug trackers."""
    info = collect() if info is None else info
    width = max(len(name) for name in info)
    return "\n".join(f"{name + ':':<{width + 1}} {value}" for name, value in info.items()) + "\n"


class DiagnosticsDialog(QDialog):
    """A non-modal window with the report and a Copy button."""

    def __init__(self, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.setObjectName("diagnostics_dialog")
        self.setWindowTitle("SpringLab diagnostics")
        self.setModal(False)
        self.text = QPlainTextEdit(self)
        self.text.setObjectName("diagnostics_text")
        self.text.setReadOnly(True)
        self.text.setLineWrapMode(QPlainTextEdit.LineWrapMode.NoWrap)
        self.text.setFont(QFontDatabase.systemFont(QFontDatabase.SystemFont.FixedFont))
        self.status = QLabel("Paste this into a bug report.", self)
        self.status.setObjectName("diagnostics_status")
        buttons = QDialogButtonBox(QDialogButtonBox.StandardButton.Close, self)
        self.copy_button = QPushButton("&Copy", self)
        self.copy_button.setObjectName("diagnostics_copy")
        self.copy_button.setToolTip("Copy the report to the clipboard")
        self.copy_button.setDefault(True)
        buttons.addButton(self.copy_button, QDialogButtonBox.ButtonRole.ActionRole)
        self.copy_button.clicked.connect(self.copy)
        buttons.rejected.connect(self.close)
        layout = QVBoxLayout(self)
        layout.addWidget(self.text, 1)
        layout.addWidget(self.status)
        layout.addWidget(buttons)
        self.resize(640, 420)
        self.refresh()

    def refresh(self) -> None:
        """Gather the facts again (the screens or the cache may have changed)."""
        self.text.setPlainText(report_text())

    def report(self) -> str:
        return self.text.toPlainText()

    def copy(self) -> None:
        """Put the whole report on the clipboard."""
        QGuiApplication.clipboard().setText(self.report())
        self.status.setText("Copied to the clipboard.")
