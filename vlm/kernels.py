"""Influence kernels: Biot-Savart of straight vortex segments and rings, ground images.

Every kernel is a numba function over flat float64 arrays
(`parallel=True`, strict IEEE arithmetic, `cache=True`), vectorised over the
target points, with a plain-numpy twin (`*_numpy`) that the tests compare
against. Velocities are per unit circulation unless a strength is given [m/s
per m^2/s]. A segment A -> B of circulation Gamma induces at P (Katz & Plotkin
eq. 10.115)

    v = Gamma / (4 pi) (r1 x r2) / |r1 x r2|^2  r0 . (r1/|r1| - r2/|r2|),
    r0 = B - A, r1 = P - A, r2 = P - B,

with r0 formed as r1 - r2 and every dot product taken directly (the
shortcut (|r1| + |r2|)/(|r1||r2|(|r1||r2| + r1.r2)) loses digits beside long
segments). Inside the core radius rc (distance to the line below rc, or to an
end point) the velocity is set to zero: a segment induces nothing on itself.

The ground plane is {r : lambda . r = d} in body axes (lambda pointing into
the ground, any length: the homogeneous extension used by the attitude
derivatives). The image of r is r - 2 (lambda . r - d) lambda / |lambda|^2;
an image ring has the reflected corners in the same order and strength -Gamma
(DESIGN.md), so the normal velocity of a ring and its image vanishes on the plane.

Contents
--------
- `segment_velocity(points, seg_a, seg_b, gamma, rc)`
- `ring_velocity(points, corners, gamma, image_corners, rc)`
- `ring_normalwash_matrix(points, normals, corners, image_corners, column, n_cols, rc)`
- `reflect_points(points, plane)`
- numpy twins of each, suffixed `_numpy`.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit, prange

FOUR_PI_INV = 1.0 / (4.0 * math.pi)

_JIT = dict(parallel=True, fastmath=False, cache=True)


@njit(inline="always", fastmath=False, cache=True)
def _seg(r1x, r1y, r1z, n1, r2x, r2y, r2z, n2, rc2):
    """Velocity per unit circulation of the segment with end vectors r1 = P - A, r2 = P - B."""
    cx = r1y * r2z - r1z * r2y
    cy = r1z * r2x - r1x * r2z
    cz = r1x * r2y - r1y * r2x
    c2 = cx * cx + cy * cy + cz * cz
    r0x = r1x - r2x
    r0y = r1y - r2y
    r0z = r1z - r2z
    l2 = r0x * r0x + r0y * r0y + r0z * r0z
    if c2 <= rc2 * l2 or n1 * n1 <= rc2 or n2 * n2 <= rc2:
        return 0.0, 0.0, 0.0
    k = FOUR_PI_INV * ((r0x * r1x + r0y * r1y + r0z * r1z) / n1 - (r0x * r2x + r0y * r2y + r0z * r2z) / n2) / c2
    return k * cx, k * cy, k * cz


@njit(inline="always", fastmath=False, cache=True)
def _ring(px, py, pz, c, r, rc2):
    """Velocity per unit circulation at P of ring r of corners c (R, 4, 3)."""
    ax = px - c[r, 0, 0]
    ay = py - c[r, 0, 1]
    az = pz - c[r, 0, 2]
    bx = px - c[r, 1, 0]
    by = py - c[r, 1, 1]
    bz = pz - c[r, 1, 2]
    cx = px - c[r, 2, 0]
    cy = py - c[r, 2, 1]
    cz = pz - c[r, 2, 2]
    dx = px - c[r, 3, 0]
    dy = py - c[r, 3, 1]
    dz = pz - c[r, 3, 2]
    na = math.sqrt(ax * ax + ay * ay + az * az)
    nb = math.sqrt(bx * bx + by * by + bz * bz)
    nc = math.sqrt(cx * cx + cy * cy + cz * cz)
    nd = math.sqrt(dx * dx + dy * dy + dz * dz)
    u1, v1, w1 = _seg(ax, ay, az, na, bx, by, bz, nb, rc2)
    u2, v2, w2 = _seg(bx, by, bz, nb, cx, cy, cz, nc, rc2)
    u3, v3, w3 = _seg(cx, cy, cz, nc, dx, dy, dz, nd, rc2)
    u4, v4, w4 = _seg(dx, dy, dz, nd, ax, ay, az, na, rc2)
    return u1 + u2 + u3 + u4, v1 + v2 + v3 + v4, w1 + w2 + w3 + w4


@njit(**_JIT)
def segment_velocity(points, seg_a, seg_b, gamma, rc):
    """Velocity (M, 3) [m/s] at points (M, 3) of segments seg_a -> seg_b (K, 3) of circulation gamma (K,)."""
    m = points.shape[0]
    out = np.zeros((m, 3))
    rc2 = rc * rc
    for i in prange(m):
        px, py, pz = points[i, 0], points[i, 1], points[i, 2]
        su = 0.0
        sv = 0.0
        sw = 0.0
        for s in range(seg_a.shape[0]):
            r1x = px - seg_a[s, 0]
            r1y = py - seg_a[s, 1]
            r1z = pz - seg_a[s, 2]
            r2x = px - seg_b[s, 0]
            r2y = py - seg_b[s, 1]
            r2z = pz - seg_b[s, 2]
            n1 = math.sqrt(r1x * r1x + r1y * r1y + r1z * r1z)
            n2 = math.sqrt(r2x * r2x + r2y * r2y + r2z * r2z)
            u, v, w = _seg(r1x, r1y, r1z, n1, r2x, r2y, r2z, n2, rc2)
            g = gamma[s]
            su += g * u
            sv += g * v
            sw += g * w
        out[i, 0] = su
        out[i, 1] = sv
        out[i, 2] = sw
    return out


@njit(**_JIT)
def ring_velocity(points, corners, gamma, image_corners, rc):
    """Velocity (M, 3) [m/s] at points of rings (R, 4, 3) of strength gamma (R,) and their images.

    `image_corners` is (R, 4, 3) (images of strength -gamma) or (0, 4, 3) for free air.
    """
    m = points.shape[0]
    nr = corners.shape[0]
    img = image_corners.shape[0] == nr
    out = np.zeros((m, 3))
    rc2 = rc * rc
    for i in prange(m):
        px, py, pz = points[i, 0], points[i, 1], points[i, 2]
        su = 0.0
        sv = 0.0
        sw = 0.0
        for r in range(nr):
            g = gamma[r]
            if g == 0.0:
                continue
            u, v, w = _ring(px, py, pz, corners, r, rc2)
            if img:
                ui, vi, wi = _ring(px, py, pz, image_corners, r, rc2)
                u -= ui
                v -= vi
                w -= wi
            su += g * u
            sv += g * v
            sw += g * w
        out[i, 0] = su
        out[i, 1] = sv
        out[i, 2] = sw
    return out


@njit(**_JIT)
def ring_normalwash_matrix(points, normals, corners, image_corners, column, n_cols, rc):
    """Influence matrix (M, n_cols): normal velocity at points (M, 3) along normals (M, 3).

    Ring r (unit strength, with its image of strength -1 when `image_corners`
    is (R, 4, 3)) adds to column `column[r]`: a wake ring whose strength equals
    a trailing-edge ring's adds to that ring's column (the steady Kutta condition).
    """
    m = points.shape[0]
    nr = corners.shape[0]
    img = image_corners.shape[0] == nr
    out = np.zeros((m, n_cols))
    rc2 = rc * rc
    for i in prange(m):
        px, py, pz = points[i, 0], points[i, 1], points[i, 2]
        nx, ny, nz = normals[i, 0], normals[i, 1], normals[i, 2]
        for r in range(nr):
            u, v, w = _ring(px, py, pz, corners, r, rc2)
            if img:
                ui, vi, wi = _ring(px, py, pz, image_corners, r, rc2)
                u -= ui
                v -= vi
                w -= wi
            out[i, column[r]] += u * nx + v * ny + w * nz
    return out


@njit(**_JIT)
def reflect_points(points, plane):
    """Mirror images (..., 3) of points in the plane {lambda . r = d}, plane = (lx, ly, lz, d)."""
    flat = points.reshape(-1, 3)
    out = np.empty_like(flat)
    lx, ly, lz, d = plane[0], plane[1], plane[2], plane[3]
    l2 = lx * lx + ly * ly + lz * lz
    for i in prange(flat.shape[0]):
        s = 2.0 * (lx * flat[i, 0] + ly * flat[i, 1] + lz * flat[i, 2] - d) / l2
        out[i, 0] = flat[i, 0] - s * lx
        out[i, 1] = flat[i, 1] - s * ly
        out[i, 2] = flat[i, 2] - s * lz
    return out.reshape(points.shape)


# ----------------------------------------------------------------------------
# numpy twins (reference implementations for the tests; K&P's textbook form)


def segment_velocity_numpy(points, seg_a, seg_b, gamma, rc):
    """numpy twin of `segment_velocity`."""
    p = np.asarray(points, float)[:, None, :]
    a = np.asarray(seg_a, float)[None]
    b = np.asarray(seg_b, float)[None]
    r0 = b - a
    r1 = p - a
    r2 = p - b
    cr = np.cross(r1, r2)
    c2 = np.sum(cr * cr, axis=-1)
    n1 = np.linalg.norm(r1, axis=-1)
    n2 = np.linalg.norm(r2, axis=-1)
    l2 = np.sum(r0 * r0, axis=-1)
    bad = (c2 <= rc * rc * l2) | (n1 <= rc) | (n2 <= rc)
    with np.errstate(divide="ignore", invalid="ignore"):
        k = np.sum(r0 * (r1 / n1[..., None] - r2 / n2[..., None]), axis=-1) / (4 * np.pi * c2)
    k = np.where(bad, 0.0, k) * np.asarray(gamma, float)[None]
    return np.sum(k[..., None] * np.where(bad[..., None], 0.0, cr), axis=1)


def _ring_segments(corners):
    c = np.asarray(corners, float)
    a = c.reshape(-1, 4, 3)
    b = np.roll(a, -1, axis=1)
    return a.reshape(-1, 3), b.reshape(-1, 3)


def ring_velocity_numpy(points, corners, gamma, image_corners, rc):
    """numpy twin of `ring_velocity`."""
    a, b = _ring_segments(corners)
    g = np.repeat(np.asarray(gamma, float), 4)
    v = segment_velocity_numpy(points, a, b, g, rc)
    if len(image_corners) == len(corners):
        ai, bi = _ring_segments(image_corners)
        v -= segment_velocity_numpy(points, ai, bi, g, rc)
    return v


def ring_normalwash_matrix_numpy(points, normals, corners, image_corners, column, n_cols, rc):
    """numpy twin of `ring_normalwash_matrix`."""
    points = np.asarray(points, float)
    out = np.zeros((points.shape[0], n_cols))
    for r in range(len(corners)):
        img = image_corners[r:r + 1] if len(image_corners) == len(corners) else image_corners[:0]
        v = ring_velocity_numpy(points, corners[r:r + 1], np.ones(1), img, rc)
        out[:, column[r]] += np.sum(v * normals, axis=1)
    return out


def reflect_points_numpy(points, plane):
    """numpy twin of `reflect_points`."""
    lam = np.asarray(plane[:3], float)
    p = np.asarray(points, float)
    s = 2.0 * (p @ lam - plane[3]) / (lam @ lam)
    return p - s[..., None] * lam
