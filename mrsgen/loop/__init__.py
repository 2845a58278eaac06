"""Stage 5: Algorithm 1 in simulation: the plant and the sensors in Python, the generated
station (estimators, NMPC and their policy) through cffi."""

from .plant import PLANTS, TeamPlant, plant_step_function
from .sensors import TeamSensors
from .simulate import CONTROLLERS, ESTIMATORS, Log, simulate
from .trajectories import TeamTrajectory, open_loop

__all__ = ["CONTROLLERS", "ESTIMATORS", "PLANTS", "Log", "TeamPlant", "TeamSensors",
           "TeamTrajectory", "open_loop", "plant_step_function", "simulate"]
