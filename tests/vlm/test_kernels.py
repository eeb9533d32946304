"""numba kernels against their numpy twins, and the image plane's zero normal velocity."""

import math

import numpy as np
import pytest

from vlm import FlightCondition, assemble, ground_from_attitude
from vlm import kernels as K
from vlm.steady import SteadySettings, wake_direction

RC = 1e-3


def _far_points(rng, segs_a, segs_b, n, rc=RC):
    """Random points more than 10 core radii from every segment."""
    pts = rng.uniform(-2, 2, size=(4 * n, 3))
    d = np.full(len(pts), np.inf)
    for a, b in zip(segs_a, segs_b):
        ab = b - a
        t = np.clip(((pts - a) @ ab) / (ab @ ab), 0, 1)
        d = np.minimum(d, np.linalg.norm(pts - (a + t[:, None] * ab), axis=1))
    keep = pts[d > 10 * rc][:n]
    assert len(keep) == n
    return np.ascontiguousarray(keep)


def _random_rings(rng, n):
    c = rng.uniform(-1, 1, size=(n, 1, 3)) + 0.3 * rng.uniform(-1, 1, size=(n, 4, 3))
    return np.ascontiguousarray(c)


def _rel_err(a, b):
    return np.max(np.abs(a - b)) / np.max(np.abs(b))


@pytest.fixture(scope="module")
def case():
    rng = np.random.default_rng(7)
    rings = _random_rings(rng, 40)
    plane = np.array([-math.sin(0.1), math.sin(0.2) * math.cos(0.1), math.cos(0.2) * math.cos(0.1), 1.7])
    images = K.reflect_points_numpy(rings, plane)
    a = np.concatenate([rings.reshape(-1, 3), images.reshape(-1, 3)])
    b = np.concatenate([np.roll(rings, -1, axis=1).reshape(-1, 3), np.roll(images, -1, axis=1).reshape(-1, 3)])
    pts = _far_points(rng, a, b, 150)
    normals = rng.normal(size=pts.shape)
    normals /= np.linalg.norm(normals, axis=1)[:, None]
    return rng, rings, images, plane, pts, normals


def test_reflect_points_matches_numpy(case):
    _, rings, images, plane, _, _ = case
    got = K.reflect_points(rings, plane)
    assert _rel_err(got, images) < 1e-12
    # an image of an image is the point itself, and points on the plane are fixed
    assert _rel_err(K.reflect_points(got, plane), rings) < 1e-12


def test_segment_velocity_matches_numpy(case):
    rng, rings, _, _, pts, _ = case
    a = rings.reshape(-1, 3)
    b = np.roll(rings, -1, axis=1).reshape(-1, 3)
    g = rng.normal(size=len(a))
    got = K.segment_velocity(pts, a, b, g, RC)
    ref = K.segment_velocity_numpy(pts, a, b, g, RC)
    print("segment kernel rel. error", _rel_err(got, ref))
    assert _rel_err(got, ref) < 1e-12


@pytest.mark.parametrize("with_image", [False, True])
def test_ring_velocity_matches_numpy(case, with_image):
    rng, rings, images, _, pts, _ = case
    g = rng.normal(size=len(rings))
    img = images if with_image else np.zeros((0, 4, 3))
    got = K.ring_velocity(pts, rings, g, img, RC)
    ref = K.ring_velocity_numpy(pts, rings, g, img, RC)
    print("ring kernel rel. error", _rel_err(got, ref))
    assert _rel_err(got, ref) < 1e-12


@pytest.mark.parametrize("with_image", [False, True])
def test_influence_matrix_matches_numpy(case, with_image):
    rng, rings, images, _, pts, normals = case
    column = rng.integers(0, 25, size=len(rings)).astype(np.int64)
    img = images if with_image else np.zeros((0, 4, 3))
    got = K.ring_normalwash_matrix(pts, normals, rings, img, column, 25, RC)
    ref = K.ring_normalwash_matrix_numpy(pts, normals, rings, img, column, 25, RC)
    print("influence kernel rel. error", _rel_err(got, ref))
    assert _rel_err(got, ref) < 1e-12


def test_segment_inside_core_induces_nothing():
    a = np.array([[0.0, 0, 0]])
    b = np.array([[1.0, 0, 0]])
    on_line = np.array([[0.5, 0.0, 0.0], [0.5, 0.5 * RC, 0.0], [2.0, 0.0, 0.0]])
    v = K.segment_velocity(on_line, a, b, np.ones(1), RC)
    assert np.all(v == 0.0)


def test_infinite_line_limit():
    """A long segment tends to the 2-D vortex, Gamma / (2 pi d)."""
    a = np.array([[-1e4, 0.0, 0.0]])
    b = np.array([[1e4, 0.0, 0.0]])
    v = K.segment_velocity(np.array([[0.0, 0.0, -0.5]]), a, b, np.ones(1), RC)
    assert v[0, 1] == pytest.approx(1.0 / (2 * math.pi * 0.5), rel=1e-8)


def test_ground_plane_has_zero_normal_velocity(delta16):
    """Image method: on 200 random points of a tilted ground (theta 5, phi 10 deg) the
    normal velocity induced by lattice, wake and images is below 1e-12 V."""
    lat = delta16
    flight = FlightCondition(10.0, math.radians(8.0))
    g = ground_from_attitude(lat, 0.3, math.radians(5.0), math.radians(10.0), "trailing_edge")
    system = assemble(lat, g, wake_direction(flight, "freestream"), SteadySettings())
    gamma = system.solve(system.rhs_flight(flight))
    rng = np.random.default_rng(3)
    lam = np.asarray(g.lam)
    e1 = np.cross(lam, [0.0, 1.0, 0.0])
    e1 /= np.linalg.norm(e1)
    e2 = np.cross(lam, e1)
    origin = np.asarray(g.height_point) + g.h * lam
    st = rng.uniform(-3, 3, size=(200, 2))
    pts = origin + st[:, :1] * e1 + st[:, 1:] * e2
    assert np.max(np.abs(g.heights(pts))) < 1e-12
    v = system.velocity(pts, gamma)
    vn = np.abs(v @ lam)
    print("max |v.n| on the ground / V:", vn.max() / flight.speed, " max |v| / V:",
          np.linalg.norm(v, axis=1).max() / flight.speed)
    assert vn.max() < 1e-12 * flight.speed
    assert np.linalg.norm(v, axis=1).max() > 1e-3 * flight.speed  # the test sees a real flow
