"""Stage 7: a networked team on one machine. A process per observed robot (its body moving in
wall-clock time, taking speed commands, publishing its odometry), the sensor process (the
observing robot's range / bearing (/ elevation) measurements and odometry) and the station
process (the generated estimators and NMPC), over Eclipse Cyclone DDS with ROS 2 topic names and
message layouts, best effort, with loss, delay, jitter and silent robots injected.

Modules: `topics` (types, names, QoS), `clock` (team time), `link` (faults), `process` (a
child's side: handshake, DDS endpoints, parent watch), `robot`, `sensor`, `station` (the three
kinds of process), `run` (starts and stops them), `record` (results.json)."""

from .run import FieldOptions, run_field, run_team
from .supervisor import FieldError

__all__ = ["FieldError", "FieldOptions", "run_field", "run_team"]
