"""Faults where a real link has them, injected at the sender of every message: loss, delay and
jitter (all in team time), seeded.

A message is lost with probability `loss`; one that goes is delivered `delay + U(-jitter,
jitter)` (at least 0) after it was sent, but never before the message sent before it on the
same link (a link keeps its order, as a radio link's queue; a delayed message delays the ones
behind it). Delayed messages wait in the process's `Courier`, a thread that writes each at its
instant. With no fault a message is written at once, in the caller's thread.

Each link counts what it sent, dropped, and, when told a message's deadline (cmd_vel, whose
Twist has no stamp a receiver could judge), the ones it delivers after it. Receivers count what
they got and, for stamped messages, what came after they needed it."""

from __future__ import annotations

import heapq
import threading
import time
import zlib
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

from .clock import TeamClock

LINK_STREAM = 0x11A4
#: what puts a message on the network (a DataWriter's write); messages are DDS samples
Write = Callable[[Any], object]


@dataclass(frozen=True)
class LinkFaults:
    """Per message: the probability it is lost, its delay and the jitter around it (team s)."""

    loss: float = 0.0
    delay_s: float = 0.0
    jitter_s: float = 0.0

    def __post_init__(self) -> None:
        if not 0.0 <= self.loss <= 1.0:
            raise ValueError(f"loss must be in [0, 1], got {self.loss}")
        if self.delay_s < 0 or self.jitter_s < 0:
            raise ValueError("delay and jitter must be >= 0")

    @property
    def delays(self) -> bool:
        """Whether messages can be late: a delayed link needs a Courier."""
        return self.delay_s > 0 or self.jitter_s > 0

    @property
    def worst_delay_s(self) -> float:
        """The longest delay a message can get (team s)."""
        return self.delay_s + self.jitter_s

    def draw(self, rng: np.random.Generator) -> float | None:
        """One message's fate: None when it is lost, else its delay (team s, at least 0)."""
        if self.loss and rng.random() < self.loss:
            return None
        if not self.jitter_s:
            return self.delay_s
        return max(0.0, self.delay_s + rng.uniform(-self.jitter_s, self.jitter_s))


class Courier:
    """A thread that writes delayed messages at their wall-clock instants."""

    def __init__(self) -> None:
        self._heap: list[tuple[float, int, Write, Any]] = []
        self._cv = threading.Condition()
        self._seq = 0
        self._closed = False
        self.undelivered = 0
        self._thread = threading.Thread(target=self._run, name="courier", daemon=True)
        self._thread.start()

    def post(self, wall_due: float, write: Write, msg: Any) -> None:
        """Queues msg for write(msg) at the wall-clock instant wall_due; returns at once."""
        with self._cv:
            heapq.heappush(self._heap, (wall_due, self._seq, write, msg))
            self._seq += 1
            self._cv.notify()

    def _run(self) -> None:
        while True:
            with self._cv:
                while not self._closed and (not self._heap
                                            or self._heap[0][0] > time.monotonic()):
                    timeout = None if not self._heap else self._heap[0][0] - time.monotonic()
                    self._cv.wait(timeout)
                if self._closed:
                    return
                _, _, write, msg = heapq.heappop(self._heap)
            write(msg)

    def close(self) -> int:
        """Stops; returns how many messages were still waiting (never delivered)."""
        with self._cv:
            self._closed = True
            self.undelivered = len(self._heap)
            self._heap.clear()
            self._cv.notify()
        self._thread.join(timeout=1.0)
        return self.undelivered


def link_rng(seed: int, name: str) -> np.random.Generator:
    """The faults of a link: a stream of its own (the run's seed, the link's name)."""
    return np.random.default_rng([int(seed), LINK_STREAM, zlib.crc32(name.encode())])


class Link:
    """The sending side of one topic, with its faults. `write(msg)` puts a message on the
    network (a DataWriter's write); `send` is what the process calls."""

    def __init__(self, name: str, write: Write, faults: LinkFaults, clock: TeamClock,
                 rng: np.random.Generator, courier: Courier | None = None) -> None:
        if faults.delays and courier is None:
            raise ValueError(f"link {name}: a delayed link needs a courier")
        self.name, self._write, self.faults = name, write, faults
        self.clock, self.rng, self.courier = clock, rng, courier
        self.sent = self.dropped = self.late = 0
        self._last_due = -np.inf

    def send(self, msg: Any, deadline: float | None = None) -> bool:
        """Offers msg to the link: False when the link loses it. deadline (team s): the
        delivery counts as late after it."""
        self.sent += 1
        delay = self.faults.draw(self.rng)
        if delay is None:
            self.dropped += 1
            return False
        now = self.clock.now()
        due = max(now + delay, self._last_due)
        self._last_due = due
        if deadline is not None and due > deadline:
            self.late += 1
        if due <= now or self.courier is None:
            self._write(msg)
        else:
            self.courier.post(self.clock.wall(due), self._write, msg)
        return True

    def counts(self) -> dict[str, int]:
        """What the link did, for the run's record."""
        return {"sent": self.sent, "dropped": self.dropped, "late": self.late}


class Inbound:
    """The faults of a link injected where its messages arrive, for a sender that injects none
    (the station's commands: the C node sends them as they are, and so, to be measured alike,
    does the Python station). A message is lost with probability `loss`, else taken `delay +
    U(-jitter, jitter)` (at least 0) after it arrived, never before the one that arrived before
    it; `due(now)` gives the messages whose time has come, in order."""

    def __init__(self, name: str, faults: LinkFaults, rng: np.random.Generator) -> None:
        self.name, self.faults, self.rng = name, faults, rng
        self._queue: list[tuple[float, int, Any]] = []
        self._seq = 0
        self._last_due = -np.inf
        self.arrived = self.dropped = self.late = 0

    def arrive(self, msg: Any, now: float, deadline: float | None = None) -> None:
        """msg arrived at team time now; deadline: its delivery counts as late after it."""
        self.arrived += 1
        delay = self.faults.draw(self.rng)
        if delay is None:
            self.dropped += 1
            return
        due = max(now + delay, self._last_due)
        self._last_due = due
        if deadline is not None and due > deadline:
            self.late += 1
        heapq.heappush(self._queue, (due, self._seq, msg))
        self._seq += 1

    def next_due(self) -> float | None:
        """When the next message is due (team s), None with none waiting."""
        return self._queue[0][0] if self._queue else None

    def due(self, now: float) -> list[tuple[float, Any]]:
        """(due time, message) of every message due by now, in order."""
        out = []
        while self._queue and self._queue[0][0] <= now:
            due, _, msg = heapq.heappop(self._queue)
            out.append((due, msg))
        return out

    @property
    def waiting(self) -> int:
        """Messages arrived but not yet due."""
        return len(self._queue)
