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


def test_benchmark_reference_kernel_matches(case):
    """The plain kernel that benchmarks/bench_steady.py times the production kernel against builds the
    same matrix (else the speed ratio it prints means nothing)."""
    import sys
    from pathlib import Path

    sys.path.insert(0, str(Path(__file__).parents[2] / "benchmarks"))
    import reference_kernel as ref

    _, rings, images, _, pts, normals = case
    p, n = K._soa_points(pts), K._soa_points(normals)
    prod = K._normalwash_rows(p, n, K._ring_table(rings), K._ring_table(images), True, RC)
    for kernel in (ref.plain_matrix, ref.naive_matrix):
        got = kernel(p, n, ref.corner_rows(rings), ref.corner_rows(images), RC)
        assert _rel_err(got, prod) < 1e-12


def test_smooth_core_kernels_match_numpy(case):
    """The smooth core (free sheets) in the segment, ring and grid kernels against the numpy twin,
    at points anywhere, also within the core and on the segments' lines."""
    rng, rings, images, _, _, _ = case
    rc = 0.05
    pts = np.concatenate([rng.uniform(-1.5, 1.5, size=(120, 3)), rings[:10].reshape(-1, 3),
                          0.5 * (rings[:10, 0] + rings[:10, 1]) + 0.3 * rc * rng.normal(size=(10, 3))])
    a = rings.reshape(-1, 3)
    b = np.roll(rings, -1, axis=1).reshape(-1, 3)
    g = rng.normal(size=len(a))
    got = K.segment_velocity(pts, a, b, g, rc, core="smooth")
    assert np.all(np.isfinite(got))
    assert _rel_err(got, K.segment_velocity_numpy(pts, a, b, g, rc, core="smooth")) < 1e-12
    gr = rng.normal(size=len(rings))
    got = K.ring_velocity(pts, rings, gr, images, rc, core="smooth")
    assert _rel_err(got, K.ring_velocity_numpy(pts, rings, gr, images, rc, core="smooth")) < 1e-12
    nodes = rng.uniform(-1, 1, size=(5, 4, 3))
    port, star = np.array([0, 1, 2]), np.array([1, 2, 3])
    sg, cg = rng.normal(size=(5, 3)), rng.normal(size=(4, 4))
    got = K.grid_velocity(pts, nodes, sg, cg, port, star, rc, core="smooth")
    assert _rel_err(got, K.grid_velocity_numpy(pts, nodes, sg, cg, port, star, rc, core="smooth")) < 1e-12
    with pytest.raises(ValueError, match="unknown vortex core"):
        K.segment_velocity(pts, a, b, g, rc, core="rankine")


@pytest.mark.parametrize("core", ["cutoff", "smooth"])
def test_strength_sets_equal_one_set_at_a_time(case, core):
    """The ring and grid kernels given K strength sets at once (each segment evaluated once for all)
    return, set by set, what one set at a time does, images included; a set of zeros gives zeros."""
    rng, rings, images, _, pts, _ = case
    rc = 0.05 if core == "smooth" else RC
    g = rng.normal(size=(len(rings), 4))
    g[:, 2] = 0.0
    got = K.ring_velocity(pts, rings, g, images, rc, core)
    assert got.shape == (4, len(pts), 3)
    for k in (0, 1, 3):
        assert _rel_err(got[k], K.ring_velocity(pts, rings, g[:, k], images, rc, core)) < 1e-14
    assert np.all(got[2] == 0.0)
    nodes = rng.uniform(-1, 1, size=(6, 5, 3))
    port, star = np.arange(4), np.arange(1, 5)
    sg, cg = rng.normal(size=(3, 6, 4)), rng.normal(size=(3, 5, 5))
    got = K.grid_velocity(pts, nodes, sg, cg, port, star, rc, core)
    assert got.shape == (3, len(pts), 3)
    for k in range(3):
        assert _rel_err(got[k], K.grid_velocity(pts, nodes, sg[k], cg[k], port, star, rc, core)) < 1e-14
    # many sets go by matrix products (K.SETS_BY_PRODUCT), over more segments than one batch
    nodes = rng.uniform(-1, 1, size=(12, 15, 3))
    port, star = np.arange(14), np.arange(1, 15)
    n = K.SETS_BY_PRODUCT + 1
    sg, cg = rng.normal(size=(n, 12, 14)), rng.normal(size=(n, 11, 15))
    sg[3] = 0.0
    cg[3] = 0.0
    got = K.grid_velocity(pts, nodes, sg, cg, port, star, rc, core)
    assert 12 * 14 + 11 * 15 > K.SET_BATCH and got.shape == (n, len(pts), 3)
    for k in (0, 5, n - 1):
        assert _rel_err(got[k], K.grid_velocity(pts, nodes, sg[k], cg[k], port, star, rc, core)) < 1e-13
    assert np.all(got[3] == 0.0)


def test_smooth_core_line_profile():
    """A long segment with the smooth core induces Gamma h / (2 pi (h^2 + rc^2)): zero on the line,
    largest, Gamma / (4 pi rc), at h = rc, and within (rc / h)^2 of the cutoff kernel far away."""
    rc = 0.02
    a = np.array([[-1e4, 0.0, 0.0]])
    b = np.array([[1e4, 0.0, 0.0]])
    h = np.array([0.0, 0.3 * rc, rc, 3 * rc, 50 * rc])
    pts = np.stack([np.zeros_like(h), np.zeros_like(h), -h], axis=1)
    v = K.segment_velocity(pts, a, b, np.ones(1), rc, core="smooth")[:, 1]
    assert v[0] == 0.0
    assert np.allclose(v, h / (2 * math.pi * (h * h + rc * rc)), rtol=1e-8, atol=0.0)
    assert v[2] == pytest.approx(1.0 / (4 * math.pi * rc), rel=1e-8) and v[2] == v.max()
    cut = K.segment_velocity(pts[-1:], a, b, np.ones(1), rc)[0, 1]
    assert abs(v[-1] / cut - 1.0) < 1.01 * (rc / h[-1]) ** 2


def test_cutoff_core_is_a_capsule_around_the_segment():
    """Within rc of the segment (its side or an end) the cutoff core induces nothing; beyond an end,
    within rc of the line's extension, the singular law holds (the kernel once zeroed a cylinder
    around the whole line); exactly on the extension the velocity is zero."""
    rc = 0.01
    a, b, g = np.array([[0.0, 0.0, 0.0]]), np.array([[1.0, 0.0, 0.0]]), np.ones(1)
    inside = np.array([[0.5, 0.005, 0.0], [1.004, 0.003, 0.0], [-0.002, 0.0, 0.009]])
    assert np.all(K.segment_velocity(inside, a, b, g, rc) == 0.0)
    beyond = np.array([[1.5, 0.005, 0.0], [-0.3, 0.0, -0.008]])
    singular = K.segment_velocity(beyond, a, b, g, 1e-12)
    got = K.segment_velocity(beyond, a, b, g, rc)
    assert np.all(np.abs(singular[:, 1:]).max(axis=1) > 1e-4)
    assert np.allclose(got, singular, rtol=1e-12, atol=0.0)
    assert np.allclose(K.segment_velocity_numpy(beyond, a, b, g, rc), singular, rtol=1e-12, atol=0.0)
    assert np.all(K.segment_velocity(np.array([[1.5, 0.0, 0.0], [-2.0, 0.0, 0.0]]), a, b, g, rc) == 0.0)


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


@pytest.mark.parametrize("with_image", [False, True])
def test_banded_grids_match_one_grid_per_band(case, with_image):
    """`grid_velocity_bands`: each band of targets (sizes 0, 1, BLOCK + 7, 300: one task, several, and
    a part one) sees its own stacked grid (3, 5 and 2 row edges) and that grid's image alone, as the
    numpy twin of one grid at a time has it."""
    rng, _, _, plane, _, _ = case
    port, star = np.arange(4), np.arange(1, 5)
    rows = [3, 5, 2, 4]
    grids = [(rng.uniform(-1, 1, size=(e, 5, 3)), rng.normal(size=(e, 4)), rng.normal(size=(e, 5))) for e in rows]
    sizes = [0, 1, K.BLOCK + 7, 300]
    pts = rng.uniform(-1.5, 1.5, size=(sum(sizes), 3))
    tptr = np.concatenate([[0], np.cumsum(sizes)])
    eptr = np.concatenate([[0], np.cumsum(rows)])
    nodes, sg, cg = (np.concatenate(x) for x in zip(*grids))
    got = K.grid_velocity_bands(pts, nodes, sg, cg, eptr, tptr, port, star, RC, plane=plane if with_image else None)
    for k, (w, s, c) in enumerate(grids):
        p = pts[tptr[k]:tptr[k + 1]]
        want = K.grid_velocity_numpy(p, w, s, c[:-1], port, star, RC)
        if with_image:
            want -= K.grid_velocity_numpy(p, K.reflect_points_numpy(w, plane), s, c[:-1], port, star, RC)
        if len(p):
            assert _rel_err(got[tptr[k]:tptr[k + 1]], want) < 1e-12


def test_point_vortices_match_numpy_and_short_segments(case):
    """`point_vortex_velocity` against its numpy twin, and a segment of circulation Gamma from a to b
    seen from 100 lengths away is the point vortex Gamma (b - a) at its midpoint (to 1e-4: the
    difference falls as (length / distance)^2)."""
    rng, _, _, _, pts, _ = case
    y = rng.uniform(-1, 1, size=(37, 3))
    alpha = rng.normal(size=(37, 3))
    assert _rel_err(K.point_vortex_velocity(pts, y, alpha), K.point_vortex_velocity_numpy(pts, y, alpha)) < 1e-13
    a, b = np.array([[0.0, 0.0, 0.0]]), np.array([[0.01, 0.02, -0.005]])
    far = 100 * 0.0229 * rng.normal(size=(50, 3)) / np.sqrt(3)
    far = far[np.linalg.norm(far, axis=1) > 1.0]
    seg = K.segment_velocity(far, a, b, np.array([2.0]), 1e-9)
    pv = K.point_vortex_velocity(far, 0.5 * (a + b), 2.0 * (b - a))
    assert _rel_err(pv, seg) < 1e-4
