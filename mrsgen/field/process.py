"""The child's side of a field process: its configuration, its tie to the parent (it dies with
it), the handshake with the supervisor (field.supervisor: `ready` on its protocol pipe once its
DDS endpoints have matched their peers, then `start <t0>` on stdin: the monotonic instant of
team time 0), its DDS participant and endpoints, and its result file.

A child's stdout is the protocol pipe only: anything else printed (by Python or by a C library)
goes to its stderr, which the supervisor keeps in its log file (supervisor.child_file)."""

from __future__ import annotations

import ctypes
import json
import os
import signal
import sys
import time
from pathlib import Path
from typing import Any, TypeVar

from cyclonedds.core import InstanceState, ReadCondition, SampleState, ViewState, WaitSet
from cyclonedds.domain import DomainParticipant
from cyclonedds.idl import IdlStruct
from cyclonedds.pub import DataWriter
from cyclonedds.sub import DataReader
from cyclonedds.topic import Topic

from . import topics
from .supervisor import child_file

PR_SET_PDEATHSIG = 1
MATCH_TIMEOUT_S = 60.0
_M = TypeVar("_M", bound=IdlStruct)


class Child:
    """One field process as its main function sees it."""

    def __init__(self, config_path: str, role: str, name: str = "") -> None:
        self.config = json.loads(Path(config_path).read_text())
        self.role, self.name = role, name
        self.parent = int(self.config["parent_pid"])
        _die_with_parent(self.parent)
        real_time(int(self.config.get("priority", 0)), f"{role} {name}".strip())
        # the protocol pipe is a copy of stdout; stdout itself becomes stderr
        self._protocol = os.fdopen(os.dup(1), "w", buffering=1)
        os.dup2(2, 1)
        sys.stdout = sys.stderr
        self.participant = DomainParticipant(int(self.config["domain"]))
        self._topics: dict[str, Topic[Any]] = {}
        self._expected: list[tuple[DataWriter[Any] | DataReader[Any], int]] = []

    # --- endpoints
    def _topic(self, name: str, kind: type[_M]) -> Topic[_M]:
        if name not in self._topics:
            self._topics[name] = Topic(self.participant, name, kind)
        return self._topics[name]

    def writer(self, name: str, kind: type[_M], readers: int = 1) -> DataWriter[_M]:
        """A best-effort writer of topic name; the handshake waits for `readers` readers."""
        w = DataWriter(self.participant, self._topic(name, kind), qos=topics.qos())
        self._expected.append((w, readers))
        return w

    def reader(self, name: str, kind: type[_M], writers: int = 1) -> DataReader[_M]:
        """A best-effort reader of topic name; the handshake waits for `writers` writers."""
        r = DataReader(self.participant, self._topic(name, kind), qos=topics.qos())
        self._expected.append((r, writers))
        return r

    def waitset(self, readers: list[DataReader[Any]]) -> WaitSet:
        """A wait set that wakes when one of readers has data not yet taken."""
        ws = WaitSet(self.participant)
        for r in readers:
            ws.attach(ReadCondition(r, SampleState.NotRead | ViewState.Any
                                    | InstanceState.Any))
        return ws

    # --- the handshake
    def _matched(self) -> bool:
        for entity, n in self._expected:
            status = (entity.get_publication_matched_status() if isinstance(entity, DataWriter)
                      else entity.get_subscription_matched_status())
            if status.current_count < n:
                return False
        return True

    def ready_and_wait_start(self) -> float:
        """Waits for every endpoint's peers, says `ready`, returns the start instant."""
        deadline = time.monotonic() + MATCH_TIMEOUT_S
        while not self._matched():
            if time.monotonic() > deadline:
                raise RuntimeError(f"{self.role} {self.name}: DDS peers not matched in "
                                   f"{MATCH_TIMEOUT_S:.0f} s")
            self.check_parent()
            time.sleep(0.01)
        self._protocol.write("ready\n")
        line = sys.stdin.readline().split()
        if len(line) != 2 or line[0] != "start":
            raise SystemExit(f"{self.role} {self.name}: no start from the parent ({line})")
        return float(line[1])

    def check_parent(self) -> None:
        """Ends this process when its parent is gone (a fallback of the death signal)."""
        if os.getppid() != self.parent:
            os._exit(3)

    def write_result(self, data: dict[str, Any]) -> None:
        """The process's record for the parent, written whole or not at all (rename)."""
        path = child_file(self.config["work_dir"], f"{self.role} {self.name}".strip(), ".json")
        tmp = path.with_suffix(".tmp")
        tmp.write_text(json.dumps(data))
        os.replace(tmp, path)


def _die_with_parent(parent: int) -> None:
    """The kernel kills this process when its parent dies (Linux); if the parent is already
    gone, end now."""
    if sys.platform.startswith("linux"):
        try:
            libc = ctypes.CDLL(None, use_errno=True)
            libc.prctl(PR_SET_PDEATHSIG, signal.SIGKILL, 0, 0, 0)
        except (OSError, AttributeError):
            pass
    if os.getppid() != parent:
        os._exit(3)


def real_time(priority: int, who: str) -> None:
    """Every field process at the real-time priority of the run (SCHED_FIFO): the station as a
    robot's control loop runs (the C node takes it with --priority), the robots and the sensor
    as the physics and the sensors they stand for, which other programs on this computer do not
    delay. Refused without the privilege: one line in the process's log, normal scheduling."""
    if priority <= 0 or not hasattr(os, "sched_setscheduler"):
        return
    try:
        os.sched_setscheduler(0, os.SCHED_FIFO, os.sched_param(priority))
    except OSError as err:
        print(f"{who}: priority {priority} not allowed here ({err}); normal scheduling",
              file=sys.stderr)


def wait_ns(seconds: float) -> int:
    """A wait set's timeout: seconds (>= 0) in ns."""
    return max(0, int(seconds * 1e9))
