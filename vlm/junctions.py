"""Sanity of a multi-surface geometry: surfaces that cross, and junctions that almost meet.

A vortex lattice represents each surface by its own rings; two surfaces may share
an edge (a fin under a T-tail, a wing root on a fuselage line), but

- two surfaces that pass through each other give nonsense (two crossing plates:
  CL 7553), and
- an edge that stops a little short of another surface puts two vortex lines a
  small distance apart, whose mutual induction is huge: the fin of
  `data/lippisch_wig.toml` lowered 0.1 / 1 / 10 mm below its T-tail gave CL
  -2.87 / 0.003 / 0.290 against 0.319 joined.

`check_surfaces(names, grids, extent)` refuses both before any solve (GeometryError naming
the two surfaces and the place), and snaps a junction that misses by less than
`SNAP` x the lattice's extent (round-off in a geometry file) onto the other
surface, saying so in the returned notes.

A *gap* is a grid node on the boundary of one surface at a distance d from a grid line of
another with 0 < d < GAP x the smaller median grid-segment length of the two: closer than a
fraction of a panel, farther than round-off.
"""

from __future__ import annotations

import numpy as np

from .errors import GeometryError

#: a junction missing by less than SNAP x the lattice extent is snapped (round-off)
SNAP = 1e-7
#: a boundary node closer than GAP x the panel size to another surface, and not on it, is a gap
GAP = 0.5
#: barycentric and segment-parameter margin of a crossing (touching along an edge is not one)
_EDGE = 1e-6


def _boundary_nodes(g: np.ndarray) -> np.ndarray:
    """Indices (k, 2) of the grid nodes on the boundary of a (nc+1, ns+1, 3) grid."""
    nc, ns = g.shape[0] - 1, g.shape[1] - 1
    idx = {(i, j) for i in range(nc + 1) for j in (0, ns)} | {(i, j) for i in (0, nc) for j in range(ns + 1)}
    return np.array(sorted(idx), dtype=np.int64)


def _grid_segments(g: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Every grid line segment (chordwise and spanwise) of a grid: starts, ends (S, 3)."""
    a = np.concatenate([g[:-1, :].reshape(-1, 3), g[:, :-1].reshape(-1, 3)])
    b = np.concatenate([g[1:, :].reshape(-1, 3), g[:, 1:].reshape(-1, 3)])
    return a, b


def _triangles(g: np.ndarray) -> np.ndarray:
    """(T, 3, 3) two triangles per panel of a grid."""
    p00, p01, p11, p10 = g[:-1, :-1], g[:-1, 1:], g[1:, 1:], g[1:, :-1]
    t1 = np.stack([p00, p01, p11], axis=-2).reshape(-1, 3, 3)
    t2 = np.stack([p00, p11, p10], axis=-2).reshape(-1, 3, 3)
    return np.concatenate([t1, t2])


def _point_segment(p: np.ndarray, a: np.ndarray, b: np.ndarray):
    """Distances (P, S) of points to segments and the nearest points (P, S, 3)."""
    ab = b - a
    ll = np.einsum("sk,sk->s", ab, ab)
    t = np.einsum("psk,sk->ps", p[:, None, :] - a[None], ab) / np.where(ll > 0, ll, 1.0)
    t = np.clip(t, 0.0, 1.0)
    q = a[None] + t[..., None] * ab[None]
    return np.linalg.norm(p[:, None, :] - q, axis=-1), q


def _centroid_lines(g: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Segments joining the centres of neighbouring panels (they cross a grid line mid-way, so
    a crossing along another surface's grid line is not missed): starts, ends (S, 3)."""
    c = 0.25 * (g[:-1, :-1] + g[:-1, 1:] + g[1:, 1:] + g[1:, :-1])
    a = np.concatenate([c[:-1, :].reshape(-1, 3), c[:, :-1].reshape(-1, 3)])
    b = np.concatenate([c[1:, :].reshape(-1, 3), c[:, 1:].reshape(-1, 3)])
    return a, b


def _boundary_segments(g: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    sides = [g[0, :], g[-1, :], g[:, 0], g[:, -1]]
    return (np.concatenate([x[:-1] for x in sides]), np.concatenate([x[1:] for x in sides]))


def _crossing(a: np.ndarray, b: np.ndarray, grid: np.ndarray, tol: float):
    """A point where a segment (a, b) passes through the surface of `grid` away from its
    boundary (farther than tol), or None. A segment in the surface's plane or ending on it is
    not a crossing; nor is one meeting the surface's boundary (a shared edge, a T junction)."""
    tri = _triangles(grid)
    ba, bb = _boundary_segments(grid)
    step = max(1, 2_000_000 // max(tri.shape[0], 1))  # bounded memory: segments in chunks
    v0, e1, e2 = tri[:, 0], tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0]
    area = np.linalg.norm(np.cross(e1, e2), axis=1)
    for s0 in range(0, a.shape[0], step):
        sa, sb = a[s0:s0 + step], b[s0:s0 + step]
        d = sb - sa                                                    # (S, 3)
        pvec = np.cross(d[:, None, :], e2[None])                       # (S, T, 3)
        det = np.einsum("tk,stk->st", e1, pvec)
        ok = np.abs(det) > 1e-9 * np.linalg.norm(d, axis=1)[:, None] * np.maximum(area, 1e-300)[None]
        inv = np.where(ok, 1.0 / np.where(ok, det, 1.0), 0.0)
        tvec = sa[:, None, :] - v0[None]
        u = np.einsum("stk,stk->st", tvec, pvec) * inv
        qvec = np.cross(tvec, e1[None])
        v = np.einsum("sk,stk->st", d, qvec) * inv
        t = np.einsum("tk,stk->st", e2, qvec) * inv
        # triangle edges included (an interior grid line of the surface is inside it)
        hit = ok & (u >= -_EDGE) & (v >= -_EDGE) & (u + v <= 1.0 + _EDGE) & (t > _EDGE) & (t < 1.0 - _EDGE)
        for s, k in np.argwhere(hit):
            p = sa[s] + t[s, k] * d[s]
            if _point_segment(p[None], ba, bb)[0].min() > tol:
                return p
    return None


def _boxes_overlap(g1, g2, pad) -> bool:
    lo1, hi1 = g1.reshape(-1, 3).min(0) - pad, g1.reshape(-1, 3).max(0) + pad
    lo2, hi2 = g2.reshape(-1, 3).min(0), g2.reshape(-1, 3).max(0)
    return bool(np.all(lo1 <= hi2) and np.all(lo2 <= hi1))


def _median_segment(g) -> float:
    a, b = _grid_segments(g)
    ln = np.linalg.norm(b - a, axis=1)
    return float(np.median(ln[ln > 0])) if np.any(ln > 0) else 0.0


def check_surfaces(names, grids, extent: float) -> tuple[list, list[str]]:
    """Grids (with round-off junctions snapped) and notes; GeometryError on a crossing or a gap.

    names : surface names; grids : (nc+1, ns+1, 3) panel-corner grids [m]; extent : size of the
    lattice [m] (the snapping tolerance is SNAP x extent)."""
    grids = [np.array(g, dtype=float, copy=True) for g in grids]
    notes: list[str] = []
    snap = SNAP * extent
    for k in range(len(grids)):
        for m in range(k + 1, len(grids)):
            gap = GAP * min(_median_segment(grids[k]), _median_segment(grids[m]))
            if not _boxes_overlap(grids[k], grids[m], gap):
                continue
            # crossings first: a grid line or a line of panel centres of one surface through the
            # other away from its boundary, both ways
            for s1, s2 in ((k, m), (m, k)):
                lines = [_grid_segments(grids[s1]), _centroid_lines(grids[s1])]
                a = np.concatenate([x[0] for x in lines])
                b = np.concatenate([x[1] for x in lines])
                p = _crossing(a, b, grids[s2], snap)
                if p is not None:
                    raise GeometryError(
                        f"surfaces {names[s1]!r} and {names[s2]!r} cross each other at "
                        f"({p[0]:.6g}, {p[1]:.6g}, {p[2]:.6g}) m: surfaces may share an edge, not pass "
                        "through each other")
            # then gaps: boundary nodes of one surface near a grid line of the other, both ways
            for s1, s2 in ((k, m), (m, k)):
                g1 = grids[s1]
                bn = _boundary_nodes(g1)
                pts = g1[bn[:, 0], bn[:, 1]]
                a, b = _grid_segments(grids[s2])
                dist, near = _point_segment(pts, a, b)
                j = np.argmin(dist, axis=1)
                dmin = dist[np.arange(pts.shape[0]), j]
                close = np.flatnonzero((dmin > 0) & (dmin < gap))
                wide = close[dmin[close] > snap]
                if wide.size:
                    q = wide[np.argmin(dmin[wide])]
                    p = pts[q]
                    raise GeometryError(
                        f"surfaces {names[s1]!r} and {names[s2]!r}: edges {dmin[q]:.3g} m apart at "
                        f"({p[0]:.6g}, {p[1]:.6g}, {p[2]:.6g}) m, closer than {GAP:g} panel ({gap:.3g} m) "
                        "without meeting: join them (give the same points) or move them apart")
                if close.size:
                    for q in close:
                        g1[bn[q, 0], bn[q, 1]] = near[q, j[q]]
                    p = pts[close[0]]
                    notes.append(f"junction of surfaces {names[s1]!r} and {names[s2]!r}: {close.size} node(s) "
                                 f"near ({p[0]:.6g}, {p[1]:.6g}, {p[2]:.6g}) m snapped onto {names[s2]!r} by up "
                                 f"to {dmin[close].max():.3g} m")
    return grids, notes
