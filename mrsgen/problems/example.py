"""The package's example program (main.c): the spec's whole Algorithm 1 closed loop in C, the
plant, the sensors and the station. This module gives the numbers it runs with: the duration,
the initial states, the sensors' noise, which measurements are angles and the figures' windows
(as `mrsgen simulate` computes them).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

from ..model import initial_team_state, pad_rows, team_layout, team_models
from ..spec import Spec
from .base import measurement_sigmas, odometry_sigmas

#: the estimation RMSE is taken from min(SKIP_S, duration / 2) on: here for the example program,
#: and study.metrics's figures of a run (which imports it)
SKIP_S = 5.0
#: the noise file main.c --noise reads starts with this word (mrsgen.loop.noise writes it)
NOISE_MAGIC = "mrsgen-noise"


@dataclass(frozen=True)
class ExampleProblem:
    template: ClassVar[str] = "main"
    name: str                               # the spec's name: the package prefix
    robots: tuple[str, ...]
    ekf_prefixes: tuple[str, ...]           # whose _measure(x, y) is each robot's h(x)
    steps: int                              # samples 0..steps, as simulate: steps = duration / dt
    dt: float
    duration: float
    initial: tuple[float, ...]              # the team's initial states, robot-major (M x NX)
    measurement_sigma: tuple[float, ...]    # M x NY: range, bearing[, elevation]
    speed_sigma: tuple[float, ...]          # M x NU: the robots' odometry
    observer_sigma: tuple[float, ...]       # M x NXI: the observer's odometry, per robot's row
    angle_mask: tuple[int, ...]             # M x NY: 1 where a measurement is an angle
    positions: tuple[int, ...]              # state indices of the position
    heading: int                            # state index of the heading
    skip_limit_s: float                     # estimation figures from min(this, end / 2) on
    pair_distance: float                    # 2 rc (0 without collision rows)
    observer_distance: float                # rc + rp
    default_estimate: str                   # "mhe" or "ekf": the spec's estimator
    noise_magic: str = NOISE_MAGIC          # the first word of a noise file


def example_problem(spec: Spec) -> ExampleProblem:
    """What the example program renders: the spec's noise, masks and the team's sizes."""
    models = team_models(spec)
    layout = team_layout(models)
    # each robot's row: its own first, zeros after (the station's strides)
    odo = [odometry_sigmas(spec, m.speeds, m.observer_speeds) for m in models]
    meas = pad_rows([measurement_sigmas(spec.sensors, m.kind) for m in models], layout.ny_max)
    speed = pad_rows([o[:m.nu] for o, m in zip(odo, models, strict=True)], layout.nu_max)
    observer = [v for o, m in zip(odo, models, strict=True) for v in o[m.nu:]]
    mask = pad_rows([[i in m.angle_measurements for i in range(m.ny)] for m in models],
                    layout.ny_max)
    col = spec.controller.collision
    steps = spec.steps
    return ExampleProblem(
        name=spec.name, robots=tuple(m.name for m in models),
        ekf_prefixes=tuple(f"{spec.name}_{m.name}_ekf" for m in models),
        steps=steps, dt=float(spec.dt), duration=float(spec.duration),
        initial=tuple(float(v) for v in initial_team_state(spec).ravel()),
        measurement_sigma=tuple(map(float, meas.ravel())),
        speed_sigma=tuple(map(float, speed.ravel())),
        observer_sigma=tuple(map(float, observer)), angle_mask=tuple(map(int, mask.ravel())),
        positions=layout.position, heading=layout.heading,
        skip_limit_s=SKIP_S,   # main.c: from min(SKIP_S, end / 2), tracking over the last third
        pair_distance=2 * col.robot_radius if col else 0.0,
        observer_distance=col.robot_radius + col.observer_radius if col else 0.0,
        default_estimate=spec.estimator.kind,
    )

