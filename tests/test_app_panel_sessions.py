"""Each side panel's settings are the state's: set in its widgets, saved with the session, shown on opening."""

from __future__ import annotations

from gui import settle, shown_window

from springlab.app.state.presets import find_preset

DOCKS = ("orbit_diagram", "basins", "poincare", "spectrum")


def show_panels(qtbot, window) -> None:
    for name in DOCKS:
        window.docks[name].show()
    qtbot.waitUntil(lambda: all(window.panel(name).isVisible() for name in DOCKS), timeout=5000)


def test_the_panels_settings_go_into_the_session_file_and_come_back_in_the_widgets(qtbot, tmp_path):
    window = shown_window(qtbot)
    window.apply_preset(find_preset("Ueda, chaotic"))
    show_panels(qtbot, window)
    orbit, basins = window.panel("orbit_diagram"), window.panel("basins")
    poincare, spectrum = window.panel("poincare"), window.panel("spectrum")
    orbit.low.setText("7.25")
    orbit.high.setText("7.75")
    orbit.values.setValue(4)
    orbit.periods.setValue(3)
    orbit.transient.setValue(2)
    assert orbit.compute()  # the typed range is read (and kept) when the diagram is asked for
    basins.grid.setValue(120)
    poincare.periods.setValue(250)
    spectrum.skip.setValue(20)
    settle(qtbot, window, timeout=60_000)
    panels = window.state.session.panels
    assert panels.orbit.value_range == (7.25, 7.75) and (panels.orbit.values, panels.orbit.periods) == (4, 3)
    assert (panels.basins.grid, panels.poincare.periods, panels.spectrum.skip_percent) == (120, 250, 20)
    path = tmp_path / "panels.springlab"
    assert window.features["sessions"].save_to(path)

    other = shown_window(qtbot)
    show_panels(qtbot, other)
    assert other.state.session.panels != panels  # a fresh window has the defaults
    assert other.features["sessions"].open_path(path)
    assert other.state.session.panels == panels
    orbit, basins = other.panel("orbit_diagram"), other.panel("basins")
    assert (orbit.low.text(), orbit.high.text()) == ("7.25", "7.75")
    assert (orbit.values.value(), orbit.periods.value(), orbit.transient.value()) == (4, 3, 2)
    assert basins.grid.value() == 120
    assert other.panel("poincare").periods.value() == 250 and other.panel("spectrum").skip.value() == 20
    settle(qtbot, other, timeout=60_000)
