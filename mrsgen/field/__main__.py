"""`python -m mrsgen.field ROLE CONFIG [ROBOT]`: one field process (run.py starts them). Once
its result is written it ends at once (os._exit: the DDS library's and the interpreter's
teardown would take about a second and do nothing the run needs)."""

from __future__ import annotations

import os
import sys


def main(argv: list[str]) -> None:
    """A field child's entry point: `python -m mrsgen.field ROLE CONFIG [ROBOT]`."""
    if len(argv) < 2 or argv[0] not in ("robot", "sensor", "station"):
        raise SystemExit("usage: python -m mrsgen.field robot|sensor|station CONFIG [ROBOT]")
    role, config = argv[0], argv[1]
    if role == "robot":
        from .robot import main as robot

        robot(config, argv[2])
    elif role == "sensor":
        from .sensor import main as sensor

        sensor(config)
    else:
        from .station import main as station

        station(config)


if __name__ == "__main__":
    main(sys.argv[1:])
    sys.stdout.flush()
    sys.stderr.flush()
    os._exit(0)
