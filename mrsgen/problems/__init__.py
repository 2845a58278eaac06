"""The solver IR: plain data that says everything a generated solver needs.

Each solver of a package has its module (ekf, mhe, estimator, nmpc, station) with a dataclass and
a builder from the Spec; the templates only render these objects.
"""

from __future__ import annotations

from ..model import team_models
from ..spec import Spec
from .ekf import EkfProblem, ekf_problem
from .estimator import EstimatorProblem, estimator_problem
from .mhe import MheProblem, mhe_problem
from .nmpc import NmpcProblem, nmpc_problem
from .station import StationProblem, station_problem

#: the IR of one solver of a package
Problem = EkfProblem | MheProblem | EstimatorProblem | NmpcProblem | StationProblem


def package_problems(spec: Spec) -> list[Problem]:
    """Every solver of a spec's package, in a fixed order: each robot's EKF, MHE and estimator
    (the station's policy over both), the team NMPC, the station."""
    models = team_models(spec)
    estimators = [estimator_problem(spec, m) for m in models]
    nmpc = nmpc_problem(spec, models)
    return ([ekf_problem(spec, m) for m in models] + [mhe_problem(spec, m) for m in models]
            + estimators + [nmpc, station_problem(spec, models, estimators, nmpc)])
