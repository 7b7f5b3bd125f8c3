"""Measurement.from_csv against the files sensor software writes, and Measurement from arrays.

Each header style is written here as its tool exports it, with a known motion
x = 0.3 + 0.05·cos(2t) (or its acceleration), so the values read can be
checked number by number after the unit conversion.
"""

from __future__ import annotations

import os
import threading

import numpy as np
import pytest

from springlab.model import Measurement, RecordingError, recording_csv

T = np.round(np.linspace(0.0, 4.0, 41), 6)
X = np.round(0.3 + 0.05 * np.cos(2.0 * T), 6)  # metres
A = np.round(-0.2 * np.cos(2.0 * T), 6)  # m/s², the acceleration of X − 0.3


def write(tmp_path, text: str, name: str = "run.csv"):
    path = tmp_path / name
    path.write_text(text, encoding="utf-8")
    return path


def rows(columns, sep: str = ",", decimal: str = ".") -> str:
    return "\n".join(sep.join(f"{v:.6g}".replace(".", decimal) for v in row) for row in zip(*columns, strict=True))


HEADERS = {
    # Vernier Graphical Analysis: "Run 1: " before each column.
    "vernier-ga": ("Run 1: Time (s),Run 1: Position (m),Run 1: Velocity (m/s)\n", ",", ".", (T, X, X * 0), 1.0),
    # Logger Pro, text export with tabs.
    "logger-pro": ("Latest: Time (s)\tLatest: Position (m)\n", "\t", ".", (T, X), 1.0),
    # PASCO Capstone: the unit between the name and the run.
    "pasco": ("Time (s) Run #1,Position (m) Run #1\n", ",", ".", (T, X), 1.0),
    # Tracker: the track's name, then bare short names (no units: SI assumed, and said).
    "tracker": ("mass A\nt,x,y\n", ",", ".", (T, X * 0 + 0.1, X), 1.0),
    # A spreadsheet in centimetres and milliseconds, decimal commas and semicolons.
    "spreadsheet-cm-ms": ("t (ms);x (cm)\n", ";", ",", (T * 1000, X * 100), 1.0),
    "millimetres-tab": ("Time (s)\tDistance (mm)\n", "\t", ",", (T, X * 1000), 1.0),
    # Logger Pro's older layout: names on one line, units on the next.
    "names-then-units": ("Time\tPosition\ns\tm\n", "\t", ".", (T, X), 1.0),
}


@pytest.mark.parametrize("style", HEADERS)
def test_each_header_style_is_read_in_si(tmp_path, style):
    header, sep, decimal, columns, _ = HEADERS[style]
    path = write(tmp_path, header + rows(columns, sep, decimal) + "\n")
    measurement = Measurement.from_csv(path)
    assert measurement.quantity == "x"
    np.testing.assert_allclose(measurement.t, T, rtol=0, atol=1e-9)
    np.testing.assert_allclose(measurement.x, X, rtol=0, atol=1e-9)
    assert measurement.source.startswith("run.csv: ")


def test_tracker_without_units_says_what_it_assumed_and_takes_the_column_that_moves(tmp_path):
    header, sep, decimal, columns, _ = HEADERS["tracker"]
    measurement = Measurement.from_csv(write(tmp_path, header + rows(columns, sep, decimal)))
    assert "'y'" in measurement.source
    notes = " ".join(measurement.notes)
    assert "moves most" in notes and "read as s" in notes and "read as m" in notes


@pytest.mark.parametrize("sep,decimal", [(",", "."), (";", ","), ("\t", ".")])
def test_phyphox_acceleration_export(tmp_path, sep, decimal):
    """phyphox: quoted headers, x/y/z and |a|; the axis that moves is taken, the unsigned |a| never."""
    names = ["Time (s)", "Acceleration x (m/s^2)", "Acceleration y (m/s^2)", "Acceleration z (m/s^2)",
             "Absolute acceleration (m/s^2)"]
    header = sep.join(f'"{n}"' for n in names) + "\n"
    lines = [sep.join(f"{v:.9E}".replace(".", decimal) for v in (t, 0.01, 9.81, a, 9.9 + 3 * a))
             for t, a in zip(T, A, strict=True)]
    measurement = Measurement.from_csv(write(tmp_path, header + "\n".join(lines)))
    assert measurement.quantity == "a" and measurement.x is None
    np.testing.assert_allclose(measurement.a, A, atol=1e-9)
    assert "Acceleration z" in measurement.source


def test_several_runs_side_by_side_pair_the_motion_with_its_own_time(tmp_path):
    """Capstone writes each run's columns side by side; the run that moves most is read with its own times."""
    header = "Time (s) Run #1,Position (m) Run #1,Time (s) Run #2,Position (m) Run #2\n"
    quiet = np.full_like(X, 0.3)
    measurement = Measurement.from_csv(write(tmp_path, header + rows((T + 100, quiet, T, X))))
    np.testing.assert_allclose(measurement.t, T, atol=1e-9)
    np.testing.assert_allclose(measurement.x, X, atol=1e-9)
    assert "Run #2" in measurement.source and "nearest before" in " ".join(measurement.notes)


def test_position_is_preferred_to_acceleration(tmp_path):
    text = "Time (s),Acceleration (m/s^2),Position (m)\n" + rows((T, A, X))
    measurement = Measurement.from_csv(write(tmp_path, text))
    assert measurement.quantity == "x"
    np.testing.assert_allclose(measurement.x, X, atol=1e-9)


def test_unsorted_uneven_times_blank_and_nan_rows(tmp_path):
    rng = np.random.default_rng(4)
    t = np.sort(rng.uniform(0.0, 5.0, 60))
    x = np.cos(3.0 * t)
    order = rng.permutation(60)
    lines = ["t (s),x (m)"]
    for i, j in enumerate(order):
        lines.append(f"{t[j]:.17g},{x[j]:.17g}")
        if i % 10 == 3:
            lines += ["", f"{t[j] + 0.001:.17g},NaN", ",", f"{t[j] + 0.002:.17g},"]
    measurement = Measurement.from_csv(write(tmp_path, "\n".join(lines)))
    np.testing.assert_array_equal(measurement.t, t)
    np.testing.assert_array_equal(measurement.x, x)
    assert measurement.skipped == 12  # a NaN and an empty cell, six times over; a row of blanks is no row


def test_columns_and_units_can_be_named_when_the_header_is_unclear(tmp_path):
    text = "when,where,other\n" + rows((T * 1000, X * 100, X))
    path = write(tmp_path, text)
    measurement = Measurement.from_csv(path, time="when", value=1, time_unit="ms", value_unit="cm")
    np.testing.assert_allclose(measurement.t, T, atol=1e-12)
    np.testing.assert_allclose(measurement.x, X, atol=1e-12)


@pytest.mark.parametrize("text,expected", [
    ("t (s),x (m)\n0,0.1\n0.1,0.2\n0.2,abc\n", "line 4: 'x (m)' holds 'abc'; expected a number such as 0.125"),
    ("t (s);x (m)\n0;0,1\n0,1;zwei\n", "line 3: 'x (m)' holds 'zwei'; expected a number such as 0,125"),
    ("t (s),x (furlong)\n0,1\n1,2\n", "the unit 'furlong' of 'x (furlong)' is not one SpringLab reads; "
                                      "expected one of m, cm, mm"),
    ("Voltage (V),Current (A)\n0,1\n1,2\n", "line 1: no column of the header is the time"),
    ("t (s),v (m/s)\n0,1\n1,2\n", "no column records the motion; expected a position such as 'x (m)'"),
    ("", "is empty: expected a header such as 't (s), x (m)'"),
    ("just words\nand more words\n", "has no row of numbers in its first 51 lines"),
    ("t (s),x (m)\n0,1\n1,2\n2,3\n", "a measurement needs at least 8 samples; got 3"),
    # The first line refused is named, whichever column it is in.
    ("t (s),x (m)\n0,0.1\n0.1,oops\nlater,0.3\n", "line 3: 'x (m)' holds 'oops'"),
    ("t (s),x (m)\n0,0.1\nsoon,0.2\n0.2,oops\n", "line 3: 't (s)' holds 'soon'"),
    # A quoted cell with a line break in it is one cell, refused whole.
    ('t (s),x (m)\n0,0.1\n0.1,"0.2\n0.3"\n', "line 3: 'x (m)' holds '0.2\\n0.3'"),
])
def test_refusals_name_the_line_and_what_was_expected(tmp_path, text, expected):
    with pytest.raises(RecordingError) as caught:
        Measurement.from_csv(write(tmp_path, text))
    assert expected in str(caught.value)
    assert str(caught.value).startswith("run.csv")
    assert "Traceback" not in str(caught.value)


def test_a_binary_file_a_folder_and_a_missing_file_are_refused(tmp_path):
    binary = tmp_path / "photo.csv"
    binary.write_bytes(b"\x89PNG\r\n\x1a\n\0\0\0\rIHDR")
    with pytest.raises(RecordingError, match="is not a text table"):
        Measurement.from_csv(binary)
    with pytest.raises(RecordingError, match=r"not a regular file \(it is a folder\)"):
        Measurement.from_csv(tmp_path)
    with pytest.raises(RecordingError, match="no such file"):
        Measurement.from_csv(tmp_path / "missing.csv")


@pytest.mark.skipif(not hasattr(os, "mkfifo"), reason="named pipes are a POSIX feature")
def test_a_named_pipe_is_refused_without_blocking(tmp_path):
    pipe = tmp_path / "pipe.csv"
    os.mkfifo(pipe)
    outcome = []
    reader = threading.Thread(target=lambda: outcome.append(_refusal(pipe)), daemon=True)
    reader.start()
    reader.join(10)
    assert outcome and "not a regular file (it is a named pipe)" in outcome[0]


def _refusal(path) -> str:
    try:
        Measurement.from_csv(path)
    except RecordingError as error:
        return str(error)
    return ""


def test_a_file_over_the_size_limit_is_refused_before_it_is_read(tmp_path, monkeypatch):
    path = write(tmp_path, "t (s),x (m)\n" + rows((T, X)))
    monkeypatch.setattr(recording_csv, "MAX_CSV_BYTES", 100)
    with pytest.raises(RecordingError, match=r"is \d+ bytes; a measurement file may be at most 100"):
        Measurement.from_csv(path)


def test_a_file_in_a_windows_encoding_is_read(tmp_path):
    path = tmp_path / "run.csv"
    path.write_bytes(("Zeit (s);Höhe (cm)\n" + rows((T, X * 100), ";", ",")).encode("cp1252"))
    measurement = Measurement.from_csv(path, value="Höhe (cm)")
    np.testing.assert_allclose(measurement.x, X, atol=1e-9)


# -- from arrays --------------------------------------------------------------

def test_from_arrays_sorts_and_drops_nan_rows():
    measurement = Measurement([3.0, 1.0, 2.0, np.nan, 4, 5, 6, 7, 8, 9], x=[30, 10, 20, 1, 40, np.nan, 60, 70, 80, 90])
    np.testing.assert_array_equal(measurement.t, [1, 2, 3, 4, 6, 7, 8, 9])
    np.testing.assert_array_equal(measurement.x, [10, 20, 30, 40, 60, 70, 80, 90])
    assert measurement.skipped == 2 and measurement.duration == 8.0 and len(measurement) == 8
    assert not measurement.t.flags.writeable


@pytest.mark.parametrize("kwargs,expected", [
    ({"t": T}, "give exactly one of them"),
    ({"t": T, "x": X, "a": X}, "give exactly one of them"),
    ({"t": T, "x": X[:-1]}, "t and x must be of equal length; got 41 and 40"),
    ({"t": T, "a": np.where(T > 1, np.inf, A)}, "a must hold finite numbers"),
    ({"t": T[:5], "x": X[:5]}, "at least 8 samples; got 5"),
    ({"t": np.ones(10), "x": np.arange(10.0)}, "all 10 samples are at the same time"),
    ({"t": [[1, 2]], "x": [[1, 2]]}, "t must be a 1-D sequence"),
    ({"t": ["a"] * 9, "x": X[:9]}, "t must be a sequence of real numbers"),
])
def test_from_arrays_refusals(kwargs, expected):
    with pytest.raises(RecordingError, match=None) as caught:
        Measurement(**kwargs)
    assert expected in str(caught.value)


def test_the_model_exports_the_recording_as_measurement_and_the_peaks_result_apart():
    import springlab.model
    from springlab.model import measurement, recording

    assert springlab.model.Measurement is recording.Measurement
    assert springlab.model.PeakMeasurement is measurement.PeakMeasurement
    assert not hasattr(measurement, "Measurement")
