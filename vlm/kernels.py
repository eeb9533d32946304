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
segments). Two vortex cores of radius rc:

- "cutoff" (the lattice, prescribed wakes): inside the core (distance to the
  line below rc, or to an end point) the velocity is set to zero, so a segment
  induces nothing on itself;
- "smooth" (free vortex sheets): the denominator becomes |r1 x r2|^2 +
  rc^2 |r0|^2, i.e. the singular law times h^2 / (h^2 + rc^2) at distance h
  from the line (the Scully / Vatistas n = 1 core: an infinite line induces
  Gamma h / (2 pi (h^2 + rc^2)), largest, Gamma / (4 pi rc), at h = rc). A node
  of a rolling-up sheet that passes near a point then changes its velocity
  continuously, not by a jump to zero.

Inside the numba kernels a smooth core is passed as a negative radius -rc; the
public functions take `core="cutoff"` or `"smooth"` and a positive rc.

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
- `grid_velocity(points, nodes, span_g, chord_g, port, star, rc)`: a wake grid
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
def _seg(r1x, r1y, r1z, n1, i1, r2x, r2y, r2z, n2, i2, rc):
    """Velocity per unit circulation of the segment with end vectors r1 = P - A, r2 = P - B.

    n1, n2 are |r1|, |r2| and i1, i2 their inverses (taken with |r| >= rc).
    Branch-free in the targets, so that loops over rings or targets vectorise;
    the cutoff is a select, not a branch, and never divides by zero. rc < 0
    selects the smooth core of radius -rc (the same for every call of a kernel).
    """
    cx = r1y * r2z - r1z * r2y
    cy = r1z * r2x - r1x * r2z
    cz = r1x * r2y - r1y * r2x
    c2 = cx * cx + cy * cy + cz * cz
    r0x = r1x - r2x
    r0y = r1y - r2y
    r0z = r1z - r2z
    l2 = r0x * r0x + r0y * r0y + r0z * r0z
    num = (r0x * r1x + r0y * r1y + r0z * r1z) * i1 - (r0x * r2x + r0y * r2y + r0z * r2z) * i2
    if rc >= 0.0:
        ok = (c2 > rc * rc * l2) & (n1 > rc) & (n2 > rc)
        den = c2 if ok else 1.0
    else:
        den = c2 + rc * rc * l2
        ok = den > 0.0
        den = den if ok else 1.0
    k = FOUR_PI_INV * num / den
    k = k if ok else 0.0
    return k * cx, k * cy, k * cz


@njit(inline="always", fastmath=False, cache=True)
def _corner(px, py, pz, c, k, r, rc):
    """P - corner k of ring r (c in (12, R) layout), its norm and inverse norm."""
    x = px - c[3 * k, r]
    y = py - c[3 * k + 1, r]
    z = pz - c[3 * k + 2, r]
    n = math.sqrt(x * x + y * y + z * z)
    return x, y, z, n, 1.0 / max(n, rc, 1e-300)


@njit(inline="always", fastmath=False, cache=True)
def _ring(px, py, pz, c, r, rc):
    """Velocity per unit circulation at P of ring r of corners c, (12, R) layout."""
    ax, ay, az, na, ia = _corner(px, py, pz, c, 0, r, rc)
    bx, by, bz, nb, ib = _corner(px, py, pz, c, 1, r, rc)
    cx, cy, cz, nc, ic = _corner(px, py, pz, c, 2, r, rc)
    dx, dy, dz, nd, id_ = _corner(px, py, pz, c, 3, r, rc)
    u1, v1, w1 = _seg(ax, ay, az, na, ia, bx, by, bz, nb, ib, rc)
    u2, v2, w2 = _seg(bx, by, bz, nb, ib, cx, cy, cz, nc, ic, rc)
    u3, v3, w3 = _seg(cx, cy, cz, nc, ic, dx, dy, dz, nd, id_, rc)
    u4, v4, w4 = _seg(dx, dy, dz, nd, id_, ax, ay, az, na, ia, rc)
    return u1 + u2 + u3 + u4, v1 + v2 + v3 + v4, w1 + w2 + w3 + w4


def _soa(corners):
    """(R, 4, 3) ring corners -> (12, R) contiguous rows A.x, A.y, A.z, B.x, ..., D.z."""
    return np.ascontiguousarray(np.asarray(corners, dtype=np.float64).reshape(-1, 12).T)


def _soa_points(points):
    return np.ascontiguousarray(np.asarray(points, dtype=np.float64).reshape(-1, 3).T)


BLOCK = 128  # targets per task of the velocity kernels (vectorised over targets)


@njit(inline="always", cache=True)
def _block(p, blk):
    """Block blk of the (3, M) targets: first index, size, copies of x, y, z, and zeroed sums."""
    i0 = blk * BLOCK
    nb = min(p.shape[1], i0 + BLOCK) - i0
    return (i0, nb, p[0, i0:i0 + nb].copy(), p[1, i0:i0 + nb].copy(), p[2, i0:i0 + nb].copy(),
            np.zeros(nb), np.zeros(nb), np.zeros(nb))


@njit(inline="always", cache=True)
def _put(out, i0, su, sv, sw):
    nb = su.shape[0]
    out[0, i0:i0 + nb] = su
    out[1, i0:i0 + nb] = sv
    out[2, i0:i0 + nb] = sw


@njit(**_JIT)
def _segment_velocity(p, sa, sb, gamma, rc):
    m = p.shape[1]
    out = np.zeros((3, m))
    nblk = (m + BLOCK - 1) // BLOCK
    for blk in prange(nblk):
        i0, nb, px, py, pz, su, sv, sw = _block(p, blk)
        for s in range(sa.shape[1]):
            ax, ay, az = sa[0, s], sa[1, s], sa[2, s]
            bx, by, bz = sb[0, s], sb[1, s], sb[2, s]
            g = gamma[s]
            for i in range(nb):
                r1x = px[i] - ax
                r1y = py[i] - ay
                r1z = pz[i] - az
                r2x = px[i] - bx
                r2y = py[i] - by
                r2z = pz[i] - bz
                n1 = math.sqrt(r1x * r1x + r1y * r1y + r1z * r1z)
                n2 = math.sqrt(r2x * r2x + r2y * r2y + r2z * r2z)
                u, v, w = _seg(r1x, r1y, r1z, n1, 1.0 / max(n1, rc, 1e-300), r2x, r2y, r2z, n2,
                               1.0 / max(n2, rc, 1e-300), rc)
                su[i] += g * u
                sv[i] += g * v
                sw[i] += g * w
        _put(out, i0, su, sv, sw)
    return out


CORES = ("cutoff", "smooth")


def _core_radius(rc, core):
    """The kernels' signed core radius: rc for the cutoff core, -rc for the smooth one."""
    rc = float(rc)
    if core not in CORES:
        raise ValueError(f"unknown vortex core {core!r}; valid: {', '.join(CORES)}")
    if not (math.isfinite(rc) and rc > 0.0):
        raise ValueError(f"core radius must be finite and > 0, got {rc!r}")
    return rc if core == "cutoff" else -rc


def segment_velocity(points, seg_a, seg_b, gamma, rc, core="cutoff"):
    """Velocity (M, 3) [m/s] at points (M, 3) of segments seg_a -> seg_b (K, 3) of circulation gamma (K,)."""
    out = _segment_velocity(_soa_points(points), _soa_points(seg_a), _soa_points(seg_b),
                            np.ascontiguousarray(gamma, dtype=np.float64), _core_radius(rc, core))
    return out.T.copy()


@njit(**_JIT)
def _ring_velocity(p, c, gamma, ci, has_image, rc):
    m = p.shape[1]
    out = np.zeros((3, m))
    nblk = (m + BLOCK - 1) // BLOCK
    for blk in prange(nblk):
        i0 = blk * BLOCK
        nb = min(m, i0 + BLOCK) - i0
        # block-local targets and sums in 1-D arrays: the target loop vectorises
        px = p[0, i0:i0 + nb].copy()
        py = p[1, i0:i0 + nb].copy()
        pz = p[2, i0:i0 + nb].copy()
        su = np.zeros(nb)
        sv = np.zeros(nb)
        sw = np.zeros(nb)
        for r in range(c.shape[1]):
            g = gamma[r]
            if g == 0.0:
                continue
            for i in range(nb):
                u, v, w = _ring(px[i], py[i], pz[i], c, r, rc)
                su[i] += g * u
                sv[i] += g * v
                sw[i] += g * w
            if has_image:
                for i in range(nb):
                    u, v, w = _ring(px[i], py[i], pz[i], ci, r, rc)
                    su[i] -= g * u
                    sv[i] -= g * v
                    sw[i] -= g * w
        _put(out, i0, su, sv, sw)
    return out


def ring_velocity(points, corners, gamma, image_corners, rc, core="cutoff"):
    """Velocity (M, 3) [m/s] at points of rings (R, 4, 3) of strength gamma (R,) and their images.

    `image_corners` is (R, 4, 3) (images of strength -gamma) or (0, 4, 3) for free air.
    Vectorised over the targets; each target sums the rings in order, so the
    result does not depend on the thread count.
    """
    c = _soa(corners)
    has_image = len(image_corners) == len(corners) and len(corners) > 0
    ci = _soa(image_corners) if has_image else c
    out = _ring_velocity(_soa_points(points), c, np.ascontiguousarray(gamma, dtype=np.float64), ci,
                         has_image, _core_radius(rc, core))
    return out.T.copy()


@njit(inline="always", fastmath=False, cache=True)
def _add_segment(g, ax, ay, az, an, ai, bx, by, bz, bn, bi, rc, su, sv, sw):
    """Add g times the velocity of the segment a -> b (node vectors of a block of targets) to the sums."""
    for i in range(su.shape[0]):
        u, v, w = _seg(ax[i], ay[i], az[i], an[i], ai[i], bx[i], by[i], bz[i], bn[i], bi[i], rc)
        su[i] += g * u
        sv[i] += g * v
        sw[i] += g * w


@njit(**_JIT)
def _grid_velocity(p, nodes, span_g, chord_g, port, star, rc):
    """Velocity (3, M) of a vortex grid: nodes (E, J, 3) in rows (row edges e = 0..E-1),
    spanwise segments port[t] -> star[t] on every row edge with strength span_g (E, T),
    chordwise segments node j of edge e -> edge e+1 with strength chord_g (E-1, J).

    Each target's vector to a node, its norm and inverse are computed once and
    shared by the (up to four) segments meeting there.
    """
    m = p.shape[1]
    ne, nj = nodes.shape[0], nodes.shape[1]
    nt = port.shape[0]
    out = np.zeros((3, m))
    nblk = (m + BLOCK - 1) // BLOCK
    for blk in prange(nblk):
        i0, nb, px, py, pz, su, sv, sw = _block(p, blk)
        # node vectors of the current and previous row edge, one array per quantity
        cx = np.empty((nj, nb))
        cy = np.empty((nj, nb))
        cz = np.empty((nj, nb))
        cn = np.empty((nj, nb))
        ci = np.empty((nj, nb))
        qx = np.empty((nj, nb))
        qy = np.empty((nj, nb))
        qz = np.empty((nj, nb))
        qn = np.empty((nj, nb))
        qi = np.empty((nj, nb))
        for e in range(ne):
            for j in range(nj):
                nx, ny, nz = nodes[e, j, 0], nodes[e, j, 1], nodes[e, j, 2]
                rx = cx[j]
                ry = cy[j]
                rz = cz[j]
                rn = cn[j]
                ri = ci[j]
                for i in range(nb):
                    x = px[i] - nx
                    y = py[i] - ny
                    z = pz[i] - nz
                    n = math.sqrt(x * x + y * y + z * z)
                    rx[i] = x
                    ry[i] = y
                    rz[i] = z
                    rn[i] = n
                    ri[i] = 1.0 / max(n, rc, 1e-300)
            for t in range(nt):
                g = span_g[e, t]
                if g == 0.0:
                    continue
                a = port[t]
                b = star[t]
                _add_segment(g, cx[a], cy[a], cz[a], cn[a], ci[a], cx[b], cy[b], cz[b], cn[b], ci[b], rc, su, sv, sw)
            if e > 0:
                for j in range(nj):
                    g = chord_g[e - 1, j]
                    if g == 0.0:
                        continue
                    _add_segment(g, qx[j], qy[j], qz[j], qn[j], qi[j], cx[j], cy[j], cz[j], cn[j], ci[j], rc,
                                 su, sv, sw)
            cx, qx = qx, cx
            cy, qy = qy, cy
            cz, qz = qz, cz
            cn, qn = qn, cn
            ci, qi = qi, ci
        _put(out, i0, su, sv, sw)
    return out


def grid_velocity(points, nodes, span_g, chord_g, port, star, rc, core="cutoff"):
    """Velocity (M, 3) [m/s] at points of a vortex grid (a wake): see `_grid_velocity`."""
    out = _grid_velocity(_soa_points(points), np.ascontiguousarray(nodes, dtype=np.float64),
                         np.ascontiguousarray(span_g, dtype=np.float64), np.ascontiguousarray(chord_g, dtype=np.float64),
                         np.ascontiguousarray(port, dtype=np.int64), np.ascontiguousarray(star, dtype=np.int64),
                         _core_radius(rc, core))
    return out.T.copy()


def grid_velocity_numpy(points, nodes, span_g, chord_g, port, star, rc, core="cutoff"):
    """numpy twin of `grid_velocity` (through the segment twin)."""
    a = np.concatenate([nodes[:, port].reshape(-1, 3), nodes[:-1].reshape(-1, 3)])
    b = np.concatenate([nodes[:, star].reshape(-1, 3), nodes[1:].reshape(-1, 3)])
    g = np.concatenate([np.asarray(span_g).reshape(-1), np.asarray(chord_g).reshape(-1)])
    return segment_velocity_numpy(points, a, b, g, rc, core)


@njit(**_JIT)
def _normalwash_rows(p, nrm, c, ci, has_image, rc):
    """W (R, M): normal velocity at every target of each unit ring (and its image)."""
    m = p.shape[1]
    nr = c.shape[1]
    out = np.empty((nr, m))
    px = p[0]
    py = p[1]
    pz = p[2]
    nx = nrm[0]
    ny = nrm[1]
    nz = nrm[2]
    for r in prange(nr):
        # vectorised over targets: the ring's corners are broadcast, the targets contiguous
        for i in range(m):
            u, v, w = _ring(px[i], py[i], pz[i], c, r, rc)
            out[r, i] = u * nx[i] + v * ny[i] + w * nz[i]
        if has_image:
            for i in range(m):
                u, v, w = _ring(px[i], py[i], pz[i], ci, r, rc)
                out[r, i] -= u * nx[i] + v * ny[i] + w * nz[i]
    return out


def ring_normalwash_matrix(points, normals, corners, image_corners, column, n_cols, rc):
    """Influence matrix (M, n_cols): normal velocity at points (M, 3) along normals (M, 3).

    Ring r (unit strength, with its image of strength -1 when `image_corners`
    is (R, 4, 3)) adds to column `column[r]`: a wake ring whose strength equals
    a trailing-edge ring's adds to that ring's column (the steady Kutta condition).
    The matrix is returned in Fortran order (LAPACK's), built without a copy.
    """
    c = _soa(corners)
    has_image = len(image_corners) == len(corners) and len(corners) > 0
    ci = _soa(image_corners) if has_image else c
    column = np.asarray(column, dtype=np.int64)
    rows = _normalwash_rows(_soa_points(points), _soa_points(normals), c, ci, has_image, _core_radius(rc, "cutoff"))
    direct = min(int(n_cols), len(column))
    if direct == n_cols and np.array_equal(column[:direct], np.arange(direct)):
        at = rows[:direct]
        rest = slice(direct, None)
    else:
        at = np.zeros((int(n_cols), rows.shape[1]))
        rest = slice(0, None)
    np.add.at(at, column[rest], rows[rest])
    return at.T


@njit(**_JIT)
def _reflect(p, plane):
    out = np.empty_like(p)
    lx, ly, lz, d = plane[0], plane[1], plane[2], plane[3]
    l2 = lx * lx + ly * ly + lz * lz
    for i in prange(p.shape[1]):
        s = 2.0 * (lx * p[0, i] + ly * p[1, i] + lz * p[2, i] - d) / l2
        out[0, i] = p[0, i] - s * lx
        out[1, i] = p[1, i] - s * ly
        out[2, i] = p[2, i] - s * lz
    return out


def reflect_points(points, plane):
    """Mirror images (..., 3) of points in the plane {lambda . r = d}, plane = (lx, ly, lz, d)."""
    pts = np.asarray(points, dtype=np.float64)
    out = _reflect(_soa_points(pts), np.ascontiguousarray(plane, dtype=np.float64))
    return out.T.reshape(pts.shape).copy()


# ----------------------------------------------------------------------------
# numpy twins (reference implementations for the tests; K&P's textbook form)


def segment_velocity_numpy(points, seg_a, seg_b, gamma, rc, core="cutoff"):
    """numpy twin of `segment_velocity`."""
    _core_radius(rc, core)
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
    if core == "smooth":
        den = c2 + rc * rc * l2
        bad = den <= 0.0
        n1, n2 = np.maximum(n1, 1e-300), np.maximum(n2, 1e-300)
    else:
        den = c2
        bad = (c2 <= rc * rc * l2) | (n1 <= rc) | (n2 <= rc)
    with np.errstate(divide="ignore", invalid="ignore"):
        k = np.sum(r0 * (r1 / n1[..., None] - r2 / n2[..., None]), axis=-1) / (4 * np.pi * den)
    k = np.where(bad, 0.0, k) * np.asarray(gamma, float)[None]
    return np.sum(k[..., None] * np.where(bad[..., None], 0.0, cr), axis=1)


def _ring_segments(corners):
    c = np.asarray(corners, float)
    a = c.reshape(-1, 4, 3)
    b = np.roll(a, -1, axis=1)
    return a.reshape(-1, 3), b.reshape(-1, 3)


def ring_velocity_numpy(points, corners, gamma, image_corners, rc, core="cutoff"):
    """numpy twin of `ring_velocity`."""
    a, b = _ring_segments(corners)
    g = np.repeat(np.asarray(gamma, float), 4)
    v = segment_velocity_numpy(points, a, b, g, rc, core)
    if len(image_corners) == len(corners):
        ai, bi = _ring_segments(image_corners)
        v -= segment_velocity_numpy(points, ai, bi, g, rc, core)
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
