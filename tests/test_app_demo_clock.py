"""The playback clock on a fake wall clock: time from the clock, speed, pause, seek, end and loop."""

from __future__ import annotations

import pytest

from springlab.app.views.playback import FRAME_MS, SPEED_RANGE, PlaybackClock, sample_index


class FakeTime:
    def __init__(self) -> None:
        self.now = 100.0

    def __call__(self) -> float:
        return self.now


@pytest.fixture
def clock(qapp):
    fake = FakeTime()
    clock = PlaybackClock(now=fake)
    clock.set_end(10.0)
    clock.fake = fake
    yield clock
    clock.pause()


def tick(clock: PlaybackClock, seconds: float) -> None:
    clock.fake.now += seconds
    clock._tick()


def test_sample_index_rounds_and_clamps():
    assert sample_index(0.0, 0.1, 11) == 0
    assert sample_index(0.149, 0.1, 11) == 1
    assert sample_index(0.151, 0.1, 11) == 2
    assert sample_index(-3.0, 0.1, 11) == 0
    assert sample_index(99.0, 0.1, 11) == 10
    assert sample_index(float("nan"), 0.1, 11) == 0


def test_time_comes_from_the_wall_clock_not_from_frames(clock):
    clock.play()
    assert clock.playing and clock._timer.interval() == FRAME_MS
    tick(clock, 0.016)
    tick(clock, 0.100)  # a late frame: time still follows the wall clock
    tick(clock, 0.016)
    assert clock.t == pytest.approx(0.132, abs=1e-12)
    assert clock.ticks == 3 and clock.max_gap == pytest.approx(0.100)


def test_speed_scales_the_advance(clock):
    clock.set_speed(2.0)
    clock.play()
    tick(clock, 0.5)
    assert clock.t == pytest.approx(1.0)
    clock.set_speed(0.5)  # re-anchored: what was played at 2x stays
    tick(clock, 0.5)
    assert clock.t == pytest.approx(1.25)
    assert clock.elapsed_real == pytest.approx(1.0) and clock.advanced == pytest.approx(1.25)
    clock.set_speed(100.0)
    assert clock.speed == SPEED_RANGE[1]
    clock.set_speed(0.0)
    assert clock.speed == SPEED_RANGE[0]


def test_pause_stops_and_play_goes_on(clock):
    clock.play()
    tick(clock, 1.0)
    clock.pause()
    clock.fake.now += 5.0  # paused: no time passes
    assert clock.t == pytest.approx(1.0) and not clock.playing
    clock.play()
    tick(clock, 1.0)
    assert clock.t == pytest.approx(2.0)


def test_seek_and_restart(clock):
    clock.play()
    tick(clock, 1.0)
    clock.seek(7.5)
    tick(clock, 1.0)
    assert clock.t == pytest.approx(8.5)
    clock.restart()
    assert clock.t == 0.0 and clock.playing
    clock.seek(-4.0)
    assert clock.t == 0.0
    clock.seek(40.0)
    assert clock.t == 10.0


def test_stops_at_the_end_or_loops(clock):
    seen = []
    clock.playingChanged.connect(seen.append)
    clock.play()
    tick(clock, 12.0)
    assert clock.t == 10.0 and not clock.playing and seen == [True, False]
    clock.play()  # at the end, play starts again from 0
    assert clock.t == 0.0 and clock.playing
    clock.loop = True
    tick(clock, 13.0)
    assert clock.t == pytest.approx(3.0) and clock.playing


def test_a_shorter_trajectory_clamps_the_time(clock):
    clock.seek(8.0)
    clock.set_end(20.0)
    assert clock.t == 8.0  # a new trajectory keeps the time
    clock.set_end(5.0)
    assert clock.t == 5.0
