"""The session document without a window: JSON round trip, strict checks, and the broken-file corpus."""

from __future__ import annotations

import dataclasses
import itertools
import json
import math
import re
from pathlib import Path

import pytest

from springlab.app.files.session_file import APP_LIMITS
from springlab.model import Oscillator
from springlab.session import (
    FORMAT,
    MAX_FILE_BYTES,
    VERSION,
    Display,
    PhaseOptions,
    RunRecord,
    SeedRecord,
    Session,
    SessionError,
    ViewRecord,
    dumps,
    from_dict,
    loads,
    read_session,
    to_dict,
)

CORPUS = Path(__file__).parent / "data" / "broken_sessions"

#: Every broken file of the corpus and what its one error message must contain (the field path first).
EXPECTED: dict[str, str] = json.loads((CORPUS / "expected.json").read_text("utf-8"))


def sample_session() -> Session:
    return Session(
        oscillator=Oscillator(m=2.0, k=3.5, b=0.25, A=0.75, omega=1.3),
        run=RunRecord(x0=0.1, v0=-0.2, t_end=30.0, dt=0.01, scheme="rk2"),
        seeds=(SeedRecord(1.0, 2.0, "forward", 0, True), SeedRecord(-1.5, 0.25, "both", 5, False)),
        time_view=ViewRecord((0.0, 30.0), (-2.5, 2.5), True),
        phase_view=ViewRecord((-3.25, 4.5), (-1.0, 2.0), False),
        phase=PhaseOptions(field=False, density=40, scaled=True, nullclines=True, equilibria=False,
                           manifolds=True, field_time=12.5),
        display=Display(theme="dark", zoom=1.5),
        preset=None,
    )


def test_round_trip_is_exact():
    session = sample_session()
    text = dumps(session)
    assert loads(text, APP_LIMITS) == session
    document = json.loads(text)
    assert document["format"] == FORMAT and document["version"] == VERSION
    # Every Oscillator field is written, whatever fields it has.
    assert set(document["oscillator"]) == {f.name for f in dataclasses.fields(Oscillator)}


def test_floats_survive_exactly():
    session = dataclasses.replace(sample_session(), run=RunRecord(1 / 3, math.pi, 12 * math.pi,
                                                                  12 * math.pi / 5000, "euler"))
    assert loads(dumps(session), APP_LIMITS).run == session.run


def test_missing_optional_sections_take_defaults():
    document = to_dict(sample_session())
    for key in ("seeds", "view", "phase_plane", "display", "preset", "app_version"):
        document.pop(key)
    session = from_dict(document, APP_LIMITS)
    assert session.seeds == () and session.time_view is None and session.phase == PhaseOptions()


def test_oscillator_fields_missing_from_an_older_file_take_their_defaults():
    document = to_dict(sample_session())
    document["oscillator"] = {"m": 2.0, "k": 3.0}
    assert from_dict(document, APP_LIMITS).oscillator == Oscillator(m=2.0, k=3.0)


def test_text_fields_of_the_oscillator_are_checked_generically():
    """A law given as a string field is validated by type and length with no edit of the format code."""
    from springlab.session.sections import _oscillator

    @dataclasses.dataclass(frozen=True)
    class WithLaw:
        m: float = 1.0
        spring: str = "k*x"
        linear: bool = True

    assert _oscillator({"spring": "k*x + x**3"}, "oscillator", WithLaw) == WithLaw(spring="k*x + x**3")
    with pytest.raises(SessionError, match=r"^oscillator\.spring: must be a string, got 3\.0$"):
        _oscillator({"spring": 3.0}, "oscillator", WithLaw)
    with pytest.raises(SessionError, match=r"^oscillator\.spring: must be at most 500 characters"):
        _oscillator({"spring": "x" * 501}, "oscillator", WithLaw)
    with pytest.raises(SessionError, match=r"^oscillator\.linear: must be true or false"):
        _oscillator({"linear": 1}, "oscillator", WithLaw)


def test_a_file_larger_than_the_cap_is_refused_before_reading(tmp_path):
    path = tmp_path / "huge.springlab.json"
    seeds = ",".join('{"x0": 0.0, "v0": 0.0}' for _ in range(MAX_FILE_BYTES // 20))
    path.write_text('{"format": "springlab-session", "version": 1, "seeds": [' + seeds + "]}")
    with pytest.raises(SessionError, match=f"may be at most {MAX_FILE_BYTES:,}"):
        read_session(path, APP_LIMITS)


def test_a_missing_file_is_an_os_error(tmp_path):
    with pytest.raises(FileNotFoundError):
        read_session(tmp_path / "nothing.springlab.json", APP_LIMITS)


def test_the_corpus_is_covered():
    files = {p.name for p in CORPUS.glob("*.springlab.json")} - {"valid.springlab.json"}
    assert files == set(EXPECTED)


def test_the_valid_corpus_file_loads():
    session = read_session(CORPUS / "valid.springlab.json", APP_LIMITS)
    assert len(session.seeds) == 4 and session.seeds[2] == SeedRecord(2.5, 0.0, "backward", 3, False)


@pytest.mark.parametrize("name", sorted(EXPECTED))
def test_each_broken_file_gives_one_clear_error(name):
    with pytest.raises(SessionError) as caught:
        read_session(CORPUS / name, APP_LIMITS)
    message = str(caught.value)
    assert EXPECTED[name] in message
    assert "\n" not in message and len(message) < 300
    assert "Traceback" not in message


@pytest.mark.parametrize("name", sorted(EXPECTED))
def test_each_message_reads_well(name):
    """Proofread: no doubled word, no number longer than a float's every digit, none of Python's own advice."""
    with pytest.raises(SessionError) as caught:
        read_session(CORPUS / name, APP_LIMITS)
    message = str(caught.value)
    words = re.findall(r"[A-Za-z]+", re.sub(r'"[^"]*"', '""', message))  # the file's own text aside
    doubled = [a for a, b in itertools.pairwise(words) if a.lower() == b.lower() and len(a) > 1]
    assert not doubled, f"doubled word in {message!r}"
    assert not re.search(r"\d{18,}", message.replace(",", "")), message  # a float's shortest form has <= 17
    assert "sys." not in message and "set_int_max_str_digits" not in message


@pytest.mark.parametrize("dt, shown", [(1e-300, "dt = 1e-300 s is about 3.8e+301"),
                                        (1.2345678901234e-9, "dt = 1.23456789e-09 s is 30,536,280,868"),
                                        (1e-4, "dt = 0.0001 s is 376,991")])
def test_numbers_in_messages_are_compact_and_exact_enough(dt, shown):
    document = json.loads((CORPUS / "valid.springlab.json").read_text("utf-8"))
    document["run"]["dt"] = dt
    with pytest.raises(SessionError) as caught:
        loads(json.dumps(document), APP_LIMITS)
    assert shown in str(caught.value)


def test_a_huge_integer_is_named_by_its_length_in_any_field():
    document = (CORPUS / "valid.springlab.json").read_text("utf-8")
    for field in ('"style": 0', '"density": 30'):
        huge = document.replace(field, field.split(":")[0] + ": -" + "9" * 8000)
        with pytest.raises(SessionError, match="an integer with 8,000 digits, which is too large"):
            loads(huge, APP_LIMITS)


def test_a_laws_constants_round_trip_and_are_validated_like_every_field():
    session = dataclasses.replace(sample_session(), oscillator=Oscillator(
        spring="k*x + eps*x**3", forcing="A*sin(omega*t) + A2*sin(2*omega*t)", constants={"eps": 0.3, "A2": -1.5}))
    document = json.loads(dumps(session))
    assert document["oscillator"]["constants"] == {"A2": -1.5, "eps": 0.3}
    assert loads(dumps(session), APP_LIMITS) == session

    def refused(edit) -> str:
        broken = json.loads(dumps(session))
        edit(broken["oscillator"])
        with pytest.raises(SessionError) as caught:
            from_dict(broken, APP_LIMITS)
        return str(caught.value)

    assert "oscillator.constants.eps: must be a finite number, got \"NaN\"" in refused(
        lambda o: o["constants"].update(eps="NaN"))
    assert "oscillator.constants.eps: must be a finite number, got true" in refused(
        lambda o: o["constants"].update(eps=True))
    assert "oscillator.constants: must be a JSON object of names and numbers" in refused(
        lambda o: o.update(constants=[0.3]))
    assert "oscillator.constants.x: 'x' already has a meaning" in refused(lambda o: o["constants"].update(x=1.0))
    assert "oscillator.spring: the name 'eps' is not defined; declare it" in refused(
        lambda o: o["constants"].pop("eps"))
    assert "at most 16 constants" in refused(lambda o: o.update(constants={f"c{i}": 1.0 for i in range(17)}))


def test_a_version_1_file_without_constants_still_opens():
    document = to_dict(sample_session())
    del document["oscillator"]["constants"]
    assert from_dict(document, APP_LIMITS).oscillator.constants == {}
