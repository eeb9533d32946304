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
  from the file's text (a database's stored geometry); `parse_toml(text, path)`: the TOML
  document, its syntax or nesting refused naming the file.
- `GEOMETRY_SCHEMA`: the keys of every table of a geometry file and the type each takes.
- `spacing(n, kind, cluster)`: panel edges in [0, 1] (`SPACINGS`: uniform, cosine).
- `has_camber(surface)`, `cambered_normals(grid, normal, slope)`: cambered sections (mean lines of
  `vlm.camber`): the mean line's normals of the boundary condition.
- `check_folds(name, grid)`: a surface that folds back onto itself or passes through itself
  (`FOLD`), refused; `lattice_rings(surfaces)`: the ring count of surfaces before any is built.

What cannot be right is refused by name (`GeometryError` naming the file, the surface, the section
or key, and the reason), before any large array is built: counts that are not whole numbers >= 1;
incidences beyond +-90 deg and dihedrals of 90 deg or more; a lattice whose solve would not fit the
memory budget (`vlm.steady.solve_memory`); a surface whose panels come within `FOLD` of a panel of
each other without sharing a node (a fold, or the two halves of a mirrored surface meeting); a
[reference] area, span or chord more than `REFERENCE_FACTOR` away from the lattice's own (other
units); and a file nested too deeply to parse.
"""

from __future__ import annotations

import hashlib
import json
import math
import tomllib
from dataclasses import dataclass, field
from pathlib import Path

import numbers

import numpy as np
from scipy.spatial import cKDTree

from frames.files import check_keys

from .errors import GeometryError
from .junctions import check_surfaces
from .steady import machine_memory, solve_memory

SPACINGS = ("uniform", "cosine")
#: two panels of one surface that share no grid node and come closer than FOLD x the smaller panel
#: height (the centroid of one to the other, or crossing it) are a fold. On any flat or smoothly
#: curved grid (uniform or cosine, pointed tips, kinks, the shipped vehicles) that distance is at
#: least about 1.06 panel heights (half the panel itself and a whole one between): a quarter leaves
#: a factor of four, and a sheet nearer than a quarter panel to another one is not resolved by the
#: lattice (the induction between them grows as 1/d: the wing folded 1 cm back over itself, CL -0.26
#: for 0.24; the delta at dihedral 89.99 deg, CL 1521).
FOLD = 0.25
#: a [reference] S, b or c_ref more than this factor away from the lattice's own (the panel area,
#: the span, their ratio) is in other units (millimetres) or of another body
REFERENCE_FACTOR = 10.0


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
    camber : the section's mean line (`vlm.camber.MeanLine`), None for a flat one;
        between sections the camber (its slope, or z/c with the surface's
        camber_geometry) is interpolated along the span like the incidence.
    """

    leading_edge: tuple[float, float, float]
    chord: float
    incidence: float = 0.0
    camber: object = None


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
    sharp_leading_edge : whether the leading edge is sharp or rounded (a file's
        `edge = "sharp"` or `"rounded"`); the edge integration (`vlm.forces`) keeps
        suction_efficiency (0 to 1) of a rounded one's suction and none of a sharp
        one's, whose suction becomes vortex lift with leading-edge separation
        (`vlm.forces.suction_analogy`).
    suction_efficiency : the share of a rounded leading edge's suction that is
        realised, in [0, 1] (1: all of it, potential flow).
    controls : `vlm.controls.Control`s of the surface (hinge, span range, gains).
    camber_geometry : with cambered sections, move the panel corners onto the
        mean line; False (the default): the lattice stays on the chord surface and
        the boundary condition takes the mean line's normal at each collocation
        point (the thin-surface approximation, as AVL does).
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
    camber_geometry: bool = False
    suction_efficiency: float = 1.0
    controls: tuple = ()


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
    surface_names : names of the surfaces; sharp_leading_edge, suction_efficiency : per surface.
    controls : `vlm.controls.LatticeControl`s (their rings, hinge axes, gains); `deflected`.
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
    suction_efficiency: tuple = ()
    controls: tuple = ()
    reference_points: dict = field(default_factory=dict)
    source_hash: str = ""
    surfaces: tuple = ()
    build_args: dict = field(default_factory=dict)
    notes: tuple = ()

    def deflected(self, deflections: dict) -> "Lattice":
        """The same lattice with controls deflected, {name: delta [rad]}: the normals of their
        panels rotated about the hinge axes (`vlm.controls.deflected_normals`)."""
        import dataclasses

        from .controls import deflected_normals

        return dataclasses.replace(self, normal=deflected_normals(self, deflections))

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


def _surface_grid(surf: Surface, on_mean_line: bool | None = None) -> np.ndarray:
    """Panel-corner grid (n_chord+1, n_span_total+1, 3) of a surface, port to starboard; on the
    mean line of cambered sections when on_mean_line (default: the surface's camber_geometry),
    else on the chord surface."""
    if on_mean_line is None:
        on_mean_line = surf.camber_geometry
    secs = surf.sections
    n_seg = len(secs) - 1
    le = np.array([s.leading_edge for s in secs], dtype=float)
    chord = np.array([s.chord for s in secs], dtype=float)
    inc = np.array([s.incidence for s in secs], dtype=float)
    if not (np.all(np.isfinite(le)) and np.all(np.isfinite(chord)) and np.all(np.isfinite(inc))
            and math.isfinite(surf.dihedral)):
        raise GeometryError(f"surface {surf.name!r}: non-finite section data")
    for k, x in enumerate(inc):
        if abs(x) > 0.5 * math.pi:
            raise GeometryError(f"surface {surf.name!r} section {k + 1}: incidence {math.degrees(x):.6g} deg is "
                                "beyond +-90 deg (a chord turned past the vertical: not a lifting section)")
    if abs(surf.dihedral) >= 0.5 * math.pi:
        raise GeometryError(f"surface {surf.name!r}: dihedral {math.degrees(surf.dihedral):.6g} deg is not within "
                            "(-90, 90) deg: at 90 deg or more the surface folds onto itself (its mirror half)")
    if np.any(chord < 0):
        raise GeometryError(f"surface {surf.name!r}: negative chord {chord.min()} m")
    if surf.mirrored:
        if np.any(le[:, 1] < -1e-12):
            raise GeometryError(f"surface {surf.name!r}: a mirrored surface is given for y >= 0")
        if abs(le[0, 1]) > 1e-12:
            raise GeometryError(
                f"surface {surf.name!r}: a mirrored surface must start at y = 0 (root at y = {le[0, 1]} m)"
            )
        if np.all(np.abs(le[:, 1]) <= 1e-12):
            raise GeometryError(f"surface {surf.name!r} lies in the plane of symmetry y = 0: mirrored, its two halves "
                                "would coincide (a singular system); a fin is given with mirrored = false")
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
    for k, eta in _span_stations(surf):
        lead = le[k][None, :] * (1 - eta[:, None]) + le[k + 1][None, :] * eta[:, None]
        cv = chord_vec[k][None, :] * (1 - eta[:, None]) + chord_vec[k + 1][None, :] * eta[:, None]
        col = lead[None, :, :] + fc[:, None, None] * cv[None, :, :]
        if on_mean_line:  # the corners onto the mean line: z/c along the section's upper side
            z = _camber_at(surf, k, eta, fc, "z")                     # (n_chord + 1, columns)
            ax = axes[k][None, :] * (1 - eta[:, None]) + axes[k + 1][None, :] * eta[:, None]
            up = np.cross(cv, ax)                                   # chord (aft) x span: the upper side
            up /= np.maximum(np.linalg.norm(up, axis=-1, keepdims=True), 1e-300)
            col = col + z[..., None] * np.linalg.norm(cv, axis=-1)[None, :, None] * up[None, :, :]
        cols.append(col)
    grid = np.concatenate(cols, axis=1)
    if surf.mirrored:
        mirror = grid[:, :0:-1, :].copy()
        mirror[..., 1] *= -1.0
        grid = np.concatenate([mirror, grid], axis=1)
    return grid


def _span_stations(surf: Surface):
    """(segment k, eta) of the grid's columns, root to tip: eta the fraction along segment k
    (each segment's first column is the last of the one before, so it is left out after the first)."""
    n_span = _span_counts(surf)
    for k in range(len(surf.sections) - 1):
        eta = spacing(n_span[k], surf.span_spacing, "end" if surf.mirrored and k == 0 else "both")
        yield k, (eta if k == 0 else eta[1:])


def _camber_at(surf: Surface, k: int, eta, x, what: str) -> np.ndarray:
    """z/c (what="z") or dz/dx ("slope") at chord fractions x (n,) and segment-k fractions eta (m,):
    (n, m), each section's mean line (none: flat) interpolated linearly along the span."""
    a, b = surf.sections[k].camber, surf.sections[k + 1].camber
    fa = np.zeros(len(x)) if a is None else getattr(a, what)(x)
    fb = np.zeros(len(x)) if b is None else getattr(b, what)(x)
    return fa[:, None] * (1 - eta[None, :]) + fb[:, None] * eta[None, :]


def has_camber(surf: Surface) -> bool:
    """Whether any section of the surface carries a mean line with camber."""
    return any(s.camber is not None and s.camber.cambered for s in surf.sections)


def _camber_slopes(surf: Surface) -> np.ndarray:
    """dz/dx of the mean line at each panel's collocation point (3/4 of its chordwise extent, the
    middle of its span), (n_chord, n_span_total), port to starboard like the grid."""
    fc = spacing(surf.n_chord, surf.chord_spacing)
    x_col = fc[:-1] + 0.75 * np.diff(fc)
    nodes = np.concatenate([_camber_at(surf, k, eta, x_col, "slope") for k, eta in _span_stations(surf)], axis=1)
    if surf.mirrored:
        nodes = np.concatenate([nodes[:, :0:-1], nodes], axis=1)
    return 0.5 * (nodes[:, :-1] + nodes[:, 1:])  # linear along the span: the mean of the panel's two columns


def cambered_normals(grid: np.ndarray, normal: np.ndarray, slope: np.ndarray) -> np.ndarray:
    """The mean line's unit normals (n_chord, n_span, 3) of panels on the chord surface: the panel
    normal n (to the lower side) rotated about the local spanwise axis by the camber slope s, n + s
    e_c normalised, e_c the panel's chordwise unit vector (aft) made normal to n. The thin-surface
    approximation: the mean line z = z(x) has the tangent e_c - s n, to which this is normal."""
    ec = 0.5 * ((grid[1:, :-1] - grid[:-1, :-1]) + (grid[1:, 1:] - grid[:-1, 1:]))
    ec = ec - np.sum(ec * normal, axis=-1, keepdims=True) * normal
    ec /= np.linalg.norm(ec, axis=-1, keepdims=True)
    nc = normal + slope[..., None] * ec
    return nc / np.linalg.norm(nc, axis=-1, keepdims=True)


def _quad_area_normal(a, b, c, d):
    """Area vector 0.5 (c - a) x (d - b) of quadrilaterals a, b, c, d."""
    return 0.5 * np.cross(c - a, d - b)


def _is_count(n) -> bool:
    return isinstance(n, numbers.Integral) and not isinstance(n, (bool, np.bool_)) and n >= 1


def _span_counts(surf: Surface) -> tuple:
    """The spanwise counts of a surface, one per segment, checked (whole numbers >= 1, one or one per
    segment), with its section count and chordwise count: GeometryError naming the surface."""
    secs = surf.sections
    if len(secs) < 2:
        raise GeometryError(f"surface {surf.name!r}: needs at least two sections, got {len(secs)}")
    if not _is_count(surf.n_chord):
        raise GeometryError(f"surface {surf.name!r}: n_chord must be a whole number >= 1, got {surf.n_chord!r}")
    n_seg = len(secs) - 1
    n_span = (surf.n_span,) * n_seg if not isinstance(surf.n_span, (tuple, list)) else tuple(surf.n_span)
    if len(n_span) != n_seg or not all(_is_count(n) for n in n_span):
        raise GeometryError(f"surface {surf.name!r}: n_span must be one whole number >= 1 or one per segment "
                            f"({n_seg}), got {surf.n_span!r}")
    return tuple(int(n) for n in n_span)


def lattice_rings(surfaces) -> int:
    """The number of rings the lattice of `surfaces` has (counts checked, nothing built): n_chord x
    the spanwise panels (both halves of a mirrored surface), summed over the surfaces."""
    return sum(int(s.n_chord) * sum(_span_counts(s)) * (2 if s.mirrored else 1) for s in surfaces)


def _check_size(surfaces, memory_budget) -> None:
    """Refuse, before any grid is built, a lattice whose solve would need more than `memory_budget`
    bytes (default: this machine's memory, the limit `vlm.steady.assemble` applies)."""
    rings = lattice_rings(surfaces)
    need = solve_memory(rings)
    if memory_budget is None:
        memory_budget = machine_memory() or math.inf
    if need > memory_budget:
        counts = ", ".join(f"{s.name!r} {s.n_chord} x {sum(_span_counts(s)) * (2 if s.mirrored else 1)}"
                           for s in surfaces)
        raise GeometryError(f"panel counts (chordwise x spanwise) {counts}: {rings} rings, whose solve needs about "
                            f"{need / 2**30:.3g} GiB for its influence matrix, more than the memory budget of "
                            f"{memory_budget / 2**30:.3g} GiB: use fewer panels")


def _seg_dist(p, a, b):
    """Distances (K,) of points p to segments a-b (K, 3 each)."""
    ab = b - a
    ll = np.einsum("ij,ij->i", ab, ab)
    t = np.clip(np.einsum("ij,ij->i", p - a, ab) / np.where(ll > 0, ll, 1.0), 0.0, 1.0)
    return np.linalg.norm(p - a - t[:, None] * ab, axis=1)


def _tri_dist(p, a, b, c):
    """Distances (K,) of points p to triangles a, b, c (K, 3 each; a degenerate one: its edges)."""
    ab, ac, w = b - a, c - a, p - a
    n = np.cross(ab, ac)
    nn = np.einsum("ij,ij->i", n, n)
    ok = nn > 1e-24 * np.maximum(np.einsum("ij,ij->i", ab, ab), np.einsum("ij,ij->i", ac, ac)) ** 2
    inv = np.where(ok, 1.0 / np.where(ok, nn, 1.0), 0.0)
    u = np.einsum("ij,ij->i", np.cross(w, ac), n) * inv
    v = np.einsum("ij,ij->i", np.cross(ab, w), n) * inv
    inside = ok & (u >= 0) & (v >= 0) & (u + v <= 1)
    edge = np.minimum(np.minimum(_seg_dist(p, a, b), _seg_dist(p, b, c)), _seg_dist(p, c, a))
    return np.where(inside, np.abs(np.einsum("ij,ij->i", w, n)) * np.sqrt(inv), edge)


def _seg_crosses(o, e, a, b, c, eps=1e-6):
    """Whether segments o-e pass through triangles a, b, c (K pairs; Moeller-Trumbore, as
    `vlm.junctions` tests crossings between surfaces): inside the segment, on or inside the triangle."""
    d, e1, e2 = e - o, b - a, c - a
    pv = np.cross(d, e2)
    det = np.einsum("ij,ij->i", e1, pv)
    area = np.linalg.norm(np.cross(e1, e2), axis=1)
    big = np.maximum(np.einsum("ij,ij->i", e1, e1), np.einsum("ij,ij->i", e2, e2))
    # a degenerate triangle (the half of a pointed tip's panel) is none: no hit from round-off
    ok = (area > 1e-9 * big) & (np.abs(det) > 1e-9 * np.linalg.norm(d, axis=1) * area)
    inv = np.where(ok, 1.0 / np.where(ok, det, 1.0), 0.0)
    tv = o - a
    u = np.einsum("ij,ij->i", tv, pv) * inv
    qv = np.cross(tv, e1)
    v = np.einsum("ij,ij->i", d, qv) * inv
    t = np.einsum("ij,ij->i", e2, qv) * inv
    return ok & (u >= -eps) & (v >= -eps) & (u + v <= 1 + eps) & (t > eps) & (t < 1 - eps)


def _near_pairs(cen, rad):
    """Ordered pairs (i, j), i != j, of panels whose centres are nearer than rad_i + rad_j (the only
    ones that can touch): a k-d tree per class of radius (powers of two), so that small panels
    beside large ones are not compared with everything within the largest radius."""
    cls = np.floor(np.log2(rad / rad.min())).astype(int)
    trees = [(g, cKDTree(cen[g]), rad[g].max()) for g in (np.flatnonzero(cls == k) for k in np.unique(cls))]
    ii, jj = [], []
    for a, (ga, ta, ra) in enumerate(trees):
        for gb, tb, rb in trees[a:]:
            m = ta.sparse_distance_matrix(tb, ra + rb, output_type="ndarray")
            x, y = ga[m["i"]], gb[m["j"]]
            ok = (m["v"] < rad[x] + rad[y]) & (x != y)
            x, y = x[ok], y[ok]
            ii += [x] if ga is gb else [x, y]
            jj += [y] if ga is gb else [y, x]
    return np.concatenate(ii), np.concatenate(jj)


def check_folds(name: str, grid: np.ndarray, mirrored: bool = False) -> None:
    """Refuse a surface whose panels meet without sharing a grid node: one panel's centre nearer to
    another panel than `FOLD` x its smaller height, or an edge of one passing through another. That
    is a surface folded back over itself, passing through itself, or the two halves of a mirrored
    surface meeting (a dihedral near 90 deg); a smooth grid never comes near it (`FOLD`).

    name : the surface's name (in the message); grid : (nc+1, ns+1, 3) panel corners [m], port to
    starboard; mirrored : whether it is both halves of a mirrored surface (for the message).
    Vectorised over the pairs of panels a k-d tree finds within reach (0.03 s on the reference
    vehicle's 2352 rings, 0.12 s at 9408)."""
    nc, ns = grid.shape[0] - 1, grid.shape[1] - 1
    q = np.stack([grid[:-1, :-1], grid[:-1, 1:], grid[1:, 1:], grid[1:, :-1]], axis=2).reshape(-1, 4, 3)
    cen = q.mean(axis=1)
    area = 0.5 * np.linalg.norm(np.cross(q[:, 2] - q[:, 0], q[:, 3] - q[:, 1]), axis=1)
    span_edge = 0.5 * (np.linalg.norm(q[:, 1] - q[:, 0], axis=1) + np.linalg.norm(q[:, 2] - q[:, 3], axis=1))
    chord_edge = 0.5 * (np.linalg.norm(q[:, 3] - q[:, 0], axis=1) + np.linalg.norm(q[:, 2] - q[:, 1], axis=1))
    size = np.minimum(area / np.maximum(span_edge, 1e-300), area / np.maximum(chord_edge, 1e-300))
    rad = np.linalg.norm(q - cen[:, None], axis=2).max(axis=1)
    if q.shape[0] < 2 or not np.all(area > 1e-12 * area.max()):
        return  # a zero-area panel: refused by build_lattice, naming it
    # nodes by position: the corners of a pointed tip are one node, shared by its panels
    pts = grid.reshape(-1, 3)
    tol = 1e-9 * max(float(np.ptp(pts, axis=0).max()), 1e-300)
    node = np.unique(np.round(pts / tol), axis=0, return_inverse=True)[1].reshape(nc + 1, ns + 1)
    ids = np.stack([node[:-1, :-1], node[:-1, 1:], node[1:, 1:], node[1:, :-1]], axis=2).reshape(-1, 4)
    i, j = _near_pairs(cen, rad)
    tris = ((0, 1, 2), (0, 2, 3))
    normals = [np.cross(q[:, y] - q[:, x], q[:, z] - q[:, x]) for x, y, z in tris]

    def through(a, b, m):
        """Segments a-b (K, 3) through panels m (K,), either triangle: Moeller-Trumbore on the segments
        whose ends lie on both sides of the triangle's plane (the cheap test first)."""
        hit = np.zeros(len(m), dtype=bool)
        tol = 1e-10 * np.linalg.norm(b - a, axis=1)
        for n, (x, y, z) in zip(normals, tris):
            nm, o = n[m], q[m, x]
            ln = np.linalg.norm(nm, axis=1) * tol
            sa, sb = np.einsum("ij,ij->i", a - o, nm), np.einsum("ij,ij->i", b - o, nm)
            k = np.flatnonzero((sa * sb < 0) & (np.abs(sa) > ln) & (np.abs(sb) > ln))
            if k.size:
                hit[k] |= _seg_crosses(a[k], b[k], q[m[k], x], q[m[k], y], q[m[k], z])
        return hit
    shared = np.any(ids[i][:, :, None] == ids[j][:, None, :], axis=(1, 2))
    cross = np.zeros(i.size, dtype=bool)
    # panels sharing a node: a line joining the centres of neighbouring panels through the other one, two
    # sheets of the surface crossing along a grid line (as `vlm.junctions` tests surfaces)
    s_ = np.flatnonzero(shared)
    ic, jc = np.divmod(i[s_], ns)
    for di, dj in ((1, 0), (-1, 0), (0, 1), (0, -1)):
        inside = (ic + di >= 0) & (ic + di < nc) & (jc + dj >= 0) & (jc + dj < ns)
        nb = i[s_] + di * ns + dj
        k = np.flatnonzero(inside & (nb != j[s_]))
        cross[s_[k]] |= through(cen[i[s_[k]]], cen[nb[k]], j[s_[k]])
    # panels sharing none: an edge of one through the other, or its centre within FOLD of its height
    k = np.flatnonzero(~shared)
    for e in range(4):
        cross[k] |= through(q[i[k], e], q[i[k], (e + 1) % 4], j[k])
    d = np.full(i.size, np.inf)
    k = k[np.linalg.norm(cen[i[k]] - cen[j[k]], axis=1) < FOLD * size[i[k]] + rad[j[k]]]
    p = q[j[k]]
    d[k] = np.minimum(_tri_dist(cen[i[k]], p[:, 0], p[:, 1], p[:, 2]), _tri_dist(cen[i[k]], p[:, 0], p[:, 2], p[:, 3]))
    if not i.size:
        return
    ratio = np.where(cross, 0.0, d / size[i])
    k = int(np.argmin(ratio))
    if ratio[k] >= FOLD:
        return
    (i1, j1), (i2, j2) = divmod(int(i[k]), ns), divmod(int(j[k]), ns)
    c1, c2 = cen[i[k]], cen[j[k]]
    what = (f"passes through panel (chordwise {i2 + 1}, spanwise {j2 + 1}) at ({c2[0]:.4g}, {c2[1]:.4g}, "
            f"{c2[2]:.4g}) m" if cross[k] else
            f"is {d[k]:.3g} m from panel (chordwise {i2 + 1}, spanwise {j2 + 1}) at ({c2[0]:.4g}, {c2[1]:.4g}, "
            f"{c2[2]:.4g}) m without sharing an edge, less than {FOLD:g} of its panel height "
            f"({FOLD * size[i[k]]:.3g} m)")
    halves = mirrored and (j1 < ns // 2) != (j2 < ns // 2)
    why = ("its two mirrored halves meet (a dihedral near 90 deg?)" if halves else
           "it passes through itself" if cross[k] else
           "it folds back onto itself (a section chain turning back over the surface?)")
    raise GeometryError(f"surface {name!r}: panel (chordwise {i1 + 1}, spanwise {j1 + 1} from the port end) at "
                        f"({c1[0]:.4g}, {c1[1]:.4g}, {c1[2]:.4g}) m {what}: {why}; "
                        "panels of one surface may meet only along their common edges")


def build_lattice(surfaces, reference: Reference | None = None, reference_points: dict | None = None,
                  source: dict | None = None, te_offset: float | None = None,
                  memory_budget: float | None = None) -> Lattice:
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
    memory_budget : bytes a solve of the lattice may take (`vlm.steady.solve_memory`), checked on
        the counts before any grid is built; default this machine's memory.

    Raises
    ------
    GeometryError : counts that are not whole numbers >= 1, a lattice too large for the memory
        budget, incidences beyond +-90 deg or a dihedral of 90 deg or more, odd spanwise count on a
        mirrored surface, zero-area panels, non-finite or inconsistent sections, a surface folded
        onto itself (`check_folds`), surfaces that cross or nearly meet
        (`vlm.junctions.check_surfaces`), a reference S, b or c_ref off the lattice's own by more
        than `REFERENCE_FACTOR`.
    """
    surfaces = list(surfaces)
    if not surfaces:
        raise GeometryError("no surfaces given")
    _check_size(surfaces, memory_budget)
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
    names = [c.name for s in surfaces for c in s.controls]
    if len(set(names)) < len(names):
        dup = sorted({n for n in names if names.count(n) > 1})
        raise GeometryError(f"control {dup[0]!r} is given twice: a control's name must be unique in the geometry")
    for s, g in zip(surfaces, grids):  # a surface folded onto itself, or its two halves meeting
        check_folds(s.name, g, s.mirrored)
        if not (math.isfinite(s.suction_efficiency) and 0.0 <= s.suction_efficiency <= 1.0):
            raise GeometryError(f"surface {s.name!r}: suction_efficiency {s.suction_efficiency!r} is not within [0, 1]")

    corners, colloc, normal, panel_area, surf_idx, ci, si, controls = [], [], [], [], [], [], [], []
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
        n_panel = pa / area[..., None]
        if has_camber(s):
            # the boundary condition on the mean line's normal at the collocation point, from the
            # chord surface's frame: on a lattice moved onto the mean line too, where a panel's own
            # (secant) normal is the slope at its middle, not at its 3/4 point (an O(panel) error:
            # the lift of a 2408 converged as 1/n, 7% low at 8 panels, 1.1% at 64)
            flat = g if not s.camber_geometry else _surface_grid(s, on_mean_line=False)
            fn = _quad_area_normal(flat[:nc, :ns], flat[:nc, 1:], flat[1:, 1:], flat[1:, :ns])
            fn /= np.linalg.norm(fn, axis=-1, keepdims=True)
            n_panel = cambered_normals(flat, fn, _camber_slopes(s))
        normal.append(n_panel.reshape(-1, 3))
        if s.controls:
            from .controls import lattice_controls

            controls.extend(lattice_controls(s, g, n_panel, spacing(s.n_chord, s.chord_spacing), offset))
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
    else:
        _check_reference(reference, panel_area, grids)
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
        suction_efficiency=tuple(float(s.suction_efficiency) for s in surfaces),
        controls=tuple(controls),
        reference=reference,
        reference_points=points,
        source_hash=h,
        surfaces=tuple(surfaces),
        build_args={"reference": reference, "reference_points": reference_points, "source": desc},
        notes=notes,
    )


def _check_reference(ref: Reference, panel_area, grids) -> None:
    """Refuse a reference area, span or chord more than REFERENCE_FACTOR away from the lattice's
    own (its panel area, its extent across y, or z where it has none in y, and their ratio): a
    reference in other units (a wing in millimetres with S in m^2) or of another body."""
    pts = np.concatenate([g.reshape(-1, 3) for g in grids])
    ext = np.ptp(pts, axis=0)
    area = float(panel_area.sum())
    span = float(max(ext[1], ext[2]))  # a fin alone spans z
    own = {"S": (area, "m^2", "the lattice's panel area"), "b": (span, "m", "the lattice's span (y, or z)"),
           "c_ref": (area / span, "m", "the lattice's mean chord (area / span)")}
    for key, (value, unit, what) in own.items():
        given = getattr(ref, key)
        if not (value / REFERENCE_FACTOR <= given <= value * REFERENCE_FACTOR):
            raise GeometryError(f"reference {key} = {given:.6g} {unit} is more than {REFERENCE_FACTOR:g} times "
                                f"{'larger' if given > value else 'smaller'} than {what}, {value:.6g} {unit}: "
                                "the reference and the sections in different units (metres)?")


def _surface_dict(s: Surface) -> dict:
    return {
        "name": s.name,
        "sections": [[list(x.leading_edge), x.chord, x.incidence] + ([x.camber.as_dict()] if x.camber else [])
                     for x in s.sections],
        "n_chord": s.n_chord,
        "n_span": s.n_span,
        "chord_spacing": s.chord_spacing,
        "span_spacing": s.span_spacing,
        "mirrored": s.mirrored,
        "dihedral": s.dihedral,
        **({"camber_geometry": True} if s.camber_geometry else {}),
        **({"edge": "rounded", "suction_efficiency": s.suction_efficiency} if not s.sharp_leading_edge else {}),
        **({"controls": [[c.name, c.hinge, list(c.span), list(c.gains)] for c in s.controls]} if s.controls else {}),
    }


def _whole(n) -> bool:
    """A whole number (an integer, or a float with no fraction), not a boolean."""
    return not isinstance(n, (bool, np.bool_)) and (
        isinstance(n, numbers.Integral) or (isinstance(n, (float, np.floating)) and float(n).is_integer()))


def _check_counts(n_chord, n_span):
    if not (_whole(n_chord) and n_chord >= 1):
        raise GeometryError(f"n_chord must be a positive integer, got {n_chord!r}")
    if not (_whole(n_span) and n_span >= 2):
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
                "edge": "string", "suction_efficiency": "number", "camber_geometry": "boolean",
                "section": "array of tables", "control": "array of tables"},
    "control": {"name": "string", "hinge": "number", "span": "2 numbers", "gains": "2 numbers"},
    "section": {"leading_edge": "3 numbers", "chord": "number", "incidence_deg": "number",
                "camber": "a NACA four-digit string or a table of [x/c, z/c] pairs"},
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
                isinstance(v, (int, float)) and not isinstance(v, bool) for v in value),
            "2 numbers": isinstance(value, list) and len(value) == 2 and all(
                isinstance(v, (int, float)) and not isinstance(v, bool) for v in value),
            "a NACA four-digit string or a table of [x/c, z/c] pairs": isinstance(value, str) or (
                isinstance(value, list) and all(isinstance(r, list) and len(r) == 2 and all(
                    isinstance(v, (int, float)) and not isinstance(v, bool) for v in r) for r in value))}[kind]


def _check_table(path, where: str, table: dict, schema: str):
    """Refuse an unknown key (with the closest known one) or a value of the wrong type."""
    check_keys(path, where, table, GEOMETRY_SCHEMA[schema], _is, GeometryError)


def load_geometry(path, n_chord: int | None = None, n_span: int | None = None,
                  spacing_override: str | None = None, refine: float = 1.0,
                  memory_budget: float | None = None) -> Lattice:
    """Multi-surface geometry from a TOML file (format: data/README.md).

    Every table is checked against `GEOMETRY_SCHEMA`: an unknown key (a typo such as
    n_chrod, or [[surfaces]] for [[surface]]) or a value of the wrong type (a string for a
    boolean, a float for a count) is refused naming the file, table, key, what was found and
    what is allowed. `n_chord` and `n_span` (per segment, one side) override every surface's
    counts when given, to refine or coarsen a geometry file uniformly; `refine` multiplies the
    file's own counts instead (rounded, at least 1: a lattice convergence study). Counts that
    are not whole numbers >= 1 (in the file or given), incidences beyond +-90 deg, dihedrals of 90
    deg or more and a file nested too deeply to parse are refused naming the file, the surface, the
    section and the key; `memory_budget` [bytes]: that of `build_lattice`, checked on the counts
    before any grid is built.
    """
    path = Path(path)
    try:
        text = path.read_text()
    except OSError as exc:
        raise GeometryError(f"{path}: cannot read geometry: {exc}") from exc
    return geometry_from_text(text, path, n_chord, n_span, spacing_override, refine, memory_budget)


def parse_toml(text: str, path) -> dict:
    """A geometry file's TOML document, or GeometryError naming `path` and the reason (a syntax
    error, or nesting so deep that the parser runs out of stack: not a RecursionError)."""
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise GeometryError(f"{path}: cannot read geometry: {exc}") from exc
    except RecursionError:
        raise GeometryError(f"{path}: cannot read geometry: arrays or tables nested too deeply to parse (a geometry "
                    "file nests at most a few levels)") from None


def _file_counts(path, name, sd, n_chord, n_span):
    """The file's counts of one surface table and the overrides, checked: whole numbers >= 1."""
    for key, value in (("n_chord", n_chord), ("n_span", n_span)):
        if value is not None and not (_whole(value) and value >= 1):
            raise GeometryError(f"{path}: surface {name!r}: the {key} override must be a whole number >= 1, "
                                f"got {value!r}")
    for key in ("n_chord", "n_span"):
        value = sd.get(key, 8)
        if not all(v >= 1 for v in (value if isinstance(value, list) else [value])):
            raise GeometryError(f"{path}: surface {name!r}: {key} must be a whole number >= 1 (a panel count), "
                                f"found {value!r}")


#: a surface's leading edge in a geometry file: keeps its suction, or sheds it
EDGES = ("rounded", "sharp")


def _file_edge(path, name, sd) -> str:
    """A surface table's `edge` ("sharp" when not given, as before the key existed) and its
    `suction_efficiency`, checked: GeometryError naming the surface."""
    edge = sd.get("edge", "sharp")
    if edge not in EDGES:
        raise GeometryError(f"{path}: surface {name!r}: edge = {edge!r} is not one of {', '.join(map(repr, EDGES))}")
    if "suction_efficiency" in sd:
        eta = sd["suction_efficiency"]
        if edge != "rounded":
            raise GeometryError(f"{path}: surface {name!r}: suction_efficiency is the share of a rounded edge's "
                                f"suction; this edge is {edge!r}")
        if not (math.isfinite(eta) and 0.0 <= eta <= 1.0):
            raise GeometryError(f"{path}: surface {name!r}: suction_efficiency = {eta!r} is not within [0, 1]")
    return edge


def _file_controls(path, name, sd) -> tuple:
    """A surface table's [[surface.control]] tables as `vlm.controls.Control`s, checked (keys,
    hinge, span range, gains): GeometryError naming the file, the surface and the control."""
    from .controls import Control, check_control

    out = []
    for k, cd in enumerate(sd.get("control", [])):
        _check_table(path, f"surface {name!r} control {k + 1}", cd, "control")
        if "name" not in cd or "hinge" not in cd:
            raise GeometryError(f"{path}: surface {name!r} control {k + 1}: needs a name and a hinge (chord fraction)")
        c = Control(cd["name"], float(cd["hinge"]), tuple(cd.get("span", (0.0, 1.0))),
                    tuple(cd.get("gains", (1.0, 1.0))))
        try:
            check_control(name, c)
        except GeometryError as exc:
            raise GeometryError(f"{path}: {exc}") from None
        out.append(c)
    return tuple(out)


def _file_camber(path, name, j, sec):
    """A section's mean line (`vlm.camber.mean_line`), or GeometryError naming the section."""
    if "camber" not in sec:
        return None
    from .camber import mean_line

    try:
        return mean_line(sec["camber"])
    except ValueError as exc:
        raise GeometryError(f"{path}: surface {name!r} section {j + 1}: {exc}") from None


def _file_angles(path, name, sd):
    """Incidences beyond +-90 deg and a dihedral of 90 deg or more, refused naming the key."""
    for j, sec in enumerate(sd.get("section", [])):
        x = sec.get("incidence_deg", 0.0)
        if not (math.isfinite(x) and abs(x) <= 90.0):
            raise GeometryError(f"{path}: surface {name!r} section {j + 1}: incidence_deg = {x!r} is beyond "
                                "+-90 deg (a chord turned past the vertical: not a lifting section)")
    x = sd.get("dihedral_deg", 0.0)
    if not (math.isfinite(x) and abs(x) < 90.0):
        raise GeometryError(f"{path}: surface {name!r}: dihedral_deg = {x!r} is not within (-90, 90) deg: at 90 deg "
                            "or more the surface folds onto itself (its mirror half)")


def geometry_from_text(text: str, source="geometry", n_chord: int | None = None, n_span: int | None = None,
                       spacing_override: str | None = None, refine: float = 1.0,
                       memory_budget: float | None = None) -> Lattice:
    """The lattice of a geometry file's text (`load_geometry`; `source` names it in errors and
    in the lattice's source: a path or a label). The vehicle tables of the text ([mass],
    [propulsion], [drag], [controls]) and its [database] table are allowed and left to their
    readers (`flightsim.vehicle`, `pipelines.regen`)."""
    path = Path(str(source))
    if not (math.isfinite(refine) and refine > 0):
        raise GeometryError(f"refine must be finite and > 0, got {refine!r}")

    def scaled(n):
        return max(1, int(round(n * refine)))
    doc = parse_toml(text, path)
    _check_table(path, "top level", doc, "top")
    if "reference" in doc:
        _check_table(path, "[reference]", doc["reference"], "reference")
    for pname, pval in doc.get("points", {}).items():
        if not _is(pval, "3 numbers"):
            raise GeometryError(f"{path}: [points]: {pname} must be 3 numbers, found {pval!r}")
    surfaces = []
    for k, sd in enumerate(doc.get("surface", [])):
        name = sd.get("name", f"surface{k}")
        if "sharp_leading_edge" in sd:
            raise GeometryError(f"{path}: surface {name!r}: sharp_leading_edge is now edge = \"sharp\" or "
                                "\"rounded\" (a rounded edge keeps its suction, with suction_efficiency)")
        _check_table(path, f"surface {name!r}", sd, "surface")
        for j, sec in enumerate(sd.get("section", [])):
            _check_table(path, f"surface {name!r} section {j + 1}", sec, "section")
        _file_counts(path, name, sd, n_chord, n_span)
        _file_angles(path, name, sd)
        edge = _file_edge(path, name, sd)
        controls = _file_controls(path, name, sd)
        cambers = [_file_camber(path, name, j, sec) for j, sec in enumerate(sd.get("section", []))]
        try:
            sections = tuple(
                Section(tuple(float(x) for x in sec["leading_edge"]), float(sec["chord"]),
                        math.radians(float(sec.get("incidence_deg", 0.0))), cam)
                for sec, cam in zip(sd["section"], cambers)
            )
            surfaces.append(Surface(
                name=name,
                sections=sections,
                n_chord=int(n_chord) if n_chord is not None else scaled(sd.get("n_chord", 8)),
                n_span=int(n_span) if n_span is not None else (
                    tuple(scaled(n) for n in sd["n_span"]) if isinstance(sd.get("n_span", 8), list)
                    else scaled(sd.get("n_span", 8))),
                chord_spacing=spacing_override or sd.get("chord_spacing", "cosine"),
                span_spacing=spacing_override or sd.get("span_spacing", "cosine"),
                mirrored=sd.get("mirrored", True),
                dihedral=math.radians(float(sd.get("dihedral_deg", 0.0))),
                sharp_leading_edge=edge == "sharp",
                controls=controls,
                suction_efficiency=float(sd.get("suction_efficiency", 1.0)),
                camber_geometry=sd.get("camber_geometry", False),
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
    try:
        return build_lattice(surfaces, ref, pts, source={"file": path.name, "doc": doc, "n_chord": n_chord,
                                                         "n_span": n_span, "refine": refine},
                             memory_budget=memory_budget)
    except GeometryError as exc:  # the lattice's refusals name the file too
        raise GeometryError(f"{path}: {exc}") from exc
