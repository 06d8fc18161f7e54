"""The Cramér-Rao bound: its Jacobian against finite differences of an independent projection, and
its covariance against a Monte-Carlo maximum-likelihood estimator (which reaches it to first order)."""
import math

import numpy as np
import pytest

from imav_analysis import crb, rotations
from imav_analysis.config import Arena, Camera, default_config_path


@pytest.fixture(scope="module")
def scene():
    arena = Arena(default_config_path("arena.yaml"))
    camera = Camera(default_config_path("ardrone_front.yaml"), default_config_path("front_camera_mount.yaml"))
    points = np.vstack([arena.corners["door"], arena.corners["window"]])
    R = rotations.from_rpy(0.03, -0.05, 0.08)
    p = np.array([arena.facade_x - 6.0, 0.25, 1.5])
    return camera, points, R, p


def rodrigues(w):
    theta = np.linalg.norm(w)
    if theta < 1e-15:
        return np.eye(3)
    k = crb.skew(w / theta)
    return np.eye(3) + math.sin(theta) * k + (1 - math.cos(theta)) * k @ k


def pixels(camera, R_wb, p_wb, points):
    """Written out from the definitions, sharing nothing with crb.jacobian but the camera numbers."""
    R_wo = R_wb @ camera.R_base_optical
    c = p_wb + R_wb @ camera.t_base_optical
    out = []
    k1, k2, p1, p2, k3 = camera.D
    for X in points:
        P = R_wo.T @ (X - c)
        x, y = P[0] / P[2], P[1] / P[2]
        r2 = x * x + y * y
        radial = 1 + k1 * r2 + k2 * r2 ** 2 + k3 * r2 ** 3
        xd = x * radial + 2 * p1 * x * y + p2 * (r2 + 2 * x * x)
        yd = y * radial + p1 * (r2 + 2 * y * y) + 2 * p2 * x * y
        K = camera.K
        out += [K[0, 0] * xd + K[0, 1] * yd + K[0, 2], K[1, 1] * yd + K[1, 2]]
    return np.array(out)


def test_jacobian_matches_finite_differences(scene):
    camera, points, R, p = scene
    J, px, depth = crb.jacobian(camera, R, p, points)
    assert np.all(depth > 0)
    assert px.reshape(-1) == pytest.approx(pixels(camera, R, p, points), abs=1e-9)
    h = 1e-6
    numeric = np.zeros_like(J)
    for i in range(6):
        d = np.zeros(6)
        d[i] = h
        plus = pixels(camera, rodrigues(d[:3]) @ R, p + d[3:], points)
        minus = pixels(camera, rodrigues(-d[:3]) @ R, p - d[3:], points)
        numeric[:, i] = (plus - minus) / (2 * h)
    assert np.max(np.abs(J - numeric)) < 1e-5 * np.max(np.abs(J))


def test_bound_is_reached_by_maximum_likelihood(scene):
    camera, points, R0, p0 = scene
    sigma = 1.0
    cov = crb.pose_covariance(camera, R0, p0, points, sigma)
    truth = pixels(camera, R0, p0, points)
    rng = np.random.default_rng(8)
    estimates = []
    for _ in range(1000):
        observed = truth + rng.normal(0.0, sigma, truth.shape)
        R, p = R0.copy(), p0.copy()
        for _ in range(4):  # Gauss-Newton from the truth: converges in two or three steps
            J, px, _ = crb.jacobian(camera, R, p, points)
            step = np.linalg.lstsq(J, observed - px.reshape(-1), rcond=None)[0]
            R, p = rodrigues(step[:3]) @ R, p + step[3:]
        estimates.append(p)
    errors = np.array(estimates) - p0
    empirical = errors.T @ errors / len(errors)
    # 1000 trials: the trace of a sample covariance is within about 5 % (one sigma) of the truth.
    assert np.trace(empirical) == pytest.approx(np.trace(cov[3:, 3:]), rel=0.15)
    assert np.sqrt(np.diag(empirical)) == pytest.approx(np.sqrt(np.diag(cov[3:, 3:])), rel=0.15)


def test_bound_scales_with_sigma_and_distance(scene):
    camera, points, R, p = scene
    near = crb.pose_covariance(camera, R, p, points, 1.0)
    assert crb.pose_covariance(camera, R, p, points, 2.0) == pytest.approx(4.0 * near, rel=1e-9)
    far = crb.pose_covariance(camera, R, p - np.array([3.0, 0, 0]), points, 1.0)
    assert np.trace(far[3:, 3:]) > 2.0 * np.trace(near[3:, 3:])  # roughly with distance squared or more


def test_bound_refuses_degenerate_input(scene):
    camera, points, R, p = scene
    assert crb.pose_covariance(camera, R, p, points[:2], 1.0) is None          # too few corners
    behind = p + np.array([20.0, 0, 0])                                         # the façade behind the camera
    assert crb.pose_covariance(camera, R, behind, points, 1.0) is None
    stamps, bounds, skipped = crb.flight_bound(camera, [(1, p, [0, 0, 0, 1], points), (2, p, [0, 0, 0, 1],
                                                                                         points[:1])], 1.0)
    assert stamps.tolist() == [1] and skipped == 1 and bounds[0] > 0
