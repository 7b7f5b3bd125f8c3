"""Under the command line's policy, freed memory goes back to the system once the window has been idle, never
during a burst."""

import sys

import numpy as np
import pytest

from springlab.app import MainWindow
from springlab.process_policy.idle_memory import IdleTrimmer, release_free_memory, release_when_idle


def rss_mb() -> float:
    with open("/proc/self/statm") as statm:
        return int(statm.read().split()[1]) * 4096 / 2**20


@pytest.mark.perf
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

    from springlab.process_policy import idle_memory as memory

    threads: list[str] = []
    real = memory.release_free_memory
    monkeypatch.setattr(memory, "release_free_memory", lambda: (threads.append(threading.current_thread().name),
                                                                real())[1])
    window = MainWindow()
    qtbot.addWidget(window)
    assert window.findChild(IdleTrimmer) is None  # a window alone leaves the process's memory to its program
    trimmer = release_when_idle(window)  # as the springlab command installs it
    trimmer.set_idle_ms(5000)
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


def test_the_wait_starts_again_when_the_engine_falls_quiet(qtbot):
    """A job cancelled after the last redraw frees its arrays when it ends: the release follows that."""
    window = MainWindow()
    qtbot.addWidget(window)
    trimmer = release_when_idle(window)
    trimmer.stop()
    assert trimmer.remaining_ms == -1
    window.engine.quiet.emit()
    assert trimmer.remaining_ms > 0


def test_an_idle_release_empties_qts_pixmap_cache_except_while_playback_uses_it(qtbot):
    from PySide6.QtGui import QPixmap, QPixmapCache

    from springlab.process_policy.idle_memory import PIXMAP_CACHE_DEFAULT_KB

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


def _live_heap_mb(qtbot) -> float:
    """Bytes malloc has handed out and not had back (every arena, and the blocks it mapped)."""
    import ctypes
    import gc

    class Info(ctypes.Structure):
        _fields_ = [(name, ctypes.c_size_t) for name in ("arena", "ordblks", "smblks", "hblks", "hblkhd", "usmblks",
                                                         "fsmblks", "uordblks", "fordblks", "keepcost")]

    mallinfo2 = ctypes.CDLL("libc.so.6").mallinfo2
    mallinfo2.restype = Info
    gc.collect()
    qtbot.wait(100)  # deleteLater's objects go with the event loop
    info = mallinfo2()
    return (info.uordblks + info.hblkhd) / 2**20


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="glibc's mallinfo2")
def test_panels_hidden_after_a_large_window_keep_no_copy_of_their_background(qtbot):
    """Every panel shown in a 3000 × 2000 window, then hidden again: their plots keep no viewport-sized pixmaps.

    A plot that caches its background keeps a copy of it at the size it was last
    painted, and a hidden plot is not painted again: about 14 MB here.
    """
    from PySide6.QtWidgets import QTabWidget

    window = MainWindow()
    qtbot.addWidget(window)
    window.resize(1024, 700)
    window.show()
    qtbot.waitExposed(window)
    for name in list(window.docks):
        try:
            window.panel(name)
        except KeyError:  # built with the window
            continue
    layout = window.saveState()

    def show_every_panel() -> None:
        for dock in window.docks.values():
            dock.show()
            dock.raise_()
            qtbot.wait(50)
            for tabs in dock.findChildren(QTabWidget):
                for index in range(tabs.count()):
                    tabs.setCurrentIndex(index)
                    qtbot.wait(30)

    def back_to_the_first_layout() -> None:
        window.restoreState(layout)
        window.resize(1024, 700)
        qtbot.wait(300)

    show_every_panel()
    back_to_the_first_layout()
    before = _live_heap_mb(qtbot)
    window.resize(3000, 2000)
    qtbot.wait(300)
    show_every_panel()
    back_to_the_first_layout()
    assert _live_heap_mb(qtbot) - before < 4.0


HUGE_PAGES = """
import os, sys
os.environ["QT_QPA_PLATFORM"] = "offscreen"
from numpy._core import multiarray
before = multiarray._get_madvise_hugepage()
import springlab.app
from springlab.app.shell.main_window import ensure_application
ensure_application()
springlab.app.MainWindow().show()
alone = multiarray._get_madvise_hugepage()
from springlab.cli import _application
_application()
print(before, alone, multiarray._get_madvise_hugepage())
"""


@pytest.mark.parametrize("chosen, expected", [(None, "False"), ("1", "True")])
def test_the_command_keeps_numpy_arrays_off_huge_pages_unless_the_user_chose(chosen, expected):
    """numpy's huge-page advice marks malloc's heap for good (what the idle release gives back is filled
    again): the command turns it off, a window alone leaves it, and NUMPY_MADVISE_HUGEPAGE=1 is kept."""
    import os
    import subprocess

    env = {k: v for k, v in os.environ.items() if k != "NUMPY_MADVISE_HUGEPAGE"}
    if chosen is not None:
        env["NUMPY_MADVISE_HUGEPAGE"] = chosen
    done = subprocess.run([sys.executable, "-c", HUGE_PAGES], env=env, capture_output=True, text=True, timeout=300,
                          check=True)
    before, alone, command = done.stdout.split()
    assert alone == before, "building a window changed numpy's huge-page advice"
    assert command == expected


THRESHOLDS = """
import ctypes, sys
import numpy as np
from springlab.process_policy.malloc_thresholds import fix_malloc_thresholds
if sys.argv[1] == "fixed":
    fix_malloc_thresholds()
class Info(ctypes.Structure):
    _fields_ = [(n, ctypes.c_size_t) for n in ("arena", "ordblks", "smblks", "hblks", "hblkhd", "usmblks",
                                               "fsmblks", "uordblks", "fordblks", "keepcost")]
libc = ctypes.CDLL("libc.so.6")
libc.mallinfo2.restype = Info
np.ones(16 << 17)  # a 16 MiB block, freed at once: glibc's sliding threshold rises to it
before = libc.mallinfo2().hblkhd
array = np.ones(8 << 17)  # 8 MiB
print(libc.mallinfo2().hblkhd - before >= 8 << 20)
"""


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="glibc's malloc")
@pytest.mark.parametrize("policy, mapped", [("sliding", "False"), ("fixed", "True")])
def test_the_commands_malloc_thresholds_keep_large_arrays_in_mappings_of_their_own(policy, mapped):
    """After a 16 MiB array was freed, glibc serves an 8 MiB one from the heap; under the command's fixed
    thresholds it gets a mapping of its own, unmapped when freed."""
    import os
    import subprocess

    env = {k: v for k, v in os.environ.items() if not k.startswith("MALLOC_")}
    done = subprocess.run([sys.executable, "-c", THRESHOLDS, policy], env=env, capture_output=True, text=True,
                          timeout=120, check=True)
    assert done.stdout.split() == [mapped]


ARENAS = """
import ctypes, sys, tempfile, threading
from springlab.process_policy.malloc_arenas import one_malloc_arena
if sys.argv[1] == "one":
    assert one_malloc_arena()
libc = ctypes.CDLL("libc.so.6")
libc.fopen.restype = ctypes.c_void_p
libc.fopen.argtypes = [ctypes.c_char_p, ctypes.c_char_p]
libc.malloc_info.argtypes = [ctypes.c_int, ctypes.c_void_p]
libc.fclose.argtypes = [ctypes.c_void_p]
libc.malloc.restype = ctypes.c_void_p
libc.malloc.argtypes = [ctypes.c_size_t]
libc.free.argtypes = [ctypes.c_void_p]
def work():
    for block in [libc.malloc(1000) for _ in range(1000)]:
        libc.free(block)
threads = [threading.Thread(target=work) for _ in range(3)]
for thread in threads:
    thread.start()
for thread in threads:
    thread.join()
with tempfile.NamedTemporaryFile(suffix=".xml") as out:
    stream = libc.fopen(out.name.encode(), b"w")
    libc.malloc_info(0, stream)
    libc.fclose(stream)
    print(open(out.name).read().count("<heap nr="))
"""


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="glibc's malloc")
@pytest.mark.parametrize("policy, heaps", [("glibc", lambda n: n > 1), ("one", lambda n: n == 1)])
def test_the_commands_threads_allocate_from_the_heap_malloc_trim_returns(policy, heaps):
    """Threads that allocate get heaps of their own, whose free top ``malloc_trim`` keeps; under the command's
    policy every thread allocates from the main heap."""
    import os
    import subprocess

    env = {k: v for k, v in os.environ.items() if not k.startswith("MALLOC_")}
    done = subprocess.run([sys.executable, "-c", ARENAS, policy], env=env, capture_output=True, text=True,
                          timeout=120, check=True)
    assert heaps(int(done.stdout)), done.stdout
