"""The generated EKF against an independent numpy EKF (hand-written Jacobians of eq. 1-4)."""

import numpy as np
import pytest


def f_and_jacobians(x, u, xi, dt):
    """Euler step of eq. 1-3 for a nonholonomic aerial robot: u = [vx, vz, wz], xi likewise."""
    px, py, pz, phi = x
    vx, vz, wz = u
    vbx, vbz, wbz = xi
    c, s = np.cos(phi), np.sin(phi)
    xn = x + dt * np.array([vx * c - vbx + py * wbz, vx * s - px * wbz, vz - vbz, wz - wbz])
    F = np.eye(4) + dt * np.array([[0, wbz, 0, -vx * s], [-wbz, 0, 0, vx * c],
                                   [0, 0, 0, 0], [0, 0, 0, 0]])
    G = dt * np.array([[c, 0, 0, -1, 0, py], [s, 0, 0, 0, 0, -px],
                       [0, 1, 0, 0, -1, 0], [0, 0, 1, 0, 0, -1]])
    return xn, F, G


def h_and_jacobian(x):
    px, py, pz, _ = x
    rho2 = px**2 + py**2
    rho, r2 = np.sqrt(rho2), rho2 + pz**2
    r = np.sqrt(r2)
    h = np.array([r, np.arctan2(py, px), np.arctan2(pz, rho)])
    H = np.array([[px / r, py / r, pz / r, 0],
                  [-py / rho2, px / rho2, 0, 0],
                  [-pz * px / (r2 * rho), -pz * py / (r2 * rho), rho / r2, 0]])
    return h, H


def numpy_ekf(x, P, data, dt, odo_var, meas_var):
    out = []
    for u, xi, y in data:
        x, F, G = f_and_jacobians(x, u, xi, dt)
        P = F @ P @ F.T + G @ np.diag(odo_var) @ G.T
        P = (P + P.T) / 2
        h, H = h_and_jacobian(x)
        e = y - h
        e[1:] = np.arctan2(np.sin(e[1:]), np.cos(e[1:]))
        S = H @ P @ H.T + np.diag(meas_var)
        K = P @ H.T @ np.linalg.inv(S)
        x = x + K @ e
        IKH = np.eye(4) - K @ H
        P = IKH @ P @ IKH.T + K @ np.diag(meas_var) @ K.T
        P = (P + P.T) / 2
        out.append((x.copy(), P.copy()))
    return out


@pytest.mark.parametrize("robot", ["R1", "R3"])
def test_generated_ekf_equals_numpy_ekf(paper_sim_package, robot):
    spec = paper_sim_package.spec
    ekf = paper_sim_package.ekf(robot)
    rng = np.random.default_rng(3)
    x_true = np.array([1.0, 2.5, 0.3, 0.2])
    y0 = h_and_jacobian(x_true)[0] + rng.normal(0, 0.01, 3)
    ekf.start(y0)
    x, P = ekf.x, ekf.P
    r0 = y0[0]
    # eq. 14, independently
    assert x == pytest.approx([r0 * np.cos(y0[2]) * np.cos(y0[1]),
                               r0 * np.cos(y0[2]) * np.sin(y0[1]), r0 * np.sin(y0[2]), 0.0],
                              abs=1e-12)
    data = []
    for k in range(120):
        u = np.array([0.3 + 0.1 * np.sin(k / 7), 0.05, 0.4 * np.cos(k / 11)])
        xi = np.array([0.1, 0.0, -0.05])
        x_true = f_and_jacobians(x_true, u, xi, spec.dt)[0]
        # a bearing near +-pi exercises the wrapped residual
        y = h_and_jacobian(x_true)[0] + rng.normal(0, [0.0167, 0.0175, 0.0175])
        data.append((u + rng.normal(0, 0.01, 3), xi + rng.normal(0, 0.01, 3), y))
    odo_var = np.array([0.01, 0.01, 0.0873, 0.01, 0.01, 0.0873]) ** 2
    meas_var = np.array([0.0167, 0.0175, 0.0175]) ** 2
    reference = numpy_ekf(x, P, data, spec.dt, odo_var, meas_var)
    for (u, xi, y), (xr, Pr) in zip(data, reference, strict=True):
        assert ekf.predict(u, xi) == ekf.status_codes.OK
        assert ekf.update(y) == ekf.status_codes.OK
        np.testing.assert_allclose(ekf.x, xr, rtol=0, atol=1e-9)
        np.testing.assert_allclose(ekf.P, Pr, rtol=0, atol=1e-9)
        assert np.array_equal(ekf.P, ekf.P.T)
        assert np.all(np.linalg.eigvalsh(ekf.P) > 0)


def test_ekf_wraps_bearing_residuals(paper_sim_package):
    ekf = paper_sim_package.ekf("R2")
    x = np.array([-2.0, 1e-3, 0.5, 0.0])
    P = np.diag([0.01, 0.01, 0.01, 0.1])
    ekf.set_state(x, P)
    # true bearing just below +pi, measured just above -pi: the residual is small, not ~2 pi
    y = np.array([np.linalg.norm(x), -np.pi + 1e-3, np.arctan2(0.5, 2.0)])
    assert ekf.update(y) == ekf.status_codes.OK
    assert np.linalg.norm(ekf.x - x) < 0.05


def test_ekf_reports_non_finite_input(paper_sim_package):
    ekf = paper_sim_package.ekf("R1")
    ekf.start([2.0, 0.1, 0.1])
    before = ekf.x
    assert ekf.predict([np.nan, 0, 0], [0, 0, 0]) != ekf.status_codes.OK
    np.testing.assert_array_equal(ekf.x, before)
