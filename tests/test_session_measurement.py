"""A measurement in the session file: its arrays kept exactly, refusals by field, older files still open."""

from __future__ import annotations

import json

import numpy as np
import pytest

from springlab.app.files.session_file import APP_LIMITS
from springlab.document import MAX_SESSION_SAMPLES, FitSettings, Session
from springlab.model import Measurement, Oscillator, RunSettings
from springlab.session import SessionError, dumps, loads

T = np.linspace(0.0, 3.0, 61)
X = 0.4 + 0.05 * np.cos(6.0 * T) * np.exp(-0.1 * T) + 1e-4 * np.sin(37.0 * T)


def session(**fields) -> Session:
    return Session(Oscillator(m=0.2, k=7.9, b=0.045), RunSettings(0.05, 0.0, 20.0, 0.01, "rk4"), **fields)


def test_the_measurement_and_the_fit_settings_round_trip_exactly():
    measurement = Measurement(T, x=X, source="run.csv: 't (s)' and 'x (m)'", notes=("assumed s",), skipped=2)
    fit = FitSettings(free=("k", "b", "eps"), x_eq=0.41, t0=0.5)
    text = dumps(session(measurement=measurement).replace(
        panels=session().panels.__class__(fit=fit)))
    loaded = loads(text, APP_LIMITS)
    np.testing.assert_array_equal(loaded.measurement.t, T)
    np.testing.assert_array_equal(loaded.measurement.x, X)
    assert loaded.measurement.source == measurement.source and loaded.measurement.notes == ("assumed s",)
    assert loaded.measurement.skipped == 2 and loaded.panels.fit == fit
    # each array on one line of its own, not a line per sample
    assert len(text.splitlines()) < 150 and json.loads(text)["measurement"]["quantity"] == "x"


def test_a_version_2_file_without_a_measurement_still_opens():
    document = json.loads(dumps(session()))
    document["version"] = 2
    del document["panels"]["fit"]
    loaded = loads(json.dumps(document), APP_LIMITS)
    assert loaded.measurement is None and loaded.panels.fit == FitSettings()


@pytest.mark.parametrize("change,expected", [
    (lambda m: m.update(t=[*m["t"][:3], "soon", *m["t"][4:]]), r"^measurement\.t\[3\]: must be a finite number"),
    (lambda m: m.update(values=m["values"][:-1]), r"^measurement: t and x must be of equal length"),
    (lambda m: m.update(quantity="v"), r"^measurement\.quantity: must be one of \"x\", \"a\""),
    (lambda m: m.update(t=m["t"][:3], values=m["values"][:3]), r"needs at least 8 samples; got 3"),
    (lambda m: m.update(extra=1), r"^measurement\.extra: is not a field"),
    (lambda m: m.update(values=[1e13] * len(m["t"])), r"^measurement\.values\[0\]: must be from -1e12 to 1e12"),
])
def test_a_bad_measurement_is_refused_by_its_field(change, expected):
    document = json.loads(dumps(session(measurement=Measurement(T, x=X))))
    change(document["measurement"])
    with pytest.raises(SessionError, match=expected):
        loads(json.dumps(document), APP_LIMITS)


def test_a_measurement_longer_than_a_session_keeps_is_refused_in_words():
    t = np.arange(MAX_SESSION_SAMPLES + 1, dtype=float)
    with pytest.raises(ValueError, match=r"^phone\.csv holds 100,001 samples; a session keeps at most 100,000"):
        session(measurement=Measurement(t, a=np.sin(t), source="phone.csv: 't' and 'a'"))


@pytest.mark.parametrize("fields,expected", [
    ({"free": ("k", "k")}, "distinct names"),
    ({"free": ["k"]}, "distinct names"),
    ({"x_eq": float("nan")}, "x_eq must be a finite number"),
    ({"t0": -1.0}, "t0 must be a finite number from 0"),
])
def test_fit_settings_refuse_what_no_fit_can_use(fields, expected):
    with pytest.raises(ValueError, match=expected):
        FitSettings(**fields)
