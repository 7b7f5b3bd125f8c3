"""Slider specs and the constant slider's range dialog: no value or typed range makes them raise."""

from __future__ import annotations

import math

import pytest
from PySide6.QtWidgets import QSlider

from springlab.app.state.specs import CONSTANT_LIMITS, SPECS, check_constant_range, constant_spec
from springlab.app.views import parameter_panel

EXTREMES = (0.0, -0.0, 5e-324, -5e-324, 1e-300, 1.0, -1.0, 1e12, -1e12, 1e155, 2e306, -1e308, 1e308,
            1.7976931348623157e308, -1.7976931348623157e308, math.inf, -math.inf, math.nan)


@pytest.mark.parametrize("name", sorted(SPECS))
def test_every_spec_places_any_value_on_its_slider(name):
    spec = SPECS[name]
    for value in EXTREMES:
        position = spec.to_slider(value)
        assert isinstance(position, int) and 0 <= position <= spec.slider_steps, (value, position)
    assert spec.to_slider(1e308) == spec.slider_steps and spec.to_slider(-1e308) == 0


def test_a_constant_spec_is_made_for_any_finite_value_and_any_range():
    for value in EXTREMES:
        spec = constant_spec("eps", value)
        low, high = spec.slider_range
        assert CONSTANT_LIMITS[0] <= low < high <= CONSTANT_LIMITS[1]
        assert 0 <= spec.to_slider(value) <= spec.slider_steps
    for bad in ((-1e308, 1e308), (1e-300, 2e-300), (0.0, 5e-324), (2.0, 1.0), (math.nan, 1.0)):
        spec = constant_spec("eps", 0.5, bad)  # a range it cannot cover: the default one
        assert spec.slider_range == (-10.0, 10.0) and spec.slider_steps == 1000


@pytest.mark.parametrize(("low", "high", "words"), [
    (-1e308, 1e308, "within -1e+06 … 1e+06"),
    (1e-300, 2e-300, "at least 0.001 wide"),
    (0.0, 5e-324, "at least 0.001 wide"),
    (3.0, 1.0, "low < high"),
    (math.inf, 1.0, "two finite numbers"),
])
def test_a_range_the_slider_cannot_cover_is_refused_in_words(low, high, words):
    with pytest.raises(ValueError, match=words.replace("+", r"\+")):
        check_constant_range(low, high)


@pytest.mark.parametrize("typed", ["-1e308, 1e308", "1e-300, 2e-300", "0, 5e-324", "2, 1", "nan, 1"])
def test_the_range_dialog_refuses_a_bad_range_and_keeps_the_old_one(qtbot, window, monkeypatch, typed):
    assert window.apply_laws(spring="k*x + eps*x**3")
    panel = window.parameter_panel
    panel.set_constant_range("eps", -2.0, 2.0)
    slider = window.findChild(QSlider, "slider_eps")
    before = (panel.specs["eps"].slider_range, slider.maximum(), slider.value())
    warnings: list[str] = []
    monkeypatch.setattr(parameter_panel.QInputDialog, "getText", lambda *a, **k: (typed, True))
    monkeypatch.setattr(parameter_panel.QMessageBox, "warning", lambda _parent, _title, text: warnings.append(text))
    panel._ask_range("eps")
    assert len(warnings) == 1 and warnings[0].startswith("Not applied") and "keeps its range" in warnings[0]
    assert (panel.specs["eps"].slider_range, slider.maximum(), slider.value()) == before
    slider.setValue(slider.maximum())  # the slider still works over its old range
    assert window.state.oscillator.constants["eps"] == pytest.approx(2.0)
