"""The sensors' noise of a run, recorded: what `simulate` draws for a seed, as the file the
generated example program reads (`./<name>_example --noise FILE`), so that the C closed loop
runs on the same noise as the Python one and their states can be compared sample for sample.

The file (text, one sample a line, values as repr: an exact round trip):

    mrsgen-noise NAME M NY NU NXI SAMPLES
    k  n_y[M*NY]  n_u[M*NU]  n_xi[M*NXI]        for k = 0 .. SAMPLES-1 (robot-major)

n_y is added to each robot's h(x), n_u to the speeds applied over the last sample, n_xi to the
observer's speeds (row i: robot i's estimator's draw); at k = 0 there is no odometry (zeros).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..model import team_models
from ..problems.example import NOISE_MAGIC
from ..spec import Spec
from .sensors import TeamSensors


@dataclass(frozen=True)
class Noise:
    """A run's noise per sample k = 0..steps: y (steps+1, M, ny), u (steps+1, M, nu), xi
    (steps+1, M, nxi); the odometry's zero at k = 0."""

    y: np.ndarray
    u: np.ndarray
    xi: np.ndarray

    @property
    def samples(self) -> int:
        """The samples the noise covers."""
        return int(self.y.shape[0])


def draw_noise(spec: Spec, seed: int = 0, steps: int | None = None,
               measurement_sigma: tuple[float, ...] | None = None) -> Noise:
    """The noise `simulate(spec, ..., seed=seed, measurement_sigma=...)` draws with an estimator
    (the same generator, the same order), without running the loop: its draws do not depend on
    the states. Faults (their own stream) are not part of it."""
    steps = spec.steps if steps is None else steps
    sensors = TeamSensors(spec, team_models(spec), np.random.default_rng(seed), measurement_sigma)
    draws = [sensors.draw(odometry=k > 0) for k in range(steps + 1)]
    return Noise(*(np.array([d[j] for d in draws]) for j in range(3)))


def write_noise(path: str | Path, spec: Spec, noise: Noise) -> Path:
    """The noise file main.c --noise reads."""
    path = Path(path)
    M, ny = noise.y.shape[1:]
    nu, nxi = noise.u.shape[2], noise.xi.shape[2]
    lines = [f"{NOISE_MAGIC} {spec.name} {M} {ny} {nu} {nxi} {noise.samples}"]
    for k in range(noise.samples):
        values = [*noise.y[k].ravel(), *noise.u[k].ravel(), *noise.xi[k].ravel()]
        lines.append(" ".join([str(k), *(repr(float(v)) for v in values)]))
    path.write_text("\n".join(lines) + "\n")
    return path


def read_noise(path: str | Path) -> Noise:
    """A noise file back (what write_noise wrote)."""
    lines = Path(path).read_text().splitlines()
    head = lines[0].split()
    if len(head) != 7 or head[0] != NOISE_MAGIC:
        raise ValueError(f"{path}: not a noise file (first line '{NOISE_MAGIC} NAME M NY NU NXI "
                         "SAMPLES')")
    M, ny, nu, nxi, samples = map(int, head[2:])
    rows = np.array([[float(v) for v in line.split()[1:]] for line in lines[1:1 + samples]])
    a, b = M * ny, M * (ny + nu)
    return Noise(rows[:, :a].reshape(samples, M, ny), rows[:, a:b].reshape(samples, M, nu),
                 rows[:, b:].reshape(samples, M, nxi))


def record_noise(path: str | Path, spec: Spec, seed: int = 0,
                 measurement_sigma: tuple[float, ...] | None = None) -> Path:
    """Write the noise of `simulate(spec, ..., seed=seed)` for main.c --noise."""
    return write_noise(path, spec, draw_noise(spec, seed, measurement_sigma=measurement_sigma))
