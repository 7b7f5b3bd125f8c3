"""The engine: products recomputed when what they read changes, inline or in the pool, the newest winning."""

from __future__ import annotations

import dataclasses
import threading
import time

import pytest
from PySide6.QtCore import QObject, Qt, Signal

from springlab.app.compute.engine import Engine
from springlab.app.compute.products import INLINE_COST, Product, product
from springlab.model.work import checkpoint


@dataclasses.dataclass(frozen=True)
class Doc:
    a: int = 0
    b: int = 0


class FakeState(QObject):
    """What the engine needs of the state: the value, its version and ``edited`` with the changed fields."""

    edited = Signal(object)

    def __init__(self) -> None:
        super().__init__()
        self.session = Doc()
        self.version = 0

    def set(self, **values: int) -> None:
        self.session = dataclasses.replace(self.session, **values)
        self.version += 1
        self.edited.emit(frozenset(values))


class Recorder:
    def __init__(self, engine: Engine) -> None:
        self.ready, self.failed, self.progress, self.pending = [], [], [], []
        engine.ready.connect(lambda name, result: self.ready.append((name, result)))
        engine.failed.connect(lambda name, message: self.failed.append((name, message)))
        engine.progressed.connect(lambda name, fraction: self.progress.append((name, fraction)))
        engine.pending_changed.connect(lambda name, waiting: self.pending.append((name, waiting)))

    def values(self, name: str) -> list:
        return [result.value for n, result in self.ready if n == name]


@pytest.fixture
def state():
    return FakeState()


def make(state, *products: Product) -> tuple[Engine, Recorder]:
    engine = Engine(state, products)
    return engine, Recorder(engine)


def settle(qtbot, engine: Engine) -> None:
    qtbot.waitUntil(lambda: not engine.busy, timeout=5000)


calls: list[tuple[str, int]] = []


@product(reads=("a",))
def doubled(doc, view, progress):
    calls.append(("doubled", doc.a))
    return 2 * doc.a + (view or 0)


def test_an_inline_product_is_computed_when_wanted_and_again_only_when_what_it_reads_changes(qtbot, state):
    calls.clear()
    engine, seen = make(state, doubled)
    engine.want("doubled")
    assert seen.values("doubled") == [0]  # at once, before want returns
    state.set(b=5)  # not read by the product
    settle(qtbot, engine)
    assert calls == [("doubled", 0)]
    state.set(a=3)
    settle(qtbot, engine)
    assert seen.values("doubled") == [0, 6] and engine.result("doubled").version == 2
    assert seen.pending == []  # inline: never waiting


@dataclasses.dataclass(frozen=True)
class Part:
    used: int = 0
    unused: int = 0


def test_a_product_reading_part_of_a_field_is_left_alone_when_another_part_changes(qtbot, state):
    state.session = Doc(a=Part())
    seen = []
    engine, _ = make(state, Product("part", ("a.used",), lambda doc, view, progress: seen.append(doc.a.used)))
    engine.want("part")
    state.set(a=Part(0, 5))
    settle(qtbot, engine)
    assert seen == [0]
    state.set(a=Part(3, 5))
    settle(qtbot, engine)
    assert seen == [0, 3]


def test_a_new_view_input_recomputes_and_the_same_one_does_not(qtbot, state):
    calls.clear()
    engine, seen = make(state, doubled)
    engine.want("doubled", view=1)
    settle(qtbot, engine)
    engine.want("doubled", view=1)
    engine.want("doubled", view=10)
    settle(qtbot, engine)
    assert seen.values("doubled") == [1, 10] and len(calls) == 2
    assert engine.result("doubled").view == 10


def test_an_unwanted_product_is_not_computed_and_a_product_wanted_again_is_handed_out_without_recomputing(
        qtbot, state):
    calls.clear()
    engine, seen = make(state, doubled)
    state.set(a=1)
    settle(qtbot, engine)
    assert calls == []
    engine.want("doubled")
    engine.drop("doubled")
    engine.want("doubled")
    settle(qtbot, engine)
    assert calls == [("doubled", 1)] and seen.values("doubled") == [2, 2]
    engine.drop("doubled")
    state.set(a=4)  # changed while not wanted: computed afresh when wanted again
    engine.want("doubled")
    settle(qtbot, engine)
    assert calls[-1] == ("doubled", 4) and seen.values("doubled")[-1] == 8


def test_a_burst_of_edits_is_computed_once_for_the_newest_state(qtbot, state):
    calls.clear()
    engine, seen = make(state, doubled)
    engine.want("doubled")  # the first request computes at once; the event loop has not caught up since
    for a in range(1, 20):
        state.set(a=a)
    settle(qtbot, engine)
    assert calls == [("doubled", 0), ("doubled", 19)]
    assert seen.values("doubled") == [0, 38] and engine.computed["doubled"] == 2


def test_a_held_engine_computes_the_requests_as_one_on_release(qtbot, state):
    calls.clear()
    engine, _ = make(state, doubled)
    engine.hold()
    engine.want("doubled")
    for a in range(5):
        state.set(a=a)
    assert calls == [] and engine.busy and engine.held
    engine.release()
    assert calls == [("doubled", 4)] and not engine.held
    engine.release()  # nothing owed: nothing computed
    settle(qtbot, engine)
    assert len(calls) == 1


def blocking_product(started: threading.Event, go: threading.Event, name: str = "slow") -> Product:
    """A pool product that waits for ``go``, checking for cancellation as a model call does."""
    def compute(doc, view, progress):
        started.set()
        while not go.wait(0.005):
            checkpoint()
        progress(0.5)
        return doc.a

    return Product(name, ("a",), compute, "background")


def test_a_background_product_reports_pending_and_progress_then_its_result(qtbot, state):
    started, go = threading.Event(), threading.Event()
    engine, seen = make(state, blocking_product(started, go))
    engine.want("slow")
    assert seen.ready == [] and engine.is_pending("slow") and seen.pending == [("slow", True)]
    assert started.wait(5)
    go.set()
    qtbot.waitUntil(lambda: bool(seen.ready), timeout=5000)
    assert seen.values("slow") == [0] and seen.progress == [("slow", 0.5)]
    assert seen.pending == [("slow", True), ("slow", False)] and not engine.is_pending("slow")


def test_the_newest_request_wins_and_the_older_one_is_cancelled(qtbot, state):
    started, go = threading.Event(), threading.Event()
    engine, seen = make(state, blocking_product(started, go))
    engine.want("slow")
    assert started.wait(5)
    first = engine._slots["slow"].token
    state.set(a=7)
    qtbot.waitUntil(lambda: engine._slots["slow"].token not in (None, first))
    assert first.cancelled  # the older call stops at its next checkpoint
    go.set()
    qtbot.waitUntil(lambda: bool(seen.ready), timeout=5000)
    settle(qtbot, engine)
    assert seen.values("slow") == [7] and engine.result("slow").version == 1
    assert seen.pending == [("slow", True), ("slow", False)]  # waiting throughout: no flicker between requests


def test_a_result_computed_for_an_old_state_is_never_shown(qtbot, state):
    """The worker has posted its result to the GUI thread when the state changes: its token was not yet
    cancelled, so only the request it was computed for tells it from the newest one."""
    posted = threading.Event()
    engine, seen = make(state, Product("stubborn", ("a",), lambda doc, view, progress: doc.a, "background"))
    engine._finished.connect(lambda *_outcome: posted.set(), Qt.ConnectionType.DirectConnection)
    engine.want("stubborn")
    assert posted.wait(5)  # the result for a = 0 waits in the GUI thread's queue
    state.set(a=2)
    qtbot.waitUntil(lambda: bool(seen.ready), timeout=5000)
    settle(qtbot, engine)
    assert seen.values("stubborn") == [2] and [result.version for _, result in seen.ready] == [1]


def test_cancel_stops_the_model_call_and_nothing_is_shown_until_the_next_change(qtbot, state):
    started, go = threading.Event(), threading.Event()
    engine, seen = make(state, blocking_product(started, go))
    engine.want("slow")
    assert started.wait(5)
    token = engine._slots["slow"].token
    engine.cancel("slow")
    assert token.cancelled and not engine.is_pending("slow")
    go.set()
    settle(qtbot, engine)
    assert seen.ready == []
    state.set(a=3)
    qtbot.waitUntil(lambda: bool(seen.ready), timeout=5000)
    assert seen.values("slow") == [3]


def test_a_cancelled_job_counts_as_running_until_it_reaches_its_checkpoint_then_the_engine_is_quiet(qtbot, state):
    """A cancelled job holds its arrays until it ends: ``quiet`` (which starts the idle memory release) waits."""
    started, go = threading.Event(), threading.Event()

    def compute(doc, view, progress):
        started.set()
        go.wait(5)  # a long kernel call between two checkpoints
        checkpoint()
        return doc.a

    engine, seen = make(state, Product("slow", ("a",), compute, "background"))
    quiet: list[int] = []
    engine.quiet.connect(lambda: quiet.append(engine.running))
    engine.want("slow")
    assert started.wait(5)
    engine.cancel("slow")
    settle(qtbot, engine)
    assert not engine.busy and engine.running == 1 and quiet == []
    go.set()
    qtbot.waitUntil(lambda: bool(quiet), timeout=5000)
    assert quiet == [0] and engine.running == 0 and seen.ready == []


def test_a_failure_is_reported_with_the_exception_named_and_the_next_change_computes_again(qtbot, state):
    def fragile(doc, view, progress):
        if doc.a < 0:
            raise ValueError("a must not be negative")
        return doc.a

    engine, seen = make(state, Product("fragile", ("a",), fragile), Product("fragile_bg", ("a",), fragile,
                                                                              "background"))
    engine.want("fragile")
    engine.want("fragile_bg")
    settle(qtbot, engine)
    state.set(a=-1)
    settle(qtbot, engine)
    assert sorted(seen.failed) == [("fragile", "ValueError: a must not be negative"),
                                   ("fragile_bg", "ValueError: a must not be negative")]
    assert not engine.is_pending("fragile_bg")
    state.set(a=1)
    settle(qtbot, engine)
    assert seen.values("fragile")[-1] == 1 and seen.values("fragile_bg")[-1] == 1


def test_a_cost_estimate_runs_small_work_inline_and_large_work_in_the_pool(qtbot, state):
    threads = []

    def where(doc, view, progress):
        threads.append(threading.current_thread() is threading.main_thread())
        return doc.a

    engine, seen = make(state, Product("sized", ("a",), where, lambda doc, view: doc.a * 1000))
    engine.want("sized")
    assert seen.values("sized") == [0]
    state.set(a=INLINE_COST // 1000 + 1)
    settle(qtbot, engine)
    assert threads == [True, False] and seen.values("sized")[-1] == INLINE_COST // 1000 + 1


def test_products_share_one_pool_and_a_dropped_one_is_cancelled(qtbot, state):
    started, go = threading.Event(), threading.Event()
    engine, seen = make(state, blocking_product(started, go, "one"), doubled)
    engine.want("one")
    engine.want("doubled")
    assert started.wait(5)
    token = engine._slots["one"].token
    engine.drop("one")
    assert token.cancelled and not engine.is_pending("one")
    go.set()
    settle(qtbot, engine)
    assert [name for name, _ in seen.ready] == ["doubled"]


def test_after_shutdown_nothing_is_handed_out(qtbot, state):
    started, go = threading.Event(), threading.Event()
    engine, seen = make(state, blocking_product(started, go))
    engine.want("slow")
    assert started.wait(5)
    engine.shutdown()
    go.set()
    state.set(a=1)
    time.sleep(0.05)
    qtbot.wait(20)
    assert seen.ready == []


def test_an_unknown_product_is_named_with_the_known_ones(state):
    engine, _ = make(state, doubled)
    with pytest.raises(KeyError, match=r"no product 'nope'.*doubled"):
        engine.want("nope")


def test_a_refusal_in_words_is_no_error_in_the_log_and_a_bug_is(qtbot, state, caplog):
    """A model's ValueError is the panel's message; any other exception is logged with its traceback."""
    def refusing(doc, view, progress):
        if doc.a < 0:
            raise ValueError("a must not be negative")
        if doc.a > 5:
            raise ZeroDivisionError("a bug")
        return doc.a

    engine, seen = make(state, Product("refusing", ("a",), refusing, "background"))
    engine.want("refusing")
    settle(qtbot, engine)
    with caplog.at_level("INFO", logger="springlab.app.compute.engine"):
        state.set(a=-1)
        settle(qtbot, engine)
        assert seen.failed == [("refusing", "ValueError: a must not be negative")]
        assert [record.levelname for record in caplog.records] == ["INFO"]
        state.set(a=6)
        settle(qtbot, engine)
    assert caplog.records[-1].levelname == "ERROR" and caplog.records[-1].exc_info is not None
