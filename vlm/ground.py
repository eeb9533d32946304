"""The ground plane seen from the body, and clearance checks.

Conventions (DESIGN.md): the ground normal lambda points down, into the
ground, in body axes, lambda = L (0, 0, 1) = (-sin theta, sin phi cos theta,
cos phi cos theta) for pitch theta and roll phi relative to the ground. With
the height point r_h at height h, the plane is {r : lambda . (r - r_h) = h},
stored as {lambda . r = d} with d = h + lambda . r_h, and the height of a body
point is h - lambda . (r - r_h).

Contents
--------
- `ground_normal(pitch, roll)`: lambda from the attitude [rad] (from `frames`).
- `Ground`: lambda, h and the height point; `plane`, `heights`, `images`.
- `ground_from_attitude(lattice, h, pitch, roll, height_point)`: the ground at h [m] of a point;
  `ground_at_h_over_c(lattice, h_over_c, pitch, roll, height_point)`: at h/c of it.
- `check_clearance(lattice, ground, min_clearance)`; `clearance_text(height)`: a signed height as
  words ("0.26 m below the ground", never "-0.26 m above" it).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from frames import ground_normal

from .errors import GroundContactError, InputError
from .kernels import reflect_points




@dataclass(frozen=True)
class Ground:
    """A flat ground below the body.

    Attributes
    ----------
    lam : (3,) ground normal in body axes (unit for a physical attitude).
    h : height of the height point above the ground [m], > 0.
    height_point : (3,) the point h is measured at, body axes [m].
    height_point_name : its name ("trailing_edge", "apex", ..., "given").
    """

    lam: tuple[float, float, float]
    h: float
    height_point: tuple[float, float, float]
    height_point_name: str = "given"

    def __post_init__(self):
        lam = np.asarray(self.lam, float)
        if lam.shape != (3,) or not np.all(np.isfinite(lam)) or np.linalg.norm(lam) < 1e-12:
            raise InputError(f"ground normal lambda must be 3 finite numbers, not all zero, got {self.lam!r}")
        if not math.isfinite(self.h) or self.h <= 0.0:
            raise InputError(f"height h must be finite and > 0 m, got {self.h!r}")
        p = np.asarray(self.height_point, float)
        if p.shape != (3,) or not np.all(np.isfinite(p)):
            raise InputError(f"height point must be 3 finite coordinates [m], got {self.height_point!r}")

    @property
    def plane(self) -> np.ndarray:
        """(4,) = (lambda_x, lambda_y, lambda_z, d): the plane {lambda . r = d}."""
        lam = np.asarray(self.lam, float)
        return np.array([*lam, self.h + lam @ np.asarray(self.height_point, float)])

    def heights(self, points) -> np.ndarray:
        """Height above the ground of body points (..., 3) [m]."""
        pl = self.plane
        return (pl[3] - np.asarray(points, float) @ pl[:3]) / np.linalg.norm(pl[:3])

    def images(self, points) -> np.ndarray:
        """Mirror images of body points (..., 3) in the ground plane [m]."""
        return reflect_points(np.ascontiguousarray(points, dtype=float), self.plane)


def ground_from_attitude(lattice, h: float, pitch: float, roll: float, height_point) -> Ground:
    """Ground at height h [m] of a named lattice point (or coordinates) for pitch and roll [rad]."""
    for name, val in (("h", h), ("pitch", pitch), ("roll", roll)):
        if not math.isfinite(val):
            raise InputError(f"{name} must be finite, got {val!r}")
    name, p = lattice.point(height_point)
    return Ground(tuple(ground_normal(pitch, roll)), float(h), tuple(p), name)


def ground_at_h_over_c(lattice, h_over_c: float, pitch: float, roll: float, height_point) -> Ground:
    """Ground at h/c of a lattice point: h = h_over_c x the lattice's reference chord c_ref [m]
    (the one place a height over chord becomes metres)."""
    if not (math.isfinite(h_over_c) and h_over_c > 0):
        raise InputError(f"h/c must be finite and > 0, got {h_over_c!r}")
    return ground_from_attitude(lattice, h_over_c * lattice.reference.c_ref, pitch, roll, height_point)


def clearance_text(height: float) -> str:
    """A signed height [m] in words that mean what they say: "0.1 m above the ground", "on the
    ground", "0.26 m below the ground" (`aerodb.errors` words the model's contact alike)."""
    if height > 0:
        return f"{height:.4g} m above the ground"
    if height < 0:
        return f"{-height:.4g} m below the ground"
    return "on the ground"


def check_clearance(lattice, ground: Ground | None, min_clearance: float = 0.0) -> float:
    """Smallest height of any lattice point [m]; raises if it is <= min_clearance.

    Raises
    ------
    GroundContactError : naming the lowest point (body axes) and its clearance.
    """
    if ground is None:
        return math.inf
    pts = lattice.all_points()
    hts = ground.heights(pts)
    k = int(np.argmin(hts))
    if hts[k] <= min_clearance:
        p = pts[k]
        raise GroundContactError(
            f"lattice point ({p[0]:.4g}, {p[1]:.4g}, {p[2]:.4g}) m is {clearance_text(hts[k])} "
            f"(the minimum clearance is {min_clearance:.4g} m above the ground) with h = {ground.h:.4g} m at the "
            f"{ground.height_point_name} point; raise h or reduce the attitude"
        )
    return float(hts[k])
