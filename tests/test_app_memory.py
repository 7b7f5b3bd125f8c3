"""Freed memory goes back to the system once the window has been idle, never during a burst."""

import sys

import numpy as np
import pytest

from springlab.app import MainWindow
from springlab.app.compute.memory import IdleTrimmer, release_free_memory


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

    from springlab.app.compute import memory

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
        qtbot.waitUntil(lambda: not window.engine.busy, timeout=5000)
        assert trimmer.remaining_ms > 3000
        assert trimmer.releases == 0
    trimmer.set_idle_ms(100)
    trimmer.poke()
    qtbot.waitUntil(lambda: trimmer.releases == 1, timeout=5000)
    qtbot.wait(400)
    assert trimmer.releases == 1  # once per quiet spell, not on a timer
    assert threads == ["springlab-memory"]  # a trim of a big heap takes a while: never on the GUI thread


TUNED_FREE = """
import ctypes, os, sys
import numpy as np
from springlab.app.compute.memory import tune_allocator

class MallInfo2(ctypes.Structure):
    _fields_ = [(name, ctypes.c_size_t) for name in
                "arena ordblks smblks hblks hblkhd usmblks fsmblks uordblks fordblks keepcost".split()]

libc = ctypes.CDLL("libc.so.6")
if not hasattr(libc, "mallinfo2"):
    print("skip"); sys.exit()
libc.mallinfo2.restype = MallInfo2
mapped = lambda: libc.mallinfo2().hblkhd  # bytes in allocations with pages of their own
if sys.argv[1] == "tuned":
    print(sorted(tune_allocator()))
big = np.ones(16 * 2**20 // 8)  # untuned, glibc raises its mmap threshold to 16 MB when this is freed
del big
before = mapped()
array = np.ones(2 * 2**20 // 8)
print(mapped() - before >= 2 * 2**20)  # the 2 MB array got pages of its own: freeing it returns them at once
"""


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="glibc's mallopt")
@pytest.mark.parametrize("mode", ["tuned", "untuned"])
def test_after_tuning_a_large_free_does_not_send_later_arrays_to_the_heap(mode):
    import os
    import subprocess
    from pathlib import Path

    import springlab

    env = {name: value for name, value in os.environ.items() if not name.startswith("MALLOC_")}
    env["PYTHONPATH"] = str(Path(springlab.__file__).resolve().parents[1])
    result = subprocess.run([sys.executable, "-c", TUNED_FREE, mode], capture_output=True, text=True, env=env,
                            check=True, timeout=60)
    lines = result.stdout.split("\n")
    if lines[0] == "skip":
        pytest.skip("mallinfo2 needs glibc 2.33")
    if mode == "tuned":  # a fresh process, so the heap has no free chunk the array could reuse
        assert lines[0] == "['MALLOC_ARENA_MAX', 'MALLOC_MMAP_THRESHOLD_']"
        assert lines[1] == "True"
    else:  # what the tuning prevents: glibc's own behaviour puts it on the heap
        assert lines[0] == "False"


def test_the_users_malloc_variables_win(monkeypatch):
    from springlab.app.compute.memory import tune_allocator

    monkeypatch.setenv("MALLOC_MMAP_THRESHOLD_", "65536")
    monkeypatch.setenv("MALLOC_ARENA_MAX", "4")
    assert tune_allocator() == {}


def test_an_idle_release_empties_qts_pixmap_cache_except_while_playback_uses_it(qtbot):
    from PySide6.QtGui import QPixmap, QPixmapCache

    from springlab.app.compute.memory import PIXMAP_CACHE_DEFAULT_KB

    trimmer = IdleTrimmer(idle_ms=10)
    pixmap = QPixmap(64, 64)
    pixmap.fill()
    assert QPixmapCache.cacheLimit() == PIXMAP_CACHE_DEFAULT_KB
    QPixmapCache.insert("springlab-test", pixmap)
    trimmer.poke()
    qtbot.waitUntil(lambda: trimmer.releases == 1, timeout=3000)
    assert QPixmapCache.find("springlab-test") is None
    QPixmapCache.setCacheLimit(4 * PIXMAP_CACHE_DEFAULT_KB)  # as playback raises it for the plots' items
    try:
        QPixmapCache.insert("springlab-test", pixmap)
        trimmer.poke()
        qtbot.waitUntil(lambda: trimmer.releases == 2, timeout=3000)
        assert QPixmapCache.find("springlab-test") is not None
    finally:
        QPixmapCache.setCacheLimit(PIXMAP_CACHE_DEFAULT_KB)
        QPixmapCache.clear()
