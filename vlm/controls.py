"""Control surfaces in the lattice: a hinge line at a chord fraction over a span range of a
surface, and the deflection as the rotation of the boundary condition's normals behind it.

A deflection delta [rad] rotates the normal n of every panel whose collocation point lies behind
the hinge (chord fraction >= `hinge`) and whose middle lies in the span range, about the local
hinge axis a (the panel's spanwise direction), by gain delta: n' = n cos + (a x n) sin. The
rings stay where they are (small angles, as AVL does); the rotation is exact, so a deflection
and its negative are mirror images to round-off. Positive: the trailing edge toward the panel
normal's side, down on a wing; the gains per side (port, starboard) turn that into the
vehicle's convention: eq. 27's delta_e > 0 trailing edge down (gains 1, 1), delta_a > 0 right
aileron down (-1, 1), delta_r > 0 trailing edge left (the fin's gain by the side its normal
points to).

Contents
--------
- `Control`: a control of a surface (name, hinge chord fraction, span range as fractions of the
  half-span from the root, gains (port, starboard)); `check_control(surface_name, control)`.
- `LatticeControl`: its rings in a lattice, their hinge axes and gains; `lattice_controls(...)`:
  those of one surface's grid.
- `deflected_normals(lattice, deflections)`: the lattice's normals with controls deflected
  ({name: delta [rad]}).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .errors import GeometryError, InputError


@dataclass(frozen=True)
class Control:
    """A control surface: name, hinge (chord fraction of the hinge line, 0 < hinge < 1), span
    (lo, hi) fractions of the surface's half-span from its root (0) to its tip (1), gains
    (port, starboard) multiplying the deflection (an unmirrored surface uses the second)."""

    name: str
    hinge: float
    span: tuple = (0.0, 1.0)
    gains: tuple = (1.0, 1.0)


def check_control(surface_name: str, c: Control) -> None:
    """Refuse (GeometryError naming the surface and the control) a hinge at or beyond the chord's
    ends, a span range outside the surface or empty, gains that are not two finite numbers."""
    where = f"surface {surface_name!r} control {c.name!r}"
    if not (math.isfinite(c.hinge) and 0.0 < c.hinge < 1.0):
        raise GeometryError(f"{where}: hinge = {c.hinge!r} must be a chord fraction strictly between 0 (the leading "
                            "edge) and 1 (the trailing edge)")
    lo, hi = (float(x) for x in c.span)
    if not (0.0 <= lo < hi <= 1.0):
        raise GeometryError(f"{where}: span = [{lo:g}, {hi:g}] must be fractions of the half-span with 0 <= lo < hi "
                            "<= 1 (root 0, tip 1)")
    if len(c.gains) != 2 or not all(math.isfinite(float(g)) for g in c.gains):
        raise GeometryError(f"{where}: gains must be two finite numbers (port, starboard), got {c.gains!r}")


@dataclass(frozen=True)
class LatticeControl:
    """A control's rings in the lattice (indices), the unit hinge axis of each (k, 3) and its
    gain (k,)."""

    name: str
    surface: str
    rings: np.ndarray
    axis: np.ndarray
    gain: np.ndarray


def _span_fraction(grid: np.ndarray, mirrored: bool) -> np.ndarray:
    """Fraction of the half-span (root 0, tip 1) of each grid column along the leading edge."""
    le = grid[0]
    s = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(le, axis=0), axis=1))])
    if mirrored:
        mid = (len(le) - 1) // 2
        return np.abs(s - s[mid]) / max(s[mid], s[-1] - s[mid])
    return s / s[-1]


def lattice_controls(surface, grid: np.ndarray, normal: np.ndarray, chord_fractions: np.ndarray,
                     offset: int) -> list[LatticeControl]:
    """The `LatticeControl`s of one surface: grid (n_chord+1, n_span+1, 3), panel normals
    (n_chord, n_span, 3), chord fractions of the grid rows, the surface's first ring index.
    Refuses a control that holds no panel and two that share one."""
    nc, ns = normal.shape[:2]
    x_col = chord_fractions[:-1] + 0.75 * np.diff(chord_fractions)
    eta_col = _span_fraction(grid, surface.mirrored)
    eta_mid = 0.5 * (eta_col[:-1] + eta_col[1:])
    port = np.zeros(ns, bool)
    if surface.mirrored:
        port[: ns // 2] = True
    # the hinge axis: the panel's spanwise direction (port to starboard), normal to n, signed so that
    # a positive rotation moves the trailing edge toward n
    span = 0.5 * ((grid[:-1, 1:] - grid[:-1, :-1]) + (grid[1:, 1:] - grid[1:, :-1]))
    span = span - np.sum(span * normal, axis=-1, keepdims=True) * normal
    span /= np.linalg.norm(span, axis=-1, keepdims=True)
    aft = 0.5 * ((grid[1:, :-1] - grid[:-1, :-1]) + (grid[1:, 1:] - grid[:-1, 1:]))
    sign = np.sign(np.sum(np.cross(span, aft) * normal, axis=-1))
    axis = span * np.where(sign == 0, 1.0, sign)[..., None]
    taken = np.zeros((nc, ns), bool)
    out = []
    for c in surface.controls:
        check_control(surface.name, c)
        lo, hi = c.span
        on = (x_col[:, None] >= c.hinge) & ((eta_mid >= lo) & (eta_mid <= hi))[None, :]
        if not on.any():
            raise GeometryError(f"surface {surface.name!r} control {c.name!r}: no panel has its collocation point "
                                f"behind the hinge at {c.hinge:g} within the span {lo:g} to {hi:g} (refine the "
                                "lattice or widen the control)")
        if np.any(on & taken):
            raise GeometryError(f"surface {surface.name!r} control {c.name!r} overlaps another control of the surface "
                                "(they share panels)")
        taken |= on
        ii, jj = np.nonzero(on)
        gain = np.where(port[jj], float(c.gains[0]), float(c.gains[1]))
        out.append(LatticeControl(c.name, surface.name, offset + ii * ns + jj, axis[ii, jj], gain))
    return out


def deflected_normals(lattice, deflections: dict, normals=None) -> np.ndarray:
    """normals (N, 3) (default the lattice's boundary-condition normals) with each named control
    deflected by its delta [rad] ({name: delta}; positive: trailing edge toward the normal's side,
    times each panel's gain). InputError for an unknown name or a rotation (gain times delta) of
    90 deg or more."""
    known = {c.name: c for c in lattice.controls}
    n = np.array(lattice.normal if normals is None else normals, float)
    for name, delta in deflections.items():
        if name not in known:
            raise InputError(f"no control {name!r} in this lattice (controls: {', '.join(known) or 'none'})")
        c = known[name]
        if not math.isfinite(delta):
            raise InputError(f"control {name!r}: the deflection must be finite, got {delta!r}")
        ang = c.gain * float(delta)
        if np.max(np.abs(ang)) >= 0.5 * math.pi:
            raise InputError(f"control {name!r}: a deflection of {math.degrees(delta):.6g} deg turns its panels by "
                             f"{math.degrees(np.max(np.abs(ang))):.6g} deg (times its gains), not within +-90 deg")
        nr = n[c.rings]
        n[c.rings] = nr * np.cos(ang)[:, None] + np.cross(c.axis, nr) * np.sin(ang)[:, None]
    return n
