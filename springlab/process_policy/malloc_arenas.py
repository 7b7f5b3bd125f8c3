"""One malloc arena for the ``springlab`` command's process (glibc only).

glibc gives threads arenas of their own (up to eight per core), and
``malloc_trim`` does not shrink a thread arena's free top: only a later free
in that arena does, past the trim threshold (``malloc_thresholds``). The
engine's two pool threads each kept up to that threshold of freed space
resident, which came and went with what they last computed: in a
20,000-action soak (seed 23), 0.2 to 13.5 MB of the RSS measured every 1,000
actions after the warm-up was those two arenas' free space. With one arena
the threads' freed memory is in the main heap, which ``malloc_trim``
returns (seed 1 of the same soak: +25.4 MB with thread arenas, +17.2 MB with
one). The threads allocate their arrays once per job, so they seldom wait
for each other's lock: every panel's stall per change stayed as it was
(``bench_panels``). A user's ``MALLOC_ARENA_MAX`` is kept.
"""

from __future__ import annotations

import os

from springlab.process_policy.malloc_thresholds import glibc_mallopt

__all__ = ["one_malloc_arena"]

_M_ARENA_MAX = -8


def one_malloc_arena() -> bool:
    """Let every thread allocate from the main heap from now on; False where not glibc or the user chose.

    Call it before the process starts its worker threads: a thread that has an arena keeps it.
    """
    if os.environ.get("MALLOC_ARENA_MAX"):
        return False
    mallopt = glibc_mallopt()
    return mallopt is not None and bool(mallopt(_M_ARENA_MAX, 1))
