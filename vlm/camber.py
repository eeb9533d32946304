"""Mean lines of cambered sections: the camber z/c against the chord fraction x/c, and its slope.

A section's mean line enters the lattice through the thin-surface approximation: the boundary
condition is applied with the normal of the mean line at the collocation point (the panel normal
rotated by the camber slope about the local spanwise axis), the rings staying on the chord
surface; with `camber_geometry` the panel corners are moved onto the mean line instead
(`vlm.geometry`). Either way the section is thin: only its mean line matters.

z is positive toward the upper side of the section (against the panel normal, which points to the
lower side: down for a level wing), x/c from the leading edge (0) to the trailing edge (1).

Contents
--------
- `MeanLine`: a mean line (`z(x)`, `slope(x)`, its `spec`); `mean_line(spec)`: from a NACA
  four-digit string ("2408": 2% camber at 40% chord; the thickness digits are ignored: a thin
  section) or a table of (x/c, z/c) pairs, checked; `naca4_mean_line(m, p)`.
- `thin_airfoil(mean_line)`: thin-airfoil theory's zero-lift angle [rad] and moment coefficient
  about the quarter chord of a mean line (the checks of the lattice's camber).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

#: the largest |z/c| a mean line may have: beyond it the section is not thin
MAX_CAMBER = 0.2


@dataclass(frozen=True)
class MeanLine:
    """A mean line: `spec` as given (a NACA string or the table), the camber `m` and its
    position `p` of a NACA one (None for a table), the table's points `x`, `z` (chord fractions)."""

    spec: object
    m: float | None = None
    p: float | None = None
    x: tuple | None = None
    z_table: tuple | None = None

    @property
    def cambered(self) -> bool:
        """Whether the mean line has any camber (a NACA m > 0, a table with a z/c other than 0)."""
        return bool(self.m > 0) if self.m is not None else any(z != 0.0 for z in self.z_table)

    def z(self, x) -> np.ndarray:
        """z/c at chord fractions x (0 at the leading edge, 1 at the trailing edge)."""
        x = np.clip(np.asarray(x, float), 0.0, 1.0)
        if self.m is not None:
            m, p = self.m, self.p
            if m == 0.0:
                return np.zeros_like(x)
            return np.where(x < p, m / p ** 2 * (2 * p * x - x * x),
                            m / (1 - p) ** 2 * ((1 - 2 * p) + 2 * p * x - x * x))
        return self._spline()(x)

    def slope(self, x) -> np.ndarray:
        """dz/dx (z/c per x/c) at chord fractions x."""
        x = np.clip(np.asarray(x, float), 0.0, 1.0)
        if self.m is not None:
            m, p = self.m, self.p
            if m == 0.0:
                return np.zeros_like(x)
            return np.where(x < p, 2 * m / p ** 2 * (p - x), 2 * m / (1 - p) ** 2 * (p - x))
        return self._spline().derivative()(x)

    def _spline(self):
        from scipy.interpolate import PchipInterpolator  # monotone between points: no overshoot

        return PchipInterpolator(np.asarray(self.x), np.asarray(self.z_table))

    def as_dict(self):
        return {"spec": self.spec if isinstance(self.spec, str) else [list(r) for r in self.spec]}


def naca4_mean_line(m: float, p: float, spec: str | None = None) -> MeanLine:
    """The NACA four-digit mean line of camber m (fraction of chord) at p (fraction of chord)."""
    return MeanLine(spec if spec is not None else f"m={m:g}, p={p:g}", float(m), float(p))


def mean_line(spec) -> MeanLine:
    """A mean line from a NACA four-digit string ("2408", "NACA 4412"; "00xx": none) or a table
    [[x/c, z/c], ...] from 0 to 1 with increasing x and z 0 at both ends; ValueError naming what
    is wrong (a camber or position digit that makes no mean line, a table that is not one)."""
    if isinstance(spec, str):
        digits = spec.strip().upper().removeprefix("NACA").strip()
        if len(digits) != 4 or not digits.isdigit():
            raise ValueError(f"camber {spec!r} is not a NACA four-digit string such as \"2408\" (or give a table of "
                             "[x/c, z/c] pairs)")
        m, p = int(digits[0]) / 100.0, int(digits[1]) / 10.0
        if m > 0 and p == 0:
            raise ValueError(f"camber {spec!r}: a camber of {m:.0%} needs its position (the second digit, 1 to 9)")
        if m == 0 and p > 0:
            raise ValueError(f"camber {spec!r}: no camber (first digit 0) at a position: write \"00{digits[2:]}\"")
        return naca4_mean_line(m, p if m > 0 else 0.0, spec)
    try:
        pts = np.array(spec, float)
    except (TypeError, ValueError):
        raise ValueError(f"camber must be a NACA four-digit string or a table of [x/c, z/c] pairs, got {spec!r}") \
            from None
    if pts.ndim != 2 or pts.shape[1] != 2 or len(pts) < 3:
        raise ValueError(f"a camber table needs 3 or more [x/c, z/c] pairs, got {spec!r}")
    x, z = pts[:, 0], pts[:, 1]
    if not np.all(np.isfinite(pts)):
        raise ValueError("a camber table holds a value that is not a finite number")
    if x[0] != 0.0 or x[-1] != 1.0 or np.any(np.diff(x) <= 0):
        raise ValueError(f"a camber table's x/c must increase from 0 to 1, got {x.tolist()}")
    if abs(z[0]) > 1e-12 or abs(z[-1]) > 1e-12:
        raise ValueError(f"a camber table's z/c must be 0 at both ends (the chord line), got {z[0]:g} and {z[-1]:g}")
    if np.max(np.abs(z)) > MAX_CAMBER:
        raise ValueError(f"a camber table's |z/c| reaches {np.max(np.abs(z)):g}, beyond {MAX_CAMBER:g}: not a thin "
                         "section")
    return MeanLine(tuple(map(tuple, pts.tolist())), x=tuple(x.tolist()), z_table=tuple(z.tolist()))


def thin_airfoil(line: MeanLine, n: int = 4000) -> dict:
    """Thin-airfoil theory of a mean line: {"alpha_zero_lift": alpha_L0 [rad], "cm_quarter_chord":
    Cm about c/4, "A1", "A2"}; x = (1 - cos theta)/2, alpha_L0 = -(1/pi) int dz/dx (cos theta - 1)
    d theta, A_k = (2/pi) int dz/dx cos(k theta) d theta, Cm_c/4 = -pi/4 (A1 - A2). Midpoint sums of
    n intervals (the kink of a NACA line at p is integrable)."""
    th = (np.arange(n) + 0.5) * math.pi / n
    s = line.slope(0.5 * (1 - np.cos(th)))
    d = math.pi / n
    a0 = -float(np.sum(s * (np.cos(th) - 1))) * d / math.pi
    a1 = 2 / math.pi * float(np.sum(s * np.cos(th))) * d
    a2 = 2 / math.pi * float(np.sum(s * np.cos(2 * th))) * d
    return {"alpha_zero_lift": a0, "cm_quarter_chord": -math.pi / 4 * (a1 - a2), "A1": a1, "A2": a2}
