"""A plain numba ring kernel: the baseline the production influence kernel is measured against.

The simplest correct influence-matrix kernel one would write from Katz &
Plotkin (eq. 10.115, their ring of four segments), with no tricks: every
segment takes its own end-point norms and three divisions, the core cutoff is
an `if` (with <=, so that the zero-length segment at a pointed tip gives zero, not 0/0), strict IEEE arithmetic (no fastmath). Two loop forms:

- `plain_matrix`: rings outer (prange), targets inner, the ring's corners read
  into locals before the target loop (what lets LLVM vectorise over targets);
- `naive_matrix`: the same with the corners read inside the target loop, as
  code is first written; LLVM then keeps the loop scalar.

The benchmark takes the faster of the two as the reference. Both return the
normal-velocity matrix W (R, M) of unit rings minus their images, as
`vlm.kernels._normalwash_rows` does.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit, prange

FOUR_PI_INV = 1.0 / (4.0 * math.pi)


@njit(inline="always", cache=True)
def segment(px, py, pz, ax, ay, az, bx, by, bz, rc):
    """Velocity at P of the unit segment A -> B (K&P eq. 10.115), zero inside the core."""
    r1x, r1y, r1z = px - ax, py - ay, pz - az
    r2x, r2y, r2z = px - bx, py - by, pz - bz
    cx = r1y * r2z - r1z * r2y
    cy = r1z * r2x - r1x * r2z
    cz = r1x * r2y - r1y * r2x
    c2 = cx * cx + cy * cy + cz * cz
    n1 = math.sqrt(r1x * r1x + r1y * r1y + r1z * r1z)
    n2 = math.sqrt(r2x * r2x + r2y * r2y + r2z * r2z)
    r0x, r0y, r0z = bx - ax, by - ay, bz - az
    if n1 <= rc or n2 <= rc or c2 <= rc * rc * (r0x * r0x + r0y * r0y + r0z * r0z):
        return 0.0, 0.0, 0.0
    k = FOUR_PI_INV / c2 * ((r0x * r1x + r0y * r1y + r0z * r1z) / n1 - (r0x * r2x + r0y * r2y + r0z * r2z) / n2)
    return k * cx, k * cy, k * cz


@njit(inline="always", cache=True)
def ring(px, py, pz, a0, a1, a2, b0, b1, b2, c0, c1, c2, d0, d1, d2, rc):
    u1, v1, w1 = segment(px, py, pz, a0, a1, a2, b0, b1, b2, rc)
    u2, v2, w2 = segment(px, py, pz, b0, b1, b2, c0, c1, c2, rc)
    u3, v3, w3 = segment(px, py, pz, c0, c1, c2, d0, d1, d2, rc)
    u4, v4, w4 = segment(px, py, pz, d0, d1, d2, a0, a1, a2, rc)
    return u1 + u2 + u3 + u4, v1 + v2 + v3 + v4, w1 + w2 + w3 + w4


@njit(parallel=True, cache=True)
def plain_matrix(p, nrm, c, ci, rc):
    """W (R, M) for targets p, normals nrm (3, M) and ring corners c, images ci (12, R)."""
    m = p.shape[1]
    nr = c.shape[1]
    out = np.zeros((nr, m))
    for r in prange(nr):
        for img in range(2):
            cc = c if img == 0 else ci
            sg = 1.0 if img == 0 else -1.0
            a0, a1, a2, b0, b1, b2 = cc[0, r], cc[1, r], cc[2, r], cc[3, r], cc[4, r], cc[5, r]
            c0, c1, c2, d0, d1, d2 = cc[6, r], cc[7, r], cc[8, r], cc[9, r], cc[10, r], cc[11, r]
            for i in range(m):
                u, v, w = ring(p[0, i], p[1, i], p[2, i], a0, a1, a2, b0, b1, b2, c0, c1, c2, d0, d1, d2, rc)
                out[r, i] += sg * (u * nrm[0, i] + v * nrm[1, i] + w * nrm[2, i])
    return out


@njit(parallel=True, cache=True)
def naive_matrix(p, nrm, c, ci, rc):
    """`plain_matrix` with the corners read inside the target loop."""
    m = p.shape[1]
    nr = c.shape[1]
    out = np.zeros((nr, m))
    for r in prange(nr):
        for img in range(2):
            cc = c if img == 0 else ci
            sg = 1.0 if img == 0 else -1.0
            for i in range(m):
                u, v, w = ring(p[0, i], p[1, i], p[2, i], cc[0, r], cc[1, r], cc[2, r], cc[3, r], cc[4, r], cc[5, r],
                               cc[6, r], cc[7, r], cc[8, r], cc[9, r], cc[10, r], cc[11, r], rc)
                out[r, i] += sg * (u * nrm[0, i] + v * nrm[1, i] + w * nrm[2, i])
    return out


def corner_rows(corners):
    """(R, 4, 3) ring corners -> (12, R) rows A.x, A.y, A.z, B.x, ..., D.z."""
    return np.ascontiguousarray(np.asarray(corners, dtype=np.float64).reshape(-1, 12).T)
