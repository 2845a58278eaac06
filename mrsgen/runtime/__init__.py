"""Stage 4: a generated package compiled and loaded into Python (cffi), one thin class per
generated header: Ekf, Mhe, Estimator (a robot's, with its heading hypotheses), Nmpc, Station."""

from .csolver import SolverError
from .package import Package, build

__all__ = ["Package", "SolverError", "build"]
