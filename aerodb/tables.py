"""Plain-array interpolation tables of the database families (no xarray inside a loop).

One scheme for every family, C2 in height and C2 in attitude within the nodes:

- height: a not-a-knot cubic spline of the samples in x = log(h/c); above the
  highest sample a quadratic in tau (`frames.tau`) that takes the top
  sample's value and slope and reaches the free-air value at tau = 0
  (h = inf), so the family goes to free air with a continuous derivative;
- attitude (and the free-stream-wake nodes): tensor-product cubic splines over
  the nodes (not-a-knot; three nodes: quadratic; two: linear; one: that node
  only) in B-spline form, so an evaluation weighs the k + 1 <= 4 B-spline
  coefficients whose support holds the point on each axis (`SplineAxis`).

Layouts are chosen for the evaluation kernels in `aerodb.model`: the column
(family component) index is last and contiguous.

- `HeightSpline.build(h_over_c, samples, free)`: coefficients (n-1, 4, ncol), tail (3, ncol);
- `SplineAxis.build(nodes)`: breakpoints, B-spline basis polynomials per span, the map from node
  values to B-spline coefficients; `cardinal_weights(nodes)`: the same spline as weights of the node
  values (n-1, 4, n), for checks;
- `mirror_signs(family)`: the signs of a family's components under the mirror y -> -y;
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.interpolate import BSpline, CubicSpline, PPoly, make_interp_spline

from frames import tau, tau_slope


@dataclass(frozen=True)
class HeightSpline:
    """Cubic spline in log(h/c) of samples (n, ncol) plus the free-air tail.

    x : (n,) log of the sampled h/c; coef : (n-1, 4, ncol) ascending powers of (x - x_k);
    tail : (3, ncol) f = tail0 + tail1 tau + tail2 tau^2 above the top sample (tail0 = free air).
    """

    x: np.ndarray
    coef: np.ndarray
    tail: np.ndarray

    @classmethod
    def build(cls, h_over_c, samples, free) -> "HeightSpline":
        h = np.asarray(h_over_c, float)
        y = np.asarray(samples, float).reshape(h.size, -1)
        f_inf = np.asarray(free, float).reshape(-1)
        if h.size < 2:
            raise ValueError("a height spline needs at least 2 samples")
        x = np.log(h)
        if h.size >= 4:
            cs = CubicSpline(x, y, axis=0, bc_type="not-a-knot")
            coef = np.ascontiguousarray(np.transpose(cs.c[::-1], (1, 0, 2)))
            slope_x = cs(x[-1], 1)
        else:  # too few for a cubic: piecewise linear
            coef = np.zeros((h.size - 1, 4, y.shape[1]))
            coef[:, 0] = y[:-1]
            coef[:, 1] = np.diff(y, axis=0) / np.diff(x)[:, None]
            slope_x = coef[-1, 1]
        t_top, dt_dh = float(tau(h[-1])), float(tau_slope(h[-1]))
        slope_t = slope_x / (h[-1] * dt_dh)             # d f / d tau at the top sample
        c2 = (slope_t * t_top - (y[-1] - f_inf)) / t_top ** 2
        c1 = slope_t - 2.0 * c2 * t_top
        return cls(x, coef, np.ascontiguousarray(np.stack([f_inf, c1, c2])))

    @classmethod
    def build_solved(cls, h_over_c, samples, free, solved) -> "HeightSpline":
        """The spline of samples of which only some were solved (solved (n,) bool, the rest filled
        by a rule of the caller's): all solved, `build`; else a C1 piecewise-cubic Hermite in
        log(h/c) whose slope at a solved sample is the three-point one of solved samples alone
        (one-sided at the edge of a solved run), so that filled samples shape only the intervals
        that touch them; the free-air tail as in `build`."""
        h = np.asarray(h_over_c, float)
        ok = np.asarray(solved, bool)
        if ok.all():
            return cls.build(h, samples, free)
        y = np.asarray(samples, float).reshape(h.size, -1)
        f_inf = np.asarray(free, float).reshape(-1)
        x = np.log(h)
        slope = np.empty_like(y)
        for k in range(h.size):
            pool = [j for j in range(h.size) if ok[j] == ok[k]]
            pos = pool.index(k)
            near = pool[max(0, pos - 1):pos + 2]
            if len(near) == 2 and len(pool) >= 3:  # one-sided: three points on one side
                near = pool[:3] if pos == 0 else pool[-3:]
            if len(near) == 1:  # a lone sample: the slope to the nearest other sample
                j = k + 1 if k + 1 < h.size else k - 1
                slope[k] = (y[j] - y[k]) / (x[j] - x[k])
                continue
            slope[k] = _parabola_slope(x[near], y[near], x[k])
        coef = np.zeros((h.size - 1, 4, y.shape[1]))
        for k in range(h.size - 1):
            d = x[k + 1] - x[k]
            dy = (y[k + 1] - y[k]) / d
            coef[k, 0], coef[k, 1] = y[k], slope[k]
            coef[k, 2] = (3.0 * dy - 2.0 * slope[k] - slope[k + 1]) / d
            coef[k, 3] = (slope[k] + slope[k + 1] - 2.0 * dy) / d ** 2
        t_top, dt_dh = float(tau(h[-1])), float(tau_slope(h[-1]))
        slope_t = slope[-1] / (h[-1] * dt_dh)
        c2 = (slope_t * t_top - (y[-1] - f_inf)) / t_top ** 2
        c1 = slope_t - 2.0 * c2 * t_top
        return cls(x, np.ascontiguousarray(coef), np.ascontiguousarray(np.stack([f_inf, c1, c2])))

    def __call__(self, h_over_c: float) -> np.ndarray:
        """Plain-numpy evaluation at one h/c (the kernels' twin, for tests and set-up)."""
        h = float(h_over_c)
        if h > math.exp(self.x[-1]):
            t = float(tau(h))
            return self.tail[0] + t * (self.tail[1] + t * self.tail[2])
        xv = math.log(h)
        k = min(max(int(np.searchsorted(self.x, xv)) - 1, 0), self.x.size - 2)
        d = xv - self.x[k]
        c = self.coef[k]
        return c[0] + d * (c[1] + d * (c[2] + d * c[3]))


def _parabola_slope(xs, ys, at):
    """Slope at `at` of the polynomial through (xs, ys) (2 or 3 points; ys (m, ncol))."""
    if len(xs) == 2:
        return (ys[1] - ys[0]) / (xs[1] - xs[0])
    x0, x1, x2 = xs
    l0 = (2 * at - x1 - x2) / ((x0 - x1) * (x0 - x2))
    l1 = (2 * at - x0 - x2) / ((x1 - x0) * (x1 - x2))
    l2 = (2 * at - x0 - x1) / ((x2 - x0) * (x2 - x1))
    return l0 * ys[0] + l1 * ys[1] + l2 * ys[2]


def cardinal_weights(nodes) -> np.ndarray:
    """(max(n-1, 1), 4, n) ascending-power weights: the spline through node values y at
    nodes[k] + d in interval k is sum_p d^p sum_a W[k, p, a] y_a (not-a-knot cubic for n >= 4,
    the interpolating quadratic for 3, linear for 2, the constant for 1)."""
    nodes = np.asarray(nodes, float)
    n = nodes.size
    if n == 1:
        w = np.zeros((1, 4, 1))
        w[0, 0, 0] = 1.0
        return w
    if n == 2:
        w = np.zeros((1, 4, 2))
        w[0, 0] = (1.0, 0.0)
        w[0, 1] = np.array([-1.0, 1.0]) / (nodes[1] - nodes[0])
        return w
    cs = CubicSpline(nodes, np.eye(n), axis=0, bc_type="not-a-knot")
    return np.ascontiguousarray(np.transpose(cs.c[::-1], (1, 0, 2)))


@dataclass(frozen=True)
class SplineAxis:
    """The interpolating spline over the nodes of one axis in B-spline form.

    breaks : (m,) breakpoints (the distinct knots); basis : (m-1, 4, k+1) ascending-power polynomial
    in (x - breaks[s]) of the k + 1 B-splines that are non-zero on span s, whose first index is
    first[s] (m-1,); to_coefficients : (n, n) node values -> B-spline coefficients.
    """

    breaks: np.ndarray
    basis: np.ndarray
    first: np.ndarray
    to_coefficients: np.ndarray

    @classmethod
    def build(cls, nodes) -> "SplineAxis":
        x = np.asarray(nodes, float)
        n = x.size
        if n == 1:
            basis = np.zeros((1, 4, 1))
            basis[0, 0, 0] = 1.0
            return cls(x.copy(), basis, np.zeros(1), np.eye(1))
        k = min(3, n - 1)
        sp = make_interp_spline(x, np.eye(n), k=k)
        t = sp.t
        breaks = np.unique(t)
        basis = np.zeros((breaks.size - 1, 4, k + 1))
        first = np.zeros(breaks.size - 1)
        pps = [PPoly.from_spline(BSpline(t, np.eye(n)[j], k)) for j in range(n)]
        for s in range(breaks.size - 1):
            i = int(np.searchsorted(t, breaks[s], side="right")) - 1     # t[i] <= x < t[i+1]
            first[s] = i - k
            for q in range(k + 1):
                pp = pps[i - k + q]
                piece = int(np.searchsorted(pp.x, breaks[s], side="right")) - 1
                basis[s, :k + 1, q] = pp.c[::-1, piece]
        return cls(breaks, basis, first, np.ascontiguousarray(sp.c))

    def table(self) -> np.ndarray:
        """(m-1, 5, k+1): the basis polynomials with the first B-spline index of each span as row 4,
        the kernels' layout."""
        return np.ascontiguousarray(np.concatenate([self.basis, np.broadcast_to(
            self.first[:, None, None], (self.first.size, 1, self.basis.shape[2]))], axis=1))

    def coefficients(self, values, axis: int) -> np.ndarray:
        """B-spline coefficients of node values along `axis`."""
        return np.moveaxis(np.tensordot(self.to_coefficients, np.asarray(values, float), axes=(1, axis)), 0, axis)

    def weights(self, x: float) -> tuple[int, np.ndarray]:
        """(first, w): the spline at x is sum_q w[q] coefficient[first + q] (the kernels' twin)."""
        s = min(max(int(np.searchsorted(self.breaks, x)) - 1, 0), max(self.breaks.size - 2, 0))
        d = x - self.breaks[s]
        b = self.basis[s]
        return int(self.first[s]), b[0] + d * (b[1] + d * (b[2] + d * b[3]))


def mirror_signs(family: str, parities=None) -> np.ndarray:
    """Signs (flattened over the family's components) that take a family at roll phi to -phi on
    a mirror-symmetric vehicle: lateral indices (v, p, r; force y; moment x, z) flip, so a
    component keeps its sign with an even count of them (DESIGN.md, symmetry). A control family
    (Kdelta_*, leading axis the control) also takes each control's parity (+1: the mirror image of
    a deflection is the same deflection, an elevator; -1: its negative, an aileron or a rudder)."""
    s_i = np.array([1, -1, 1, -1, 1, -1], float)
    s_force = np.array([1, -1, 1], float)
    s_moment = np.array([-1, 1, -1], float)
    control = family.startswith("Kdelta_")
    moment = family in ("Nw", "Ma", "Mas", "KV_Q") or family.startswith(("K_Q", "Kdelta_Q"))
    s_j = s_moment if moment else s_force
    if control:
        k = (s_i[:, None, None] * s_i[None, :, None] * s_j[None, None, :]).reshape(-1)
        return (np.asarray(parities, float)[:, None] * k[None, :]).reshape(-1)
    if family == "GV":  # a sum of ring strengths per unit problem: the unit problem's sign alone
        return s_i.copy()
    if family.startswith("K_") or family in ("KV_F", "KV_Q"):
        return (s_i[:, None, None] * s_i[None, :, None] * s_j[None, None, :]).reshape(-1)
    return (s_i[:, None] * s_j[None, :]).reshape(-1)
