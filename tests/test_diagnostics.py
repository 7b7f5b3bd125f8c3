"""Help ▸ Diagnostics: the versions a bug report needs, right, non-modal and copyable."""

from __future__ import annotations

import platform
import sys

import llvmlite
import numba
import numpy as np
import pyqtgraph as pg
import PySide6
from PySide6.QtCore import Qt, qVersion
from PySide6.QtGui import QAction, QGuiApplication
from PySide6.QtWidgets import QApplication, QPushButton

import springlab
from springlab import jit_cache
from springlab.app.shell.diagnostics import DiagnosticsDialog, collect, report_text
from springlab.model import native
from springlab.pg_setup import configure_pyqtgraph

configure_pyqtgraph()


def test_collect_names_every_version_correctly(qapp):
    info = collect()
    assert info["SpringLab"] == springlab.__version__
    assert info["Python"].startswith(platform.python_version())
    assert info["Qt"].startswith(qVersion())
    assert info["PySide6"] == PySide6.__version__
    assert info["pyqtgraph"] == pg.__version__
    assert info["numpy"] == np.__version__
    assert info["numba"] == numba.__version__
    assert info["llvmlite"] == llvmlite.__version__
    assert info["Platform"] == platform.platform()
    assert info["Qt platform plugin"] == QGuiApplication.platformName() == "offscreen"
    assert info["JIT cache"] == jit_cache.describe()
    assert info["Force laws"] == native.describe()
    assert all(isinstance(value, str) and value for value in info.values())


def test_the_report_is_one_line_per_fact(qapp):
    info = collect()
    lines = report_text(info).splitlines()
    assert len(lines) == len(info)
    for line, (name, value) in zip(lines, info.items(), strict=True):
        assert line.startswith(f"{name}:") and line.endswith(value)


def test_a_library_that_is_not_imported_is_read_from_its_metadata(qapp, monkeypatch):
    monkeypatch.delitem(sys.modules, "llvmlite")
    assert collect()["llvmlite"] == llvmlite.__version__


def test_help_diagnostics_opens_a_non_modal_dialog_with_the_report(qtbot, window):
    action = window.findChild(QAction, "action_diagnostics")
    assert action is not None and action in window.menus["help"].actions()
    action.trigger()  # returns at once: the dialog does not block the window
    dialog = window.features["diagnostics"].dialog
    assert isinstance(dialog, DiagnosticsDialog) and dialog.isVisible()
    assert not dialog.isModal()
    assert dialog.report() == report_text()
    for name in ("Python", "Qt", "PySide6", "pyqtgraph", "numpy", "numba", "Platform"):
        assert f"\n{name}:" in "\n" + dialog.report()
    action.trigger()
    assert window.features["diagnostics"].dialog is dialog, "one dialog per window, raised again"
    window.state.set_value("b", 0.2)  # the window still answers while it is open
    qtbot.waitUntil(lambda: not window.engine.busy, timeout=3000)
    assert window.state.oscillator.b == 0.2


def test_copy_puts_the_report_on_the_clipboard(qtbot, window):
    window.findChild(QAction, "action_diagnostics").trigger()
    dialog = window.features["diagnostics"].dialog
    QApplication.clipboard().setText("")
    button = dialog.findChild(QPushButton, "diagnostics_copy")
    qtbot.mouseClick(button, Qt.MouseButton.LeftButton)
    assert QApplication.clipboard().text() == dialog.report()
    assert "Copied" in dialog.status.text()
    dialog.close()
