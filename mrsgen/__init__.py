"""mrsgen: generated C99 estimators (MHE, EKF) and a collision-avoiding NMPC for robot teams."""

__version__ = "0.1.0"
