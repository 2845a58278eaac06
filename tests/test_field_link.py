"""Faults where a real link has them: loss, delay and jitter (team time), seeded, in order."""

import time

import numpy as np
import pytest

from mrsgen.field.clock import TeamClock
from mrsgen.field.link import Courier, Inbound, Link, LinkFaults, link_rng


class Sink:
    def __init__(self, clock):
        self.clock, self.got = clock, []

    def __call__(self, msg):
        self.got.append((msg, self.clock.now()))


def test_a_clean_link_writes_at_once():
    clock = TeamClock(time.monotonic(), speed=5.0)
    sink = Sink(clock)
    link = Link("A/odom", sink, LinkFaults(), clock, link_rng(0, "A/odom"))
    for i in range(10):
        assert link.send(i)
    assert [m for m, _ in sink.got] == list(range(10))
    assert link.counts() == {"sent": 10, "dropped": 0, "late": 0}


def test_loss_is_seeded_and_near_its_probability():
    def dropped(seed):
        clock = TeamClock(time.monotonic())
        sink = Sink(clock)
        link = Link("A/cmd_vel", sink, LinkFaults(loss=0.1), clock, link_rng(seed, "A/cmd_vel"))
        flags = [link.send(i) for i in range(4000)]
        assert link.dropped == flags.count(False) == 4000 - len(sink.got)
        return flags

    a, b, c = dropped(0), dropped(0), dropped(1)
    assert a == b and a != c
    assert 0.08 < a.count(False) / 4000 < 0.12
    # links of one run draw from streams of their own
    assert link_rng(0, "A/cmd_vel").random() != link_rng(0, "B/cmd_vel").random()


def test_delay_and_jitter_in_team_time_in_order():
    speed = 10.0
    clock = TeamClock(time.monotonic(), speed=speed)
    sink = Sink(clock)
    courier = Courier()
    faults = LinkFaults(delay_s=0.2, jitter_s=0.1)
    link = Link("A/range_bearing", sink, faults, clock, link_rng(3, "x"), courier)
    sent = []
    for i in range(20):
        sent.append(clock.now())
        link.send(i, deadline=sent[-1] + 0.25)
        time.sleep(0.02 / speed)
    time.sleep(0.5 / speed)
    assert courier.close() == 0
    assert [m for m, _ in sink.got] == list(range(20))  # a link keeps its order
    delays = np.array([t for _, t in sink.got]) - np.array(sent)
    assert delays.min() >= 0.1 - 0.02
    assert delays.max() <= 0.3 + 0.2  # team s: 20 ms of wall-clock slack at speed 10
    assert 0 < link.late < 20  # those due after their deadline (sent + 0.25 s)


def test_a_delayed_link_needs_a_courier_and_faults_are_checked():
    clock = TeamClock(time.monotonic())
    with pytest.raises(ValueError):
        Link("x", print, LinkFaults(delay_s=0.1), clock, link_rng(0, "x"))
    with pytest.raises(ValueError):
        LinkFaults(loss=1.5)
    with pytest.raises(ValueError):
        LinkFaults(jitter_s=-1)


def test_the_courier_counts_what_it_never_delivered():
    clock = TeamClock(time.monotonic(), speed=1.0)
    courier = Courier()
    sink = Sink(clock)
    link = Link("x", sink, LinkFaults(delay_s=10.0), clock, link_rng(0, "x"), courier)
    link.send("late")
    assert courier.close() == 1 and not sink.got


def test_the_team_clock():
    start = time.monotonic()
    clock = TeamClock(start, speed=4.0)
    assert clock.wall(2.0) == pytest.approx(start + 0.5)
    assert clock.wall_span(1.0) == 0.25
    clock.sleep_until(0.2)
    assert clock.now() >= 0.2
    with pytest.raises(ValueError):
        TeamClock(start, speed=0.0)


def test_faults_where_messages_arrive_keep_order_and_count_the_late():
    """The commands' faults, injected as they arrive (link.Inbound): seeded loss, delays in
    order, a delivery after its deadline counted late, nothing due before its time."""
    faults = LinkFaults(loss=0.2, delay_s=0.08, jitter_s=0.03)
    inbound = Inbound("A/cmd_vel", faults, link_rng(4, "A/cmd_vel"))
    for k in range(200):
        inbound.arrive(k, now=0.1 * k + 0.01, deadline=0.1 * (k + 1))
    assert inbound.next_due() is not None and inbound.due(0.0) == []
    out = inbound.due(1e9)
    assert inbound.waiting == 0 and inbound.arrived == 200
    assert 20 < inbound.dropped < 60 and len(out) == 200 - inbound.dropped
    dues = [d for d, _ in out]
    assert dues == sorted(dues) and [m for _, m in out] == sorted(m for _, m in out)
    assert all(d >= 0.1 * m + 0.01 + 0.05 - 1e-12 for d, m in out)   # at least delay - jitter
    late = sum(d > 0.1 * (m + 1) for d, m in out)
    assert late == inbound.late > 0
    again = Inbound("A/cmd_vel", faults, link_rng(4, "A/cmd_vel"))
    for k in range(200):
        again.arrive(k, now=0.1 * k + 0.01)
    assert [m for _, m in again.due(1e9)] == [m for _, m in out]
    clean = Inbound("B/cmd_vel", LinkFaults(), link_rng(0, "B/cmd_vel"))
    clean.arrive("u", now=2.0)
    assert clean.due(2.0) == [(2.0, "u")] and clean.dropped == clean.late == 0
