"""The command line's refusal corpus (``tests/data/cli_arguments/refused.json``): each argument list
ends with its status and a line in words, never a traceback, and writes nothing (the session read stays)."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import pytest
from test_cli import CORPUS, run

CASES = json.loads((Path(__file__).parent / "data" / "cli_arguments" / "refused.json").read_text("utf-8"))


@pytest.mark.parametrize("case", CASES, ids=lambda case: " ".join(case["args"])[-60:])
def test_a_refused_command_says_why_and_writes_nothing(tmp_path, case):
    session = tmp_path / "in.springlab.json"
    shutil.copyfile(CORPUS / "valid.springlab.json", session)
    before = session.read_bytes()

    def filled(text: str) -> str:
        return text.format(corpus=CORPUS, tmp=tmp_path, tmpname=tmp_path.name)

    result = run(*(filled(a) for a in case["args"]), cwd=tmp_path)
    assert result.returncode == case["status"], result.stderr
    assert filled(case["stderr"]) in result.stderr and "Traceback" not in result.stderr
    assert session.read_bytes() == before
    assert [p.name for p in tmp_path.iterdir()] == [session.name]
