"""What the window's views are handed is always the current state's: never an older edit's result."""

from __future__ import annotations

from gui import settle, shown_window

from springlab.app.state.presets import find_preset


def test_every_result_handed_to_the_views_is_for_the_state_at_that_moment(qtbot):
    """Edits faster than the Duffing sweeps and Poincaré section compute: each one supersedes a running request."""
    window = shown_window(qtbot)
    window.apply_preset(find_preset("Duffing, hardening"))
    window.apply_workspace("resonance")
    window.docks["poincare"].show()
    settle(qtbot, window, timeout=120_000)
    engine, handed = window.engine, []
    engine.ready.connect(lambda name, result: handed.append(
        (name, result.version, window.state.version, engine.is_current(name))))
    pending_seen = set()
    engine.pending_changed.connect(lambda name, waiting: pending_seen.add(name) if waiting else None)
    for k in (1.1, 1.2, 1.3, 1.4):
        window.state.set_value("k", k)
        qtbot.wait(30)  # the sweeps take far longer: each edit lands while the previous one computes
    settle(qtbot, window, timeout=120_000)
    assert {"resonance", "poincare"} <= pending_seen  # they did run in the pool, and were superseded
    names = {name for name, *_ in handed}
    assert {"frame", "resonance", "poincare"} <= names
    stale = [entry for entry in handed if not entry[3] or entry[1] > entry[2]]
    assert stale == []
    for name in ("resonance", "poincare"):
        assert engine.is_current(name)  # and the last thing shown is the newest state's
    assert engine.computed["resonance"] < 5  # four edits, and the sweeps of the superseded ones never arrived
