"""Stage 5: Algorithm 1 in simulation: the plant and the sensors in Python, the generated
station (estimators, NMPC and their policy) through cffi."""

from .noise import Noise, draw_noise, read_noise, record_noise, write_noise
from .plant import PLANTS, TeamPlant, plant_step_function
from .sensors import TeamSensors
from .simulate import (
    CONTROLLERS,
    COUNTS,
    ESTIMATORS,
    Log,
    simulate,
    station_counts,
    still_samples,
)
from .trajectories import Trajectory, open_loop, team_inputs

__all__ = ["CONTROLLERS", "COUNTS", "ESTIMATORS", "PLANTS", "Log", "Noise", "TeamPlant",
           "TeamSensors", "Trajectory", "draw_noise", "open_loop", "plant_step_function",
           "read_noise", "record_noise", "simulate", "station_counts", "still_samples",
           "team_inputs", "write_noise"]
