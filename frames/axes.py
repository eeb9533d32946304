"""The axis conventions (../shared/DESIGN.md): rotations, ground normal, wind axes, rates.

Body axes x forward, y starboard, z down; Earth axes x north, y east, z down,
the ground the plane Earth z = 0. Euler angles (psi, theta, phi) in the
aerospace 3-2-1 order. Every package (vlm, aerodb, flightsim) takes its
rotations, wind axes, ground normal and dimensionless rates from here; a numba
kernel that needs one inline keeps a copy that is tested against this module.

Contents
--------
- `body_to_earth(theta, phi, psi=0)`: rotation matrix R, r_earth = R r_body.
- `ground_normal(theta, phi)`: lambda, the Earth's down axis in body axes.
- `attitude_from_normal(lam)`: (theta, phi) from lambda.
- `normal_rate(lam, omega)`: d(lambda)/dt in body axes for body rates omega.
- `euler_rates(theta, phi, omega)`: (phi_dot, theta_dot, psi_dot).
- `body_velocity(V, alpha, beta)`, `wind_angles(v_b)`: v = V (cos a cos b, sin b, sin a cos b).
- `wind_axes(alpha, beta)`: rows x_w, y_w, z_w in body axes; `wind_coefficients(force, ...)`.
- `level_pitch(alpha, beta, phi)`: the pitch that makes the flight path level.
- `flight_path_angle(v_b, lam)`: gamma, climbing positive.
- `hat_rates(omega, V, b, c)` / `dimensional_rates(hats, V, b, c)`: p b/V, q c/V, r b/V.
- `point_height(h_ref, lam, r, r_ref)`: height above the ground of body point r.
- `LAMBDA0`: the ground normal of level flight, (0, 0, 1).
- `MAX_ROTATION_SPEED`, `rotation_speed(omega, points, centre)`: the quasi-steady range of body
  rates, which the lattice (`vlm.steady.check_rates`) and the flight model
  (`flightsim.dynamics.FlightModel.check_range`) both hold to.
"""

from __future__ import annotations

import math

import numpy as np

__all__ = ["body_to_earth", "ground_normal", "attitude_from_normal", "normal_rate", "euler_rates",
           "body_velocity", "wind_angles", "wind_axes", "wind_coefficients", "level_pitch",
           "flight_path_angle", "hat_rates", "dimensional_rates", "point_height", "LAMBDA0",
           "MAX_ROTATION_SPEED", "rotation_speed"]

#: ground normal of level flight in body axes
LAMBDA0 = np.array([0.0, 0.0, 1.0])

#: the largest speed a rotation may add at a point of the vehicle, |omega x (r - r_c)|, over the
#: flight speed V, for the quasi-steady aerodynamics: the lattice sheds a straight rigid wake
#: along the free stream and its strengths are linear in the rates (the apparent-mass and damping
#: derivatives are their slopes). At 0.5 V the local flow is turned by atan(0.5) = 27 deg from the
#: free stream (beyond the small angles of a thin lifting surface), and the real wake is a helix
#: of radius V / omega = 2 r, curved within a span of the trailing edge. Flight is far inside it:
#: p b/(2V) of 0.1 at a wing tip is 0.1 V; the paper's pitch disturbance of 0.8 rad/s at 40 m/s
#: adds 0.06 V at the reference vehicle's nose.
MAX_ROTATION_SPEED = 0.5


def rotation_speed(omega, points, centre=(0.0, 0.0, 0.0)) -> tuple[float, int]:
    """(the largest |omega x (r - centre)| [m/s] over points (n, 3) [m], the index of its point),
    for body rates omega [rad/s]."""
    speed = np.linalg.norm(np.cross(np.asarray(omega, float), np.asarray(points, float) - np.asarray(centre, float)),
                           axis=-1)
    k = int(np.argmax(speed))
    return float(speed[k]), k


def body_to_earth(theta: float, phi: float, psi: float = 0.0) -> np.ndarray:
    """R (3, 3), r_earth = R r_body, for Euler angles psi (heading), theta (pitch), phi (roll) [rad]."""
    ct, st = math.cos(theta), math.sin(theta)
    cf, sf = math.cos(phi), math.sin(phi)
    cs, ss = math.cos(psi), math.sin(psi)
    return np.array([[ct * cs, sf * st * cs - cf * ss, cf * st * cs + sf * ss],
                     [ct * ss, sf * st * ss + cf * cs, cf * st * ss - sf * cs],
                     [-st, sf * ct, cf * ct]])


def ground_normal(theta: float, phi: float) -> np.ndarray:
    """lambda = R^T (0, 0, 1) = (-sin theta, sin phi cos theta, cos phi cos theta): the Earth's
    down axis (into the ground) in body axes; independent of the heading."""
    return np.array([-math.sin(theta), math.sin(phi) * math.cos(theta), math.cos(phi) * math.cos(theta)])


def attitude_from_normal(lam) -> tuple[float, float]:
    """(theta, phi) [rad] of a unit ground normal lambda (the inverse of `ground_normal`,
    theta in [-pi/2, pi/2])."""
    lam = np.asarray(lam, float)
    return math.asin(max(-1.0, min(1.0, -float(lam[0])))), math.atan2(float(lam[1]), float(lam[2]))


def normal_rate(lam, omega) -> np.ndarray:
    """d(lambda)/dt seen from the body rotating at omega [rad/s]: lambda x omega (a fixed Earth
    direction turns backward in the body)."""
    return np.cross(np.asarray(lam, float), np.asarray(omega, float))


def euler_rates(theta: float, phi: float, omega) -> np.ndarray:
    """(phi_dot, theta_dot, psi_dot) [rad/s] for body rates omega = (p, q, r) (paper eq_euler)."""
    p, q, r = (float(x) for x in omega)
    cf, sf, ct, tt = math.cos(phi), math.sin(phi), math.cos(theta), math.tan(theta)
    return np.array([p + (q * sf + r * cf) * tt, q * cf - r * sf, (q * sf + r * cf) / ct])


def body_velocity(speed: float, alpha: float, beta: float = 0.0) -> np.ndarray:
    """v_b = V (cos a cos b, sin b, sin a cos b) [m/s]."""
    ca, sa, cb, sb = math.cos(alpha), math.sin(alpha), math.cos(beta), math.sin(beta)
    return speed * np.array([ca * cb, sb, sa * cb])


def wind_angles(v_b) -> tuple[float, float, float]:
    """(V, alpha, beta) of a body velocity [m/s, rad]; refuses V = 0."""
    u, v, w = (float(x) for x in v_b)
    speed = math.sqrt(u * u + v * v + w * w)
    if not speed > 0.0:
        raise ValueError(f"the wind angles need a non-zero velocity, got {tuple(v_b)!r}")
    return speed, math.atan2(w, u), math.asin(max(-1.0, min(1.0, v / speed)))


def wind_axes(alpha: float, beta: float) -> np.ndarray:
    """Rows x_w (along the vehicle velocity), y_w, z_w of the wind axes in body axes."""
    ca, sa, cb, sb = math.cos(alpha), math.sin(alpha), math.cos(beta), math.sin(beta)
    return np.array([[ca * cb, sb, sa * cb], [-ca * sb, cb, -sa * sb], [-sa, 0.0, ca]])


def wind_coefficients(force, moment, alpha: float, beta: float, qs: float, b: float, c: float) -> dict:
    """Coefficients of a body-axis force [N] and moment [N m] for q S = qs [N]:
    CL = -F . z_w / qS (lift up), CD = -F . x_w / qS, CY = F . y_w / qS; Cx, Cy, Cz body axes;
    Cl = L / (qS b), Cm = M / (qS c), Cn = N / (qS b)."""
    w = wind_axes(alpha, beta)
    f, m = np.asarray(force, float), np.asarray(moment, float)
    return {"CL": float(-f @ w[2] / qs), "CD": float(-f @ w[0] / qs), "CY": float(f @ w[1] / qs),
            "Cx": float(f[0] / qs), "Cy": float(f[1] / qs), "Cz": float(f[2] / qs),
            "Cl": float(m[0] / (qs * b)), "Cm": float(m[1] / (qs * c)), "Cn": float(m[2] / (qs * b))}


def flight_path_angle(v_b, lam) -> float:
    """gamma [rad], climbing positive: sin(gamma) = -v . lambda / V."""
    v = np.asarray(v_b, float)
    speed = float(np.linalg.norm(v))
    if not speed > 0.0:
        raise ValueError("the flight-path angle needs a non-zero velocity")
    return math.asin(max(-1.0, min(1.0, -float(v @ np.asarray(lam, float)) / speed)))


def level_pitch(alpha: float, beta: float = 0.0, phi: float = 0.0) -> float:
    """Pitch theta [rad] for which the flight path is level (v . lambda = 0) at roll phi:
    -sin(theta) cos(a) cos(b) + cos(theta) (sin(phi) sin(b) + cos(phi) sin(a) cos(b)) = 0;
    theta = alpha at zero roll and sideslip."""
    ca, sa, cb, sb = math.cos(alpha), math.sin(alpha), math.cos(beta), math.sin(beta)
    return math.atan2(math.sin(phi) * sb + math.cos(phi) * sa * cb, ca * cb)


def hat_rates(omega, speed: float, b: float, c: float) -> np.ndarray:
    """(p b/V, q c/V, r b/V) of body rates omega [rad/s] (the paper's dimensionless rates)."""
    p, q, r = (float(x) for x in omega)
    return np.array([p * b / speed, q * c / speed, r * b / speed])


def dimensional_rates(hats, speed: float, b: float, c: float) -> np.ndarray:
    """(p, q, r) [rad/s] of the dimensionless rates (p b/V, q c/V, r b/V)."""
    ph, qh, rh = (float(x) for x in hats)
    return np.array([ph * speed / b, qh * speed / c, rh * speed / b])


def point_height(h_ref: float, lam, r, r_ref=(0.0, 0.0, 0.0)):
    """Height above the ground [m] of body point(s) r (..., 3), the point r_ref being at h_ref:
    h_ref - lambda . (r - r_ref) (z down: a point below r_ref along lambda is lower)."""
    lam = np.asarray(lam, float)
    return h_ref - (np.asarray(r, float) - np.asarray(r_ref, float)) @ lam
