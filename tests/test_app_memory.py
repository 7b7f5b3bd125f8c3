"""Freed memory goes back to the system once the window has been idle, never during a burst."""

import sys

import numpy as np
import pytest

from springlab.app import MainWindow
from springlab.app.memory import IdleTrimmer, release_free_memory


def rss_mb() -> float:
    with open("/proc/self/statm") as statm:
        return int(statm.read().split()[1]) * 4096 / 2**20


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="glibc's malloc_trim")
def test_release_returns_freed_heap_to_the_system():
    # Many mid-sized arrays (below the mmap threshold) land in the heap; freed, glibc keeps them.
    blocks = [np.ones(100_000 // 8) for _ in range(2_000)]  # ~200 MB
    del blocks[::2]
    del blocks[: len(blocks) - 10]
    before = rss_mb()
    assert release_free_memory()
    assert rss_mb() < before - 50


def test_the_window_releases_memory_only_after_a_quiet_spell_and_off_the_gui_thread(qtbot, monkeypatch):
    import threading

    from springlab.app import memory

    threads: list[str] = []
    real = memory.release_free_memory
    monkeypatch.setattr(memory, "release_free_memory", lambda: (threads.append(threading.current_thread().name),
                                                                real())[1])
    window = MainWindow()
    qtbot.addWidget(window)
    window.redrawn.disconnect(window.memory.poke)  # the window's own trimmer: replaced by one to watch
    window.memory.stop()
    window.memory = trimmer = IdleTrimmer(window, idle_ms=5000)
    window.redrawn.connect(trimmer.poke)
    window.show()
    qtbot.waitExposed(window)
    for b in np.linspace(0.1, 1.0, 10):  # a burst: each redraw starts the wait again (no timing assumed)
        window.state.update(b=float(b))
        qtbot.waitUntil(lambda: not window.scheduler.pending, timeout=5000)
        assert trimmer.remaining_ms > 3000
        assert trimmer.releases == 0
    trimmer.set_idle_ms(100)
    trimmer.poke()
    qtbot.waitUntil(lambda: trimmer.releases == 1, timeout=5000)
    qtbot.wait(400)
    assert trimmer.releases == 1  # once per quiet spell, not on a timer
    assert threads == ["springlab-memory"]  # a trim of a big heap takes a while: never on the GUI thread
