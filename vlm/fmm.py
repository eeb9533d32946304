"""Velocities of many vortex segments by a fast multipole method: far field by FMM, near field direct.

A segment A -> B of circulation Gamma induces (Biot-Savart, the singular law
outside the core)

    u(x) = 1/(4 pi) int_A^B Gamma dl x (x - y) / |x - y|^3
         = curl psi(x),  psi(x) = int Gamma dl / (4 pi |x - y|),

so the velocity of a segment set is the curl of a vector potential whose three
components are Laplace potentials. Gauss-Legendre quadrature of order
`GAUSS_ORDER` along each segment turns the segments into point charges
alpha_k = Gamma (B - A) w_k / 2 (one per component) at the Gauss points; the
Flatiron Institute's FMM (`fmm3dpy.lfmm3d`, three densities, gradients at the
targets) sums them, and u = curl psi from the gradients.

The quadrature is accurate only away from a segment. For a target at a
distance d from the midpoint of a segment of length l (on the segment's
axis, the worst case), the n-point rule's error falls like rho^(-2n) with
rho = 2d/l + sqrt((2d/l)^2 - 1), the Bernstein ellipse through the target:
at d = `near_factor` l = 3 l, rho = 11.9 and the 4-point rule is within
about 3e-9 of the segment's own velocity. Every (target, segment) pair
closer than that is corrected exactly: the quadrature's contribution, as the
FMM computed it, is taken away and the exact cutoff-core Biot-Savart of
`vlm.kernels` put in (pairs found with scipy's k-d tree). Segments longer
than `max_length` are first split into equal pieces, so that one 30-chord
starting-wake segment does not make every point near it a near pair.

The result equals `vlm.kernels.segment_velocity` (cutoff core) to the FMM
tolerance, because that core is a capsule around each segment: beyond 3
lengths the direct kernel follows the singular law too.

Contents
--------
- `segment_velocity_fmm(points, seg_a, seg_b, gamma, rc, tol, near_factor, max_length)`
- `FMM_DEFAULTS`: tolerance and near-field factor (those of `UnsteadySettings`).
- `split_segments(seg_a, seg_b, gamma, max_length)`: segments cut into pieces of at most max_length.

Speed: `benchmarks/bench_free_wake.py` against the direct sums on the machine it runs on; on
2 cores the FMM of fmm3dpy's wheel did not pay below 3e4 wake panels, hence the time march leaves
it off by default (docs/notes/free-wake-far-field.md).
"""

from __future__ import annotations

import math

import numpy as np
from scipy.spatial import cKDTree

from .kernels import _quadrature_near_correction

GAUSS_ORDER = 4
_T, _W = np.polynomial.legendre.leggauss(GAUSS_ORDER)
FMM_DEFAULTS = {"tol": 1e-8, "near_factor": 3.0}


def fmm3d():
    """The fmm3dpy module, or an ImportError that says how to install it."""
    try:
        import fmm3dpy
    except ImportError as exc:  # pragma: no cover - depends on the environment
        raise ImportError("the FMM far field needs fmm3dpy (pip install fmm3dpy, or the project's 'fmm' extra)") \
            from exc
    return fmm3dpy


def split_segments(seg_a, seg_b, gamma, max_length):
    """Segments longer than max_length [m] cut into equal pieces no longer than it (same circulation)."""
    a, b, g = (np.asarray(x, float) for x in (seg_a, seg_b, gamma))
    if max_length is None or len(a) == 0:
        return a, b, g
    pieces = np.maximum(1, np.ceil(np.linalg.norm(b - a, axis=1) / max_length)).astype(np.int64)
    if np.all(pieces == 1):
        return a, b, g
    seg = np.repeat(np.arange(len(a)), pieces)
    k = np.arange(len(seg)) - np.repeat(np.cumsum(pieces) - pieces, pieces)
    f0 = (k / pieces[seg])[:, None]
    f1 = ((k + 1) / pieces[seg])[:, None]
    d = (b - a)[seg]
    return a[seg] + f0 * d, a[seg] + f1 * d, g[seg]


def _near_pairs(points, a, b, near_factor):
    """(ptr, idx): CSR rows per target of the segments whose midpoint lies within near_factor x length.

    Segments are grouped by length in octaves, one k-d tree each, so that the search radius fits
    the group."""
    mid = 0.5 * (a + b)
    length = np.linalg.norm(b - a, axis=1)
    tree_p = cKDTree(points)
    rows, cols = [], []
    positive = length > 0
    if np.any(positive):
        octave = np.floor(np.log2(np.where(positive, length, 1.0) / length[positive].min())).astype(np.int64)
        for o in np.unique(octave[positive]):
            sel = np.flatnonzero(positive & (octave == o))
            radius = near_factor * length[sel].max()
            pairs = tree_p.sparse_distance_matrix(cKDTree(mid[sel]), radius, output_type="ndarray")
            i, j = pairs["i"], sel[pairs["j"]]
            keep = pairs["v"] < near_factor * length[j]
            rows.append(i[keep])
            cols.append(j[keep])
    rows = np.concatenate(rows) if rows else np.zeros(0, np.int64)
    cols = np.concatenate(cols) if cols else np.zeros(0, np.int64)
    order = np.argsort(rows, kind="stable")
    ptr = np.zeros(len(points) + 1, np.int64)
    np.add.at(ptr, rows + 1, 1)
    return np.cumsum(ptr), cols[order].astype(np.int64)


def segment_velocity_fmm(points, seg_a, seg_b, gamma, rc, tol=FMM_DEFAULTS["tol"],
                         near_factor=FMM_DEFAULTS["near_factor"], max_length=None):
    """Velocity (M, 3) [m/s] at points (M, 3) of segments seg_a -> seg_b (K, 3) of circulation gamma (K,),
    cutoff core rc [m]: `vlm.kernels.segment_velocity` by FMM far field and direct near field.

    tol : the FMM's requested precision (fmm3dpy eps); near_factor : pairs closer than this many
    segment lengths (target to the segment's midpoint) are summed exactly; max_length [m]: longer
    segments are split first (None: no split).
    """
    pts = np.ascontiguousarray(np.asarray(points, float).reshape(-1, 3))
    a, b, g = split_segments(seg_a, seg_b, gamma, max_length)
    if len(pts) == 0 or len(a) == 0:
        return np.zeros((len(pts), 3))
    if not (math.isfinite(tol) and 0 < tol < 1e-2):
        raise ValueError(f"FMM tolerance must lie in (0, 1e-2), got {tol!r}")
    if not (math.isfinite(near_factor) and near_factor >= 1.5):
        raise ValueError(f"near_factor must be >= 1.5 segment lengths, got {near_factor!r}")
    r0 = b - a
    f = 0.5 * (1.0 + _T)
    y = (a[:, None, :] + f[None, :, None] * r0[:, None, :]).reshape(-1, 3)
    alpha = (g[:, None, None] * r0[:, None, :] * (0.5 * _W)[None, :, None]).reshape(-1, 3)
    out = fmm3d().lfmm3d(eps=tol, sources=np.ascontiguousarray(y.T), charges=np.ascontiguousarray(alpha.T),
                          targets=np.ascontiguousarray(pts.T), pgt=2, nd=3)
    gr = out.gradtarg  # (3 densities, 3 derivatives, M): d psi_d / d x_j
    u = np.stack([gr[2, 1] - gr[1, 2], gr[0, 2] - gr[2, 0], gr[1, 0] - gr[0, 1]], axis=1)
    ptr, idx = _near_pairs(pts, a, b, near_factor)
    u += _quadrature_near_correction(np.ascontiguousarray(pts.T), ptr, idx, np.ascontiguousarray(a.T),
                                     np.ascontiguousarray(b.T), g, _T, _W, float(rc)).T
    return u
