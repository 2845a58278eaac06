"""Algorithm 1 of the paper: plant, noisy sensors and odometry, an estimator per robot, a
controller.

The plant is the spec's discrete model ("model": the paper's simulations, solver and plant
alike) or the kinematics integrated finely ("exact": RK4, 10 substeps per sample, so the Euler
model the solver uses is off by its discretisation error). The robots execute the controls
they are sent, the odometry reports them with noise. Everything is seeded.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

import casadi as ca
import numpy as np

from .model import RobotModel, initial_team_state, team_models, wrap_angle
from .problems import measurement_sigmas, odometry_sigmas
from .spec import Spec

PLANT_SUBSTEPS = 10


PLANTS = ("model", "exact")


def plant_step_function(model: RobotModel, plant: str = "exact") -> ca.Function:
    """x(t + dt) from x(t) under constant speeds: the spec's discrete model, or integrated
    finely."""
    x, u, xi = model.symbols()
    if plant == "model":
        return ca.Function("plant", [x, u, xi], [model.discrete(x, u, xi)])
    h = model.dt / PLANT_SUBSTEPS
    xk = x
    for _ in range(PLANT_SUBSTEPS):
        k1 = model.rate(xk, u, xi)
        k2 = model.rate(xk + h / 2 * k1, u, xi)
        k3 = model.rate(xk + h / 2 * k2, u, xi)
        k4 = model.rate(xk + h * k3, u, xi)
        xk = xk + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
    return ca.Function("plant", [x, u, xi], [xk])


class Sensors:
    """Range/bearing(/elevation) and odometry with Gaussian noise of the spec's sigmas."""

    def __init__(self, spec: Spec, model: RobotModel, rng: np.random.Generator,
                 measurement_sigma: tuple[float, ...] | None = None):
        x = ca.SX.sym("x", model.nx)
        self._h = ca.Function("h", [x], [model.measure(x)])
        self.measurement_sigma = np.array(measurement_sigma
                                          or measurement_sigmas(spec.sensors, model.kind))
        odo = np.array(odometry_sigmas(spec, model.speeds, model.observer_speeds))
        self.speed_sigma, self.observer_sigma = odo[:model.nu], odo[model.nu:]
        self.model, self.rng = model, rng

    def measure(self, x: np.ndarray) -> np.ndarray:
        y = np.array(self._h(x)).ravel() + self.rng.normal(0.0, self.measurement_sigma)
        for i in self.model.angle_measurements:
            y[i] = wrap_angle(y[i])
        return y

    def odometry(self, u: np.ndarray, xi: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        return (u + self.rng.normal(0.0, self.speed_sigma),
                xi + self.rng.normal(0.0, self.observer_sigma))


class ReferenceSpeeds:
    """The 'controller' with no feedback: each robot is sent its reference speeds."""

    def __init__(self, models: list[RobotModel]):
        self.models = models
        self.last_feedback_s = self.last_preparation_s = 0.0
        self.status = self.failures = 0

    def reset(self, x_team: np.ndarray, t0: float) -> None:
        pass

    def control(self, x_team: np.ndarray, t: float, P_team=None) -> np.ndarray:
        return np.array([np.array(m.reference(t)[1]).ravel() for m in self.models])


class TruthEstimator:
    """Feeds back the true state (for `--estimator truth`)."""

    def __init__(self, nx: int):
        self.x, self.P = np.zeros(nx), np.zeros((nx, nx))
        self.last_time_s, self.status = 0.0, 0


class EkfEstimator:
    """The generated EKF behind the estimator protocol: predict with odometry, then update.
    Noise sigmas given here replace the spec's (a study's noise case)."""

    def __init__(self, ekf, odometry_sigma=None, measurement_sigma=None):
        self.ekf = ekf
        if odometry_sigma is not None and measurement_sigma is not None:
            ekf.set_noise(odometry_sigma, measurement_sigma)
        self.last_time_s, self.status = 0.0, 0

    def start(self, y: np.ndarray) -> None:
        self.ekf.start(y)
        self.x, self.P = self.ekf.x, self.ekf.P

    def step(self, y: np.ndarray, u_odo: np.ndarray, xi_odo: np.ndarray) -> None:
        s1 = self.ekf.predict(u_odo, xi_odo)
        t1 = self.ekf.solve_time
        s2 = self.ekf.update(y)
        self.last_time_s = t1 + self.ekf.solve_time
        self.status = s1 or s2
        self.x, self.P = self.ekf.x, self.ekf.P


@dataclass
class Log:
    """Everything a run produced, per step k = 0..steps (arrays indexed [k, robot, ...])."""

    spec: Spec
    estimator: str
    controller: str
    plant: str
    t: np.ndarray
    x_true: np.ndarray
    x_est: np.ndarray
    P_est: np.ndarray
    x_ref: np.ndarray
    u: np.ndarray
    timing_s: dict[str, np.ndarray] = field(default_factory=dict)
    estimator_status: np.ndarray | None = None
    controller_status: np.ndarray | None = None
    controller_failures: int = 0
    controller_relaxations: int = 0
    controller_replans: int = 0


def simulate(spec: Spec, make_estimator: Callable[[RobotModel], object] | None,
             controller, *, seed: int = 0, estimator_name: str = "truth",
             controller_name: str = "reference", x0: np.ndarray | None = None,
             measurement_sigma: tuple[float, ...] | None = None,
             plant: str = "model", progress: bool = False) -> Log:
    """Run Algorithm 1 for spec.steps samples. `make_estimator(model)` gives one estimator per
    robot (None: feed back the truth); `controller` follows the controller protocol."""
    from tqdm import tqdm

    models = team_models(spec)
    M, nx, nu = len(models), models[0].nx, models[0].nu
    rng = np.random.default_rng(seed)
    sensors = [Sensors(spec, m, rng, measurement_sigma) for m in models]
    plants = [plant_step_function(m, plant) for m in models]
    xi_fn = models[0].observer_speed_function
    steps, dt = spec.steps, spec.dt
    x = initial_team_state(spec) if x0 is None else np.array(x0, dtype=float)
    estimators = ([make_estimator(m) for m in models] if make_estimator
                  else [TruthEstimator(nx) for _ in models])
    t = np.arange(steps + 1) * dt
    log = Log(spec, estimator_name, controller_name, plant, t,
              x_true=np.zeros((steps + 1, M, nx)), x_est=np.zeros((steps + 1, M, nx)),
              P_est=np.zeros((steps + 1, M, nx, nx)), x_ref=np.zeros((steps + 1, M, nx)),
              u=np.zeros((steps, M, nu)))
    times = {"estimator": np.zeros((steps, M)), "feedback": np.zeros(steps),
             "preparation": np.zeros(steps)}
    est_status = np.zeros((steps + 1, M), dtype=int)
    ctrl_status = np.zeros(steps, dtype=int)
    u_prev = xi_prev = None
    for k in tqdm(range(steps + 1), disable=not progress, desc=spec.name, unit="step"):
        xi = np.array(xi_fn(t[k])).ravel()
        for i, (est, sen) in enumerate(zip(estimators, sensors, strict=True)):
            if make_estimator is None:
                est.x = x[i].copy()
                continue
            y = sen.measure(x[i])
            if k == 0:
                est.start(y)
            else:
                est.step(y, *sen.odometry(u_prev[i], xi_prev))
                times["estimator"][k - 1, i] = est.last_time_s
            est_status[k, i] = est.status
        x_hat = np.array([e.x for e in estimators])
        log.x_true[k], log.x_est[k] = x, x_hat
        log.P_est[k] = np.array([e.P for e in estimators])
        log.x_ref[k] = np.array([np.array(m.reference(t[k])[0]).ravel() for m in models])
        if k == steps:
            break
        if k == 0:
            controller.reset(x_hat, t[0])
        P_hat = log.P_est[k] if make_estimator is not None else None
        u = np.asarray(controller.control(x_hat, t[k], P_hat), dtype=float).reshape(M, nu)
        times["feedback"][k] = controller.last_feedback_s
        times["preparation"][k] = controller.last_preparation_s
        ctrl_status[k] = controller.status
        log.u[k] = u
        x = np.array([np.array(p(x[i], u[i], xi)).ravel() for i, p in enumerate(plants)])
        u_prev, xi_prev = u, xi
    log.timing_s = times
    log.estimator_status, log.controller_status = est_status, ctrl_status
    log.controller_failures = int(getattr(controller, "failures", 0))
    log.controller_relaxations = int(getattr(controller, "relaxations", 0))
    log.controller_replans = int(getattr(controller, "replans", 0))
    return log
