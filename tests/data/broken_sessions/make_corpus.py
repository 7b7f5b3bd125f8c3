"""Write the broken-session corpus beside this script (run once; the files are committed).

    python tests/data/broken_sessions/make_corpus.py

Each file breaks one rule of the session format; ``expected.json`` says what
its error message must contain (read by ``tests/test_session_format.py`` and
``tests/test_session_window.py``). ``valid.springlab.json`` is the
well-formed document the others are made from.
"""

from __future__ import annotations

import copy
import json
from pathlib import Path

HERE = Path(__file__).resolve().parent

VALID = {
    "format": "springlab-session",
    "version": 1,
    "app_version": "0.1.0",
    "preset": None,
    "oscillator": {"m": 1.0, "k": 1.0, "b": 0.1, "A": 0.5, "omega": 1.0},
    "run": {"x0": 1.0, "v0": 0.0, "t_end": 37.69911184307752, "dt": 0.007539822368615503, "scheme": "rk4"},
    "seeds": [
        {"x0": 0.5, "v0": -1.0, "direction": "forward", "style": 0, "visible": True},
        {"x0": -2.0, "v0": 1.5, "direction": "both", "style": 1, "visible": True},
        {"x0": 2.5, "v0": 0.0, "direction": "backward", "style": 3, "visible": False},
        {"x0": 1.0, "v0": 1.0, "direction": "forward", "style": 4, "visible": True},
    ],
    "view": {
        "time": {"x": [0.0, 37.69911184307752], "y": [-5.0, 5.0], "automatic": True},
        "phase": {"x": [-4.0, 4.0], "y": [-3.0, 3.0], "automatic": False},
    },
    "phase_plane": {"field": True, "density": 30, "scaled": False, "nullclines": True, "equilibria": True,
                    "manifolds": False, "field_time": 0.0},
    "display": {"theme": "dark", "zoom": 1.15},
}


#: What the one error message for each broken file must contain (the field path first).
EXPECTED = {
    "truncated.springlab.json": "not valid JSON",
    "empty.springlab.json": "the file is empty",
    "whitespace.springlab.json": "the file is empty",
    "array.springlab.json": "must be a JSON object",
    "not_a_session.springlab.json": "format: is missing",
    "wrong_format.springlab.json": "format: must be \"springlab-session\"",
    "unknown_version.springlab.json": "version: must be 1",
    "version_string.springlab.json": "version: must be 1, 2 or 3, got \"1\"",
    "mass_string.springlab.json": "oscillator.m: must be a finite number, got \"heavy\"",
    "negative_mass.springlab.json": "oscillator.m: must be a finite real number greater than 0",
    "unknown_field.springlab.json": "oscillator.mass: is not a field of oscillator",
    "missing_run.springlab.json": "run: is missing",
    "run_not_object.springlab.json": "run: must be a JSON object",
    "nan_literal.springlab.json": "seeds[3].x0: must be a finite number, got NaN",
    "nan_string.springlab.json": "seeds[3].x0: must be a finite number, got \"NaN\"",
    "infinity_dt.springlab.json": "run.dt: must be a finite number greater than 0, got Infinity",
    "overflow_number.springlab.json": "oscillator.k: must be a finite number, got 1e999",
    "bool_as_number.springlab.json": "run.x0: must be a finite number, got true",
    "negative_dt.springlab.json": "run.dt: must be a finite number greater than 0, got -0.01",
    "too_many_steps.springlab.json": "run.dt: t_end/dt must be at most 200,000 steps",
    "unknown_scheme.springlab.json": "run.scheme: must be one of \"euler\", \"euler-cromer\", \"rk2\", \"rk4\"",
    "too_many_seeds.springlab.json": "seeds: must hold at most 200 seeds, got 201",
    "seed_not_object.springlab.json": "seeds[1]: must be a JSON object",
    "bad_direction.springlab.json": "seeds[0].direction: must be one of \"forward\", \"backward\", \"both\"",
    "negative_style.springlab.json": "seeds[2].style: must be a whole number from 0",
    "visible_string.springlab.json": "seeds[0].visible: must be true or false, got \"yes\"",
    "reversed_range.springlab.json": "view.phase.x: must have low < high",
    "range_one_number.springlab.json": "view.time.y: must be [low, high]",
    "density_too_high.springlab.json": "phase_plane.density: must be a whole number from 10 to 60, got 1000",
    "field_time_after_end.springlab.json": "phase_plane.field_time: must be a finite number from 0 to",
    "unknown_theme.springlab.json": "display.theme: must be one of \"light\", \"dark\", \"projector\", got \"neon\"",
    "zoom_too_big.springlab.json": "display.zoom: must be a finite number from 0.6 to 3, got 50.0",
    "long_preset.springlab.json": "preset: must be at most 500 characters, got 10,000",
    "long_scheme.springlab.json": "run.scheme: must be one of",
    "duplicate_key.springlab.json": "the key \"m\" appears twice",
    "deeply_nested.springlab.json": "nested too deeply",
    "utf16_bom.springlab.json": "the file is UTF-16 text; a session must be UTF-8",
    "utf16_no_bom.springlab.json": "NUL bytes",
    "latin1.springlab.json": "the file is not UTF-8 text (byte 0xE9",
    "binary.springlab.json": "NUL bytes",
    "unterminated_string.springlab.json": "not valid JSON: Unterminated string starting at line 5, column 13",
    "tiny_dt.springlab.json": "run.dt: t_end/dt must be at most 200,000 steps; t_end = 37.69911184 s with "
                              "dt = 1e-300 s is about 3.8e+301",
    "huge_integer.springlab.json": "oscillator.k: must be a finite number, got an integer with 5,000 digits, "
                                   "which is too large",
    # Values that pass as finite numbers but overflow what is computed from them (m·ω², a slider position).
    "omega_overflows.springlab.json": "oscillator.omega: must be between -1e6 and 1e6 (larger values overflow",
    "k_overflows.springlab.json": "oscillator.k: must be between -1e6 and 1e6",
    "b_overflows.springlab.json": "oscillator.b: must be between -1e6 and 1e6",
    "amplitude_overflows.springlab.json": "oscillator.A: must be between -1e6 and 1e6",
    "constant_overflows.springlab.json": "oscillator.constants.eps: must be between -1e6 and 1e6",
    "start_overflows.springlab.json": "run.x0: must be between -1e12 and 1e12",
    "seed_overflows.springlab.json": "seeds[1].v0: must be between -1e12 and 1e12",
    "duration_overflows.springlab.json": "run.t_end: must be at most 1e12",
    "lone_surrogate_preset.springlab.json": "preset: holds an invalid character (a lone UTF-16 surrogate, U+D800",
    "lone_surrogate_law.springlab.json": "oscillator.spring: holds an invalid character",
    "range_of_one_float_width.springlab.json": "view.time.y: must have low < high (a range of non-zero width), "
                                               "got [1.0, 1.0000000000000002]",
}


def changed(edit) -> str:
    document = copy.deepcopy(VALID)
    edit(document)
    return json.dumps(document, indent=2, ensure_ascii=False)


def main() -> None:
    text = json.dumps(VALID, indent=2)
    files: dict[str, bytes | str] = {
        "valid.springlab.json": text,
        "truncated.springlab.json": text[: len(text) // 2],
        "empty.springlab.json": b"",
        "whitespace.springlab.json": "  \n\t\n",
        "array.springlab.json": "[1, 2, 3]",
        "not_a_session.springlab.json": json.dumps({"name": "my-package", "version": "1.0.0"}),
        "wrong_format.springlab.json": changed(lambda d: d.update(format="springlab-settings")),
        "unknown_version.springlab.json": changed(lambda d: d.update(version=99)),
        "version_string.springlab.json": changed(lambda d: d.update(version="1")),
        "mass_string.springlab.json": changed(lambda d: d["oscillator"].update(m="heavy")),
        "negative_mass.springlab.json": changed(lambda d: d["oscillator"].update(m=-1.0)),
        "unknown_field.springlab.json": changed(lambda d: d["oscillator"].update(mass=2.0)),
        "missing_run.springlab.json": changed(lambda d: d.pop("run")),
        "run_not_object.springlab.json": changed(lambda d: d.update(run=[1, 0, 10, 0.01, "rk4"])),
        "nan_literal.springlab.json": changed(lambda d: d["seeds"][3].update(x0=float("nan"))),
        "nan_string.springlab.json": changed(lambda d: d["seeds"][3].update(x0="NaN")),
        "infinity_dt.springlab.json": changed(lambda d: d["run"].update(dt=float("inf"))),
        "overflow_number.springlab.json": text.replace('"k": 1.0', '"k": 1e999'),
        "bool_as_number.springlab.json": changed(lambda d: d["run"].update(x0=True)),
        "negative_dt.springlab.json": changed(lambda d: d["run"].update(dt=-0.01)),
        "too_many_steps.springlab.json": changed(lambda d: d["run"].update(dt=1e-9)),
        "unknown_scheme.springlab.json": changed(lambda d: d["run"].update(scheme="leapfrog")),
        "too_many_seeds.springlab.json": changed(
            lambda d: d.update(seeds=[{"x0": i * 0.01, "v0": 0.0} for i in range(201)])),
        "seed_not_object.springlab.json": changed(lambda d: d["seeds"].__setitem__(1, [0.5, 1.0])),
        "bad_direction.springlab.json": changed(lambda d: d["seeds"][0].update(direction="sideways")),
        "negative_style.springlab.json": changed(lambda d: d["seeds"][2].update(style=-1)),
        "visible_string.springlab.json": changed(lambda d: d["seeds"][0].update(visible="yes")),
        "reversed_range.springlab.json": changed(lambda d: d["view"]["phase"].update(x=[4.0, -4.0])),
        "range_one_number.springlab.json": changed(lambda d: d["view"]["time"].update(y=[1.0])),
        "density_too_high.springlab.json": changed(lambda d: d["phase_plane"].update(density=1000)),
        "field_time_after_end.springlab.json": changed(lambda d: d["phase_plane"].update(field_time=1e6)),
        "unknown_theme.springlab.json": changed(lambda d: d["display"].update(theme="neon")),
        "zoom_too_big.springlab.json": changed(lambda d: d["display"].update(zoom=50.0)),
        "long_preset.springlab.json": changed(lambda d: d.update(preset="x" * 10_000)),
        "long_scheme.springlab.json": changed(lambda d: d["run"].update(scheme="rk4" * 5_000)),
        "duplicate_key.springlab.json": text.replace('"m": 1.0,', '"m": 1.0, "m": 2.0,'),
        "deeply_nested.springlab.json": "[" * 100_000 + "]" * 100_000,
        "utf16_bom.springlab.json": b"\xff\xfe" + text.encode("utf-16-le"),
        "utf16_no_bom.springlab.json": text.encode("utf-16-le"),
        "latin1.springlab.json": changed(lambda d: d.update(preset="Résonance")).encode("latin-1"),
        "binary.springlab.json": bytes(range(256)) * 4,
        "unterminated_string.springlab.json": text[: text.index('"preset"')] + '"preset": "Reso',
        "tiny_dt.springlab.json": changed(lambda d: d["run"].update(dt=1e-300)),
        "huge_integer.springlab.json": text.replace('"k": 1.0', '"k": 1' + "0" * 4999),
        "omega_overflows.springlab.json": changed(lambda d: d["oscillator"].update(omega=1e155)),
        "k_overflows.springlab.json": changed(lambda d: d["oscillator"].update(k=2e306)),
        "b_overflows.springlab.json": changed(lambda d: d["oscillator"].update(b=1e306)),
        "amplitude_overflows.springlab.json": changed(lambda d: d["oscillator"].update(A=1e308)),
        "constant_overflows.springlab.json": changed(lambda d: d["oscillator"].update(
            spring="k*x + eps*x**3", constants={"eps": 1e308})),
        "start_overflows.springlab.json": changed(lambda d: d["run"].update(x0=-1e300)),
        "seed_overflows.springlab.json": changed(lambda d: d["seeds"][1].update(v0=1e200)),
        "duration_overflows.springlab.json": changed(lambda d: d["run"].update(t_end=1e300, dt=1e296)),
        # JSON may spell a lone surrogate ("\ud800"); json.dumps writes it escaped, as a hostile file would.
        "lone_surrogate_preset.springlab.json": text.replace('"preset": null', '"preset": "\\ud800"'),
        "lone_surrogate_law.springlab.json": text.replace('"k": 1.0,', '"k": 1.0, "spring": "k*x\\udfff",'),
        "range_of_one_float_width.springlab.json": changed(
            lambda d: d["view"]["time"].update(y=[1.0, 1.0000000000000002])),
    }
    assert set(files) - {"valid.springlab.json"} == set(EXPECTED)
    (HERE / "expected.json").write_text(json.dumps(EXPECTED, indent=2, ensure_ascii=False) + "\n", "utf-8")
    for name, content in files.items():
        data = content.encode("utf-8") if isinstance(content, str) else content
        (HERE / name).write_bytes(data)
    print(f"wrote {len(files)} files to {HERE}")


if __name__ == "__main__":
    main()
