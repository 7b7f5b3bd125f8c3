"""The ``springlab`` command starts the window with malloc as Python's object allocator (glibc only).

Each case runs the command's ``main()`` in a fresh interpreter, as the
console script does (no arguments: ``sys.argv``), with the window's start
replaced by a line saying which allocator serves Python's objects, so the
restart itself (same process, same arguments) is what is checked.
"""

from __future__ import annotations

import os
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

from springlab.process_policy import object_allocator

ROOT = Path(__file__).resolve().parents[1]

#: The command's entry point, with the window's start replaced by a report of the allocator.
ENTRY = textwrap.dedent("""
    import os, sys
    print("started", os.getpid(), flush=True)
    import springlab.cli
    import subprocess

    def report(*args, **kwargs):
        child = subprocess.run([sys.executable, "-c", "import sys; print(sys.getallocatedblocks())"],
                               capture_output=True, text=True, check=True).stdout.strip()
        print("window", os.getpid(), sys.getallocatedblocks(), child, os.environ.get("PYTHONMALLOC"), sys.argv[1:],
              flush=True)
        return 0

    springlab.cli._run_app = report
    from springlab.__main__ import main
    sys.exit(main())
""")

GLIBC = sys.platform.startswith("linux") and bool(os.confstr("CS_GNU_LIBC_VERSION"))
pytestmark = pytest.mark.skipif(not GLIBC, reason="the policy is for Linux with glibc only")


def run_command(*arguments: str, **environment: str) -> list[list[str]]:
    env = {key: value for key, value in os.environ.items()
           if key not in (object_allocator.ENVIRONMENT, object_allocator.MARKER)}
    env.update(QT_QPA_PLATFORM="offscreen", PYTHONPATH=str(ROOT), **environment)
    result = subprocess.run([sys.executable, "-c", ENTRY, *arguments], env=env, capture_output=True, text=True,
                            timeout=120, check=False)
    assert result.returncode == 0, result.stderr
    return [line.split(" ", 1) for line in result.stdout.splitlines()
            if line.startswith(("started", "window"))]


def test_a_start_of_the_window_runs_again_in_the_same_process_with_malloc_serving_pythons_objects():
    lines = run_command("--preset", "resonance")
    assert [kind for kind, _ in lines] == ["started", "started", "window"]
    first, second = lines[0][1], lines[1][1]
    assert first == second  # the same process: a launcher or a signal sent to it still reaches the app
    pid, blocks, child_blocks, allocator, arguments = lines[2][1].split(" ", 4)
    assert pid == first
    assert blocks == "0"  # no object in Python's arenas
    assert arguments == "['--preset', 'resonance']"
    # What the window starts (the kernels' compilation) gets the user's environment and Python's allocator.
    assert allocator == "None" and int(child_blocks) > 0


def test_an_allocator_the_user_chose_is_kept():
    lines = run_command("--preset", "resonance", PYTHONMALLOC="pymalloc")
    assert [kind for kind, _ in lines] == ["started", "window"]
    _pid, blocks, child_blocks, allocator, _arguments = lines[1][1].split(" ", 4)
    assert allocator == "pymalloc" and int(blocks) > 0 and int(child_blocks) > 0


def test_malloc_chosen_by_the_user_is_kept_for_what_the_window_starts_too():
    lines = run_command("--preset", "resonance", PYTHONMALLOC="malloc")
    assert [kind for kind, _ in lines] == ["started", "window"]
    _pid, blocks, child_blocks, allocator, _arguments = lines[1][1].split(" ", 4)
    assert (blocks, child_blocks, allocator) == ("0", "0", "malloc")


@pytest.mark.parametrize("arguments", [["--list-presets"], ["--version"], ["export", "--help"], ["fit", "--help"]])
def test_commands_that_end_by_themselves_run_as_started(arguments):
    assert [kind for kind, _ in run_command(*arguments)] == ["started"]


def test_main_called_by_a_program_never_restarts_its_process(monkeypatch):
    import springlab.__main__ as entry
    import springlab.cli

    restarts = []
    monkeypatch.setattr(os, "execve", lambda *args: restarts.append(args))
    monkeypatch.setattr(springlab.cli, "_run_app", lambda *args, **kwargs: 0)
    assert entry.main(["--preset", "resonance"]) == 0
    assert restarts == []


@pytest.mark.parametrize("arguments, opens", [
    ([], True), (["lesson.springlab.json"], True), (["--preset", "pendulum"], True), (["--desktop", "a.json"], True),
    (["export", "--preset", "x", "--png", "a.png"], False), (["fit", "data.csv"], False), (["--prepare"], False),
    (["--help"], False), (["-h"], False), (["--version"], False), (["--list-presets"], False),
])
def test_which_starts_open_the_window(arguments, opens):
    assert object_allocator.opens_a_window(arguments) is opens


def test_where_the_interpreter_would_not_read_the_choice_nothing_restarts(monkeypatch):
    assert not object_allocator.wanted({"PYTHONMALLOC": "pymalloc"})
    monkeypatch.setattr(sys, "frozen", True, raising=False)
    assert not object_allocator.wanted({})
    monkeypatch.delattr(sys, "frozen")
    monkeypatch.setattr(sys, "platform", "darwin")
    assert not object_allocator.wanted({})


def test_an_interpreter_that_cannot_start_again_goes_on_as_it_is(monkeypatch):
    def refuse(*_args):
        raise PermissionError("not executable")

    monkeypatch.delenv("PYTHONMALLOC", raising=False)
    monkeypatch.setattr(os, "execve", refuse)
    assert object_allocator.restart_with_malloc() is False
