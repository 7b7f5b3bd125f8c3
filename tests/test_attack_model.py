"""The model under attack: values that overflowed downstream are refused in words, bad calls name what is allowed.

The cases live in ``tests/data/attack_model_calls.py``, a corpus kept for
good: each once crashed a view, a start or a command (OverflowError,
"negative dimensions", a silent NaN). Beside them, the bounds the model
documents are checked to hold at their ends.
"""

from __future__ import annotations

import importlib.util
import math
import re
import warnings
from pathlib import Path

import numpy as np
import pytest

from springlab.model import Oscillator, energy, frequency_response, steady_state_amplitude, steady_state_phase
from springlab.model.oscillator import MASS_RANGE, MAX_MAGNITUDE, MIN_MAGNITUDE

_SPEC = importlib.util.spec_from_file_location("attack_model_calls",
                                               Path(__file__).parent / "data" / "attack_model_calls.py")
CORPUS = importlib.util.module_from_spec(_SPEC)
_SPEC.loader.exec_module(CORPUS)


@pytest.mark.parametrize(("fields", "message"), CORPUS.OVERFLOWING_FIELDS, ids=repr)
def test_a_value_that_would_overflow_downstream_is_refused_in_words(fields, message):
    with pytest.raises(ValueError, match="^" + re.escape(message)):
        Oscillator(**fields)


@pytest.mark.parametrize(("what", "call", "message"), CORPUS.REFUSED_CALLS,
                         ids=[case[0] for case in CORPUS.REFUSED_CALLS])
def test_a_call_outside_the_range_is_refused_naming_what_is_allowed(what, call, message):
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # a RuntimeWarning on the way is a failure too
        with pytest.raises(ValueError, match="^" + re.escape(message)):
            call()


def _extremes() -> list[Oscillator]:
    """Oscillators at the ends of every bound, driven and not."""
    low, high = MASS_RANGE
    cases = []
    for m in (low, high):
        for size in (MIN_MAGNITUDE, MAX_MAGNITUDE):
            for sign in (1.0, -1.0):
                cases.append(Oscillator(m=m, k=sign * size, b=sign * MAX_MAGNITUDE, A=-sign * MAX_MAGNITUDE,
                                        omega=sign * size))
    return cases


@pytest.mark.parametrize("osc", _extremes(), ids=repr)
def test_every_product_stays_finite_at_the_ends_of_the_bounds(osc):
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert math.isfinite(steady_state_amplitude(osc))
        assert math.isfinite(steady_state_phase(osc))
        assert math.isfinite(osc.omega**2 * osc.m) and math.isfinite(osc.k / osc.m) and math.isfinite(osc.b / osc.m)
        # The energy of any state the kernels keep (|x|, |v| up to their divergence bound of 1e100).
        assert math.isfinite(energy(osc, 1e100, 1e100))
        assert math.isfinite(osc.period or 0.0) and math.isfinite(2.0 * math.pi / abs(osc.omega))
    response = frequency_response(osc, [abs(osc.omega)], method="analytic")
    assert np.isfinite(response.amplitude).all() and np.isfinite(response.phase).all()


def test_the_app_sliders_take_every_value_the_model_accepts():
    from springlab.app.state.specs import OSCILLATOR_SPECS, constant_spec

    for spec in OSCILLATOR_SPECS:
        for value in (-MAX_MAGNITUDE, MAX_MAGNITUDE, MASS_RANGE[0]):
            assert 0 <= spec.to_slider(value) <= spec.slider_steps
    for value in (-MAX_MAGNITUDE, MAX_MAGNITUDE, 0.0):
        spec = constant_spec("eps", value)
        assert 0 <= spec.to_slider(value) <= spec.slider_steps


def test_a_session_with_an_overflowing_value_is_refused_naming_the_field():
    from springlab.app.files.session_file import APP_LIMITS
    from springlab.session import SessionError, loads

    text = (Path(__file__).parent / "data" / "broken_sessions" / "valid.springlab.json").read_text("utf-8")
    for field, value in (("omega", "1e155"), ("k", "2e306"), ("b", "1e306"), ("A", "1e308")):
        original = {"omega": '"omega": 1.0', "k": '"k": 1.0', "b": '"b": 0.1', "A": '"A": 0.5'}[field]
        assert original in text
        # The file's own bound (1e12, for every number) or the model's (1e6), whichever refuses first.
        with pytest.raises(SessionError, match=rf"oscillator\.{field}: must be .*(between .*1e6|to 1e12)"):
            loads(text.replace(original, f'"{field}": {value}', 1), APP_LIMITS)


def test_the_steady_state_amplitude_never_overflows_however_fast_the_driving():
    osc = Oscillator(k=4.0, b=0.4, A=0.7, omega=1.3)
    omegas = np.array([1e155, 1e200, 1e300, 1.7e308])
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        amplitude = steady_state_amplitude(osc, omegas)
    assert np.isfinite(amplitude).all()
    # Far above resonance X = |A|/(m·ω²) to rounding, down to 0 where that is below the float range.
    expected = np.array([0.7 / w / w for w in omegas])
    np.testing.assert_allclose(amplitude, expected, rtol=1e-12, atol=1e-320)
    assert steady_state_amplitude(osc, 1.3) == pytest.approx(0.7 / math.hypot(4.0 - 1.69, 0.52), rel=1e-14)


@pytest.mark.parametrize(("m", "k"), [(1.0, 1e4), (1e-6, 1e6), (1e6, 1e-12), (1.0, -1e6), (2.5, 1.0)])
def test_the_resonance_panel_sweeps_only_frequencies_a_simulated_sweep_takes(m, k):
    """A stiff spring needs ω above 64·ω₀/100000: the panel's sweep starts there, and ends by 1e6 rad/s."""
    from springlab.app.compute.resonance import sweep_omegas
    from springlab.model import lowest_simulated_omega

    osc = Oscillator(m=m, k=k, b=0.3, A=0.5, omega=1.0, spring="k*x + 0.5*x**3")
    omegas = sweep_omegas(osc)
    assert omegas[0] >= lowest_simulated_omega(osc) and omegas[-1] <= MAX_MAGNITUDE and omegas[0] < omegas[-1]
    response = frequency_response(osc, omegas[[0, -1]], method="simulate", transient_periods=1, measure_periods=1)
    assert np.isfinite(response.amplitude).all()
