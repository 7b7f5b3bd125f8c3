"""Declared, not patched: features declare their menus, panels and actions; the window assembles them."""

from __future__ import annotations

import importlib
import pkgutil

import pytest
from PySide6.QtCore import SignalInstance
from PySide6.QtGui import QKeySequence
from PySide6.QtWidgets import QDockWidget, QMainWindow

import springlab.app.shell.features as features
from springlab.app import MainWindow
from springlab.app.shell.declared import Action, Menu, Panel
from springlab.document import PlaybackSettings


def feature_modules():
    return [importlib.import_module(f"{features.__name__}.{info.name}")
            for info in sorted(pkgutil.iter_modules(features.__path__), key=lambda m: m.name)]


@pytest.fixture
def window(qtbot):
    win = MainWindow()
    qtbot.addWidget(win)
    return win


def test_the_window_has_no_attribute_hooks_and_features_patch_nothing(window):
    assert "__getattr__" not in vars(MainWindow)
    assert not hasattr(window, "add_lazy_attribute")
    plain = MainWindow.__new__(MainWindow)  # what an instance gets from its class alone
    QMainWindow.__init__(plain)
    own = set(vars(window)) - set(vars(plain))
    for module in feature_modules():
        name = module.__name__.rsplit(".", 1)[1]
        assert not any(key.startswith(name) for key in own), f"{name} set an attribute on the window"
    for name, value in vars(window).items():  # no method replaced on the instance
        if callable(getattr(type(window), name, None)) and not isinstance(value, SignalInstance):
            pytest.fail(f"{name} is replaced on the instance")
    plain.deleteLater()


def test_every_declared_menu_panel_and_action_is_in_the_window(window):
    declared = 0
    for module in feature_modules():
        for menu in getattr(module, "MENUS", ()):
            assert isinstance(menu, Menu) and window.menus[menu.key].title() == menu.title
            declared += 1
        for panel in getattr(module, "PANELS", ()):
            assert isinstance(panel, Panel)
            dock = window.docks[panel.name]
            assert isinstance(dock, QDockWidget) and dock.objectName() == f"{panel.name}_dock"
            toggle = window.action(panel.toggle)
            assert toggle.shortcut() == QKeySequence(panel.shortcut) and toggle in window.menus["view"].actions()
            assert panel.menu is None or toggle in window.menus[panel.menu].actions()
            declared += 1
        for action in getattr(module, "ACTIONS", ()):
            assert isinstance(action, Action)
            built = window.action(action.name)
            assert built in window.menus[action.menu].actions() and built.toolTip() == (action.tip or action.text)
            assert built.isCheckable() == action.checkable
            declared += 1
    assert declared >= 20


def test_a_declared_panel_is_built_when_asked_for_and_once(window, qtbot):
    assert not window._lazy_panels["resonance"].is_built
    panel = window.panel("resonance")
    assert window.panel("resonance") is panel and window.docks["resonance"].widget() is panel


def test_an_unknown_action_or_panel_is_a_clear_key_error(window):
    with pytest.raises(KeyError, match="no action 'nothing'"):
        window.action("nothing")
    with pytest.raises(KeyError):
        window.panel("nothing")


def test_the_features_controllers_are_kept_by_name(window):
    assert window.sessions is window.features["sessions"]
    assert window.demo is window.features["demo"]
    assert window.exports is window.features["exports"]


def test_declared_actions_run_their_trigger(window, qtbot):
    window.action("restart").trigger()
    assert window.demo.clock.t == 0.0
    window.action("time_cursor").setChecked(False)
    assert not window.demo.cursors.visible and not window.demo.cursors.line.isVisible()
    window.action("loop").setChecked(True)
    assert window.demo.controls.loop.isChecked()
    assert window.state.session.panels.playback == PlaybackSettings(loop=True, time_cursor=False)


def test_a_checkable_action_shows_the_state_and_holds_no_truth_of_its_own(window):
    window.state.set_panel("playback", loop=True)  # a script, an opened session: not the menu
    assert window.action("loop").isChecked() and window.demo.clock.loop
    assert window.demo.controls.loop.isChecked()
    window.demo.controls.loop.setChecked(False)
    assert not window.action("loop").isChecked() and not window.state.session.panels.playback.loop


def test_every_declared_action_asks_only_for_what_the_window_provides(window):
    import inspect
    import pkgutil

    from springlab.app.shell import features

    providers = window.providers()
    for info in pkgutil.iter_modules(features.__path__):
        module = __import__(f"springlab.app.shell.features.{info.name}", fromlist=["ACTIONS"])
        for action in getattr(module, "ACTIONS", ()):
            if action.trigger is not None:
                asked = set(inspect.signature(action.trigger).parameters)
                assert asked <= set(providers), (action.name, asked - set(providers))
                assert "window" not in asked  # a callback gets the state or a controller, not the window


def test_an_action_asking_for_something_unknown_is_refused_in_words():
    from springlab.app.shell.declared import inject

    with pytest.raises(LookupError, match="asks for engine"):
        inject(lambda engine: None, {"state": object()})


def test_menus_read_in_order(window):
    names = [a.objectName() for a in window.menus["file"].actions() if a.objectName()]
    assert names == ["action_new", "action_open", "action_save", "action_save_as", "action_import_measurement",
                     "action_export_image", "action_export_csv", "action_record_animation", "action_quit"]
    help_names = [a.objectName() for a in window.menus["help"].actions()]
    assert help_names[:2] == ["action_guide", "action_about"]
