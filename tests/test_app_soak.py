"""GUI soak: a class of students clicking everything, offscreen, with figures.

One window takes a seeded random stream of user actions — slider drags to
the ends (real mouse events) and ``setValue``, typed values and garbage into
every spin box and formula field, clicks, drags and wheel turns on every plot,
undo and redo, presets, workspaces, themes, zoom, schemes, phase-plane options,
seed-table edits, play and pause, Compute and Cancel in the panels shown,
resizes — and after every action the test checks that no exception reached
the event loop and Qt printed no warning. After a warm-up it
measures memory (RSS for everything, and tracemalloc for Python and numpy
when asked, each time after the window's idle release of freed heap) and at
the end checks the window still answers.

The short soak runs with the suite; the long one on demand::

    export PYTHONMALLOC=malloc              # the allocator the springlab command gives Python's objects
    python -m pytest -m soak -s tests/test_app_soak.py
    SPRINGLAB_SOAK_ACTIONS=20000 SPRINGLAB_SOAK_SEED=7 python -m pytest -m soak -s tests/test_app_soak.py
    SPRINGLAB_SOAK_TRACEMALLOC=1 ...        # also where Python and numpy memory still held was allocated
    SPRINGLAB_SOAK_PROBE_EVERY=1000 ...     # also measure every 1000 actions, to see when it grew

A failure names the seed and the last actions, so it replays exactly.
The limits (seeds, steps, redraw time) are tested through the GUI below.
"""

from __future__ import annotations

import ctypes
import functools
import gc
import os
import random
import re
import subprocess
import sys
import tempfile
import textwrap
import threading
import time
import traceback
import tracemalloc
import warnings
import weakref
from collections import Counter, deque
from dataclasses import dataclass, field

import numpy as np
import pyqtgraph as pg
import pytest
from gui import engine_over
from PySide6.QtCore import QPoint, QPointF, QSettings, Qt, QTimer
from PySide6.QtGui import QAction, QWheelEvent
from PySide6.QtTest import QTest
from PySide6.QtWidgets import (
    QAbstractButton,
    QAbstractSpinBox,
    QApplication,
    QCheckBox,
    QComboBox,
    QDialog,
    QDockWidget,
    QLineEdit,
    QMenu,
    QSlider,
    QStyle,
    QStyleOptionSlider,
    QTableWidget,
    QTabWidget,
    QWidget,
)

from springlab.app import MainWindow
from springlab.app.state.presets import PRESETS
from springlab.app.state.seeds import MAX_SEEDS
from springlab.app.state.simulation import MAX_INTERACTIVE_STEPS
from springlab.model import MAX_SAMPLES, simulate
from springlab.pg_setup import configure_pyqtgraph
from springlab.process_policy import object_allocator
from springlab.process_policy.idle_memory import IDLE_MS, IdleTrimmer, release_free_memory, release_when_idle

configure_pyqtgraph()

SEED = int(os.environ.get("SPRINGLAB_SOAK_SEED", "20240908"))
SHORT_ACTIONS = int(os.environ.get("SPRINGLAB_SOAK_SHORT", "300"))
LONG_ACTIONS = int(os.environ.get("SPRINGLAB_SOAK_ACTIONS", "5000"))
#: Actions before the long soak's first memory measure (then every kernel is loaded and every panel shown once).
LONG_WARM_UP = int(os.environ.get("SPRINGLAB_SOAK_WARM_UP", str(min(500, LONG_ACTIONS // 5))))
#: No redraw within the limits takes longer (a perf test below).
REDRAW_BUDGET_MS = 250.0
#: Frames tracemalloc keeps per allocation: enough to name the SpringLab caller of a numpy allocation.
TRACE_FRAMES = 4
#: Actions slower than this are listed in the report with a profile of the GUI thread.
SLOW_ACTION_MS = 1000.0
#: Most memory a long session may gain after its warm-up.
MEMORY_BUDGET_MB = 15.0

#: What students type. Valid numbers, the ends of every range, and garbage.
TYPED = ["abc", "1e400", "", "-0", "nan", "1,5", "inf", "-inf", "1e-400", "0", "-1", "99999999", "0.0001",
         "1e-5", "+", "-", ".", "1.2.3", " 7 ", "½", "0x10", "1_000", "0.5", "1", "2.5", "10", "-3", "0.01",
         "100", "1000", "-100", "3.14159", "20", "0.3"]
#: What students type as force laws: valid ones (few, so compiles are reused), typos and injections.
FORMULAS = ["k*x", "k*x + 0.2*x**3", "k*sin(x)", "b*v*abs(v)", "b*sign(v)", "A*sin(omega*t)", "0", "x*", "sin(",
            "__import__('os')", "x.real", "lambda: 1", "x**9**9**9", "1e400", "", "abc", "k*x +", "b*v", "v",
            "((x))", "max(x, 0)", "2x", "1if x else 2", "k*x - 0.5*x**3", "b*v+eps2*v**3", "-k*x + x**3",
            "k*x + eps*x**3"]
#: Window actions the soak may trigger (by objectName prefix): none opens a modal dialog or quits.
SAFE_ACTIONS = ("action_undo", "action_redo", "action_clear_seeds", "action_delete_seed", "preset_",
                "action_reset_view", "action_zoom_", "theme_", "action_full_screen", "action_play",
                "action_pause", "action_restart", "action_faster", "action_slower", "action_loop",
                "action_time_cursor", "action_show_", "action_diagnostics", "action_poincare", "action_resonance",
                "action_basins", "action_orbit_diagram", "action_spectrum", "workspace_")
#: Keys pressed on whatever has focus (no modifiers: no Quit, no file dialogs).
KEYS = [Qt.Key.Key_Tab, Qt.Key.Key_Escape, Qt.Key.Key_Delete, Qt.Key.Key_Space, Qt.Key.Key_Up, Qt.Key.Key_Down,
        Qt.Key.Key_Left, Qt.Key.Key_Right, Qt.Key.Key_PageUp, Qt.Key.Key_PageDown, Qt.Key.Key_Home, Qt.Key.Key_End,
        Qt.Key.Key_Return, Qt.Key.Key_BracketLeft, Qt.Key.Key_BracketRight]
SIZES = [(200, 150), (640, 480), (1024, 700), (1400, 860), (1920, 1080), (3000, 2000), (900, 1400)]

#: Exceptions from known bugs, each pinned by an xfail test: (message part, file part) -> the test's name.
#: Counted and reported by the soak, not failed on, so the soak keeps finding new ones.
KNOWN_BUGS: dict[tuple[str, str], str] = {}  # none open
#: Widgets the soak leaves alone while a known freeze they trigger is open: objectName -> its xfail test.
AVOIDED: dict[str, str] = {}
#: SPRINGLAB_SOAK_KEEP_GOING=1: record every distinct error and Qt warning, fail only at the end (a survey).
KEEP_GOING = os.environ.get("SPRINGLAB_SOAK_KEEP_GOING", "0") == "1"
#: tracemalloc slows Python code about fourfold and its own bookkeeping blurs the RSS figure, so both soaks
#: measure RSS only unless SPRINGLAB_SOAK_TRACEMALLOC=1, which also names where the memory still held was
#: allocated.
TRACEMALLOC = os.environ.get("SPRINGLAB_SOAK_TRACEMALLOC")
#: Every this many actions after the warm-up, the RSS is measured as at the end (0: never), to see when it grew.
PROBE_EVERY = int(os.environ.get("SPRINGLAB_SOAK_PROBE_EVERY", "0"))
#: SPRINGLAB_SOAK_BREAKDOWN=1: each probe also says where the resident memory sits (malloc's live and free
#: bytes, Python's blocks, the mappings by kind), as change from the warm-up measure.
BREAKDOWN = os.environ.get("SPRINGLAB_SOAK_BREAKDOWN", "0") == "1"


# -- helpers ---------------------------------------------------------------
def laws_compiled() -> int:
    """How many force laws this process has compiled to native code."""
    from springlab.model import native

    return native.compiled_count()


def kernel_specialisations() -> set[str]:
    """Every numba kernel's compiled or loaded specialisations in this process, as 'name(signature)'."""
    loaded = set()
    for module in [m for key, m in list(sys.modules.items()) if key.startswith("springlab.") and m is not None]:
        for name, value in list(vars(module).items()):
            for signature in getattr(value, "signatures", ()) if hasattr(value, "py_func") else ():
                loaded.add(f"{module.__name__.rsplit('.', 1)[-1]}.{name}{signature}")
    return loaded


def rss_mb() -> float:
    """Resident set size of this process [MB] (Linux /proc; 0 elsewhere)."""
    try:
        with open("/proc/self/statm") as statm:
            pages = int(statm.read().split()[1])
    except OSError:
        return 0.0
    return pages * os.sysconf("SC_PAGE_SIZE") / 2**20


class _MallInfo2(ctypes.Structure):
    _fields_ = [(name, ctypes.c_size_t) for name in
                ("arena", "ordblks", "smblks", "hblks", "hblkhd", "usmblks", "fsmblks", "uordblks", "fordblks",
                 "keepcost")]


@functools.cache
def _mallinfo2():
    try:
        libc = ctypes.CDLL("libc.so.6")
        libc.mallinfo2.restype = _MallInfo2
        return libc.mallinfo2
    except (OSError, AttributeError):
        return None


def held_now(arrays_start: Counter) -> str:
    """The numpy arrays gained since ``arrays_start`` by holder, and every visible top-level window with its size.

    A probe that finds a block of megabytes held names what holds it: an array's holder, or a
    window whose backing store is that large.
    """
    arrays = arrays_by_holder()
    arrays.subtract(arrays_start)
    gained = ", ".join(f"{where} {change / 2**20:+.2f}" for where, change in arrays.most_common(3) if change)
    windows = ", ".join(f"{type(w).__name__} {w.objectName() or '?'} {w.width()}×{w.height()}"
                        for w in QApplication.topLevelWidgets() if w.isVisible())
    return f"arrays {gained or 'none gained'}; windows {windows}"


def arrays_by_holder() -> Counter:
    """Bytes of every numpy array a gc-tracked object holds, by the holder's type (or dict key).

    Arrays made by compiled kernels are allocated by numba's runtime, which
    tracemalloc does not see; this sees them. Containers of arrays only are
    not tracked by gc (numpy arrays are not), so those are looked into too.
    A base array shared by views is counted once.
    """
    held: Counter = Counter()
    seen: set[int] = set()

    def visit(value, where: str, depth: int) -> None:
        if isinstance(value, np.ndarray):
            base = value
            while isinstance(base.base, np.ndarray):
                base = base.base
            if id(base) not in seen:
                seen.add(id(base))
                held[where] += base.nbytes
        elif depth and isinstance(value, (tuple, list, dict)) and not gc.is_tracked(value):
            for item in (value.values() if isinstance(value, dict) else value):
                visit(item, where, depth - 1)

    for holder in gc.get_objects():
        if isinstance(holder, dict):
            for key, value in list(holder.items()):
                visit(value, f"dict[{key!r}]" if isinstance(key, str) else "dict", 3)
        else:
            name = type(holder).__name__
            if name in DRAWING_BUFFERS:
                name = f"{name} of {_owner(holder)}"
            for value in gc.get_referents(holder):
                visit(value, name, 3)
    return held


#: pyqtgraph's drawing buffers, named in the breakdown by the item (and the view) that holds them.
DRAWING_BUFFERS = ("PrimitiveArray", "SymbolAtlas")


def _owner(buffer) -> str:
    """The class, name and widget of the object whose attribute ``buffer`` is (a plot item, for a buffer)."""
    for referrer in gc.get_referrers(buffer):
        if not isinstance(referrer, dict):
            continue
        for owner in gc.get_referrers(referrer):
            if getattr(owner, "__dict__", None) is referrer:
                opts = getattr(owner, "opts", None)
                label = opts.get("name") if isinstance(opts, dict) else None
                try:
                    widget = owner.getViewWidget()
                except (AttributeError, RuntimeError):
                    widget = None
                place = widget.objectName() if widget is not None and widget.objectName() else ""
                if widget is not None and not place:
                    place = _widget_path(widget)
                return " ".join(part for part in (type(owner).__name__, label and repr(label), place and f"in {place}")
                                if part)
    return "?"


def _widget_path(widget) -> str:
    """The objectNames (else class names) of a widget's first named ancestors, nearest first."""
    names, parent = [], widget.parentWidget()
    while parent is not None and len(names) < 3:
        if parent.objectName():
            names.append(parent.objectName())
        parent = parent.parentWidget()
    return "/".join(names) or "window"


def memory_breakdown() -> dict[str, float]:
    """Where the resident memory sits [MB]: malloc's bytes in use and free, Python's blocks, mappings by kind.

    Free malloc bytes still resident after a trim are fragmentation: pages that
    also hold a live object. Linux and glibc only; empty elsewhere.
    """
    parts: dict[str, float] = {}
    mallinfo2 = _mallinfo2()
    if mallinfo2 is not None:
        info = mallinfo2()
        parts.update(malloc_used=info.uordblks / 2**20, malloc_free=info.fordblks / 2**20,
                     malloc_mmapped=info.hblkhd / 2**20)
    parts["python_blocks_k"] = sys.getallocatedblocks() / 1e3
    try:
        with open("/proc/self/smaps") as smaps:
            kind, arena_end = "anon", 0
            for line in smaps:
                head = line.split(None, 1)
                if "-" in head[0] and len(head[0]) > 8 and not head[0].endswith(":"):
                    fields = line.split()
                    name = fields[5] if len(fields) > 5 else ""
                    start = int(head[0].split("-")[0], 16)
                    anonymous = not name or name.startswith("[anon")
                    if anonymous and "x" not in fields[1] and start % ARENA_ALIGNMENT == 0:
                        arena_end = start + ARENA_ALIGNMENT  # a thread arena's heap (split where advice differs)
                    kind = ("heap" if name == "[heap]" else "stack" if name.startswith("[stack") else
                            "file_rw" if not anonymous and "w" in fields[1] else
                            "file_ro" if not anonymous else
                            "anon_x" if "x" in fields[1] else  # machine code compiled in this process
                            "arena" if start < arena_end else "anon")
                    parts["mappings"] = parts.get("mappings", 0.0) + 1
                elif head[0] == "Rss:":
                    parts[kind] = parts.get(kind, 0.0) + int(head[1].split()[0]) / 1024
                elif head[0] == "AnonHugePages:":  # transparent huge pages, in any kind of mapping
                    parts["huge"] = parts.get("huge", 0.0) + int(head[1].split()[0]) / 1024
    except OSError:
        pass
    try:
        with open("/proc/self/status") as status:
            parts["threads"] = float(next(line.split()[1] for line in status if line.startswith("Threads:")))
    except (OSError, StopIteration):
        pass
    return parts


#: glibc's thread arenas are mappings aligned to their largest size (64 MiB on 64-bit): how they are told apart.
ARENA_ALIGNMENT = 64 * 2**20


def font_files_mapped() -> Counter:
    """How many times each font file is mapped (``drawing.font_faces``: once each, however long the session)."""
    with open("/proc/self/maps") as maps:
        paths = [line.split(maxsplit=5)[-1].strip() for line in maps if line.count(" ") >= 5]
    return Counter(path for path in paths if path.lower().endswith((".ttf", ".otf", ".ttc", ".pfb")))


def mappings_rss() -> dict[int, tuple[str, float]]:
    """Every mapping's start address -> (its name and permissions, resident KiB); empty off Linux."""
    found: dict[int, tuple[str, float]] = {}
    start, label = 0, ""
    try:
        with open("/proc/self/smaps") as smaps:
            for line in smaps:
                head = line.split(None, 1)
                if "-" in head[0] and len(head[0]) > 8 and not head[0].endswith(":"):
                    fields = line.split()
                    low, high = (int(part, 16) for part in head[0].split("-"))
                    start = low
                    label = f"{fields[1]} {fields[5] if len(fields) > 5 else 'anon'} {(high - low) >> 20} MiB"
                elif head[0] == "Rss:":
                    found[start] = (label, float(head[1].split()[0]))
    except OSError:
        pass
    return found


def thread_stacks() -> dict[int, str]:
    """The stack pointer of every thread of this process waiting in a system call -> the thread's name."""
    pointers: dict[int, str] = {}
    python_names = {thread.native_id: thread.name for thread in threading.enumerate()}
    try:
        tasks = os.listdir("/proc/self/task")
    except OSError:
        return pointers
    for task in tasks:
        try:
            with open(f"/proc/self/task/{task}/syscall") as syscall, open(f"/proc/self/task/{task}/comm") as comm:
                fields, name = syscall.read().split(), comm.read().strip()
        except OSError:
            continue
        if len(fields) >= 9:
            pointers[int(fields[7], 16)] = python_names.get(int(task), name)
    return pointers


def thread_report() -> str:
    """The process's threads: Python's by name, and how many others (Qt's, numba's, glibc's)."""
    names = sorted(thread.name for thread in threading.enumerate())
    try:
        total = len(os.listdir("/proc/self/task"))
    except OSError:
        total = len(names)
    return f"threads: {', '.join(names)} and {total - len(names)} not Python's"


def grown_mappings(before: dict[int, tuple[str, float]], count: int = 6) -> str:
    """The mappings whose resident size grew most since ``before``, each as its name and growth [MB]; a
    thread's stack is named by the thread."""
    now = mappings_rss()
    growth = sorted(((rss - before.get(start, ("", 0.0))[1], start, label) for start, (label, rss) in now.items()),
                    reverse=True)[:count]
    stacks = thread_stacks()

    def owner(start: int, label: str) -> str:
        size = int(label.split()[-2]) << 20 if label.split()[-2].isdigit() else 0
        names = [name for pointer, name in stacks.items() if start <= pointer < start + max(size, 1 << 20)]
        return f" (stack of {', '.join(names)})" if names else ""

    return ", ".join(f"{label} at {start:#x}{owner(start, label)} {kib / 1024:+.1f}" for kib, start, label in growth)


def malloc_heaps() -> str:
    """glibc's malloc_info, per arena: the bytes it has from the system and its free bytes in bins [MB]."""
    libc = ctypes.CDLL("libc.so.6")
    libc.fopen.restype = ctypes.c_void_p
    with tempfile.NamedTemporaryFile(suffix=".xml") as out:
        handle = libc.fopen(out.name.encode(), b"w")
        libc.malloc_info(0, ctypes.c_void_p(handle))
        libc.fclose(ctypes.c_void_p(handle))
        text = out.read().decode()
    heaps = []
    for number, body in re.findall(r'<heap nr="(\d+)">(.*?)</heap>', text, re.S):
        system = re.search(r'<system type="current" size="(\d+)"', body)
        rest = re.search(r'<total type="rest" count="\d+" size="(\d+)"', body)
        heaps.append(f"#{number} {int(system[1]) / 2**20:.1f}/{int(rest[1]) / 2**20:.1f}")
    return "arenas (system/free in bins MB): " + " ".join(heaps)


def settle(window, budget_s: float = 10.0) -> None:
    """Let the event loop deliver everything queued, including the coalesced redraw."""
    deadline = time.perf_counter() + budget_s
    QApplication.processEvents()
    while window.engine.busy and time.perf_counter() < deadline:
        QApplication.processEvents()
    QApplication.processEvents()


def usable(widget: QWidget, window: QWidget) -> bool:
    """A widget a student could reach: shown within the window, enabled, of some size."""
    return widget.isVisibleTo(window) and widget.isEnabled() and widget.width() > 2 and widget.height() > 2


def in_spin_box(widget: QWidget) -> bool:
    parent = widget.parentWidget()
    while parent is not None:
        if isinstance(parent, (QAbstractSpinBox, QTableWidget)):
            return True
        parent = parent.parentWidget()
    return False


def slider_handle(slider: QSlider) -> QPoint:
    option = QStyleOptionSlider()
    slider.initStyleOption(option)
    rect = slider.style().subControlRect(QStyle.ComplexControl.CC_Slider, option,
                                         QStyle.SubControl.SC_SliderHandle, slider)
    return rect.center()


def data_to_pixel(plot: pg.PlotWidget, x: float, y: float) -> QPoint:
    """Viewport pixel of data point (x, y), as the style guide says."""
    view = plot.getPlotItem().getViewBox()
    return plot.mapFromScene(view.mapViewToScene(QPointF(x, y)))


def tame_sessions(window, tmp_path) -> None:
    """Answer the sessions feature's prompts without a modal dialog and keep its files in ``tmp_path``."""
    sessions = getattr(window, "sessions", None)
    if sessions is None:
        return
    if hasattr(sessions, "settings"):
        sessions.settings = QSettings(str(tmp_path / "soak-settings.ini"), QSettings.Format.IniFormat)
    for name, answer in (("ask_unsaved", lambda: "discard"), ("ask_restore", lambda *_: False),
                         ("ask_open_path", lambda *_: None), ("ask_save_path", lambda *_: None),
                         ("show_error", lambda *_: None)):
        if hasattr(sessions, name):
            setattr(sessions, name, answer)


class StackSampler:
    """Samples the GUI thread's stack every few ms, so a slow action says where its time went.

    The three innermost SpringLab functions on the stack are counted as one
    call chain (innermost first); ``top()`` gives the chains seen most.
    """

    def __init__(self, interval_s: float = 0.01) -> None:
        self.target = threading.get_ident()
        self.interval_s = interval_s
        self.counts: Counter[str] = Counter()
        self.active = False
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._run, name="soak-sampler", daemon=True)
        self._thread.start()

    def _run(self) -> None:
        while not self._stop.wait(self.interval_s):
            if self.active:
                self.counts[self._chain()] += 1

    def _chain(self) -> str:
        """The innermost SpringLab functions on the GUI thread's stack now.

        The frames are held only while they are read: a frame held after its call returned keeps
        that call's locals, and a Qt object whose last reference this thread then dropped would be
        deleted in the GUI thread at whatever Python call comes next (PySide's deferred deletion),
        which can deadlock inside a signal's emission.
        """
        frame = sys._current_frames().get(self.target)
        chain: list[str] = []
        while frame is not None and len(chain) < 3:
            code = frame.f_code
            if "springlab" in code.co_filename and "test_app_soak" not in code.co_filename:
                chain.append(f"{os.path.basename(code.co_filename)}:{code.co_name}")
            frame = frame.f_back
        return " < ".join(chain) or "outside springlab"

    def start_action(self) -> None:
        self.counts.clear()
        self.active = True

    def top(self, n: int = 3) -> str:
        self.active = False
        total = sum(self.counts.values()) or 1
        return ", ".join(f"{name} {100 * count / total:.0f}%" for name, count in self.counts.most_common(n))

    def stop(self) -> None:
        self._stop.set()


class ModalWatchdog:
    """Closes any modal dialog or popup menu an action opened, so the soak never blocks; records them."""

    def __init__(self) -> None:
        self.closed: Counter[str] = Counter()
        self.timer = QTimer()
        self.timer.setInterval(50)
        self.timer.timeout.connect(self.sweep)
        self.timer.start()

    def sweep(self) -> None:
        for widget in (QApplication.activeModalWidget(), QApplication.activePopupWidget()):
            if widget is not None:
                self.closed[type(widget).__name__ + ":" + (widget.objectName() or widget.windowTitle())] += 1
                if isinstance(widget, QDialog):
                    widget.reject()
                else:
                    widget.close()

    def stop(self) -> None:
        self.timer.stop()


@dataclass
class SoakReport:
    """The figures of one soak run."""

    seed: int
    actions: int = 0
    seconds: float = 0.0
    kinds: Counter = field(default_factory=Counter)
    slowest: dict = field(default_factory=dict)
    tracemalloc: bool = True
    worst_action_ms: float = 0.0
    worst_action: str = ""
    worst_redraw_ms: float = 0.0
    worst_redraw_action: str = ""
    slow_redraws: Counter = field(default_factory=Counter)
    redraws: int = 0
    tracemalloc_growth_mb: float = 0.0
    tracemalloc_peak_mb: float = 0.0
    rss_growth_mb: float = 0.0
    tracer_mb: float = 0.0  # tracemalloc's own traces, in RSS but not the app's: not counted in the growth
    rss_start_mb: float = 0.0
    rss_peak_mb: float = 0.0
    known_bugs: Counter = field(default_factory=Counter)
    dialogs_closed: Counter = field(default_factory=Counter)
    max_seeds: int = 0
    max_steps: int = 0
    laws_compiled: int = 0
    #: Kernel specialisations numba loaded after the warm-up measure (each holds 0.4 to 1 MB of machine code).
    kernels_loaded: list = field(default_factory=list)
    #: (action, RSS − start [MB] measured as at the end, that action) every PROBE_EVERY actions.
    rss_probes: list = field(default_factory=list)
    #: Where the memory still held at the end was allocated (tracemalloc, largest first).
    growth_sites: list = field(default_factory=list)
    #: Actions slower than SLOW_ACTION_MS, with where the GUI thread spent the time.
    slow_actions: list = field(default_factory=list)
    #: KEEP_GOING only: distinct problems -> [count, the action after which it first happened, details].
    problems: dict = field(default_factory=dict)

    def summary(self) -> str:
        kinds = ", ".join(f"{name} {count} (max {self.slowest[name]:.0f} ms)"
                          for name, count in self.kinds.most_common())
        slow = ", ".join(f"{name} {count}" for name, count in self.slow_redraws.most_common()) or "none"
        return (
            f"soak seed {self.seed}: {self.actions} actions in {self.seconds:.1f} s "
            f"({1e3 * self.seconds / max(self.actions, 1):.1f} ms each on average; "
            f"tracemalloc {'on' if self.tracemalloc else 'off'})\n"
            f"  worst action {self.worst_action_ms:.0f} ms ({self.worst_action})\n"
            f"  redraws {self.redraws}, worst {self.worst_redraw_ms:.0f} ms ({self.worst_redraw_action}); "
            f"over {REDRAW_BUDGET_MS:.0f} ms: {slow}\n"
            f"  memory after warm-up: tracemalloc {self.tracemalloc_growth_mb:+.1f} MB "
            f"(peak {self.tracemalloc_peak_mb:.0f} MB), RSS {self.rss_growth_mb:+.1f} MB "
            f"(from {self.rss_start_mb:.0f} MB, peak {self.rss_peak_mb:.0f} MB"
            + (f"; not counting tracemalloc's own {self.tracer_mb:.1f} MB" if self.tracer_mb else "") + ")\n"
            f"  force laws compiled after warm-up: {self.laws_compiled} "
            f"(native code, freed when no longer used); kernels loaded after warm-up: "
            f"{', '.join(self.kernels_loaded) or 'none'}\n"
            f"  most seeds {self.max_seeds}, most steps {self.max_steps:,}; "
            f"known bugs hit: {dict(self.known_bugs) or 'none'}; "
            f"dialogs closed: {dict(self.dialogs_closed) or 'none'}\n"
            f"  actions: {kinds}"
            + "".join(f"\n  RSS after #{index}: {growth:+.1f} MB ({what})" for index, growth, what in self.rss_probes)
            + "".join(f"\n  HELD {site}" for site in self.growth_sites)
            + f"\n  actions over {SLOW_ACTION_MS:.0f} ms: {len(self.slow_actions)}"
            + "".join(f"\n  SLOW {line}: {where}" for _, line, where in sorted(self.slow_actions, reverse=True)[:15])
            + "".join(f"\n  PROBLEM ×{count} first after {line}:\n{details}"
                      for count, line, details in self.problems.values())
        )


class Student:
    """Random user actions on one window; each returns a line describing what it did (for replays)."""

    def __init__(self, window: MainWindow, rng: random.Random) -> None:
        self.window = window
        self.rng = rng
        self.actions = [
            (self.drag_slider, 10), (self.set_slider, 8), (self.slider_keys, 3),
            (self.type_into_spin_box, 14), (self.set_spin_box_extreme, 4),
            (self.click_plot, 10), (self.drag_plot, 5), (self.wheel_plot, 3), (self.zoom_far, 1),
            (self.right_click_plot, 1),
            (self.undo_redo, 8), (self.trigger_action, 8), (self.choose_in_combo, 6), (self.toggle_check_box, 5),
            (self.edit_seed_table, 5), (self.add_typed_seed, 2), (self.type_formula, 3), (self.resize, 3),
            (self.press_key, 4), (self.play_pause, 3), (self.wait, 2), (self.compute_in_panel, 3),
        ]
        self.functions = [action for action, _ in self.actions]
        self.weights = [weight for _, weight in self.actions]

    # -- choosing ------------------------------------------------------------
    def pick(self, kind: type, exclude=lambda widget: False):
        widgets = [w for w in self.window.findChildren(kind)
                   if usable(w, self.window) and not exclude(w) and w.objectName() not in AVOIDED]
        return self.rng.choice(widgets) if widgets else None

    def plots(self) -> list[pg.PlotWidget]:
        return [p for p in self.window.findChildren(pg.PlotWidget) if usable(p, self.window)]

    def next_action(self):
        return self.rng.choices(self.functions, self.weights)[0]

    # -- sliders ---------------------------------------------------------------
    def drag_slider(self) -> str:
        slider = self.pick(QSlider)
        if slider is None:
            return "no slider"
        start = slider_handle(slider)
        horizontal = slider.orientation() == Qt.Orientation.Horizontal
        length = slider.width() if horizontal else slider.height()
        end_at = self.rng.choice([-40, 0, length - 1, length + 40, self.rng.randrange(max(length, 1))])
        end = QPoint(end_at, start.y()) if horizontal else QPoint(start.x(), end_at)
        QTest.mousePress(slider, Qt.MouseButton.LeftButton, Qt.KeyboardModifier.NoModifier, start)
        for i in range(1, 5):
            QTest.mouseMove(slider, start + (end - start) * (i / 4))
        QTest.mouseRelease(slider, Qt.MouseButton.LeftButton, Qt.KeyboardModifier.NoModifier, end)
        return f"drag {slider.objectName()} to pixel {end_at} -> {slider.value()}"

    def set_slider(self) -> str:
        slider = self.pick(QSlider)
        if slider is None:
            return "no slider"
        value = self.rng.choice([slider.minimum(), slider.maximum(),
                                 self.rng.randint(slider.minimum(), slider.maximum())])
        slider.setValue(value)
        return f"setValue {slider.objectName()} = {value}"

    def slider_keys(self) -> str:
        slider = self.pick(QSlider)
        if slider is None:
            return "no slider"
        slider.setFocus()
        key = self.rng.choice([Qt.Key.Key_Home, Qt.Key.Key_End, Qt.Key.Key_PageUp, Qt.Key.Key_PageDown,
                               Qt.Key.Key_Left, Qt.Key.Key_Right])
        QTest.keyClick(slider, key)
        return f"key {key.name} on {slider.objectName()}"

    # -- typing ----------------------------------------------------------------
    def type_into_spin_box(self) -> str:
        box = self.pick(QAbstractSpinBox)
        if box is None:
            return "no spin box"
        text = self.rng.choice(TYPED)
        box.setFocus()
        box.selectAll()
        QTest.keyClicks(box, text)
        finish = self.rng.choice([Qt.Key.Key_Return, Qt.Key.Key_Enter, Qt.Key.Key_Tab])
        QTest.keyClick(box, finish)
        return f"type {text!r} + {finish.name} into {box.objectName()} -> {box.text()!r}"

    def set_spin_box_extreme(self) -> str:
        box = self.pick(QAbstractSpinBox, exclude=lambda b: not hasattr(b, "maximum"))
        if box is None:
            return "no spin box"
        value = self.rng.choice([box.minimum(), box.maximum()])
        box.setValue(value)
        return f"setValue {box.objectName()} = {value}"

    def type_formula(self) -> str:
        field_ = self.pick(QLineEdit, exclude=lambda e: in_spin_box(e) or e.isReadOnly())
        if field_ is None:
            return "no text field"
        text = self.rng.choice(FORMULAS)
        field_.setFocus()
        field_.selectAll()
        QTest.keyClicks(field_, text)
        QTest.keyClick(field_, Qt.Key.Key_Return)
        return f"type formula {text!r} into {field_.objectName()}"

    # -- plots -----------------------------------------------------------------
    def _plot_point(self, plot: pg.PlotWidget) -> tuple[QPoint, tuple[float, float]]:
        (x0, x1), (y0, y1) = plot.getPlotItem().getViewBox().viewRange()
        x = self.rng.uniform(x0 - 0.1 * (x1 - x0), x1 + 0.1 * (x1 - x0))
        y = self.rng.uniform(y0 - 0.1 * (y1 - y0), y1 + 0.1 * (y1 - y0))
        return data_to_pixel(plot, x, y), (x, y)

    def click_plot(self) -> str:
        plots = self.plots()
        if not plots:
            return "no plot"
        plot = self.rng.choice(plots)
        pixel, (x, y) = self._plot_point(plot)
        modifier = self.rng.choice([Qt.KeyboardModifier.NoModifier] * 3 + [Qt.KeyboardModifier.ShiftModifier])
        if self.rng.random() < 0.1:
            QTest.mouseDClick(plot.viewport(), Qt.MouseButton.LeftButton, modifier, pixel)
            how = "double-click"
        else:
            QTest.mouseClick(plot.viewport(), Qt.MouseButton.LeftButton, modifier, pixel)
            how = "click"
        return f"{how} {plot.objectName()} at ({x:.3g}, {y:.3g}) {modifier.name}"

    def drag_plot(self) -> str:
        plots = self.plots()
        if not plots:
            return "no plot"
        plot = self.rng.choice(plots)
        start, _ = self._plot_point(plot)
        end = start + QPoint(self.rng.randint(-300, 300), self.rng.randint(-300, 300))
        button = self.rng.choice([Qt.MouseButton.LeftButton, Qt.MouseButton.LeftButton, Qt.MouseButton.RightButton])
        viewport = plot.viewport()
        QTest.mousePress(viewport, button, Qt.KeyboardModifier.NoModifier, start)
        for i in range(1, 7):
            QTest.mouseMove(viewport, start + (end - start) * (i / 6))
        QTest.mouseRelease(viewport, button, Qt.KeyboardModifier.NoModifier, end)
        return f"drag {plot.objectName()} {button.name} by {end - start}"

    def wheel_plot(self) -> str:
        plots = self.plots()
        if not plots:
            return "no plot"
        plot = self.rng.choice(plots)
        pixel, _ = self._plot_point(plot)
        delta = self.rng.choice([-1200, -120, 120, 1200])
        viewport = plot.viewport()
        event = QWheelEvent(QPointF(pixel), QPointF(viewport.mapToGlobal(pixel)), QPoint(0, 0), QPoint(0, delta),
                            Qt.MouseButton.NoButton, Qt.KeyboardModifier.NoModifier, Qt.ScrollPhase.NoScrollPhase,
                            False)
        QApplication.sendEvent(viewport, event)
        return f"wheel {plot.objectName()} {delta}"

    def zoom_far(self) -> str:
        """A wheel spun for a while or a long right-drag: a million times in or out; repeated, it
        reaches the views where pixel sizes underflow or overflow."""
        plots = self.plots()
        if not plots:
            return "no plot"
        plot = self.rng.choice(plots)
        factor = self.rng.choice([1e-6, 1e6])
        plot.getPlotItem().getViewBox().scaleBy((factor, factor))
        return f"zoom {plot.objectName()} ×{factor:g}"

    def right_click_plot(self) -> str:
        plots = self.plots()
        if not plots:
            return "no plot"
        plot = self.rng.choice(plots)
        pixel, _ = self._plot_point(plot)
        QTest.mouseClick(plot.viewport(), Qt.MouseButton.RightButton, Qt.KeyboardModifier.NoModifier, pixel)
        return f"right-click {plot.objectName()}"

    # -- commands --------------------------------------------------------------
    def undo_redo(self) -> str:
        redo = self.rng.random() < 0.4
        modifiers = Qt.KeyboardModifier.ControlModifier
        if redo:
            modifiers |= Qt.KeyboardModifier.ShiftModifier
        times = self.rng.choice([1, 1, 1, 3, 10])
        for _ in range(times):
            QTest.keyClick(self.window, Qt.Key.Key_Z, modifiers)
        return f"{'redo' if redo else 'undo'} ×{times}"

    def safe_actions(self) -> list[QAction]:
        return [a for a in self.window.findChildren(QAction)
                if a.objectName().startswith(SAFE_ACTIONS) and a.isEnabled()]

    def trigger_action(self) -> str:
        actions = self.safe_actions()
        if not actions:
            return "no action"
        action = self.rng.choice(actions)
        action.trigger()
        if action.objectName() == "action_diagnostics" and self.rng.random() < 0.7:
            dialog = self.window.features["diagnostics"].dialog
            if dialog is not None:
                dialog.close()
        return f"trigger {action.objectName()}"

    def compute_in_panel(self) -> str:
        """Compute or Cancel in a side panel shown (basins, orbit diagram, λ, scheme comparison)."""
        buttons = [b for b in self.window.findChildren(QAbstractButton)
                   if b.objectName().endswith(("_compute", "_cancel")) and usable(b, self.window)]
        if not buttons:
            return "no compute button"
        button = self.rng.choice(buttons)
        QTest.mouseClick(button, Qt.MouseButton.LeftButton)
        return f"click {button.objectName()}"

    def play_pause(self) -> str:
        actions = [a for a in self.window.findChildren(QAction) if "play" in a.objectName()]
        if not actions:
            return "no play action"
        if self.rng.random() < 0.5:
            QTest.keyClick(self.window, Qt.Key.Key_Space)
            return "Space"
        self.rng.choice(actions).trigger()
        return "trigger play/pause"

    def choose_in_combo(self) -> str:
        combo = self.pick(QComboBox)
        if combo is None or combo.count() == 0:
            return "no combo box"
        combo.setFocus()
        key = self.rng.choice([Qt.Key.Key_Down, Qt.Key.Key_Up, Qt.Key.Key_Home, Qt.Key.Key_End])
        QTest.keyClick(combo, key)
        return f"key {key.name} on {combo.objectName()} -> {combo.currentText()!r}"

    def toggle_check_box(self) -> str:
        box = self.pick(QCheckBox)
        if box is None:
            return "no check box"
        QTest.mouseClick(box, Qt.MouseButton.LeftButton, Qt.KeyboardModifier.NoModifier,
                         QPoint(min(8, box.width() // 2), box.height() // 2))
        return f"click {box.objectName()} -> {box.isChecked()}"

    def edit_seed_table(self) -> str:
        table = self.window.seed_panel.table
        if table.rowCount() == 0:
            return "no seeds"
        row = self.rng.randrange(table.rowCount())
        choice = self.rng.random()
        if choice < 0.3 and usable(table, self.window):
            item = table.item(row, 0)
            if item is None:
                return "no item"
            rect = table.visualItemRect(item)
            QTest.mouseClick(table.viewport(), Qt.MouseButton.LeftButton, Qt.KeyboardModifier.NoModifier,
                             rect.center())
            if self.rng.random() < 0.3:
                QTest.keyClick(table, Qt.Key.Key_Delete)
                return f"select row {row} + Delete"
            return f"select row {row}"
        column = self.rng.choice([1, 2])
        item = table.item(row, column)
        if item is None:
            return "no item"
        text = self.rng.choice(TYPED)
        if choice < 0.7 and usable(table, self.window):
            QTest.mouseDClick(table.viewport(), Qt.MouseButton.LeftButton, Qt.KeyboardModifier.NoModifier,
                              table.visualItemRect(item).center())
            editor = QApplication.focusWidget()
            if isinstance(editor, QLineEdit) and table.isAncestorOf(editor):
                editor.selectAll()
                QTest.keyClicks(editor, text)
                QTest.keyClick(editor, Qt.Key.Key_Return)
                return f"edit seed row {row} column {column}: {text!r}"
        item.setText(text)
        return f"setText seed row {row} column {column}: {text!r}"

    def add_typed_seed(self) -> str:
        panel = self.window.seed_panel
        for box in (panel.x0_box, panel.v0_box):
            box.setFocus()
            box.selectAll()
            QTest.keyClicks(box, self.rng.choice(TYPED))
        add = panel.findChild(QAbstractButton, "seed_add")
        QTest.mouseClick(add, Qt.MouseButton.LeftButton)
        return f"add typed seed ({panel.x0_box.value()}, {panel.v0_box.value()})"

    def resize(self) -> str:
        width, height = self.rng.choice(SIZES)
        self.window.resize(width, height)
        return f"resize {width}×{height}"

    def press_key(self) -> str:
        key = self.rng.choice(KEYS)
        target = QApplication.focusWidget() or self.window
        if not target.isVisible():
            target = self.window
        QTest.keyClick(target, key)
        return f"key {key.name} on {target.objectName() or type(target).__name__}"

    def wait(self) -> str:
        ms = self.rng.choice([0, 10, 40])
        QTest.qWait(ms)
        return f"wait {ms} ms"


def _known_bug(exc: BaseException, tb=None) -> str | None:
    text = str(exc)
    files = " ".join(frame.filename for frame in traceback.extract_tb(tb if tb is not None else exc.__traceback__))
    return next((test for (message, where), test in KNOWN_BUGS.items() if message in text and where in files), None)


def _growth_sites(snapshot: tracemalloc.Snapshot, count: int = 8) -> list[str]:
    """The allocation sites holding the most memory, each as size and a short call chain."""
    snapshot = snapshot.filter_traces([tracemalloc.Filter(False, tracemalloc.__file__)])
    sites = []
    for stat in snapshot.statistics("traceback")[:count]:
        chain = " < ".join(f"{os.path.basename(frame.filename)}:{frame.lineno}" for frame in reversed(stat.traceback))
        sites.append(f"{stat.size / 2**20:.1f} MB in {stat.count} blocks: {chain}")
    return sites


def _known_warning(warning: warnings.WarningMessage) -> str | None:
    text = str(warning.message)
    return next((test for (message, where), test in KNOWN_BUGS.items()
                 if message in text and where in warning.filename), None)


def _qt_problems(qtlog, seen: int) -> list[str]:
    records = qtlog.records[seen:]
    return [f"{r.type_name}: {r.message}" for r in records
            if not r.ignored and r.type_name in ("QtWarningMsg", "QtCriticalMsg", "QtFatalMsg")]


def input_values(root: QWidget) -> dict[str, object]:
    """The value of every named input under ``root`` (spin boxes, combo boxes, sliders, check boxes)."""
    values: dict[str, object] = {}
    for widget in root.findChildren(QWidget):
        name = widget.objectName()
        if not name or name.startswith("qt_") or name in values:
            continue
        if isinstance(widget, (QAbstractSpinBox, QSlider)) and hasattr(widget, "value"):
            values[name] = widget.value()
        elif isinstance(widget, QComboBox):
            values[name] = widget.currentIndex()
        elif isinstance(widget, QAbstractButton) and widget.isCheckable():
            values[name] = widget.isChecked()
    return values


def restore_inputs(window, values: dict[str, object]) -> None:
    """Set every input named in ``values`` back to its value there (what the panels compute follows it)."""
    for name, value in values.items():
        widget = window.findChild(QWidget, name)
        if widget is None or not widget.isEnabled():
            continue
        if isinstance(widget, (QAbstractSpinBox, QSlider)) and widget.value() != value:
            widget.setValue(value)
        elif isinstance(widget, QComboBox) and widget.currentIndex() != value and value < widget.count():
            widget.setCurrentIndex(value)
        elif isinstance(widget, QAbstractButton) and widget.isChecked() != value:
            widget.setChecked(value)


#: The value of every input of each soaked window as it was built (a panel's when the panel was built).
BASE_INPUTS: weakref.WeakKeyDictionary = weakref.WeakKeyDictionary()

#: The session value each soaked window started with, which ``reset`` restores whole.
BASE_SESSIONS: weakref.WeakKeyDictionary = weakref.WeakKeyDictionary()

#: The dock layout each soaked window started with (``saveState``), which ``reset`` restores.
BASE_LAYOUTS: weakref.WeakKeyDictionary = weakref.WeakKeyDictionary()


def reset(window) -> None:
    """Back to the base state: every input as it was built (the panels' own settings too), the window's
    first session value (first preset, no seeds, the default run, phase-plane options and look), default
    size and zoom, its first dock layout, paused; clean pointers and popups.

    The dock layout, because a dock the soak floated is a window of its own with its own backing
    store, and a plot in a larger dock holds larger paint buffers: bounded by the layout, not growth.

    Paused, because playing caches each plot item as a window-sized pixmap
    (bounded, freed on pause), which would blur the comparison of two measurements.
    """
    demo = getattr(window, "demo", None)
    if demo is not None:
        demo.clock.pause()
    for widget in QApplication.topLevelWidgets():
        if widget is not window and widget.isVisible() and isinstance(widget, (QDialog, QMenu)):
            widget.close()
    restore_inputs(window, BASE_INPUTS.get(window, {}))  # the panels' own settings, e.g. Poincaré periods
    base = BASE_SESSIONS.get(window)
    if base is not None:  # the whole value the window started with: laws, run, seeds, phase options, look, views
        window.state.restore(base)
    window.seeds.clear()
    window.seeds.history.clear()
    window.apply_preset(PRESETS[0])
    window.apply_zoom(1.0)
    if window.isFullScreen():
        window.toggle_full_screen()
    window.resize(1400, 860)
    layout = BASE_LAYOUTS.get(window)
    if layout is not None:
        window.restoreState(layout)
    settle(window)


#: One law of each kind the kernels are compiled for: the lesson's (evaluated inline), a native spring,
#: a native driving, and both native.
LAW_KINDS = ({}, {"spring": "k*x + 0.2*x**3"}, {"forcing": "A*cos(omega*t)"},
             {"spring": "k*sin(x)", "damping": "b*v*abs(v)", "forcing": "A*cos(omega*t)"})


def load_every_kernel() -> None:
    """Run each kernel (integration, sections, sweeps) once for each kind of law, before the warm-up measure.

    numba loads a kernel's compiled code for a kind of law the first time it
    runs (0.4 to 1 MB each, once per process); which of them a random warm-up
    happened to reach would otherwise count as growth in the memory figure.
    """
    from springlab.model import (
        Oscillator,
        basins,
        frequency_response,
        lyapunov_exponent,
        orbit_diagram,
        poincare_section,
        simulate_many,
    )

    for laws in LAW_KINDS:
        osc = Oscillator(A=1.0, omega=1.0, **laws)
        for scheme in ("euler", "rk4"):
            simulate_many(osc, [1.0, 0.5], [0.0, 0.1], 2.0, 0.01, scheme)
        poincare_section(osc, [1.0], [0.0], periods=20, transient=5)
        frequency_response(osc, np.linspace(0.5, 2.0, 3), "up")
        frequency_response(osc, np.linspace(0.5, 2.0, 3), "up", method="simulate", with_phase=True)
        orbit_diagram(osc, "A", [0.5, 1.0], transient=5, periods=20)
        basins(osc, (-1, 1), (-1, 1), 4, t_end=20 * 2 * np.pi)
        lyapunov_exponent(osc, 1.0, 0.0, periods=20, transient=5)


def visit_every_panel(window) -> None:
    """Build and show every panel and tab once, before the warm-up measure, then put the window back.

    A panel shown once holds its widgets, plots and the arrays of the case
    it shows (the schemes' comparison keeps four runs and the exact
    solution, several MB): a one-time cost, which whether a random warm-up
    opened that panel would otherwise count as growth.
    """
    for name in window.docks:
        try:
            window.panel(name)
        except KeyError:  # a panel built with the window
            continue
    hidden = [dock for dock in window.docks.values() if dock.isHidden()]
    for dock in window.docks.values():
        dock.show()
        dock.raise_()
        settle(window)
        for tabs in dock.findChildren(QTabWidget):
            current = tabs.currentIndex()
            for index in range(tabs.count()):
                tabs.setCurrentIndex(index)
                settle(window)
            tabs.setCurrentIndex(current)
    wait_for_panels(window)
    for dock in hidden:
        dock.hide()
    settle(window)


def wait_for_panels(window, timeout_s: float = 30.0) -> None:
    """Until every panel's own worker has finished what it was asked (each recomputes on its own timer)."""
    panels = [w for w in window.findChildren(QWidget) if isinstance(getattr(type(w), "pending", None), property)]
    deadline = time.perf_counter() + timeout_s
    while any(panel.pending for panel in panels) and time.perf_counter() < deadline:
        QTest.qWait(20)
    settle(window)


#: Jobs still running in the engine's pool (cancelled ones included) when each measure began to wait for them.
STRAGGLERS: list[int] = []
#: Per soaked window, how many jobs ended and redraws happened (counted once the first measure began).
ACTIVITY: weakref.WeakKeyDictionary = weakref.WeakKeyDictionary()


def measure(window) -> tuple[float, float]:
    """(tracemalloc current, RSS) [MB] in the base state after a full collection.

    The docks are as in the window's first layout: a closed panel holds
    nothing, neither what it follows nor what it computed on request, so
    what the soak's panels computed must be gone.
    """
    reset(window)
    hidden: list[QDockWidget] = []
    settle(window)
    QTest.qWait(50)
    settle(window)
    # Each panel recomputes the base case on its own timer and worker: until it is done it still
    # shows (and holds) the last case of the soak, e.g. thousands of Poincaré points.
    wait_for_panels(window)
    # A job cancelled by the soak's last actions runs on to its next checkpoint and frees its arrays then.
    STRAGGLERS.append(window.engine.running)
    events = ACTIVITY.get(window)
    if events is None:  # jobs ended and redraws: either frees memory, which the release must come after
        events = ACTIVITY[window] = [0]
        window.engine.quiet.connect(lambda: events.__setitem__(0, events[0] + 1))
        window.redrawn.connect(lambda *_: events.__setitem__(0, events[0] + 1))
    memory = window.findChild(IdleTrimmer) or release_when_idle(window)
    for _ in range(5):  # what the springlab command does for a window left alone: give freed heap back
        deadline = time.perf_counter() + 30.0
        while window.engine.running and time.perf_counter() < deadline:
            QTest.qWait(20)
        gc.collect()
        QApplication.processEvents()
        seen, released = events[0], memory.releases
        memory.poke()
        deadline = time.perf_counter() + IDLE_MS / 1e3 + 5.0
        while memory.releases == released and time.perf_counter() < deadline:
            QTest.qWait(50)
        if events[0] == seen and not window.engine.running:
            break  # nothing ran or redrew since the release began: it saw everything freed
    traced = tracemalloc.get_traced_memory()[0] / 2**20 if tracemalloc.is_tracing() else 0.0
    resident = rss_mb()
    for dock in hidden:
        dock.hide()
    settle(window)
    return traced, resident


#: What the offscreen platform says of every dock and raise_() (pyproject's qt_log_ignore): not ours.
PLATFORM_NOTICES = ("This plugin does not support propagateSizeHints", "This plugin does not support raise")


class QtOutputGuard:
    """Every Qt message, and every byte written to file descriptor 2, while the soak runs.

    Qt prints some messages straight to stderr, past pytest-qt's capture (and a
    message handler replaced for a moment lets them through too), so both are
    watched: a handler of its own, chained to pytest-qt's so ``qtlog`` still
    records everything, and fd 2 redirected at the OS level into a file that is
    read after each action. ``new_problems`` returns what appeared since its last call.
    """

    def __init__(self) -> None:
        self.messages: list[str] = []
        self._read_messages = 0
        self._read_bytes = 0
        self._previous = None
        self._saved_fd: int | None = None
        self._file = None

    def start(self) -> None:
        from PySide6.QtCore import qInstallMessageHandler

        def record(mode, context, message: str) -> None:
            self.messages.append(message)
            if self._previous is not None:
                self._previous(mode, context, message)

        self._previous = qInstallMessageHandler(record)
        sys.stderr.flush()
        self._file = tempfile.TemporaryFile()  # noqa: SIM115 (open until stop())
        self._saved_fd = os.dup(2)
        os.dup2(self._file.fileno(), 2)

    def new_problems(self) -> list[str]:
        problems = [f"Qt message: {m}" for m in self.messages[self._read_messages:]
                    if not any(notice in m for notice in PLATFORM_NOTICES)]
        self._read_messages = len(self.messages)
        if self._file is not None:
            size = os.fstat(self._file.fileno()).st_size
            if size > self._read_bytes:
                self._file.seek(self._read_bytes)
                text = self._file.read(size - self._read_bytes).decode("utf-8", "replace")
                self._read_bytes = size
                problems += [f"on stderr: {line}" for line in text.splitlines()
                             if line.strip() and not any(notice in line for notice in PLATFORM_NOTICES)]
        return problems

    def stop(self) -> None:
        from PySide6.QtCore import qInstallMessageHandler

        if self._saved_fd is not None:
            os.dup2(self._saved_fd, 2)
            os.close(self._saved_fd)
            self._saved_fd = None
        if self._file is not None:
            self._file.close()
            self._file = None
        qInstallMessageHandler(self._previous)


@pytest.mark.qt_log_ignore("QPainter::begin", extend=True)
def test_the_output_guard_sees_what_bypasses_pytest_qt(qtlog):
    """A message printed to fd 2 by C code, and one Qt sends to its handler, are both reported."""
    from PySide6.QtCore import qWarning

    guard = QtOutputGuard()
    guard.start()
    try:
        qWarning("QPainter::begin: Paint device returned engine == 0, type: 2")
        os.write(2, b"printed straight to stderr\n")
        qWarning("This plugin does not support propagateSizeHints()")
        problems = guard.new_problems()
    finally:
        guard.stop()
    assert problems == ["Qt message: QPainter::begin: Paint device returned engine == 0, type: 2",
                        "on stderr: printed straight to stderr"]
    assert any("QPainter::begin" in r.message for r in qtlog.records)  # pytest-qt still saw it


def soak(qtbot, qtlog, window, actions: int, seed: int, warm_up: int, trace: bool) -> SoakReport:
    """Run ``actions`` random actions; fail fast, naming the seed and the last actions, on any error.

    Memory is measured from action ``warm_up`` on: RSS always, Python and
    numpy allocations too when ``trace`` (tracemalloc).
    """
    rng = random.Random(seed)
    student = Student(window, rng)
    report = SoakReport(seed, tracemalloc=trace)
    recent: deque[str] = deque(maxlen=25)
    watchdog = ModalWatchdog()
    sampler = StackSampler()
    started = time.perf_counter()
    traced_start = rss_start = 0.0
    measured = False
    laws_at_start = 0
    kernels_at_start: set[str] = set()
    output = QtOutputGuard()
    output.start()
    try:
        # Warnings are recorded, not raised: raised inside a Qt virtual (a paint) they can crash Qt itself.
        with qtbot.capture_exceptions() as exceptions, warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            seen_exceptions, seen_log = 0, len(qtlog.records)
            for index in range(actions):
                if index == warm_up:
                    load_every_kernel()
                    visit_every_panel(window)
                    traced_start, rss_start = measure(window)
                    if trace:
                        tracemalloc.start(TRACE_FRAMES)
                        traced_start = tracemalloc.get_traced_memory()[0] / 2**20
                    report.rss_start_mb = rss_start
                    breakdown_start = memory_breakdown() if BREAKDOWN else {}
                    mappings_start = mappings_rss() if BREAKDOWN else {}
                    types_start = Counter(type(o).__name__ for o in gc.get_objects()) if BREAKDOWN else Counter()
                    modules_start = set(sys.modules)
                    widgets_start = {id(w) for w in window.findChildren(QWidget)} if BREAKDOWN else set()
                    arrays_start = arrays_by_holder() if BREAKDOWN else Counter()
                    laws_at_start = laws_compiled()
                    kernels_at_start = kernel_specialisations()
                    measured = True
                action = student.next_action()
                frames = window.engine.computed["frame"]
                began = time.perf_counter()
                sampler.start_action()
                description = action()
                settle(window)
                elapsed_ms = 1e3 * (time.perf_counter() - began)
                where = sampler.top()
                line = f"#{index} {action.__name__}: {description} ({elapsed_ms:.0f} ms)"
                if elapsed_ms > SLOW_ACTION_MS:
                    report.slow_actions.append((elapsed_ms, line, where))
                recent.append(line)
                report.kinds[action.__name__] += 1
                report.slowest[action.__name__] = max(report.slowest.get(action.__name__, 0.0), elapsed_ms)
                report.actions += 1
                if elapsed_ms > report.worst_action_ms:
                    report.worst_action_ms, report.worst_action = elapsed_ms, line
                if window.engine.computed["frame"] != frames:
                    report.redraws += window.engine.computed["frame"] - frames
                    if window.last_redraw_ms > report.worst_redraw_ms:
                        report.worst_redraw_ms, report.worst_redraw_action = window.last_redraw_ms, line
                    if window.last_redraw_ms > REDRAW_BUDGET_MS:
                        report.slow_redraws[action.__name__] += 1
                report.max_seeds = max(report.max_seeds, len(window.seeds))
                report.max_steps = max(report.max_steps, window.state.steps)
                if index % 50 == 0:
                    report.rss_peak_mb = max(report.rss_peak_mb, rss_mb())
                if measured and PROBE_EVERY and index > warm_up and (index - warm_up) % PROBE_EVERY == 0:
                    growth = measure(window)[1] - rss_start
                    if BREAKDOWN:
                        now = memory_breakdown()
                        description = description[:50] + f"; jobs running {STRAGGLERS[-1]}; " + " ".join(
                            f"{key} {now[key] - breakdown_start.get(key, 0.0):+.1f}" for key in now)
                    report.rss_probes.append((index, growth, description if BREAKDOWN else description[:70]))
                    # Printed as it is measured too (seen with -s), so a long soak shows its curve while it runs.
                    print(f"soak seed {seed} RSS after #{index}: {growth:+.1f} MB "
                          f"({time.perf_counter() - started:.0f} s)", flush=True)
                    if BREAKDOWN:
                        report.rss_probes.append((index, 0.0, "grown most: " + grown_mappings(mappings_start, 4)))
                        report.rss_probes.append((index, 0.0, "arrays and windows: " + held_now(arrays_start)))
                for exc_type, exc, tb in exceptions[seen_exceptions:]:
                    bug = _known_bug(exc, tb)
                    if bug is None and KEEP_GOING:
                        places = tuple((f.filename, f.lineno) for f in traceback.extract_tb(tb))
                        entry = report.problems.setdefault((exc_type.__name__, places), [0, line, "".join(
                            traceback.format_exception(exc_type, exc, tb))])
                        entry[0] += 1
                    elif bug is None:
                        history = "\n".join(recent)
                        stack = "".join(traceback.format_exception(exc_type, exc, tb))
                        pytest.fail(f"exception after action {index} (seed {seed}):\n{stack}\nlast actions:\n{history}"
                                    f"\nstate: {window.state.oscillator!r}, {window.state.run!r}, "
                                    f"{len(window.seeds)} seeds")
                    report.known_bugs[bug] += 1
                seen_exceptions = len(exceptions)
                for warning in caught:
                    bug = _known_warning(warning)
                    if bug is not None:
                        report.known_bugs[bug] += 1
                        continue
                    text = f"{warning.category.__name__}: {warning.message} ({warning.filename}:{warning.lineno})"
                    if not KEEP_GOING:
                        pytest.fail(f"warning after action {index} (seed {seed}): {text}\nlast actions:\n"
                                    + "\n".join(recent))
                    report.problems.setdefault(text, [0, line, text])[0] += 1
                caught.clear()
                problems = _qt_problems(qtlog, seen_log)
                if problems and KEEP_GOING:
                    for problem in problems:
                        report.problems.setdefault(problem, [0, line, problem])[0] += 1
                elif problems:
                    history = "\n".join(recent)
                    pytest.fail(f"Qt warning after action {index} (seed {seed}): {problems}\nlast actions:\n{history}")
                seen_log = len(qtlog.records)
                printed = output.new_problems()
                if printed and KEEP_GOING:
                    for problem in printed:
                        report.problems.setdefault(problem, [0, line, problem])[0] += 1
                elif printed:
                    history = "\n".join(recent)
                    pytest.fail(f"Qt output after action {index} (seed {seed}): {printed}\nlast actions:\n{history}")
            report.seconds = time.perf_counter() - started
            if measured:
                traced_end, rss_end = measure(window)
                if tracemalloc.is_tracing():
                    report.tracer_mb = tracemalloc.get_tracemalloc_memory() / 2**20
                    report.tracemalloc_peak_mb = tracemalloc.get_traced_memory()[1] / 2**20
                    report.tracemalloc_growth_mb = traced_end - traced_start
                    report.growth_sites = _growth_sites(tracemalloc.take_snapshot())
                report.rss_growth_mb = rss_end - rss_start - report.tracer_mb
                if BREAKDOWN:
                    now = memory_breakdown()
                    report.rss_probes.append((actions, rss_end - rss_start, f"end; jobs running {STRAGGLERS[-1]}; "
                                              + " ".join(
                        f"{key} {now[key] - breakdown_start.get(key, 0.0):+.1f}" for key in now)))
                    report.rss_probes.append((actions, 0.0, "mappings grown most: " + grown_mappings(mappings_start)))
                    report.rss_probes.append((actions, 0.0, malloc_heaps()))
                    before_trim = rss_mb()
                    release_free_memory()  # again, at once, in the GUI thread: what the release left
                    report.rss_probes.append((actions, 0.0, f"a second malloc_trim at once: RSS "
                                              f"{rss_mb() - before_trim:+.1f} MB, {thread_report()}"))
                    types = Counter(type(o).__name__ for o in gc.get_objects())
                    types.subtract(types_start)
                    report.rss_probes.append((actions, 0.0, "objects gained: " + ", ".join(
                        f"{name} {count:+}" for name, count in types.most_common(12))))
                    report.rss_probes.append((actions, 0.0, "modules imported after the warm-up: " + ", ".join(
                        sorted(set(sys.modules) - modules_start))))
                    arrays = arrays_by_holder()
                    total = (sum(arrays.values()) - sum(arrays_start.values())) / 2**20
                    arrays.subtract(arrays_start)
                    report.rss_probes.append((actions, 0.0, f"numpy arrays held: {total:+.2f} MB; " + ", ".join(
                        f"{where} {change / 2**20:+.2f}" for where, change in arrays.most_common(8))))
                    new_widgets = Counter(
                        f"{type(w).__name__} in {_widget_path(w)}" for w in window.findChildren(QWidget)
                        if id(w) not in widgets_start)
                    report.rss_probes.append((actions, 0.0, "widgets gained: " + ", ".join(
                        f"{name} ×{count}" for name, count in new_widgets.most_common(12))))
                    mapped = font_files_mapped()
                    report.rss_probes.append((actions, 0.0, "font files mapped: " + ", ".join(
                        f"{path.rsplit('/', 1)[-1]} ×{count}" for path, count in mapped.most_common())))
                report.rss_peak_mb = max(report.rss_peak_mb, rss_end)
                report.laws_compiled = laws_compiled() - laws_at_start
                report.kernels_loaded = sorted(kernel_specialisations() - kernels_at_start)
            fresh = [e for e in exceptions[seen_exceptions:] if _known_bug(e[1], e[2]) is None]
            assert not fresh, fresh
            exceptions.clear()  # recorded above: pytest-qt need not report them again
    finally:
        output.stop()
        if tracemalloc.is_tracing():
            tracemalloc.stop()
        report.dialogs_closed = watchdog.closed
        watchdog.stop()
        sampler.stop()
    return report


def assert_still_answers(qtbot, window) -> None:
    """After the soak: a typed parameter reaches the state and both plots show the model's new run."""
    reset(window)
    box = window.parameter_panel.spin_boxes["b"]
    box.setFocus()
    box.selectAll()
    QTest.keyClicks(box, "0.7")
    QTest.keyClick(box, Qt.Key.Key_Return)
    settle(window)
    assert window.state.oscillator.b == pytest.approx(0.7)
    osc, run = window.state.oscillator, window.state.run
    expected = simulate(osc, run.x0, run.v0, run.t_end, run.dt, run.scheme)
    np.testing.assert_array_equal(window.solution.x, expected.x)
    _, x_all = window.time_plot.curve.samples
    np.testing.assert_array_equal(x_all, expected.x)
    np.testing.assert_array_equal(window.phase_plot.trajectory.samples[1], expected.v)
    assert window.isVisible()


@pytest.fixture
def qt_output():
    """The guard around a whole test, its window's setup and teardown included.

    Requested before ``qtbot``, it is set up first and torn down last, after
    qtbot has closed the window: pytest-qt no longer captures then, so a message
    Qt prints while the window goes (a last paint, a pixmap cache freed) reaches
    stderr, and this fails the test on it.
    """
    guard = QtOutputGuard()
    guard.start()
    yield guard
    try:
        problems = guard.new_problems()
    finally:
        guard.stop()
    if problems:
        pytest.fail(f"Qt output outside the test's own actions: {problems}")


@pytest.fixture
def window(qt_output, qtbot, tmp_path):
    win = MainWindow()
    qtbot.addWidget(win)
    tame_sessions(win, tmp_path)
    win.show()
    qtbot.waitExposed(win)
    settle(win)
    BASE_SESSIONS[win] = win.state.to_session()
    BASE_LAYOUTS[win] = win.saveState()
    inputs = BASE_INPUTS[win] = input_values(win)
    win.panel_built.connect(lambda panel: inputs.update(
        {name: value for name, value in input_values(panel).items() if name not in inputs}))
    yield win
    reset(win)


def _run_soak(qtbot, qtlog, window, actions: int, warm_up: int, capsys, trace: bool) -> SoakReport:
    if TRACEMALLOC is not None:
        trace = TRACEMALLOC != "0"
    report = soak(qtbot, qtlog, window, actions, SEED, warm_up, trace)
    with capsys.disabled():
        print("\n" + report.summary())
    assert not report.problems, f"{len(report.problems)} distinct problems: see the summary above"
    assert_still_answers(qtbot, window)
    return report


def test_short_soak(qtbot, qtlog, window, capsys):
    """A few hundred random actions in the normal run: no exception, no Qt warning, still answering."""
    report = _run_soak(qtbot, qtlog, window, SHORT_ACTIONS, warm_up=SHORT_ACTIONS // 3, capsys=capsys, trace=False)
    assert report.actions == SHORT_ACTIONS  # memory is the long soak's to judge (-m soak)


@pytest.mark.soak
def test_long_soak(qtbot, qtlog, window, capsys):
    """Thousands of actions (SPRINGLAB_SOAK_ACTIONS, default 5000): memory growth under 15 MB after warm-up.

    Measured with the allocator the ``springlab`` command gives Python's objects (``object_allocator``).
    """
    if object_allocator.wanted():
        pytest.fail(f"the long soak measures the memory of the app, which runs with "
                    f"{object_allocator.ENVIRONMENT}={object_allocator.CHOICE}: set it for pytest too, "
                    f"or run tests/perf/bench_soak_memory.py, which does")
    report = _run_soak(qtbot, qtlog, window, LONG_ACTIONS, warm_up=LONG_WARM_UP, capsys=capsys, trace=False)
    assert report.actions == LONG_ACTIONS
    assert report.tracemalloc_growth_mb < MEMORY_BUDGET_MB, report.summary()
    assert report.rss_growth_mb < MEMORY_BUDGET_MB, report.summary()


# -- the harness itself ----------------------------------------------------
def test_pytest_qt_fails_on_an_exception_in_a_slot(qtbot, window):
    """The soak relies on pytest-qt catching slot exceptions: show that it sees one."""

    def broken() -> None:
        raise RuntimeError("raised inside a slot")

    with qtbot.capture_exceptions() as exceptions:
        window.redrawn.connect(broken)
        try:
            window.state.set_value("b", 0.42)
            settle(window)
        finally:
            window.redrawn.disconnect(broken)
    assert [str(e[1]) for e in exceptions] == ["raised inside a slot"]


def test_pytest_qt_fails_a_test_whose_slot_raises_by_default(tmp_path):
    """And without an explicit capture: a test whose slot raises fails (pytest-qt's default), in a fresh run."""
    (tmp_path / "test_slot.py").write_text(textwrap.dedent("""
        from PySide6.QtCore import QObject, Signal

        class Emitter(QObject):
            fired = Signal()

        def test_slot_raises(qtbot):
            emitter = Emitter()
            emitter.fired.connect(lambda: 1 / 0)
            emitter.fired.emit()
    """))
    env = {**os.environ, "QT_QPA_PLATFORM": "offscreen"}
    result = subprocess.run([sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider", str(tmp_path)],
                            cwd=tmp_path, env=env, capture_output=True, text=True, timeout=120, check=False)
    assert result.returncode == 1, result.stdout
    assert "Exceptions caught in Qt event loop" in result.stdout and "ZeroDivisionError" in result.stdout


def test_the_same_seed_replays_the_same_actions(qtbot, window):
    first = Student(window, random.Random(5))
    second = Student(window, random.Random(5))
    assert [first.next_action().__name__ for _ in range(50)] == [second.next_action().__name__ for _ in range(50)]


# -- limits, through the GUI -----------------------------------------------
def test_the_seed_limit_is_a_message_and_the_session_is_kept(qtbot, window):
    """Clicking seed number MAX_SEEDS + 1 on the phase plane is refused, with a message in the banner."""
    for i in range(MAX_SEEDS):
        window.seeds.add(0.001 * i, 0.0)
    settle(window)
    before, undo_steps = window.seeds.seeds, window.seeds.history.count()
    plot = window.phase_plot
    with qtbot.waitSignal(window.seeds.rejected, timeout=2000) as blocker:
        QTest.mouseClick(plot.viewport(), Qt.MouseButton.LeftButton, Qt.KeyboardModifier.NoModifier,
                         data_to_pixel(plot, 0.5, 0.5))
    settle(window)
    assert f"at most {MAX_SEEDS} seeds" in blocker.args[0]
    assert f"at most {MAX_SEEDS} seeds" in window.banner.text() and window.banner.isVisible()
    assert window.seeds.seeds == before and window.seeds.history.count() == undo_steps
    assert window.seed_panel.table.rowCount() == MAX_SEEDS


def test_the_step_limit_is_a_message_and_the_session_is_kept(qtbot, window):
    """Typing a dt that makes T/dt exceed MAX_INTERACTIVE_STEPS is refused with a message naming the limit."""
    before = (window.state.oscillator, window.state.run)
    box = window.parameter_panel.spin_boxes["dt"]
    t_end = window.state.run.t_end
    too_small = t_end / (MAX_INTERACTIVE_STEPS * 2)
    assert too_small >= box.minimum()
    with qtbot.waitSignal(window.state.rejected, timeout=2000) as blocker:
        box.setFocus()
        box.selectAll()
        QTest.keyClicks(box, f"{too_small:.5f}")
        QTest.keyClick(box, Qt.Key.Key_Return)
    settle(window)
    assert f"{MAX_INTERACTIVE_STEPS:,} steps" in blocker.args[0]
    assert f"{MAX_INTERACTIVE_STEPS:,} steps" in window.banner.text() and window.banner.isVisible()
    assert (window.state.oscillator, window.state.run) == before
    assert len(window.solution) == window.state.steps + 1


def _fill_seeds(window, count: int, direction: str = "forward") -> None:
    for i in range(count):
        window.seeds.add(0.01 * i, 0.1, direction)


def test_seeds_times_steps_beyond_the_sample_cap_still_draw(qtbot, window):
    """100 seeds at 200,000 steps, more than one batch of the model holds, draw without an exception."""
    window.state.update(t_end=20.0, dt=0.0001)
    assert window.state.steps == MAX_INTERACTIVE_STEPS
    count = MAX_SAMPLES // (MAX_INTERACTIVE_STEPS + 1) + 1  # 100: one trajectory too many for one batch
    with qtbot.capture_exceptions() as exceptions:
        _fill_seeds(window, count)
        settle(window)
    assert not exceptions, "".join(traceback.format_exception(*exceptions[0]))
    assert len(window.seed_runs) == len(window.seeds) == count


def _redraw_eighty_seeds_at_the_step_limit(window) -> None:
    window.state.update(t_end=20.0, dt=0.0001)
    _fill_seeds(window, 80)
    settle(window)
    window.state.set_value("b", 0.31)
    settle(window)


def test_eighty_seeds_at_the_step_limit_run_within_the_seeds_sample_budget(qtbot, window):
    """80 seeds at 200,000 steps, each within its own limit: together they run for a shorter time, not T."""
    from springlab.app.compute.seed_runs import SEED_SAMPLE_BUDGET

    _redraw_eighty_seeds_at_the_step_limit(window)
    runs = window.seed_runs.values()
    assert len(runs) == 80
    assert sum(len(run.t) for run in runs) <= SEED_SAMPLE_BUDGET
    assert all(run.t[-1] < window.state.run.t_end for run in runs)


@pytest.mark.perf
def test_no_redraw_within_the_limits_takes_more_than_250_ms(qtbot, window):
    """The seeds' sample budget keeps the redraw of 80 seeds at 200,000 steps within the redraw budget."""
    _redraw_eighty_seeds_at_the_step_limit(window)
    assert window.last_redraw_ms <= REDRAW_BUDGET_MS


def test_demo_loop_action_toggles_the_loop_box(qtbot, window):
    """Demo ▸ Loop checks the playback's loop box, without an exception."""
    action = window.findChild(QAction, "action_loop")
    box = window.findChild(QCheckBox, "playback_loop")
    assert action is not None and box is not None, "Demo ▸ Loop and the playback's loop box are in the window"
    with qtbot.capture_exceptions() as exceptions:
        action.trigger()
        settle(window)
    assert not exceptions, str(exceptions[0][1])
    assert action.isChecked() and box.isChecked()


def test_scheme_comparison_survives_a_reference_that_diverges_first(qtbot, window):
    """Stiff damping written as a formula (no exact solution) at dt = 0.5: RK4 at dt/10 blows up before Euler."""
    from springlab.app.state.simulation import SimulationState
    from springlab.app.views.comparison_panel import ComparisonPanel

    state = SimulationState()
    panel = ComparisonPanel(engine_over(state), window.theme)
    qtbot.addWidget(panel)
    panel.set_dt(0.5)
    for name, box in panel.checks.items():
        box.setChecked(name in ("euler", "euler-cromer"))
    panel.set_active(True)
    with qtbot.capture_exceptions() as exceptions:
        state.update(m=1.0, k=1.0, b=100.0, A=0.0, damping="b*v + 0*v", x0=1.0, v0=0.0, t_end=60.0)
        qtbot.waitUntil(lambda: not panel.pending and bool(panel.errors), timeout=10_000)
    if exceptions:
        raise exceptions[0][1]
    assert set(panel.errors) == {"euler", "euler-cromer"}


def test_scheme_comparison_survives_an_exact_solution_that_overflows(qtbot, window):
    """Negative damping makes the exact solution overflow: the reference ends where it stops being a
    number, so the error plot's range stays finite (pyqtgraph refuses "Cannot set range [nan, nan]")."""
    from springlab.app.state.simulation import SimulationState
    from springlab.app.views.comparison_panel import ComparisonPanel

    state = SimulationState()
    panel = ComparisonPanel(engine_over(state), window.theme)
    qtbot.addWidget(panel)
    panel.set_active(True)
    with qtbot.capture_exceptions() as exceptions:
        state.update(m=0.1, k=1.0, b=-5.0, A=0.0, x0=1.0, v0=0.0, t_end=1400.0)
        qtbot.waitUntil(lambda: not panel.pending, timeout=10_000)
    if exceptions:
        raise exceptions[0][1]
    assert "exact solution overflows after t = " in panel.note.text()
    assert np.isfinite(panel.exact[1]).all() and len(panel.exact[1]) < 1400.0 / panel.dt
    low, high = panel.error_plot.getPlotItem().getViewBox().viewRange()[1]
    assert np.isfinite(low) and np.isfinite(high)
    # And an error that is not a number where the run ended is left out of the plot's range.
    from springlab.app.compute.comparison_runs import _error_range

    bottom, top = _error_range({"euler": np.array([1e-3, 1.0, np.inf]), "rk4": np.array([np.nan, 1e-6])})
    assert top == 0.0 and np.isfinite(bottom)


def test_resonance_sweeps_that_all_diverge_draw_quietly(qtbot):
    from springlab.app.drawing.theme import LIGHT
    from springlab.app.state.simulation import SimulationState
    from springlab.app.views.resonance_panel import ResonancePanel

    state = SimulationState()
    panel = ResonancePanel(engine_over(state), LIGHT)
    qtbot.addWidget(panel)
    panel.resize(600, 400)
    panel.show()
    qtbot.waitExposed(panel)
    # The soak's case: a stiff cubic spring whose every sweep run diverges. Warnings are recorded, not raised:
    # raised inside a paint (pytest makes RuntimeWarning an error) they crash Qt.
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        state.update(m=0.1, k=1.0, b=100.0, A=7.5, omega=0.0, spring="k*x**3")
        qtbot.waitUntil(lambda: "simulated sweeps" in panel.status.text(), timeout=60_000)
        panel.plot.grab()
    panel.shutdown()
    messages = [str(w.message) for w in caught]
    assert not [m for m in messages if "All-NaN" in m], messages


def test_manifolds_of_many_saddles_stay_within_their_budget(qtbot, window):
    """A pendulum law in a wide view at the step cap has 16 saddles (x 4 branches x 200,000 steps): only
    the nearest saddles are traced, within a sample budget, and the plot says so."""
    from springlab.app.compute.manifolds import MANIFOLD_SAMPLE_BUDGET, MAX_MANIFOLD_SADDLES
    from springlab.app.state.simulation import MAX_INTERACTIVE_STEPS

    run = window.state.run
    window.state.update(spring="k*sin(x)", k=1.0, b=0.0, t_end=run.dt * MAX_INTERACTIVE_STEPS)
    window.phase_controls.manifold_box.setChecked(True)
    settle(window)
    view = window.phase_plot.getPlotItem().getViewBox()
    view.setRange(xRange=(-50.0, 50.0), yRange=(-4.0, 4.0), padding=0)
    settle(window)
    layer = window.phase_plot.manifolds
    saddles = [eq for eq in window.phase_plot.equilibria if eq.kind == "saddle"]
    assert len(saddles) >= 10
    assert len(layer.saddles) == MAX_MANIFOLD_SADDLES
    centre_distance = sorted(abs(eq.x) for eq in saddles)
    assert sorted(abs(eq.x) for eq in layer.saddles) == pytest.approx(centre_distance[:MAX_MANIFOLD_SADDLES])
    samples = sum(len(s.t) for branch in layer.branches.values() for s in branch)
    assert 0 < samples <= MANIFOLD_SAMPLE_BUDGET
    note = window.phase_plot.field_note.toPlainText()
    assert f"{MAX_MANIFOLD_SADDLES} of {len(saddles)} saddles" in note and "traced for" in note
    # Drawn thinned to the screen: far fewer points than samples, NaN breaks between branches.
    drawn = layer.unstable.getData()[0]
    assert 0 < len(drawn) < samples / 4
    assert np.isnan(drawn).sum() == len(layer.branches["unstable"]) - 1
