"""The one home of the axis conventions: rotations, ground normal, wind axes, rates, heights."""

import math

import numpy as np
import pytest

import frames


def test_ground_normal_is_earth_down_in_body_axes():
    rng = np.random.default_rng(0)
    for _ in range(20):
        th, ph, ps = rng.uniform(-1.2, 1.2), rng.uniform(-3, 3), rng.uniform(-3, 3)
        r = frames.body_to_earth(th, ph, ps)
        assert np.allclose(r @ r.T, np.eye(3), atol=1e-14) and np.linalg.det(r) == pytest.approx(1.0)
        lam = frames.ground_normal(th, ph)
        assert np.allclose(r.T @ [0, 0, 1], lam, atol=1e-14)          # independent of the heading
        assert np.allclose(frames.attitude_from_normal(lam), (th, math.atan2(lam[1], lam[2])), atol=1e-13)
    # nose up: Earth down has a backward body component; right wing down: a starboard one
    assert frames.ground_normal(0.1, 0.0)[0] < 0 and frames.ground_normal(0.0, 0.1)[1] > 0


def test_normal_rate_is_the_euler_kinematics():
    """d(lambda)/dt = lambda x omega agrees with lambda(theta(t), phi(t)) moved by the Euler rates."""
    th, ph, om = 0.3, -0.4, np.array([0.2, -0.5, 0.7])
    rates = frames.euler_rates(th, ph, om)
    dt = 1e-6
    num = (frames.ground_normal(th + rates[1] * dt, ph + rates[0] * dt)
           - frames.ground_normal(th - rates[1] * dt, ph - rates[0] * dt)) / (2 * dt)
    assert np.allclose(num, frames.normal_rate(frames.ground_normal(th, ph), om), atol=1e-9)


def test_wind_axes_angles_and_level_pitch():
    v = frames.body_velocity(30.0, 0.2, -0.1)
    assert np.allclose(frames.wind_angles(v), (30.0, 0.2, -0.1), atol=1e-14)
    w = frames.wind_axes(0.2, -0.1)
    assert np.allclose(w @ w.T, np.eye(3), atol=1e-14) and np.allclose(w[0] * 30.0, v)
    for a, b, ph in ((0.1, 0.0, 0.0), (0.15, 0.05, 0.3), (-0.05, -0.1, -0.5)):
        th = frames.level_pitch(a, b, ph)
        assert frames.flight_path_angle(frames.body_velocity(1.0, a, b), frames.ground_normal(th, ph)) == \
            pytest.approx(0.0, abs=1e-14)
    assert frames.level_pitch(0.1) == pytest.approx(0.1)
    # lift is up (-z_w) and drag opposes the velocity
    c = frames.wind_coefficients(-w[2] * 2.0 - w[0], np.zeros(3), 0.2, -0.1, 1.0, 1.0, 1.0)
    assert c["CL"] == pytest.approx(2.0) and c["CD"] == pytest.approx(1.0) and c["CY"] == pytest.approx(0.0)
    with pytest.raises(ValueError, match="non-zero velocity"):
        frames.wind_angles((0.0, 0.0, 0.0))


def test_rates_and_point_heights():
    hats = frames.hat_rates((0.1, 0.2, 0.3), 40.0, 6.8, 2.35)
    assert np.allclose(frames.dimensional_rates(hats, 40.0, 6.8, 2.35), (0.1, 0.2, 0.3))
    lam = frames.ground_normal(0.0, math.radians(10.0))
    # right tip (y > 0) of a wing rolled right-down is lower than the c.g.
    tip = frames.point_height(2.0, lam, (0.0, 3.0, 0.0))
    assert tip == pytest.approx(2.0 - 3.0 * math.sin(math.radians(10.0)))
    assert frames.point_height(2.0, lam, [[0, 0, 0], [0, -3.0, 0]], (0, 0, 0))[1] > 2.0
