"""The ω slider's scale: 0 … 2ω₀, finest at ω₀, every position a value the spin box shows, any float placed."""

from __future__ import annotations

import math

import pytest

from springlab.app.state.omega_slider import OMEGA_SLIDER_STEPS, SHARPNESS, omega_slider_spec


@pytest.mark.parametrize("w0", [1.0, 0.3, 2.0, 31.6])
def test_the_scale_runs_from_zero_through_w0_to_twice_w0(w0):
    spec = omega_slider_spec(w0)
    assert spec.slider_steps == OMEGA_SLIDER_STEPS
    assert spec.from_slider(0) == 0.0
    assert spec.from_slider(OMEGA_SLIDER_STEPS // 2) == pytest.approx(w0, abs=1e-3)
    assert spec.from_slider(OMEGA_SLIDER_STEPS) == pytest.approx(2 * w0, abs=1e-3)
    values = [spec.from_slider(p) for p in range(OMEGA_SLIDER_STEPS + 1)]
    assert values == sorted(values)
    for position in range(OMEGA_SLIDER_STEPS + 1):  # a value read off the slider, put back, reads the same
        value = spec.from_slider(position)
        assert spec.from_slider(spec.to_slider(value)) == value, (position, value)


def test_the_middle_is_sinh_a_over_a_times_finer_than_a_linear_slider():
    spec = omega_slider_spec(1.0)
    middle = OMEGA_SLIDER_STEPS // 2
    step = (spec.from_slider(middle + 20) - spec.from_slider(middle - 20)) / 40
    linear = 2.0 / OMEGA_SLIDER_STEPS
    assert linear / step == pytest.approx(math.sinh(SHARPNESS) / SHARPNESS, rel=0.05)


@pytest.mark.parametrize("w0", [None, 0.0, -1.0, math.nan, math.inf, 1e-9, 1e9])
def test_any_natural_frequency_gives_a_usable_scale(w0):
    spec = omega_slider_spec(w0)
    high = spec.limits[1]
    assert spec.centre > 0.0 and 2 * spec.centre <= high
    assert spec.from_slider(OMEGA_SLIDER_STEPS) <= high


@pytest.mark.parametrize("value", [-1.0, 0.0, 1e308, math.inf, -math.inf, math.nan, 50.0])
def test_any_value_has_a_position_on_the_slider(value):
    position = omega_slider_spec(1.0).to_slider(value)
    assert isinstance(position, int) and 0 <= position <= OMEGA_SLIDER_STEPS
    if not value > 0:
        assert position == 0
    elif value >= 2.0:
        assert position == OMEGA_SLIDER_STEPS
