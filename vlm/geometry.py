"""Geometry: lifting surfaces described by sections, and their vortex-ring lattices.

Body axes throughout: x forward, y starboard, z down [m]. A thin lifting
surface is a list of sections (leading-edge point, chord, incidence) from root
to tip; a *mirrored* surface (a wing, a tailplane) is given for y >= 0 and
reflected about y = 0, an unmirrored one (a fin) is used as given.

Lattice layout (Katz & Plotkin, ch. 12): each panel of the surface grid
carries a vortex ring whose leading segment lies on the panel's quarter-chord
line and whose rear segment lies on the next panel's quarter-chord line (a
quarter panel behind the trailing edge for the last row); the collocation point
is at the panel's three-quarter chord, mid-span. Ring corners are ordered
A (front, port), B (front, starboard), C (rear, starboard), D (rear, port) in
the direction of the grid's spanwise index, and the ring circulation Gamma is
right-handed about the ring normal n = (C - A) x (D - B) / |...| (n points down,
+z, on a wing: Gamma > 0 lifts).

Contents
--------
- `Section`, `Surface`: the description of one lifting surface.
- `Reference`: reference area, span, chord and moment point.
- `Lattice`: the assembled rings, collocation points, normals, unique segments
  and trailing-edge data of one or more surfaces.
- `build_lattice(surfaces, reference)`: surfaces -> `Lattice`.
- `delta_wing(...)`, `rectangular_wing(...)`: generators.
- `load_geometry(path, ...)`: a multi-surface geometry from a TOML file
  (format documented in `data/README.md`); `geometry_from_text(text, source, ...)`: the same
  from the file's text (a database's stored geometry).
- `GEOMETRY_SCHEMA`: the keys of every table of a geometry file and the type each takes.
- `spacing(n, kind, cluster)`: panel edges in [0, 1] (`SPACINGS`: uniform, cosine).
"""

from __future__ import annotations

import hashlib
import json
import math
import tomllib
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from frames.files import check_keys

from .errors import GeometryError
from .junctions import check_surfaces

SPACINGS = ("uniform", "cosine")


@dataclass(frozen=True)
class Section:
    """One section of a lifting surface.

    Attributes
    ----------
    leading_edge : (3,) leading-edge point in body axes [m].
    chord : chord length [m] (0 allowed at a sharp tip).
    incidence : rotation of the chord line about the local spanwise axis
        (root -> tip), right-handed [rad]; on a starboard wing panel it is the
        nose-up twist.
    """

    leading_edge: tuple[float, float, float]
    chord: float
    incidence: float = 0.0


@dataclass(frozen=True)
class Surface:
    """A thin lifting surface: sections from root to tip and its panelling.

    Attributes
    ----------
    name : label used in messages and outputs.
    sections : at least two `Section` from root to tip.
    n_chord : chordwise panels.
    n_span : panels per segment between consecutive sections, on one side
        for a mirrored surface (an int applies to every segment).
    chord_spacing, span_spacing : "uniform" or "cosine". Cosine chordwise
        spacing clusters at the leading and trailing edges; spanwise, a segment
        clusters at both of its ends, except at the symmetry plane of a
        mirrored surface (so a one-segment mirrored wing gets full-span cosine
        spacing, clustered at the tips).
    mirrored : reflect about y = 0 (sections given with y >= 0).
    dihedral : rotation of the sections about the x axis through the root
        leading edge, tips up for positive values [rad] (mirrored surfaces).
    sharp_leading_edge : whether the leading edge is sharp or rounded; with
        leading-edge separation the suction of a sharp one becomes vortex lift
        (`vlm.forces.suction_analogy`), a rounded one keeps it.
    """

    name: str
    sections: tuple[Section, ...]
    n_chord: int
    n_span: int | tuple[int, ...]
    chord_spacing: str = "cosine"
    span_spacing: str = "cosine"
    mirrored: bool = True
    dihedral: float = 0.0
    sharp_leading_edge: bool = True


@dataclass(frozen=True)
class Reference:
    """Reference quantities of the force and moment coefficients.

    Attributes
    ----------
    S : reference area [m^2].
    b : reference span [m].
    c_ref : reference chord [m].
    c_ref_definition : how c_ref was chosen ("root_chord", "mean_chord S/b", ...).
    moment_point : (3,) point the moments are taken about, body axes [m].
    moment_point_name : its name ("apex", "quarter_chord", "given", ...).
    """

    S: float
    b: float
    c_ref: float
    c_ref_definition: str
    moment_point: tuple[float, float, float]
    moment_point_name: str = "given"

    def __post_init__(self):
        for k in ("S", "b", "c_ref"):
            v = getattr(self, k)
            if not (isinstance(v, (int, float)) and math.isfinite(v) and v > 0):
                raise GeometryError(f"reference {k} must be a finite number > 0, got {v!r}")
        p = np.asarray(self.moment_point, dtype=float)
        if p.shape != (3,) or not np.all(np.isfinite(p)):
            raise GeometryError(f"reference moment point must be 3 finite coordinates [m], got {self.moment_point!r}")

    def with_moment_point(self, point, name="given") -> "Reference":
        p = np.asarray(point, dtype=float)
        if p.shape != (3,) or not np.all(np.isfinite(p)):
            raise GeometryError(f"moment point must be 3 finite coordinates [m], got {point!r}")
        return Reference(self.S, self.b, self.c_ref, self.c_ref_definition, tuple(p), name)

    def as_dict(self) -> dict:
        return {
            "S": self.S,
            "b": self.b,
            "c_ref": self.c_ref,
            "c_ref_definition": self.c_ref_definition,
            "moment_point": list(self.moment_point),
            "moment_point_name": self.moment_point_name,
        }


@dataclass(frozen=True)
class Lattice:
    """Vortex-ring lattice of one or more surfaces (all arrays in body axes, SI).

    Attributes
    ----------
    corners : (N, 4, 3) ring corners A, B, C, D [m].
    collocation : (N, 3) collocation points [m].
    normal : (N, 3) unit panel normals at the collocation points.
    ring_normal : (N, 3) unit ring normals; ring_area : (N,) ring areas [m^2].
    panel_area : (N,) areas of the surface panels [m^2].
    surface : (N,) index of the surface of each ring; chord_index, span_index : (N,).
    seg_a, seg_b : (S, 3) unique lattice segments, start and end [m].
    ring_segments : (N, 4) indices into the unique segments of the ring's
        segments A->B, B->C, C->D, D->A; ring_segment_sign : (N, 4) +1 where
        the ring runs a->b, -1 where it runs b->a.
    shed : (N, 4) bool, True for the rear segment of a trailing-edge ring,
        whose circulation passes into the wake (no bound force on it).
    te_ring : (T,) trailing-edge ring of each wake strip; te_port, te_starboard :
        (T, 3) the strip's rear corners D and C, where the wake leaves the lattice.
    grids : per-surface panel-corner grids, (n_chord+1, n_span+1, 3) each.
    surface_names : names of the surfaces; sharp_leading_edge : per surface.
    reference : default `Reference` of the coefficients.
    reference_points : named points ("apex", "trailing_edge",
        "root_chord_midpoint", "quarter_chord") of the first surface's root chord.
    source_hash : SHA-256 of the geometry description (provenance).
    notes : what the build changed and a user should know (a junction snapped, `vlm.junctions`).
    """

    corners: np.ndarray
    collocation: np.ndarray
    normal: np.ndarray
    ring_normal: np.ndarray
    ring_area: np.ndarray
    panel_area: np.ndarray
    surface: np.ndarray
    chord_index: np.ndarray
    span_index: np.ndarray
    seg_a: np.ndarray
    seg_b: np.ndarray
    ring_segments: np.ndarray
    ring_segment_sign: np.ndarray
    shed: np.ndarray
    te_ring: np.ndarray
    te_port: np.ndarray
    te_starboard: np.ndarray
    grids: tuple
    surface_names: tuple
    sharp_leading_edge: tuple
    reference: Reference
    reference_points: dict = field(default_factory=dict)
    source_hash: str = ""
    surfaces: tuple = ()
    build_args: dict = field(default_factory=dict)
    notes: tuple = ()

    def with_te_offset(self, te_offset: float) -> "Lattice":
        """The same lattice with the trailing-edge rings' rear segment te_offset [m] behind the TE."""
        return build_lattice(self.surfaces, te_offset=te_offset, **self.build_args)

    @property
    def n_rings(self) -> int:
        return self.corners.shape[0]

    @property
    def n_panels(self) -> int:
        return self.corners.shape[0]

    def ring_grids(self):
        """The unique segments as vortex grids, one per surface: [(nodes (nc+1, ns+1, 3), span, chord)], where
        span and chord are the slices of the surface's spanwise segments (row-major (nc+1, ns)) and chordwise
        ones ((nc, ns+1)) in `seg_a`/`seg_b` (the layout of `vlm.kernels.grid_velocity`, strips j -> j+1)."""
        out, off = [], 0
        for g in self.grids:
            nc, ns = g.shape[0] - 1, g.shape[1] - 1
            span = slice(off, off + (nc + 1) * ns)
            chord = slice(span.stop, span.stop + nc * (ns + 1))
            nodes = np.empty((nc + 1, ns + 1, 3))
            nodes[:, :ns] = self.seg_a[span].reshape(nc + 1, ns, 3)
            nodes[:, ns] = self.seg_b[span].reshape(nc + 1, ns, 3)[:, -1]
            out.append((nodes, span, chord))
            off = chord.stop
        return out

    def all_points(self) -> np.ndarray:
        """Every geometric point of the lattice (grid nodes and ring corners), (P, 3) [m]."""
        pts = [g.reshape(-1, 3) for g in self.grids]
        pts.append(self.corners.reshape(-1, 3))
        return np.concatenate(pts, axis=0)

    def point(self, name_or_coords) -> tuple[str, np.ndarray]:
        """Resolve a named reference point or explicit coordinates to (name, (3,) [m])."""
        if isinstance(name_or_coords, str):
            if name_or_coords not in self.reference_points:
                valid = ", ".join(sorted(self.reference_points))
                raise GeometryError(
                    f"unknown point {name_or_coords!r}; valid names: {valid}, or 3 coordinates [m]"
                )
            return name_or_coords, np.array(self.reference_points[name_or_coords], dtype=float)
        p = np.asarray(name_or_coords, dtype=float)
        if p.shape != (3,) or not np.all(np.isfinite(p)):
            raise GeometryError(f"a point must be a name or 3 finite coordinates [m], got {name_or_coords!r}")
        return "given", p


def spacing(n: int, kind: str, cluster: str = "both") -> np.ndarray:
    """Fractions 0..1 of n panels: uniform, or cosine clustered at "both" ends or the "end"."""
    if kind not in SPACINGS:
        raise GeometryError(f"unknown spacing {kind!r}; valid: {', '.join(SPACINGS)}")
    k = np.arange(n + 1) / n
    if kind == "uniform":
        return k
    if cluster == "end":
        return np.sin(0.5 * math.pi * k)
    return 0.5 * (1.0 - np.cos(math.pi * k))


def _rotate(v: np.ndarray, axis: np.ndarray, angle: float) -> np.ndarray:
    """Rodrigues rotation of v about the unit axis by angle [rad], right-handed."""
    c, s = math.cos(angle), math.sin(angle)
    return v * c + np.cross(axis, v) * s + axis * np.dot(axis, v) * (1.0 - c)


def _surface_grid(surf: Surface) -> np.ndarray:
    """Panel-corner grid (n_chord+1, n_span_total+1, 3) of a surface, port to starboard."""
    secs = surf.sections
    if len(secs) < 2:
        raise GeometryError(f"surface {surf.name!r}: needs at least two sections, got {len(secs)}")
    if surf.n_chord < 1:
        raise GeometryError(f"surface {surf.name!r}: n_chord must be >= 1, got {surf.n_chord}")
    n_seg = len(secs) - 1
    n_span = (surf.n_span,) * n_seg if isinstance(surf.n_span, int) else tuple(surf.n_span)
    if len(n_span) != n_seg or any(int(n) < 1 for n in n_span):
        raise GeometryError(
            f"surface {surf.name!r}: n_span must be one positive count or one per segment ({n_seg}), got {surf.n_span!r}"
        )
    le = np.array([s.leading_edge for s in secs], dtype=float)
    chord = np.array([s.chord for s in secs], dtype=float)
    inc = np.array([s.incidence for s in secs], dtype=float)
    if not (np.all(np.isfinite(le)) and np.all(np.isfinite(chord)) and np.all(np.isfinite(inc))):
        raise GeometryError(f"surface {surf.name!r}: non-finite section data")
    if np.any(chord < 0):
        raise GeometryError(f"surface {surf.name!r}: negative chord {chord.min()} m")
    if surf.mirrored:
        if np.any(le[:, 1] < -1e-12):
            raise GeometryError(f"surface {surf.name!r}: a mirrored surface is given for y >= 0")
        if abs(le[0, 1]) > 1e-12:
            raise GeometryError(
                f"surface {surf.name!r}: a mirrored surface must start at y = 0 (root at y = {le[0, 1]} m)"
            )
    if surf.dihedral != 0.0:
        rot = _rotate  # dihedral: rotate about x through the root leading edge, tips up
        le = np.array([le[0] + rot(p - le[0], np.array([1.0, 0, 0]), -surf.dihedral) for p in le])

    # Spanwise axis of each section (y-z projection), for the incidence rotation.
    d = np.diff(le, axis=0)
    d[:, 0] = 0.0
    seg_len = np.linalg.norm(d, axis=1)
    if np.any(seg_len <= 1e-12):
        raise GeometryError(f"surface {surf.name!r}: two consecutive sections at the same span station")
    d /= seg_len[:, None]
    axes = np.empty_like(le)
    axes[0], axes[-1] = d[0], d[-1]
    if surf.mirrored:  # the root turns about the mirror plane's normal: it stays in y = 0
        axes[0] = np.array([0.0, 1.0, 0.0])
    for k in range(1, n_seg):
        a = d[k - 1] + d[k]
        axes[k] = a / np.linalg.norm(a)
    chord_vec = np.array([chord[k] * _rotate(np.array([-1.0, 0, 0]), axes[k], inc[k]) for k in range(len(secs))])

    fc = spacing(surf.n_chord, surf.chord_spacing)
    cols = []
    for k in range(n_seg):
        cluster = "both"
        if surf.mirrored and k == 0:
            cluster = "end"
        eta = spacing(n_span[k], surf.span_spacing, cluster)
        if k > 0:
            eta = eta[1:]
        lead = le[k][None, :] * (1 - eta[:, None]) + le[k + 1][None, :] * eta[:, None]
        cv = chord_vec[k][None, :] * (1 - eta[:, None]) + chord_vec[k + 1][None, :] * eta[:, None]
        cols.append(lead[None, :, :] + fc[:, None, None] * cv[None, :, :])
    grid = np.concatenate(cols, axis=1)
    if surf.mirrored:
        mirror = grid[:, :0:-1, :].copy()
        mirror[..., 1] *= -1.0
        grid = np.concatenate([mirror, grid], axis=1)
    return grid


def _quad_area_normal(a, b, c, d):
    """Area vector 0.5 (c - a) x (d - b) of quadrilaterals a, b, c, d."""
    return 0.5 * np.cross(c - a, d - b)


def build_lattice(surfaces, reference: Reference | None = None, reference_points: dict | None = None,
                  source: dict | None = None, te_offset: float | None = None) -> Lattice:
    """Assemble the vortex-ring lattice of one or more surfaces.

    Parameters
    ----------
    surfaces : sequence of `Surface`.
    reference : coefficients' reference; default: S = sum of the panel areas of
        the first surface, b its span, c_ref = S / b, moments about the root
        leading edge.
    reference_points : extra named points [m]; the first surface's root chord
        gives "apex" (root leading edge), "trailing_edge", "root_chord_midpoint"
        and "quarter_chord".
    source : JSON-serialisable description hashed into `source_hash`.
    te_offset : largest distance [m] of the trailing-edge rings' rear segment
        behind the trailing edge, along the last panel; the segment lies at
        min(te_offset, a quarter of the last panel). Default: a quarter panel
        (Katz & Plotkin's steady lattice). The time-marching solver passes a
        quarter of the step V dt, where the vortex shed during the last step
        lies (Katz & Plotkin sec. 13.8), so steps shorter than the panels keep
        the shed vortex at the trailing edge.

    Raises
    ------
    GeometryError : odd spanwise count on a mirrored surface, zero-area panels,
        non-finite or inconsistent sections, surfaces that cross or nearly meet
        (`vlm.junctions.check_surfaces`).
    """
    surfaces = list(surfaces)
    if not surfaces:
        raise GeometryError("no surfaces given")
    grids = []
    for s in surfaces:
        g = _surface_grid(s)
        if s.mirrored and (g.shape[1] - 1) % 2:
            raise GeometryError(f"surface {s.name!r}: odd spanwise panel count")
        grids.append(g)
    notes = ()
    if len(grids) > 1:  # crossings and near-miss junctions between surfaces, before any ring is made
        pts = np.concatenate([g.reshape(-1, 3) for g in grids])
        grids, notes = check_surfaces([s.name for s in surfaces], grids, float(np.ptp(pts, axis=0).max()))
        notes = tuple(notes)

    corners, colloc, normal, panel_area, surf_idx, ci, si = [], [], [], [], [], [], []
    seg_a, seg_b, ring_segs, ring_sign, shed = [], [], [], [], []
    te_ring, te_port, te_star = [], [], []
    offset = 0
    seg_offset = 0
    for k, (s, g) in enumerate(zip(surfaces, grids)):
        nc, ns = g.shape[0] - 1, g.shape[1] - 1
        # ring corner grid: quarter-chord lines of each panel row, and a quarter
        # panel behind the trailing edge for the last one
        r = np.empty((nc + 1, ns + 1, 3))
        r[:nc] = g[:nc] + 0.25 * (g[1:] - g[:nc])
        last = g[nc] - g[nc - 1]
        if te_offset is None:
            r[nc] = g[nc] + 0.25 * last
        else:
            ln = np.linalg.norm(last, axis=-1, keepdims=True)
            r[nc] = g[nc] + np.minimum(te_offset, 0.25 * ln) * last / np.where(ln > 0, ln, 1.0)
        A = r[:nc, :ns]
        B = r[:nc, 1:]
        C = r[1:, 1:]
        D = r[1:, :ns]
        corners.append(np.stack([A, B, C, D], axis=2).reshape(-1, 4, 3))
        p34_l = g[:nc, :ns] + 0.75 * (g[1:, :ns] - g[:nc, :ns])
        p34_r = g[:nc, 1:] + 0.75 * (g[1:, 1:] - g[:nc, 1:])
        colloc.append((0.5 * (p34_l + p34_r)).reshape(-1, 3))
        pa = _quad_area_normal(g[:nc, :ns], g[:nc, 1:], g[1:, 1:], g[1:, :ns])
        area = np.linalg.norm(pa, axis=-1)
        small = area <= 1e-12 * max(area.max(), 1e-300)
        if area.max() <= 0 or np.any(small):
            i, j = np.argwhere(small)[0] if np.any(small) else (0, 0)
            raise GeometryError(
                f"surface {s.name!r}: zero-area panel at chordwise {i}, spanwise {j} "
                f"(area {area[i, j]:.3e} m^2); check chords and section positions"
            )
        panel_area.append(area.reshape(-1))
        normal.append((pa / area[..., None]).reshape(-1, 3))
        surf_idx.append(np.full(nc * ns, k))
        ii, jj = np.meshgrid(np.arange(nc), np.arange(ns), indexing="ij")
        ci.append(ii.reshape(-1))
        si.append(jj.reshape(-1))

        # unique segments: spanwise ones on each corner row, chordwise ones on each column
        n_sp = (nc + 1) * ns
        sa = r[:, :ns].reshape(-1, 3)
        sb = r[:, 1:].reshape(-1, 3)
        ca = r[:nc, :].reshape(-1, 3)
        cb = r[1:, :].reshape(-1, 3)
        seg_a.append(np.concatenate([sa, ca]))
        seg_b.append(np.concatenate([sb, cb]))

        def span_seg(i, j):
            return seg_offset + i * ns + j

        def chord_seg(i, j):
            return seg_offset + n_sp + i * (ns + 1) + j

        rs = np.empty((nc, ns, 4), dtype=np.int64)
        rs[..., 0] = span_seg(ii, jj)          # A->B, spanwise row i: +
        rs[..., 1] = chord_seg(ii, jj + 1)     # B->C, column j+1: +
        rs[..., 2] = span_seg(ii + 1, jj)      # C->D, row i+1 reversed: -
        rs[..., 3] = chord_seg(ii, jj)         # D->A, column j reversed: -
        sg = np.broadcast_to(np.array([1, 1, -1, -1], dtype=np.int64), (nc, ns, 4)).copy()
        sh = np.zeros((nc, ns, 4), dtype=bool)
        sh[nc - 1, :, 2] = True
        ring_segs.append(rs.reshape(-1, 4))
        ring_sign.append(sg.reshape(-1, 4))
        shed.append(sh.reshape(-1, 4))
        te_ring.append(offset + (nc - 1) * ns + np.arange(ns))
        te_port.append(r[nc, :ns].copy())
        te_star.append(r[nc, 1:].copy())
        offset += nc * ns
        seg_offset += n_sp + nc * (ns + 1)

    corners = np.concatenate(corners)
    area_vec = _quad_area_normal(corners[:, 0], corners[:, 1], corners[:, 2], corners[:, 3])
    ring_area = np.linalg.norm(area_vec, axis=1)
    ring_normal = area_vec / ring_area[:, None]

    g0 = grids[0]
    nc0, ns0 = g0.shape[0] - 1, g0.shape[1] - 1
    j_root = ns0 // 2 if surfaces[0].mirrored else 0
    root_le = g0[0, j_root].copy()
    root_te = g0[nc0, j_root].copy()
    points = {
        "apex": tuple(root_le),
        "trailing_edge": tuple(root_te),
        "root_chord_midpoint": tuple(0.5 * (root_le + root_te)),
        "quarter_chord": tuple(root_le + 0.25 * (root_te - root_le)),
    }
    if reference_points:
        points.update({k: tuple(float(x) for x in v) for k, v in reference_points.items()})
    panel_area = np.concatenate(panel_area)
    surf_idx = np.concatenate(surf_idx)
    if reference is None:
        S = float(panel_area[surf_idx == 0].sum())
        # an unmirrored first surface (a fin, a plate) spans whichever of y and z it extends in
        span = float(np.ptp(g0[..., 1])) if surfaces[0].mirrored else float(max(np.ptp(g0[..., 1]),
                                                                               np.ptp(g0[..., 2])))
        if not span > 0:
            raise GeometryError(f"surface {surfaces[0].name!r} has no span: give a reference (S, b, c_ref)")
        reference = Reference(S, span, S / span, "mean_chord S/b", tuple(root_le), "apex")
    desc = source if source is not None else {"surfaces": [_surface_dict(s) for s in surfaces]}
    h = hashlib.sha256(json.dumps(desc, sort_keys=True, default=str).encode()).hexdigest()
    return Lattice(
        corners=corners,
        collocation=np.concatenate(colloc),
        normal=np.concatenate(normal),
        ring_normal=ring_normal,
        ring_area=ring_area,
        panel_area=panel_area,
        surface=surf_idx,
        chord_index=np.concatenate(ci),
        span_index=np.concatenate(si),
        seg_a=np.concatenate(seg_a),
        seg_b=np.concatenate(seg_b),
        ring_segments=np.concatenate(ring_segs),
        ring_segment_sign=np.concatenate(ring_sign),
        shed=np.concatenate(shed),
        te_ring=np.concatenate(te_ring),
        te_port=np.concatenate(te_port),
        te_starboard=np.concatenate(te_star),
        grids=tuple(grids),
        surface_names=tuple(s.name for s in surfaces),
        sharp_leading_edge=tuple(s.sharp_leading_edge for s in surfaces),
        reference=reference,
        reference_points=points,
        source_hash=h,
        surfaces=tuple(surfaces),
        build_args={"reference": reference, "reference_points": reference_points, "source": desc},
        notes=notes,
    )


def _surface_dict(s: Surface) -> dict:
    return {
        "name": s.name,
        "sections": [[list(x.leading_edge), x.chord, x.incidence] for x in s.sections],
        "n_chord": s.n_chord,
        "n_span": s.n_span,
        "chord_spacing": s.chord_spacing,
        "span_spacing": s.span_spacing,
        "mirrored": s.mirrored,
        "dihedral": s.dihedral,
    }


def _check_counts(n_chord, n_span):
    if int(n_chord) != n_chord or n_chord < 1:
        raise GeometryError(f"n_chord must be a positive integer, got {n_chord!r}")
    if int(n_span) != n_span or n_span < 2:
        raise GeometryError(f"n_span (panels across the whole span) must be an integer >= 2, got {n_span!r}")
    if n_span % 2:
        raise GeometryError(
            f"n_span = {n_span} is odd: the symmetry plane y = 0 must be a panel edge, use an even count"
        )


def _finite_positive(name, value):
    if value is None or not math.isfinite(value) or value <= 0:
        raise GeometryError(f"{name} must be a finite positive number, got {value!r}")


def delta_wing(aspect_ratio: float | None = None, sweep: float | None = None, root_chord: float = 1.0,
               n_chord: int = 16, n_span: int = 32, chord_spacing: str = "cosine",
               span_spacing: str = "cosine", dihedral: float = 0.0) -> Lattice:
    """Flat sharp-edged delta wing with its apex at the origin and pointed tips.

    Give the aspect ratio or the leading-edge sweep [rad]: AR = 4 cot(sweep).
    Span b = AR c_r / 2, area S = b c_r / 2. Coefficients default to the
    delta-wing convention of the Fig. 2 cases: c_ref = root chord, moments
    about the apex; `n_span` counts panels across the whole span (even).
    """
    if (aspect_ratio is None) == (sweep is None):
        raise GeometryError("give exactly one of aspect_ratio and sweep")
    if sweep is not None:
        if not (math.isfinite(sweep) and 0 < sweep < 0.5 * math.pi):
            raise GeometryError(f"leading-edge sweep must lie in (0, 90) deg, got {math.degrees(sweep)} deg")
        aspect_ratio = 4.0 / math.tan(sweep)
    _finite_positive("aspect_ratio", aspect_ratio)
    _finite_positive("root_chord", root_chord)
    _check_counts(n_chord, n_span)
    semi = 0.25 * aspect_ratio * root_chord
    surf = Surface(
        name="delta",
        sections=(Section((0.0, 0.0, 0.0), root_chord), Section((-root_chord, semi, 0.0), 0.0)),
        n_chord=int(n_chord),
        n_span=int(n_span) // 2,
        chord_spacing=chord_spacing,
        span_spacing=span_spacing,
        mirrored=True,
        dihedral=dihedral,
    )
    S = semi * root_chord
    ref = Reference(S, 2 * semi, root_chord, "root_chord", (0.0, 0.0, 0.0), "apex")
    src = {"generator": "delta_wing", "aspect_ratio": aspect_ratio, "root_chord": root_chord,
           "n_chord": n_chord, "n_span": n_span, "chord_spacing": chord_spacing,
           "span_spacing": span_spacing, "dihedral": dihedral}
    return build_lattice([surf], ref, source=src)


def rectangular_wing(aspect_ratio: float = 6.0, chord: float = 1.0, n_chord: int = 8, n_span: int = 32,
                     chord_spacing: str = "cosine", span_spacing: str = "cosine",
                     dihedral: float = 0.0) -> Lattice:
    """Flat rectangular wing, leading edge on the y axis, span b = AR c.

    Coefficients: c_ref = chord, moments about the root quarter-chord point.
    """
    _finite_positive("aspect_ratio", aspect_ratio)
    _finite_positive("chord", chord)
    _check_counts(n_chord, n_span)
    semi = 0.5 * aspect_ratio * chord
    surf = Surface(
        name="wing",
        sections=(Section((0.0, 0.0, 0.0), chord), Section((0.0, semi, 0.0), chord)),
        n_chord=int(n_chord),
        n_span=int(n_span) // 2,
        chord_spacing=chord_spacing,
        span_spacing=span_spacing,
        mirrored=True,
        dihedral=dihedral,
    )
    ref = Reference(2 * semi * chord, 2 * semi, chord, "chord", (-0.25 * chord, 0.0, 0.0), "quarter_chord")
    src = {"generator": "rectangular_wing", "aspect_ratio": aspect_ratio, "chord": chord,
           "n_chord": n_chord, "n_span": n_span, "chord_spacing": chord_spacing,
           "span_spacing": span_spacing, "dihedral": dihedral}
    return build_lattice([surf], ref, source=src)


def _why(exc) -> str:
    return f"missing key {exc}" if isinstance(exc, KeyError) else str(exc)


#: the keys of every table of a geometry file and the type each takes (data/README.md)
GEOMETRY_SCHEMA = {
    # mass, propulsion, drag, controls: a vehicle file's flight data, checked by flightsim.vehicle;
    # database: what its database samples, checked by pipelines.regen
    "top": {"name": "string", "reference": "table", "points": "table", "surface": "array of tables",
            "mass": "table", "propulsion": "table", "drag": "table", "controls": "table",
            "database": "table"},
    "reference": {"S": "number", "b": "number", "c_ref": "number", "c_ref_definition": "string",
                  "moment_point": "3 numbers", "moment_point_name": "string"},
    "surface": {"name": "string", "mirrored": "boolean", "n_chord": "integer", "n_span": "integer or list of integers",
                "chord_spacing": "string", "span_spacing": "string", "dihedral_deg": "number",
                "sharp_leading_edge": "boolean", "section": "array of tables"},
    "section": {"leading_edge": "3 numbers", "chord": "number", "incidence_deg": "number"},
}


def _is(value, kind: str) -> bool:
    number = isinstance(value, (int, float)) and not isinstance(value, bool)
    return {"string": isinstance(value, str), "table": isinstance(value, dict),
            "array of tables": isinstance(value, list) and all(isinstance(v, dict) for v in value),
            "number": number, "boolean": isinstance(value, bool),
            "integer": isinstance(value, int) and not isinstance(value, bool),
            "integer or list of integers": (isinstance(value, int) and not isinstance(value, bool)) or (
                isinstance(value, list) and bool(value) and all(isinstance(v, int) and not isinstance(v, bool)
                                                                for v in value)),
            "3 numbers": isinstance(value, list) and len(value) == 3 and all(
                isinstance(v, (int, float)) and not isinstance(v, bool) for v in value)}[kind]


def _check_table(path, where: str, table: dict, schema: str):
    """Refuse an unknown key (with the closest known one) or a value of the wrong type."""
    check_keys(path, where, table, GEOMETRY_SCHEMA[schema], _is, GeometryError)


def load_geometry(path, n_chord: int | None = None, n_span: int | None = None,
                  spacing_override: str | None = None, refine: float = 1.0) -> Lattice:
    """Multi-surface geometry from a TOML file (format: data/README.md).

    Every table is checked against `GEOMETRY_SCHEMA`: an unknown key (a typo such as
    n_chrod, or [[surfaces]] for [[surface]]) or a value of the wrong type (a string for a
    boolean, a float for a count) is refused naming the file, table, key, what was found and
    what is allowed. `n_chord` and `n_span` (per segment, one side) override every surface's
    counts when given, to refine or coarsen a geometry file uniformly; `refine` multiplies the
    file's own counts instead (rounded, at least 1: a lattice convergence study).
    """
    path = Path(path)
    try:
        text = path.read_text()
    except OSError as exc:
        raise GeometryError(f"{path}: cannot read geometry: {exc}") from exc
    return geometry_from_text(text, path, n_chord, n_span, spacing_override, refine)


def geometry_from_text(text: str, source="geometry", n_chord: int | None = None, n_span: int | None = None,
                       spacing_override: str | None = None, refine: float = 1.0) -> Lattice:
    """The lattice of a geometry file's text (`load_geometry`; `source` names it in errors and
    in the lattice's source: a path or a label). The vehicle tables of the text ([mass],
    [propulsion], [drag], [controls]) and its [database] table are allowed and left to their
    readers (`flightsim.vehicle`, `pipelines.regen`)."""
    path = Path(str(source))
    if not (math.isfinite(refine) and refine > 0):
        raise GeometryError(f"refine must be finite and > 0, got {refine!r}")

    def scaled(n):
        return max(1, int(round(n * refine)))
    try:
        doc = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise GeometryError(f"{path}: cannot read geometry: {exc}") from exc
    _check_table(path, "top level", doc, "top")
    if "reference" in doc:
        _check_table(path, "[reference]", doc["reference"], "reference")
    for pname, pval in doc.get("points", {}).items():
        if not _is(pval, "3 numbers"):
            raise GeometryError(f"{path}: [points]: {pname} must be 3 numbers, found {pval!r}")
    surfaces = []
    for k, sd in enumerate(doc.get("surface", [])):
        name = sd.get("name", f"surface{k}")
        _check_table(path, f"surface {name!r}", sd, "surface")
        for j, sec in enumerate(sd.get("section", [])):
            _check_table(path, f"surface {name!r} section {j + 1}", sec, "section")
        try:
            sections = tuple(
                Section(tuple(float(x) for x in sec["leading_edge"]), float(sec["chord"]),
                        math.radians(float(sec.get("incidence_deg", 0.0))))
                for sec in sd["section"]
            )
            surfaces.append(Surface(
                name=name,
                sections=sections,
                n_chord=int(n_chord or scaled(sd.get("n_chord", 8))),
                n_span=int(n_span) if n_span else (
                    tuple(scaled(n) for n in sd["n_span"]) if isinstance(sd.get("n_span", 8), list)
                    else scaled(sd.get("n_span", 8))),
                chord_spacing=spacing_override or sd.get("chord_spacing", "cosine"),
                span_spacing=spacing_override or sd.get("span_spacing", "cosine"),
                mirrored=sd.get("mirrored", True),
                dihedral=math.radians(float(sd.get("dihedral_deg", 0.0))),
                sharp_leading_edge=sd.get("sharp_leading_edge", True),
            ))
        except (KeyError, TypeError, ValueError) as exc:
            raise GeometryError(f"{path}: surface {name!r}: {_why(exc)}") from exc
    if not surfaces:
        raise GeometryError(f"{path}: no [[surface]] tables")
    ref = None
    if "reference" in doc:
        r = doc["reference"]
        try:
            ref = Reference(float(r["S"]), float(r["b"]), float(r["c_ref"]), str(r.get("c_ref_definition", "given")),
                            tuple(float(x) for x in r["moment_point"]), str(r.get("moment_point_name", "given")))
        except (KeyError, TypeError, ValueError) as exc:
            raise GeometryError(f"{path}: [reference]: {_why(exc)}") from exc
    pts = {k: v for k, v in doc.get("points", {}).items()}
    return build_lattice(surfaces, ref, pts, source={"file": path.name, "doc": doc,
                                                     "n_chord": n_chord, "n_span": n_span, "refine": refine})
