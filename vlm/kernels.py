"""Influence kernels: Biot-Savart of straight vortex segments and rings, ground images.

Every kernel is a numba function over flat float64 arrays
(`parallel=True`, strict IEEE arithmetic, `cache=True`), vectorised over the
target points, with a plain-numpy twin (`*_numpy`) that the tests compare
against. Velocities are per unit circulation unless a strength is given [m/s
per m^2/s]. A segment A -> B of circulation Gamma induces at P (Katz & Plotkin
eq. 10.115)

    v = Gamma / (4 pi) (r1 x r2) / |r1 x r2|^2  r0 . (r1/|r1| - r2/|r2|),
    r0 = B - A, r1 = P - A, r2 = P - B,

with r0 = B - A taken once per segment (outside the target loops) and every
dot product taken directly (the shortcut (|r1| + |r2|)/(|r1||r2|(|r1||r2| +
r1.r2)) loses digits beside long segments). Two vortex cores of radius rc:

- "cutoff" (the lattice, prescribed wakes): inside the core (distance to the
  segment below rc: a capsule) the velocity is set to zero, so a segment
  induces nothing on itself;
- "smooth" (free vortex sheets): the denominator becomes |r1 x r2|^2 +
  rc^2 |r0|^2, i.e. the singular law times h^2 / (h^2 + rc^2) at distance h
  from the line (the Scully / Vatistas n = 1 core: an infinite line induces
  Gamma h / (2 pi (h^2 + rc^2)), largest, Gamma / (4 pi rc), at h = rc). A node
  of a rolling-up sheet that passes near a point then changes its velocity
  continuously, not by a jump to zero.

Inside the numba kernels a smooth core is passed as a negative radius -rc; the
public functions take `core="cutoff"` or `"smooth"` and a positive rc.

Speed: `benchmarks/bench_steady.py` times the influence-matrix kernel against a plain numba
ring kernel (`benchmarks/reference_kernel.py`) in the same run. A lattice's own matrix is assembled
by its unique segments (`lattice_normalwash_matrix`: a segment shared by two rings is evaluated
once, the image in the same pass).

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
- `grid_velocity(points, nodes, span_g, chord_g, port, star, rc)`: a wake grid;
  `grid_segments(...)`: its segments as a list; `grid_velocity_bands(...)`: a different
  grid for each band of targets in one pass (a free wake's rows merged away from each band)
- `grid_normalwash(...)`, `lattice_normalwash_matrix(...)`: normal velocities of a grid's
  segments into rows (an influence matrix by unique segments, or strength sets)
- `lattice_grids`, `lattice_velocity`: a lattice as grids of its unique segments
- ring, grid and lattice velocities take K strength sets at once (gamma (R, K)):
  each segment is evaluated once for all of them
- `point_vortex_velocity(points, positions, alpha)`: vector point vortices (a far field's
  equivalent sources)
- `reflect_points(points, plane)`
- `_quadrature_near_correction`: the near field of the FMM (`vlm.fmm`).
- numpy twins of each, suffixed `_numpy`: `segment_velocity_numpy`, `ring_velocity_numpy`,
  `ring_normalwash_matrix_numpy`, `grid_velocity_numpy`, `point_vortex_velocity_numpy`,
  `reflect_points_numpy`.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit, prange

FOUR_PI_INV = 1.0 / (4.0 * math.pi)

_JIT = dict(parallel=True, fastmath=False, cache=True)


ALIGNED = 1e-12  # |r1 x r2|^2 / (|r1| |r2|)^2 below which a point beyond a segment's ends is on its line


@njit(inline="always", fastmath=False, cache=True)
def _seg(r1x, r1y, r1z, n1, r2x, r2y, r2z, n2, r0x, r0y, r0z, l2, core):
    """Velocity per unit circulation, times 4 pi, of the segment with end vectors r1 = P - A, r2 = P - B.

    n1, n2 are |r1|, |r2|; r0 = B - A and l2 = |r0|^2 are the segment's own
    constants (hoisted out of the target loop by the callers); core is
    `_core_constants(rc)`. The cutoff core zeroes the points within rc of the
    segment (its capsule); a cylinder around the whole line, as first written,
    also zeroed points a few lengths beyond the ends, jumps of 3e-3 of the
    largest velocity on a rolled wake with rc = 0.02 c (and what a far-field
    expansion cannot reproduce, `vlm.fmm`). One division per segment:
    k = (r0.r1 |r2| - r0.r2 |r1|) / (|r1| |r2| (|r1 x r2|^2 + add2 l2)) is the
    textbook factor with the two inverse norms over one denominator. Both
    cores are one branch-free formula (a branch on the core, even one fixed
    per call, kept LLVM from vectorising the target loops well): the cutoff
    tests |r1 x r2|^2 > rc^2 l2 and |r1|, |r2| > rc with add2 = 0; the smooth
    core adds rc^2 l2 to the denominator with the thresholds at zero. The
    cutoff is a select, never a division by zero.
    """
    rcut, cut2, add2 = core
    cx = r1y * r2z - r1z * r2y
    cy = r1z * r2x - r1x * r2z
    cz = r1x * r2y - r1y * r2x
    c2 = cx * cx + cy * cy + cz * cz
    d1 = r0x * r1x + r0y * r1y + r0z * r1z
    d2 = r0x * r2x + r0y * r2y + r0z * r2z
    num = d1 * n2 - d2 * n1
    n12 = n1 * n2
    # the cutoff core is the capsule around the segment, not a cylinder around its whole line:
    # beyond the end points only the exactly aligned points (angle between r1 and r2 below
    # 1e-6, where the true velocity is below 1e-6 of a neighbour's and round-off is not) are zero
    beyond = (d1 < 0.0) | (d2 > 0.0)
    ok = ((c2 > cut2 * l2) | (beyond & (c2 > ALIGNED * n12 * n12))) & (n1 > rcut) & (n2 > rcut)
    den = n12 * (c2 + add2 * l2)
    den = den if ok else 1.0
    k = num / den
    k = k if ok else 0.0
    return k * cx, k * cy, k * cz


@njit(inline="always", fastmath=False, cache=True)
def _core_constants(rc):
    """(rcut, cut2, add2) of the kernels' signed core radius: rc >= 0 cutoff, rc < 0 smooth of radius -rc."""
    if rc >= 0.0:
        return rc, rc * rc, 0.0
    return 0.0, 0.0, rc * rc


@njit(inline="always", fastmath=False, cache=True)
def _node(px, py, pz, x, y, z):
    """P - node and its norm."""
    x = px - x
    y = py - y
    z = pz - z
    return x, y, z, math.sqrt(x * x + y * y + z * z)


@njit(inline="always", fastmath=False, cache=True)
def _ring_constants(t, r):
    """Ring r of a (28, R) ring table as a tuple: corners A, B, C, D, then (r0, |r0|^2) of AB, BC, CD, DA.

    Read once per ring into registers before a target loop: loads from the
    table inside the loop would keep it from vectorising.
    """
    return (t[0, r], t[1, r], t[2, r], t[3, r], t[4, r], t[5, r], t[6, r], t[7, r], t[8, r], t[9, r], t[10, r],
            t[11, r], t[12, r], t[13, r], t[14, r], t[15, r], t[16, r], t[17, r], t[18, r], t[19, r], t[20, r],
            t[21, r], t[22, r], t[23, r], t[24, r], t[25, r], t[26, r], t[27, r])


@njit(inline="always", fastmath=False, cache=True)
def _ring(px, py, pz, q, core):
    """Velocity per unit circulation, times 4 pi, at P of the ring q (`_ring_constants`)."""
    ax, ay, az, na = _node(px, py, pz, q[0], q[1], q[2])
    bx, by, bz, nb = _node(px, py, pz, q[3], q[4], q[5])
    cx, cy, cz, nc = _node(px, py, pz, q[6], q[7], q[8])
    dx, dy, dz, nd = _node(px, py, pz, q[9], q[10], q[11])
    u1, v1, w1 = _seg(ax, ay, az, na, bx, by, bz, nb, q[12], q[13], q[14], q[15], core)
    u2, v2, w2 = _seg(bx, by, bz, nb, cx, cy, cz, nc, q[16], q[17], q[18], q[19], core)
    u3, v3, w3 = _seg(cx, cy, cz, nc, dx, dy, dz, nd, q[20], q[21], q[22], q[23], core)
    u4, v4, w4 = _seg(dx, dy, dz, nd, ax, ay, az, na, q[24], q[25], q[26], q[27], core)
    return u1 + u2 + u3 + u4, v1 + v2 + v3 + v4, w1 + w2 + w3 + w4


def _ring_table(corners):
    """(R, 4, 3) ring corners -> (28, R) contiguous rows: A.x, A.y, A.z, B.x, ..., D.z, then for each
    segment AB, BC, CD, DA its r0 = end - start (3 rows) and |r0|^2."""
    c = np.asarray(corners, dtype=np.float64).reshape(-1, 4, 3)
    r0 = np.roll(c, -1, axis=1) - c
    seg = np.concatenate([r0, np.sum(r0 * r0, axis=2)[..., None]], axis=2)
    return np.ascontiguousarray(np.concatenate([c.reshape(-1, 12), seg.reshape(-1, 16)], axis=1).T)


def _soa_points(points):
    return np.ascontiguousarray(np.asarray(points, dtype=np.float64).reshape(-1, 3).T)


BLOCK = 128  # targets per task of the velocity kernels (vectorised over targets)


@njit(inline="always", cache=True)
def _block_at(p, i0, nb):
    """Targets i0..i0+nb-1 of the (3, M) targets: first index, size, copies of x, y, z, and zeroed sums."""
    return (i0, nb, p[0, i0:i0 + nb].copy(), p[1, i0:i0 + nb].copy(), p[2, i0:i0 + nb].copy(),
            np.zeros(nb), np.zeros(nb), np.zeros(nb))


@njit(inline="always", cache=True)
def _block(p, blk):
    """Block blk of BLOCK targets: `_block_at`."""
    i0 = blk * BLOCK
    return _block_at(p, i0, min(p.shape[1], i0 + BLOCK) - i0)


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
    core = _core_constants(rc)
    for blk in prange(nblk):
        i0, nb, px, py, pz, su, sv, sw = _block(p, blk)
        for s in range(sa.shape[1]):
            ax, ay, az = sa[0, s], sa[1, s], sa[2, s]
            bx, by, bz = sb[0, s], sb[1, s], sb[2, s]
            r0x, r0y, r0z = bx - ax, by - ay, bz - az
            l2 = r0x * r0x + r0y * r0y + r0z * r0z
            g = gamma[s] * FOUR_PI_INV
            for i in range(nb):
                r1x, r1y, r1z, n1 = _node(px[i], py[i], pz[i], ax, ay, az)
                r2x, r2y, r2z, n2 = _node(px[i], py[i], pz[i], bx, by, bz)
                u, v, w = _seg(r1x, r1y, r1z, n1, r2x, r2y, r2z, n2, r0x, r0y, r0z, l2, core)
                su[i] += g * u
                sv[i] += g * v
                sw[i] += g * w
        _put(out, i0, su, sv, sw)
    return out


@njit(**_JIT)
def _point_vortex_velocity(p, y, alpha):
    m = p.shape[1]
    out = np.zeros((3, m))
    nblk = (m + BLOCK - 1) // BLOCK
    for blk in prange(nblk):
        i0, nb, px, py, pz, su, sv, sw = _block(p, blk)
        for n in range(y.shape[1]):
            yx, yy, yz = y[0, n], y[1, n], y[2, n]
            ax, ay, az = FOUR_PI_INV * alpha[0, n], FOUR_PI_INV * alpha[1, n], FOUR_PI_INV * alpha[2, n]
            for i in range(nb):
                rx, ry, rz = px[i] - yx, py[i] - yy, pz[i] - yz
                r2 = rx * rx + ry * ry + rz * rz
                f = 1.0 / (r2 * math.sqrt(r2)) if r2 > 0.0 else 0.0
                su[i] += (ay * rz - az * ry) * f
                sv[i] += (az * rx - ax * rz) * f
                sw[i] += (ax * ry - ay * rx) * f
        _put(out, i0, su, sv, sw)
    return out


def point_vortex_velocity(points, positions, alpha):
    """Velocity (M, 3) [m/s] at points (M, 3) of point vortices at positions (N, 3) with vector
    strengths alpha (N, 3) [m^3/s]: alpha x r / (4 pi |r|^3), r from the vortex to the point (a
    segment of circulation Gamma from a to b seen from afar is the point vortex Gamma (b - a)). No
    core: for targets far from every vortex (a vortex on a target adds nothing)."""
    return _point_vortex_velocity(_soa_points(points), _soa_points(positions), _soa_points(alpha)).T.copy()


def point_vortex_velocity_numpy(points, positions, alpha):
    """numpy twin of `point_vortex_velocity`."""
    r = np.asarray(points, float)[:, None, :] - np.asarray(positions, float)[None, :, :]
    r2 = np.einsum("mnk,mnk->mn", r, r)
    with np.errstate(divide="ignore"):
        f = np.where(r2 > 0.0, 1.0 / (r2 * np.sqrt(r2)), 0.0)
    return FOUR_PI_INV * np.einsum("mnk,mn->mk", np.cross(np.asarray(alpha, float)[None, :, :], r), f)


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
def _ring_velocity(p, t, gamma, ti, has_image, rc):
    m = p.shape[1]
    out = np.zeros((3, m))
    nblk = (m + BLOCK - 1) // BLOCK
    core = _core_constants(rc)
    for blk in prange(nblk):
        # block-local targets and sums in 1-D arrays: the target loop vectorises
        i0, nb, px, py, pz, su, sv, sw = _block(p, blk)
        for r in range(t.shape[1]):
            g = gamma[r] * FOUR_PI_INV
            if g == 0.0:
                continue
            # the ring, then its image of strength -g: one inlined copy of the ring (two doubled the
            # kernel's compile time; the sums are the same to the bit)
            for side in range(2 if has_image else 1):
                q = _ring_constants(t if side == 0 else ti, r)
                gs = g if side == 0 else -g
                for i in range(nb):
                    u, v, w = _ring(px[i], py[i], pz[i], q, core)
                    su[i] += gs * u
                    sv[i] += gs * v
                    sw[i] += gs * w
        _put(out, i0, su, sv, sw)
    return out


@njit(inline="always", cache=True)
def _set_sums(nk, nb):
    """Zeroed sums (K, nb) of x, y, z velocity for K strength sets, and a (K,) scratch of strengths."""
    return np.zeros((nk, nb)), np.zeros((nk, nb)), np.zeros((nk, nb)), np.empty(nk)


@njit(inline="always", cache=True)
def _put_sets(out, i0, su, sv, sw):
    nb = su.shape[1]
    out[:, 0, i0:i0 + nb] = su
    out[:, 1, i0:i0 + nb] = sv
    out[:, 2, i0:i0 + nb] = sw


@njit(inline="always", cache=True)
def _edge_buffers(shape):
    """Node vectors (x, y, z, norm) of the current and of the previous row edge of a grid."""
    return (np.empty(shape), np.empty(shape), np.empty(shape), np.empty(shape), np.empty(shape), np.empty(shape),
            np.empty(shape), np.empty(shape))


@njit(inline="always", cache=True)
def _add_sets(g, tu, tv, tw, su, sv, sw):
    """su[k] += g[k] tu (likewise v, w) for every strength set k with g[k] != 0."""
    for k in range(g.shape[0]):
        gk = g[k]
        if gk == 0.0:
            continue
        a = su[k]
        b = sv[k]
        c = sw[k]
        for i in range(tu.shape[0]):
            a[i] += gk * tu[i]
            b[i] += gk * tv[i]
            c[i] += gk * tw[i]


@njit(**_JIT)
def _ring_velocity_sets(p, t, gamma, ti, has_image, rc):
    """(K, 3, M): `_ring_velocity` of K strength sets gamma (K, R), each ring's velocity evaluated once."""
    m = p.shape[1]
    nk = gamma.shape[0]
    out = np.zeros((nk, 3, m))
    nblk = (m + BLOCK - 1) // BLOCK
    core = _core_constants(rc)
    for blk in prange(nblk):
        i0, nb, px, py, pz, tu, tv, tw = _block(p, blk)
        su, sv, sw, g = _set_sums(nk, nb)
        for r in range(t.shape[1]):
            for side in range(2 if has_image else 1):
                q = _ring_constants(t if side == 0 else ti, r)
                for i in range(nb):
                    tu[i], tv[i], tw[i] = _ring(px[i], py[i], pz[i], q, core)
                for k in range(nk):
                    g[k] = (FOUR_PI_INV if side == 0 else -FOUR_PI_INV) * gamma[k, r]
                _add_sets(g, tu, tv, tw, su, sv, sw)
        _put_sets(out, i0, su, sv, sw)
    return out


def ring_velocity(points, corners, gamma, image_corners, rc, core="cutoff"):
    """Velocity (M, 3) [m/s] at points of rings (R, 4, 3) of strength gamma (R,) and their images;
    gamma (R, K), K strength sets of the same rings: (K, M, 3), each ring evaluated once for all.

    `image_corners` is (R, 4, 3) (images of strength -gamma) or (0, 4, 3) for free air.
    Vectorised over the targets; each target sums the rings in order, so the
    result does not depend on the thread count.
    """
    rc = _core_radius(rc, core)
    t = _ring_table(corners)
    has_image = len(image_corners) == len(corners) and len(corners) > 0
    ti = _ring_table(image_corners) if has_image else t
    gamma = np.asarray(gamma, dtype=np.float64)
    if gamma.ndim == 2:
        out = _ring_velocity_sets(_soa_points(points), t, np.ascontiguousarray(gamma.T), ti, has_image, rc)
        return np.ascontiguousarray(out.transpose(0, 2, 1))
    out = _ring_velocity(_soa_points(points), t, np.ascontiguousarray(gamma), ti, has_image, rc)
    return out.T.copy()


@njit(inline="always", fastmath=False, cache=True)
def _add_segment(g, a, b, ax, ay, az, an, bx, by, bz, bn, core, su, sv, sw):
    """Add g times the velocity of the segment from node a to node b (node vectors of a block of targets)."""
    r0x, r0y, r0z = b[0] - a[0], b[1] - a[1], b[2] - a[2]
    l2 = r0x * r0x + r0y * r0y + r0z * r0z
    g = g * FOUR_PI_INV
    for i in range(su.shape[0]):
        u, v, w = _seg(ax[i], ay[i], az[i], an[i], bx[i], by[i], bz[i], bn[i], r0x, r0y, r0z, l2, core)
        su[i] += g * u
        sv[i] += g * v
        sw[i] += g * w


@njit(inline="always", cache=True)
def _edge_vectors(nodes, e, px, py, pz, cx, cy, cz, cn):
    """Vectors P - node and their norms (J, nb) from a block of targets to the nodes of row edge e."""
    for j in range(nodes.shape[1]):
        nx, ny, nz = nodes[e, j, 0], nodes[e, j, 1], nodes[e, j, 2]
        rx = cx[j]
        ry = cy[j]
        rz = cz[j]
        rn = cn[j]
        for i in range(px.shape[0]):
            rx[i], ry[i], rz[i], rn[i] = _node(px[i], py[i], pz[i], nx, ny, nz)


@njit(inline="always", fastmath=False, cache=True)
def _segment_block(a, b, ax, ay, az, an, bx, by, bz, bn, core, tu, tv, tw):
    """tu, tv, tw = velocity per unit circulation of the segment from node a to node b at a block of
    targets (their node vectors)."""
    r0x, r0y, r0z = b[0] - a[0], b[1] - a[1], b[2] - a[2]
    l2 = r0x * r0x + r0y * r0y + r0z * r0z
    for i in range(tu.shape[0]):
        tu[i], tv[i], tw[i] = _seg(ax[i], ay[i], az[i], an[i], bx[i], by[i], bz[i], bn[i], r0x, r0y, r0z, l2, core)


@njit(inline="always", fastmath=False, cache=True)
def _add_segment_pair(g, a, b, ax, ay, az, an, bx, by, bz, bn, h, c, d, cx, cy, cz, cn, dx, dy, dz, dn, core, su, sv,
                      sw):
    """`_add_segment` of two segments (a -> b of strength g, c -> d of strength h) in one loop."""
    r0x, r0y, r0z = b[0] - a[0], b[1] - a[1], b[2] - a[2]
    l2 = r0x * r0x + r0y * r0y + r0z * r0z
    s0x, s0y, s0z = d[0] - c[0], d[1] - c[1], d[2] - c[2]
    m2 = s0x * s0x + s0y * s0y + s0z * s0z
    g = g * FOUR_PI_INV
    h = h * FOUR_PI_INV
    for i in range(su.shape[0]):
        u, v, w = _seg(ax[i], ay[i], az[i], an[i], bx[i], by[i], bz[i], bn[i], r0x, r0y, r0z, l2, core)
        u2, v2, w2 = _seg(cx[i], cy[i], cz[i], cn[i], dx[i], dy[i], dz[i], dn[i], s0x, s0y, s0z, m2, core)
        su[i] += g * u + h * u2
        sv[i] += g * v + h * v2
        sw[i] += g * w + h * w2


@njit(**_JIT)
def _grid_velocity_sets_axpy(p, nodes, span_g, chord_g, port, star, rc):
    """(K, 3, M): `grid_velocity` of K strength sets span_g (K, E, T), chord_g (K, E-1, J), each
    segment's velocity evaluated once and added to every set's sums (few sets: `SETS_BY_PRODUCT`)."""
    m = p.shape[1]
    ne, nj = nodes.shape[0], nodes.shape[1]
    nt = port.shape[0]
    nk = span_g.shape[0]
    out = np.zeros((nk, 3, m))
    nblk = (m + BLOCK - 1) // BLOCK
    core = _core_constants(rc)
    for blk in prange(nblk):
        i0, nb, px, py, pz, tu, tv, tw = _block(p, blk)
        su, sv, sw, g = _set_sums(nk, nb)
        cx, cy, cz, cn, qx, qy, qz, qn = _edge_buffers((nj, nb))
        for e in range(ne):
            _edge_vectors(nodes, e, px, py, pz, cx, cy, cz, cn)
            for t in range(nt):
                for k in range(nk):
                    g[k] = FOUR_PI_INV * span_g[k, e, t]
                a = port[t]
                b = star[t]
                _segment_block(nodes[e, a], nodes[e, b], cx[a], cy[a], cz[a], cn[a], cx[b], cy[b], cz[b], cn[b],
                               core, tu, tv, tw)
                _add_sets(g, tu, tv, tw, su, sv, sw)
            if e > 0:
                for j in range(nj):
                    for k in range(nk):
                        g[k] = FOUR_PI_INV * chord_g[k, e - 1, j]
                    _segment_block(nodes[e - 1, j], nodes[e, j], qx[j], qy[j], qz[j], qn[j], cx[j], cy[j], cz[j],
                                   cn[j], core, tu, tv, tw)
                    _add_sets(g, tu, tv, tw, su, sv, sw)
            cx, cy, cz, cn, qx, qy, qz, qn = qx, qy, qz, qn, cx, cy, cz, cn  # this edge is the next's previous
        _put_sets(out, i0, su, sv, sw)
    return out


#: segments per batch of the many-set kernel: their unit velocities at a block of targets are kept
#: and applied to every strength set by one matrix product (BLAS), not one update per set
SET_BATCH = 128
#: the fewest strength sets for which the matrix products pay (measured on 2352 rings, 4704 targets:
#: 6 sets 0.09 s one update per set, 0.14 s by products; 24 sets 0.27 s and 0.16 s)
SETS_BY_PRODUCT = 12


@njit(inline="always", cache=True)
def _flush_sets(gb, tb, tmp, su, sv, sw):
    """su += gb @ tb[0] (likewise v, w): a batch of segments applied to every set (tmp: scratch)."""
    np.dot(gb, tb[0], tmp)
    su += tmp
    np.dot(gb, tb[1], tmp)
    sv += tmp
    np.dot(gb, tb[2], tmp)
    sw += tmp


@njit(**_JIT)
def _grid_velocity_sets_product(p, nodes, span_g, chord_g, port, star, rc):
    """`_grid_velocity_sets_axpy` by matrix products: batches of SET_BATCH segments' unit
    velocities (SET_BATCH, nb) times their strengths (K, SET_BATCH)."""
    m = p.shape[1]
    ne, nj = nodes.shape[0], nodes.shape[1]
    nt = port.shape[0]
    nk = span_g.shape[0]
    out = np.zeros((nk, 3, m))
    nblk = (m + BLOCK - 1) // BLOCK
    core = _core_constants(rc)
    for blk in prange(nblk):
        i0, nb, px, py, pz, tu, tv, tw = _block(p, blk)
        su, sv, sw, _ = _set_sums(nk, nb)
        gb = np.zeros((nk, SET_BATCH))
        tb = np.zeros((3, SET_BATCH, nb))
        tmp = np.empty((nk, nb))
        n = 0
        cx, cy, cz, cn, qx, qy, qz, qn = _edge_buffers((nj, nb))
        for e in range(ne):
            _edge_vectors(nodes, e, px, py, pz, cx, cy, cz, cn)
            for t in range(nt):
                for k in range(nk):
                    gb[k, n] = FOUR_PI_INV * span_g[k, e, t]
                a = port[t]
                b = star[t]
                _segment_block(nodes[e, a], nodes[e, b], cx[a], cy[a], cz[a], cn[a], cx[b], cy[b], cz[b], cn[b],
                               core, tb[0, n], tb[1, n], tb[2, n])
                n += 1
                if n == SET_BATCH:
                    _flush_sets(gb, tb, tmp, su, sv, sw)
                    n = 0
            if e > 0:
                for j in range(nj):
                    for k in range(nk):
                        gb[k, n] = FOUR_PI_INV * chord_g[k, e - 1, j]
                    _segment_block(nodes[e - 1, j], nodes[e, j], qx[j], qy[j], qz[j], qn[j], cx[j], cy[j], cz[j],
                                   cn[j], core, tb[0, n], tb[1, n], tb[2, n])
                    n += 1
                    if n == SET_BATCH:
                        _flush_sets(gb, tb, tmp, su, sv, sw)
                        n = 0
            cx, cy, cz, cn, qx, qy, qz, qn = qx, qy, qz, qn, cx, cy, cz, cn  # this edge is the next's previous
        if n > 0:  # the last, partial batch: its unused columns contribute nothing
            gb[:, n:] = 0.0
            _flush_sets(gb, tb, tmp, su, sv, sw)
        _put_sets(out, i0, su, sv, sw)
    return out


@njit(inline="always", fastmath=False, cache=True)
def _grid_sums(nodes, span_g, chord_g, e0, e1, port, star, sign, core, px, py, pz, su, sv, sw):
    """Add sign times the velocity of the grid on row edges e0..e1-1 of nodes (chord_g row e between
    edges e and e + 1) to the sums of a block of targets (see `grid_velocity`)."""
    nj = nodes.shape[1]
    nt = port.shape[0]
    # node vectors of the current and previous row edge, one array per quantity
    cx, cy, cz, cn, qx, qy, qz, qn = _edge_buffers((nj, px.shape[0]))
    for e in range(e0, e1):
        _edge_vectors(nodes, e, px, py, pz, cx, cy, cz, cn)
        # spanwise segment t and chordwise segment j = t in one pass over the targets: one
        # update of the sums for two segments
        for t in range(nt):
            g = sign * span_g[e, t]
            h = sign * chord_g[e - 1, t] if e > e0 and t < nj else 0.0
            a = port[t]
            b = star[t]
            if g != 0.0 and h != 0.0:
                _add_segment_pair(g, nodes[e, a], nodes[e, b], cx[a], cy[a], cz[a], cn[a], cx[b], cy[b], cz[b],
                                  cn[b], h, nodes[e - 1, t], nodes[e, t], qx[t], qy[t], qz[t], qn[t], cx[t], cy[t],
                                  cz[t], cn[t], core, su, sv, sw)
            elif g != 0.0:
                _add_segment(g, nodes[e, a], nodes[e, b], cx[a], cy[a], cz[a], cn[a], cx[b], cy[b], cz[b], cn[b],
                             core, su, sv, sw)
            elif h != 0.0:
                _add_segment(h, nodes[e - 1, t], nodes[e, t], qx[t], qy[t], qz[t], qn[t], cx[t], cy[t], cz[t],
                             cn[t], core, su, sv, sw)
        if e > e0:
            for j in range(nt, nj):
                g = sign * chord_g[e - 1, j]
                if g == 0.0:
                    continue
                _add_segment(g, nodes[e - 1, j], nodes[e, j], qx[j], qy[j], qz[j], qn[j], cx[j], cy[j], cz[j],
                             cn[j], core, su, sv, sw)
        cx, cy, cz, cn, qx, qy, qz, qn = qx, qy, qz, qn, cx, cy, cz, cn  # this edge is the next's previous


@njit(**_JIT)
def _grid_velocity_bands(p, nodes, image, has_image, span_g, chord_g, edge_ptr, task_band, task_i0, task_n, port,
                         star, rc):
    """Velocity (3, M): the targets of task k (task_n[k] from task_i0[k]) see grid task_band[k],
    row edges edge_ptr[band] to edge_ptr[band + 1] of the stacked grids (and its image, strength
    -1, when has_image)."""
    out = np.zeros((3, p.shape[1]))
    core = _core_constants(rc)
    for k in prange(task_band.shape[0]):
        i0, nb, px, py, pz, su, sv, sw = _block_at(p, task_i0[k], task_n[k])
        e0, e1 = edge_ptr[task_band[k]], edge_ptr[task_band[k] + 1]
        # the grid, then its image of opposite strength: one inlined copy of the sums (two doubled
        # the kernel's compile time)
        for side in range(2 if has_image else 1):
            _grid_sums(nodes if side == 0 else image, span_g, chord_g, e0, e1, port, star, 1.0 - 2.0 * side, core,
                       px, py, pz, su, sv, sw)
        _put(out, i0, su, sv, sw)
    return out


def grid_velocity(points, nodes, span_g, chord_g, port, star, rc, core="cutoff"):
    """Velocity (M, 3) [m/s] at points of a vortex grid (a wake): nodes (E, J, 3) in rows (row
    edges e = 0..E-1), spanwise segments port[t] -> star[t] on every row edge with strength span_g
    (E, T), chordwise segments node j of edge e -> edge e+1 with strength chord_g (E-1, J); each
    target's vector to a node and its norm computed once and shared by the (up to four) segments
    meeting there. With strengths span_g (K, E, T), chord_g (K, E-1, J), K strength sets on the same
    grid: (K, M, 3), each segment evaluated once for all. One grid is `grid_velocity_bands` with one
    band (one kernel, compiled once, for both)."""
    span_g = np.ascontiguousarray(span_g, dtype=np.float64)
    if span_g.ndim == 3:
        args = (_soa_points(points), np.ascontiguousarray(nodes, dtype=np.float64), span_g,
                np.ascontiguousarray(chord_g, dtype=np.float64), np.ascontiguousarray(port, dtype=np.int64),
                np.ascontiguousarray(star, dtype=np.int64), _core_radius(rc, core))
        kernel = _grid_velocity_sets_product if span_g.shape[0] >= SETS_BY_PRODUCT else _grid_velocity_sets_axpy
        return np.ascontiguousarray(kernel(*args).transpose(0, 2, 1))
    chord = np.ascontiguousarray(chord_g, dtype=np.float64)
    if chord.shape[0] < span_g.shape[0]:  # the bands' layout: a chord row per row edge (the last unused)
        chord = np.concatenate([chord, np.zeros((1,) + chord.shape[1:])])
    return grid_velocity_bands(points, nodes, span_g, chord, (0, len(span_g)), (0, len(points)), port, star, rc, core)


def grid_velocity_bands(points, nodes, span_g, chord_g, edge_ptr, target_ptr, port, star, rc, core="cutoff",
                        plane=None):
    """Velocity (M, 3) [m/s] at points of a different grid for each band of targets: points
    target_ptr[k] to target_ptr[k + 1] see the grid on row edges edge_ptr[k] to edge_ptr[k + 1] of
    the stacked nodes (E, J, 3), span_g (E, T) and chord_g (E, J) (each grid's last chord_g row
    unused), laid out as in `grid_velocity`; with a plane (`reflect_points`) each grid's image too,
    of opposite strength. One parallel pass over every band, BLOCK targets a task."""
    target_ptr = np.asarray(target_ptr, dtype=np.int64)
    n = np.diff(target_ptr)
    per = (n + BLOCK - 1) // BLOCK
    task_band = np.repeat(np.arange(len(n)), per)
    first = np.repeat(np.cumsum(per) - per, per)
    task_i0 = target_ptr[task_band] + (np.arange(len(task_band)) - first) * BLOCK
    task_n = np.minimum(BLOCK, target_ptr[task_band + 1] - task_i0)
    nodes = np.ascontiguousarray(nodes, dtype=np.float64)
    image = nodes if plane is None else reflect_points(nodes, plane)
    out = _grid_velocity_bands(_soa_points(points), nodes, image, plane is not None,
                               np.ascontiguousarray(span_g, dtype=np.float64),
                               np.ascontiguousarray(chord_g, dtype=np.float64), np.asarray(edge_ptr, dtype=np.int64),
                               task_band, task_i0.astype(np.int64), task_n.astype(np.int64),
                               np.ascontiguousarray(port, dtype=np.int64), np.ascontiguousarray(star, dtype=np.int64),
                               _core_radius(rc, core))
    return out.T.copy()


def lattice_grids(grids, g_seg):
    """Per surface (nodes, span_g, chord_g, port, star) of a lattice as vortex grids (`Lattice.ring_grids`,
    nodes in any axes) carrying the net segment strengths g_seg (`vlm.forces.segment_strengths`):
    (S,), or (S, K) for K strength sets (span_g (K, E, T), chord_g (K, E-1, J))."""
    g_seg = np.asarray(g_seg)
    for nodes, span, chord in grids:
        ns = nodes.shape[1] - 1
        if g_seg.ndim == 2:
            k = g_seg.shape[1]
            sg, cg = g_seg[span].T.reshape(k, -1, ns), g_seg[chord].T.reshape(k, -1, ns + 1)
        else:
            sg, cg = g_seg[span].reshape(-1, ns), g_seg[chord].reshape(-1, ns + 1)
        yield nodes, sg, cg, np.arange(ns), np.arange(1, ns + 1)


def lattice_velocity(points, grids, g_seg, rc, core="cutoff", plane=None, image_only=False):
    """Velocity (M, 3) [m/s] at points of a lattice as grids of its unique segments, each carrying the
    net strength g_seg of its rings (`lattice_grids`): half the Biot-Savart evaluations of ring by
    ring, node vectors shared by four segments; g_seg (S, K), K strength sets: (K, M, 3). With a
    plane (`reflect_points`) its image too, reflected with the opposite sense; image_only: the
    image's velocity alone."""
    g_seg = np.asarray(g_seg, dtype=np.float64)
    v = np.zeros(g_seg.shape[1:] + (len(points), 3))
    for nodes, sg, cg, port, star in lattice_grids(grids, g_seg):
        if not image_only:
            v += grid_velocity(points, nodes, sg, cg, port, star, rc, core)
        if plane is not None:
            v -= grid_velocity(points, reflect_points(nodes, plane), sg, cg, port, star, rc, core)
    return v


@njit(inline="always", fastmath=False, cache=True)
def _segment_normalwash(a, b, ax, ay, az, an, bx, by, bz, bn, nx, ny, nz, core, w):
    """w = n . v / (4 pi): normal velocity per unit circulation of the segment from node a to node b at
    a block of targets (their node vectors and normals)."""
    r0x, r0y, r0z = b[0] - a[0], b[1] - a[1], b[2] - a[2]
    l2 = r0x * r0x + r0y * r0y + r0z * r0z
    for i in range(w.shape[0]):
        u, v, ww = _seg(ax[i], ay[i], az[i], an[i], bx[i], by[i], bz[i], bn[i], r0x, r0y, r0z, l2, core)
        w[i] = FOUR_PI_INV * (u * nx[i] + v * ny[i] + ww * nz[i])


@njit(inline="always", cache=True)
def _scatter(s, w, wi, has_image, ptr, col, coef, out, i0):
    """out[col[k], block] += coef[k] (w - wi) (wi the image's; w alone without one) for segment s's entries k."""
    if has_image:
        for i in range(w.shape[0]):
            w[i] -= wi[i]
    for k in range(ptr[s], ptr[s + 1]):
        c = coef[k]
        o = out[col[k]]
        for i in range(w.shape[0]):
            o[i0 + i] += c * w[i]


@njit(**_JIT)
def _grid_normalwash(p, nrm, nodes, image, has_image, port, star, ptr, col, coef, rc, out):
    """out (C, M) += the normal velocity along nrm (3, M) at targets p (3, M) of each segment of a vortex
    grid (`grid_velocity`'s layout; segments numbered spanwise (E, T) then chordwise (E-1, J), row-major)
    of unit strength, minus that of its image (nodes `image`) when has_image, times coef[k] into
    row col[k], k in ptr[s]..ptr[s+1] (CSR by segment).

    Each segment (and its image) is evaluated once per target for every row it adds to (a
    lattice's interior segments belong to two rings), the node vectors shared by its neighbours."""
    m = p.shape[1]
    ne, nj = nodes.shape[0], nodes.shape[1]
    nt = port.shape[0]
    nside = 2 if has_image else 1
    nblk = (m + BLOCK - 1) // BLOCK
    core = _core_constants(rc)
    for blk in prange(nblk):
        i0, nb, px, py, pz, w, wi, _ = _block(p, blk)
        nx = nrm[0, i0:i0 + nb].copy()
        ny = nrm[1, i0:i0 + nb].copy()
        nz = nrm[2, i0:i0 + nb].copy()
        # node vectors (side: grid, image) of the current and previous row edge
        cx, cy, cz, cn, qx, qy, qz, qn = _edge_buffers((2, nj, nb))
        for e in range(ne):
            _edge_vectors(nodes, e, px, py, pz, cx[0], cy[0], cz[0], cn[0])
            if has_image:
                _edge_vectors(image, e, px, py, pz, cx[1], cy[1], cz[1], cn[1])
            for t in range(nt):
                s = e * nt + t
                if ptr[s] == ptr[s + 1]:
                    continue
                a = port[t]
                b = star[t]
                for k in range(nside):
                    g = nodes if k == 0 else image
                    _segment_normalwash(g[e, a], g[e, b], cx[k, a], cy[k, a], cz[k, a], cn[k, a], cx[k, b], cy[k, b],
                                        cz[k, b], cn[k, b], nx, ny, nz, core, w if k == 0 else wi)
                _scatter(s, w, wi, has_image, ptr, col, coef, out, i0)
            if e > 0:
                for j in range(nj):
                    s = ne * nt + (e - 1) * nj + j
                    if ptr[s] == ptr[s + 1]:
                        continue
                    for k in range(nside):
                        g = nodes if k == 0 else image
                        _segment_normalwash(g[e - 1, j], g[e, j], qx[k, j], qy[k, j], qz[k, j], qn[k, j], cx[k, j],
                                            cy[k, j], cz[k, j], cn[k, j], nx, ny, nz, core, w if k == 0 else wi)
                    _scatter(s, w, wi, has_image, ptr, col, coef, out, i0)
            cx, cy, cz, cn, qx, qy, qz, qn = qx, qy, qz, qn, cx, cy, cz, cn  # this edge is the next's previous


def grid_normalwash(points, normals, nodes, port, star, seg, col, coef, out, rc, plane=None):
    """Add to out (C, M) [m/s per unit strength] the normal velocity at points (M, 3) along normals
    (M, 3) of a vortex grid's segments (`grid_velocity`'s layout, numbered spanwise then chordwise),
    with their images in `plane` (`reflect_points`) of opposite strength: segment seg[k] of
    strength coef[k] adds to row col[k] (a ring's column of an influence matrix, or a strength
    set). `out` must be C-contiguous float64; it is changed in place and returned."""
    nodes = np.ascontiguousarray(nodes, dtype=np.float64)
    n_seg = nodes.shape[0] * len(port) + (nodes.shape[0] - 1) * nodes.shape[1]
    seg = np.asarray(seg, dtype=np.int64)
    order = np.argsort(seg, kind="stable")
    ptr = np.searchsorted(seg[order], np.arange(n_seg + 1)).astype(np.int64)
    if not (out.flags.c_contiguous and out.dtype == np.float64):
        raise ValueError("out must be a C-contiguous float64 array")
    image = nodes if plane is None else reflect_points(nodes, plane)
    _grid_normalwash(_soa_points(points), _soa_points(normals), nodes, image, plane is not None,
                     np.ascontiguousarray(port, dtype=np.int64), np.ascontiguousarray(star, dtype=np.int64), ptr,
                     np.ascontiguousarray(np.asarray(col)[order], dtype=np.int64),
                     np.ascontiguousarray(np.asarray(coef, dtype=np.float64)[order]), _core_radius(rc, "cutoff"), out)
    return out


def lattice_normalwash_matrix(points, normals, lattice, grids, rc, plane=None) -> np.ndarray:
    """(N, M): the normal velocity at points (M, 3) along normals (M, 3) of each unit ring of a lattice
    (with its image in `plane` of strength -1), row r for ring r: the transpose of its influence
    matrix, as `ring_normalwash_matrix` with every shared segment evaluated once (its two rings take
    it with their signs), node vectors shared: about 2x faster on a lattice."""
    out = np.zeros((lattice.n_rings, len(points)))
    ring = np.repeat(np.arange(lattice.n_rings), 4)
    seg = lattice.ring_segments.reshape(-1)
    sign = lattice.ring_segment_sign.reshape(-1).astype(np.float64)
    covered = 0
    for nodes, span, chord in grids:
        ns = nodes.shape[1] - 1
        mine = (seg >= span.start) & (seg < chord.stop)
        covered += int(mine.sum())
        grid_normalwash(points, normals, nodes, np.arange(ns), np.arange(1, ns + 1), seg[mine] - span.start,
                        ring[mine], sign[mine], out, rc, plane)
    if covered != len(seg):
        raise ValueError(f"lattice_normalwash_matrix: {len(seg) - covered} ring segments lie in none of the grids")
    return out


def grid_segments(nodes, span_g, chord_g, port, star):
    """The segments (a, b, gamma) of a vortex grid (`grid_velocity`'s layout), spanwise then chordwise."""
    a = np.concatenate([nodes[:, port].reshape(-1, 3), nodes[:-1].reshape(-1, 3)])
    b = np.concatenate([nodes[:, star].reshape(-1, 3), nodes[1:].reshape(-1, 3)])
    g = np.concatenate([np.asarray(span_g).reshape(-1), np.asarray(chord_g).reshape(-1)])
    return a, b, g


def grid_velocity_numpy(points, nodes, span_g, chord_g, port, star, rc, core="cutoff"):
    """numpy twin of `grid_velocity` (through the segment twin)."""
    return segment_velocity_numpy(points, *grid_segments(nodes, span_g, chord_g, port, star), rc, core)


@njit(**_JIT)
def _normalwash_rows(p, nrm, t, ti, has_image, rc):
    """W (R, M): normal velocity at every target of each unit ring (and its image)."""
    m = p.shape[1]
    nr = t.shape[1]
    out = np.zeros((nr, m))
    px = p[0]
    py = p[1]
    pz = p[2]
    nx = nrm[0]
    ny = nrm[1]
    nz = nrm[2]
    core = _core_constants(rc)
    for r in prange(nr):
        # vectorised over targets: the ring's constants are broadcast, the targets contiguous
        o = out[r]
        for side in range(2 if has_image else 1):  # the ring, then its image: one inlined copy of the ring
            q = _ring_constants(t if side == 0 else ti, r)
            f = FOUR_PI_INV if side == 0 else -FOUR_PI_INV
            for i in range(m):
                u, v, w = _ring(px[i], py[i], pz[i], q, core)
                o[i] += f * (u * nx[i] + v * ny[i] + w * nz[i])
    return out


def ring_normalwash_matrix(points, normals, corners, image_corners, column, n_cols, rc):
    """Influence matrix (M, n_cols): normal velocity at points (M, 3) along normals (M, 3).

    Ring r (unit strength, with its image of strength -1 when `image_corners`
    is (R, 4, 3)) adds to column `column[r]`: a wake ring whose strength equals
    a trailing-edge ring's adds to that ring's column (the steady Kutta condition).
    The matrix is returned in Fortran order (LAPACK's), built without a copy.
    """
    rc = _core_radius(rc, "cutoff")
    t = _ring_table(corners)
    has_image = len(image_corners) == len(corners) and len(corners) > 0
    ti = _ring_table(image_corners) if has_image else t
    column = np.asarray(column, dtype=np.int64)
    rows = _normalwash_rows(_soa_points(points), _soa_points(normals), t, ti, has_image, rc)
    direct = min(int(n_cols), len(column))
    if direct == n_cols and np.array_equal(column[:direct], np.arange(direct)):
        at = rows[:direct]
        rest = slice(direct, None)
    else:
        at = np.zeros((int(n_cols), rows.shape[1]))
        rest = slice(0, None)
    idx = column[rest]
    if len(np.unique(idx)) == len(idx):
        at[idx] += rows[rest]  # distinct columns (one wake ring per strip): a plain indexed add
    else:
        np.add.at(at, idx, rows[rest])  # ten times slower, but sums repeated columns
    return at.T


@njit(parallel=True, fastmath=False, cache=True)
def _quadrature_near_correction(p, ptr, idx, a, b, g, t, w, rc):
    """Near field of `vlm.fmm` (3, M): for each target i and its near segments idx[ptr[i]:ptr[i+1]],
    the exact velocity (cutoff core rc) minus that of the segment's Gauss-point charges
    (nodes t, weights w on [-1, 1]) as the FMM sums them (a coincident point dropped).

    Here, not in vlm.fmm, because numba's cache keys a kernel on its own file: a kernel
    elsewhere that inlines `_seg` would keep a stale copy of it after `_seg` changes."""
    m = p.shape[1]
    out = np.zeros((3, m))
    core = _core_constants(rc)
    for i in prange(m):
        px, py, pz = p[0, i], p[1, i], p[2, i]
        su = 0.0
        sv = 0.0
        sw = 0.0
        for k in range(ptr[i], ptr[i + 1]):
            s = idx[k]
            ax, ay, az = a[0, s], a[1, s], a[2, s]
            bx, by, bz = b[0, s], b[1, s], b[2, s]
            r0x, r0y, r0z = bx - ax, by - ay, bz - az
            l2 = r0x * r0x + r0y * r0y + r0z * r0z
            r1x, r1y, r1z, n1 = _node(px, py, pz, ax, ay, az)
            r2x, r2y, r2z, n2 = _node(px, py, pz, bx, by, bz)
            u, v, ww = _seg(r1x, r1y, r1z, n1, r2x, r2y, r2z, n2, r0x, r0y, r0z, l2, core)
            gs = g[s] * FOUR_PI_INV
            su += gs * u
            sv += gs * v
            sw += gs * ww
            # the quadrature charges alpha = g r0 w_q / 2 at y_q: alpha x (x - y) / (4 pi |x - y|^3)
            for q in range(t.shape[0]):
                f = 0.5 * (1.0 + t[q])
                dx = px - (ax + f * r0x)
                dy = py - (ay + f * r0y)
                dz = pz - (az + f * r0z)
                d2 = dx * dx + dy * dy + dz * dz
                if d2 == 0.0:
                    continue
                c = gs * 0.5 * w[q] / (d2 * math.sqrt(d2))
                su -= c * (r0y * dz - r0z * dy)
                sv -= c * (r0z * dx - r0x * dz)
                sw -= c * (r0x * dy - r0y * dx)
        out[0, i] = su
        out[1, i] = sv
        out[2, i] = sw
    return out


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
        beyond = (np.sum(r0 * r1, axis=-1) < 0) | (np.sum(r0 * r2, axis=-1) > 0)
        aligned = c2 <= ALIGNED * (n1 * n2) ** 2
        bad = ((c2 <= rc * rc * l2) & ~(beyond & ~aligned)) | (n1 <= rc) | (n2 <= rc)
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
