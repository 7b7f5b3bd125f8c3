"""The desktop side of the app: icon resources, the window icon, the Help guide and About, packaging files."""

from __future__ import annotations

import configparser
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest
from PySide6.QtGui import QImage, QKeySequence
from PySide6.QtWidgets import QMessageBox

import springlab
from springlab.app import MainWindow
from springlab.app.state.specs import OSCILLATOR_SPECS
from springlab.app.views.help_dialogs import about_html, guide_html, shortcut_table, show_about, show_guide
from springlab.resources import ICON_SIZES, icon_png, icon_svg

ROOT = Path(__file__).resolve().parent.parent
PACKAGING = ROOT / "packaging"


@pytest.fixture
def window(qtbot):
    win = MainWindow()
    qtbot.addWidget(win)
    win.show()
    qtbot.waitExposed(win)
    return win


def test_icons_are_package_resources_of_every_size():
    for size in ICON_SIZES:
        image = QImage.fromData(icon_png(size), "PNG")
        assert (image.width(), image.height()) == (size, size)
        assert image.hasAlphaChannel()
    assert icon_svg() == (ROOT / "resources" / "springlab.svg").read_bytes()  # the packaged copy is current
    with pytest.raises(ValueError):
        icon_png(20)


def test_the_window_has_the_icon(window):
    icon = window.windowIcon()
    assert not icon.isNull()
    assert {s.width() for s in icon.availableSizes()} >= set(ICON_SIZES)


def test_the_guide_lists_controls_and_the_real_shortcuts(window, qtbot):
    html = guide_html(window)
    for spec in OSCILLATOR_SPECS:
        assert spec.tooltip.split(":")[0] in html
    assert "Shift+click" in html and "Seeds" in html
    keys = {command: k for _menu, command, k in shortcut_table(window)}
    assert keys["Save"] == QKeySequence("Ctrl+S").toString(QKeySequence.SequenceFormat.NativeText)
    assert keys["New session"] and keys["Open…"] and keys["Undo"] and keys["Export image…"]
    # An action added later shows up: the guide is read from the window, not written by hand.
    window.menus["view"].addAction(window.make_action("Brand new", lambda: None, "Ctrl+Alt+B"))
    dialog = show_guide(window)
    qtbot.addWidget(dialog)
    assert "Brand new" in dialog.browser.toPlainText()
    assert "Ctrl+Alt+B" in dialog.browser.toPlainText()
    help_texts = [a.text() for a in window.menus["help"].actions()]
    assert help_texts[0] == "SpringLab &guide"


def test_about_shows_the_version(window, monkeypatch):
    assert f"SpringLab {springlab.__version__}" in about_html()
    shown = []
    monkeypatch.setattr(QMessageBox, "exec", lambda box: shown.append(box.text()) or 0)
    about = next(a for a in window.menus["help"].actions() if "About" in a.text())
    about.trigger()
    assert len(shown) == 1 and springlab.__version__ in shown[0] and "Python" in shown[0]
    show_about(window)
    assert len(shown) == 2


SESSION_MIME = "application/x-springlab-session+json"


def test_desktop_entry():
    entry = configparser.ConfigParser(interpolation=None)
    entry.optionxform = str
    entry.read(PACKAGING / "springlab.desktop", encoding="utf-8")
    desktop = entry["Desktop Entry"]
    assert desktop["Type"] == "Application" and desktop["Name"] == "SpringLab"
    assert desktop["Exec"].split()[0] == "springlab" and desktop["Icon"] == "springlab"
    assert "Education;" in desktop["Categories"]
    assert desktop["MimeType"] == f"{SESSION_MIME};"
    assert "%f" in desktop["Exec"].split()  # a double-clicked session file reaches the command line


def test_session_mime_type_matches_the_session_suffix():
    from springlab.session import SUFFIX

    root = ET.parse(PACKAGING / "springlab-mime.xml").getroot()
    ns = {"m": "http://www.freedesktop.org/standards/shared-mime-info"}
    mime = root.find("m:mime-type", ns)
    assert mime.get("type") == SESSION_MIME
    assert [glob.get("pattern") for glob in mime.findall("m:glob", ns)] == [f"*{SUFFIX}"]
    assert mime.find("m:sub-class-of", ns).get("type") == "application/json"
    metainfo = ET.parse(PACKAGING / "springlab.metainfo.xml").getroot()
    assert metainfo.findtext("provides/mediatype") == SESSION_MIME
    assert "springlab-mime.xml" in (PACKAGING / "build.sh").read_text("utf-8")


def test_appstream_metainfo():
    root = ET.parse(PACKAGING / "springlab.metainfo.xml").getroot()
    assert root.tag == "component" and root.get("type") == "desktop-application"
    assert root.findtext("launchable") == "springlab.desktop"
    assert root.findtext("name") == "SpringLab"
    assert root.find("releases/release").get("version") == springlab.__version__


def test_pyinstaller_spec_collects_what_pkgutil_and_numba_need():
    spec = (PACKAGING / "springlab.spec").read_text("utf-8")
    assert 'collect_submodules("springlab.app.shell.features")' in spec
    assert "numba" in spec and "llvmlite" in spec and 'collect_data_files("springlab"' in spec
