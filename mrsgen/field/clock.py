"""The team's clock: team time runs `speed` times faster than the wall clock from a start
instant every process shares (CLOCK_MONOTONIC is one clock for every process of a machine).

Everything the field processes schedule (samples, timeouts, delays) is in team time: with
`--speed X` the sample time in wall-clock time shrinks by X and the physics does not change."""

from __future__ import annotations

import time


class TeamClock:
    def __init__(self, start_wall: float, speed: float = 1.0):
        if speed <= 0:
            raise ValueError(f"speed must be > 0, got {speed}")
        self.start_wall, self.speed = float(start_wall), float(speed)

    def now(self) -> float:
        """Team time (s) now."""
        return (time.monotonic() - self.start_wall) * self.speed

    def wall(self, t: float) -> float:
        """The monotonic wall-clock instant of team time t."""
        return self.start_wall + t / self.speed

    def wall_span(self, seconds: float) -> float:
        """A team-time span in wall-clock seconds."""
        return seconds / self.speed

    def sleep_until(self, t: float) -> None:
        """Sleeps until team time t (returns at once when it has passed)."""
        delay = self.wall(t) - time.monotonic()
        if delay > 0:
            time.sleep(delay)
