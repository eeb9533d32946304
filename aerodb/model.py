"""Aerodynamic force and moment coefficients from the tensor database (Lagrange forces).

Inputs: h/c of the database's height point, alpha, beta, pitch theta and roll
phi to the ground [rad], dimensionless rates p-hat = p b/V, q-hat = q c/V,
r-hat = r b/V. The flight-path angle follows from v . lambda and is returned:
sin(gamma) = -v . lambda / V. The height rate in the sink-rate terms is that of
the height point, dh/dt = -lambda . (v + omega x (r_h - r_o)). Above the
highest sample the families go to their free-air values linearly in tau.

Two models (DESIGN.md conventions: P = M^T nu, first index the unit problem):

- ``model="paper"``: the paper's eqs. F_3 and Q_3, first order in
  lambda - lambda0, with Nw in place of the paper's (r_ac - r_cg) x F:
      F = -[dh/dt (Mh + Hh dlam) + u (Mw + Hw dlam)]^T nu - [H dlam/dt]^T nu
          - omega x [(M + H dlam)^T nu]
      Q = -v x [(M + H dlam)^T nu] - u (Nw + HNw dlam)^T nu - dh/dt (Mah)^T nu - [Ha dlam/dt]^T nu
  with dlam = lambda - lambda0, dlam/dt = lambda x omega (a fixed Earth vertical
  seen from the rotating body), Hh = dH/dh. The last two moment terms (the
  height and attitude rates of the body angular impulse Ma) are this
  project's: the paper's r_ac x F has no equivalent for them. ``attitude_effect=False`` sets H = 0 (the paper's
  dashed curves).
- ``model="full"`` (default, the corrected model): the steady tensor model plus
  the remainder quadratic form K of the chosen integration (backwash and
  sidewash of the images, rate terms, and for "kutta_joukowski" induced drag and
  suction), attitude by interpolating the attitude samples where the database
  has them (pitch and roll nodes; linear in theta and phi) and to first order
  through H, Hw, HNw elsewhere, and the sink-rate terms
      F = -u Mw_lam^T nu + K_F nu nu - dh/dt Mh^T nu - [H dlam/dt]^T nu
      Q = -v x (M_lam^T nu) - u Nw_lam^T nu + K_Q nu nu - dh/dt Mah^T nu - [Ha dlam/dt]^T nu.
  At a sampled configuration (lambda0, quasi_steady=True) it reproduces the
  steady solver's force with the local velocity to round-off.

`Model.from_dataset(ds)` extracts plain arrays once: every family resampled on
a dense log-h/c grid and stacked, so a call interpolates one array and does a
few small products (no xarray inside a simulation loop).
"""

from __future__ import annotations

import json
import math

import numpy as np
from numba import njit

from .tables import Tables

DENSE = 400
TENSORS = ("M", "Mw", "Nw", "Ma")
DERIV_H = ("Mh", "Mwh", "Nwh", "Mah")
ATT = ("H", "Hw", "HNw", "Ha")
INTEGRATIONS = ("pressure_jump", "kutta_joukowski")


# offsets of the families in a stacked row, in this order (see Model.from_dataset)
_ORDER = ("M", "Mw", "Nw", "Ma", "Mh", "Mwh", "Nwh", "Mah", "H", "Hw", "HNw", "Ha", "Hh")


@njit(cache=True, fastmath=False)
def _mat(row, o, i, j):  # (6, 3) family
    return row[o + 3 * i + j]


@njit(cache=True, fastmath=False)
def _att(row, o, i, j, d):  # (6, 3, 3) family contracted with a lambda vector d
    b = o + 9 * i + 3 * j
    return row[b] * d[0] + row[b + 1] * d[1] + row[b + 2] * d[2]


@njit(cache=True, fastmath=False)
def _cross(a, b):
    return np.array([a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]])


@njit(cache=True, fastmath=False)
def _loads(row, off, okf, okq, nu, dlam, lam_dot, hdot, paper):
    """Force and moment [N, N m at V = 1 m/s] of the models from one interpolated row."""
    o_m, o_mw, o_nw, o_mh, o_mah = off[0], off[1], off[2], off[4], off[7]
    o_h, o_hw, o_hnw, o_ha, o_hh = off[8], off[9], off[10], off[11], off[12]
    u = nu[0]
    v = nu[:3]
    om = nu[3:]
    p_imp = np.zeros(3)
    f = np.zeros(3)
    q = np.zeros(3)
    for i in range(6):
        for j in range(3):
            m_ij = _mat(row, o_m, i, j) + _att(row, o_h, i, j, dlam)
            p_imp[j] += m_ij * nu[i]
            mw_ij = _mat(row, o_mw, i, j) + _att(row, o_hw, i, j, dlam)
            nw_ij = _mat(row, o_nw, i, j) + _att(row, o_hnw, i, j, dlam)
            mh_ij = _mat(row, o_mh, i, j)
            if paper:
                mh_ij += _att(row, o_hh, i, j, dlam)
            f[j] -= (u * mw_ij + hdot * mh_ij + _att(row, o_h, i, j, lam_dot)) * nu[i]
            q[j] -= (u * nw_ij + hdot * _mat(row, o_mah, i, j) + _att(row, o_ha, i, j, lam_dot)) * nu[i]
    q -= _cross(v, p_imp)
    if paper:
        f -= _cross(om, p_imp)
    else:
        for i in range(6):
            for k in range(6):
                w = nu[i] * nu[k]
                b = 18 * i + 3 * k
                for j in range(3):
                    f[j] += w * row[okf + b + j]
                    q[j] += w * row[okq + b + j]
    return f, q


@njit(cache=True, fastmath=False)
def _interp_row(stack, log_h, x):
    n = log_h.shape[0]
    if x >= log_h[n - 1]:
        return stack[n - 1].copy()
    k = np.searchsorted(log_h, x) - 1
    if k < 0:
        k = 0
    w = (x - log_h[k]) / (log_h[k + 1] - log_h[k])
    return stack[k] * (1.0 - w) + stack[k + 1] * w


@njit(cache=True, fastmath=False)
def _evaluate(stack, log_h, free_row, off, okf, okq, h_over_c, alpha, beta, theta, phi, ph, qh, rh,
              b, c, qs, paper, attitude_effect, quasi_steady, att, thetas, phis, dest, r_hp):
    """(CL, CD, CY, Cx, Cy, Cz, Cl, Cm, Cn, gamma) of one condition."""
    ca, sa, cb, sb = math.cos(alpha), math.sin(alpha), math.cos(beta), math.sin(beta)
    nu = np.array([ca * cb, sb, sa * cb, ph / b, qh / c, rh / b])
    lam = np.array([-math.sin(theta), math.sin(phi) * math.cos(theta), math.cos(phi) * math.cos(theta)])
    dlam = lam - np.array([0.0, 0.0, 1.0])
    gamma = math.asin(max(-1.0, min(1.0, -(nu[0] * lam[0] + nu[1] * lam[1] + nu[2] * lam[2]))))
    # height rate of the height point (the families' d/dh are taken there), rotation included
    vh = nu[:3] + _cross(nu[3:], r_hp)
    hdot = -(vh[0] * lam[0] + vh[1] * lam[1] + vh[2] * lam[2])
    lam_dot = _cross(lam, nu[3:])
    if not attitude_effect:
        dlam[:] = 0.0
        lam_dot[:] = 0.0
    if quasi_steady:
        hdot = 0.0
        lam_dot[:] = 0.0
    if math.isinf(h_over_c):
        row = free_row
    elif math.log(h_over_c) > log_h[-1]:
        # above the highest sample: toward free air, linearly in tau
        h_top = math.exp(log_h[-1])
        w = (math.sqrt(1 + 4 * h_over_c ** 2) - 2 * h_over_c) / (math.sqrt(1 + 4 * h_top ** 2) - 2 * h_top)
        row = free_row + w * (stack[-1] - free_row)
    else:
        row = _interp_row(stack, log_h, math.log(h_over_c))
    if (not paper) and attitude_effect and dest.shape[0] > 0 and not math.isinf(h_over_c):
        if _attitude_row(row, att, log_h, thetas, phis, dest, math.log(h_over_c), theta, phi):
            dlam[:] = 0.0  # the tensors are sampled at this lambda: no first-order correction
    f, q = _loads(row, off, okf, okq, nu, dlam, lam_dot, hdot, paper)
    out = np.empty(10)
    out[0] = -(f[0] * -sa + f[2] * ca) / qs
    out[1] = -(f[0] * nu[0] + f[1] * nu[1] + f[2] * nu[2]) / qs
    out[2] = (f[0] * -ca * sb + f[1] * cb + f[2] * -sa * sb) / qs
    out[3] = f[0] / qs
    out[4] = f[1] / qs
    out[5] = f[2] / qs
    out[6] = q[0] / (qs * b)
    out[7] = q[1] / (qs * c)
    out[8] = q[2] / (qs * b)
    out[9] = gamma
    return out


_KEYS = ("CL", "CD", "CY", "Cx", "Cy", "Cz", "Cl", "Cm", "Cn", "gamma")
ATT_FAMILIES = TENSORS + tuple(f"{k}_{i}" for i in INTEGRATIONS for k in ("K_F", "K_Q"))


@njit(cache=True, fastmath=False)
def _bracket(nodes, x):
    """(k, w) with nodes[k] <= x <= nodes[k+1], or k = -1 outside; a single node gives (0, 0)."""
    n = nodes.shape[0]
    if n == 1:
        return (0, 0.0) if abs(x - nodes[0]) < 1e-12 else (-1, 0.0)
    if x < nodes[0] - 1e-12 or x > nodes[n - 1] + 1e-12:
        return -1, 0.0
    k = min(max(np.searchsorted(nodes, x) - 1, 0), n - 2)
    return k, (x - nodes[k]) / (nodes[k + 1] - nodes[k])


@njit(cache=True, fastmath=False)
def _attitude_row(row, att, log_h, thetas, phis, dest, x, theta, phi):
    """Overwrite the tensors and K of `row` by their attitude samples at (theta, phi);
    returns False (row untouched) outside the node box."""
    ka, wa = _bracket(thetas, theta)
    kb, wb = _bracket(phis, phi)
    if ka < 0 or kb < 0:
        return False
    n = log_h.shape[0]
    if x >= log_h[n - 1]:
        kh, wh = n - 2, 1.0
    else:
        kh = min(max(np.searchsorted(log_h, x) - 1, 0), n - 2)
        wh = (x - log_h[kh]) / (log_h[kh + 1] - log_h[kh])
    na, nb = thetas.shape[0], phis.shape[0]
    for m in range(dest.shape[0]):
        acc = 0.0
        for dh in range(2):
            fh = wh if dh else 1.0 - wh
            for da in range(2 if na > 1 else 1):
                fa = (wa if da else 1.0 - wa) if na > 1 else 1.0
                for db in range(2 if nb > 1 else 1):
                    fb = (wb if db else 1.0 - wb) if nb > 1 else 1.0
                    acc += fh * fa * fb * att[kh + dh, ka + da, kb + db, m]
        row[dest[m]] = acc
    return True


class Model:
    """Database forces as plain arrays; `coefficients(...)` evaluates one condition."""

    def __init__(self, h_dense, stack, slices, shapes, free, S, b, c, rho, origin):
        self._offsets = np.array([slices[n].start for n in _ORDER], dtype=np.int64)
        self._k = {i: (slices[f"K_F_{i}"].start, slices[f"K_Q_{i}"].start) for i in INTEGRATIONS}
        self.log_h = np.log(h_dense)
        self.stack = stack
        self.slices = slices
        self.shapes = shapes
        self.free = free
        self.S, self.b, self.c, self.rho = S, b, c, rho
        self.origin = origin
        self._qs = 0.5 * rho * S
        self._r_hp = np.zeros(3)
        self._free = self._free_row()
        # attitude samples (none: first order in lambda - lambda0 through H)
        self._att = np.zeros((1, 1, 1, 1))
        self._thetas = np.zeros(1)
        self._phis = np.zeros(1)
        self._dest = np.zeros(0, dtype=np.int64)

    @classmethod
    def from_dataset(cls, ds, dense: int = DENSE, use_fits: bool = True) -> "Model":
        """Plain arrays of a database. use_fits=False interpolates the samples everywhere
        (exact at the sampled heights, which the dense grid contains)."""
        tables = Tables.from_dataset(ds)
        names = list(TENSORS + DERIV_H + ATT)
        knames = [f"{k}_{i}" for i in INTEGRATIONS for k in ("K_F", "K_Q")]
        for k in knames:
            tables.samples[k] = ds[k].values
        lo, hi = float(ds["h_over_c"].values[0]), float(ds["h_over_c"].values[-1])
        h_dense = np.unique(np.concatenate([np.geomspace(lo, hi, dense), ds["h_over_c"].values]))
        dense = len(h_dense)
        cols, slices, shapes = [], {}, {}
        start = 0
        for name in names + knames:
            vals = np.array([tables.at(name, h, use_fits) for h in h_dense])
            shapes[name] = vals.shape[1:]
            n = int(np.prod(vals.shape[1:]))
            cols.append(vals.reshape(dense, n))
            slices[name] = slice(start, start + n)
            start += n
        # dH/dh (the paper's Hh) by differences along the dense grid [per m]
        c = float(ds.attrs["c_ref"])
        hh = np.gradient(cols[names.index("H")], h_dense * c, axis=0)
        cols.append(hh)
        slices["Hh"] = slice(start, start + hh.shape[1])
        shapes["Hh"] = shapes["H"]
        stack = np.ascontiguousarray(np.concatenate(cols, axis=1))
        free = {f: ds[f + "_inf"].values for f in TENSORS}
        for k in knames:
            free[k] = ds[k + "_inf"].values
        for name in DERIV_H + ATT + ("Hh",):
            free[name] = np.zeros(shapes[name])
        model = cls(h_dense, stack, slices, shapes, free, float(ds.attrs["S"]), float(ds.attrs["b"]), c,
                    float(ds.attrs["rho"]), np.array(json.loads(ds.attrs["tensor_origin"])))
        model._r_hp = np.array(json.loads(ds.attrs["height_point_coordinates"])) - model.origin
        if "M_att" in ds:
            from scipy.interpolate import PchipInterpolator

            parts, dest = [], []
            for name in ATT_FAMILIES:
                a = ds[name + "_att"].values
                parts.append(a.reshape(a.shape[:3] + (-1,)))
                dest.append(np.arange(slices[name].start, slices[name].stop))
            samples = np.concatenate(parts, axis=3)
            spline = PchipInterpolator(np.log(ds["h_over_c"].values), samples, axis=0)
            model._att = np.ascontiguousarray(spline(np.log(h_dense)))
            model._thetas = ds["theta"].values.astype(float)
            model._phis = ds["phi"].values.astype(float)
            model._dest = np.concatenate(dest).astype(np.int64)
        return model

    def _free_row(self):
        """A stacked row holding the free-air values (h/c = inf)."""
        row = np.zeros(self.stack.shape[1])
        for name, sl in self.slices.items():
            row[sl] = np.asarray(self.free[name]).reshape(-1)
        return row

    def coefficients(self, h_over_c: float, alpha: float, beta: float = 0.0, theta: float | None = None,
                     phi: float = 0.0, p_hat: float = 0.0, q_hat: float = 0.0, r_hat: float = 0.0,
                     model: str = "full", integration: str = "pressure_jump", attitude_effect: bool = True,
                     quasi_steady: bool = False) -> dict:
        """Body-axis Cx, Cy, Cz, Cl, Cm, Cn (moments about the tensor origin), wind-axis CL, CD, CY,
        and the flight-path angle gamma [rad]. theta defaults to level flight (theta = alpha at zero roll).
        quasi_steady=True drops the sink-rate and attitude-rate terms: the configuration
        frozen, as the steady solver sees it."""
        if model not in ("full", "paper"):
            raise ValueError(f"model must be 'full' or 'paper', got {model!r}")
        if integration not in INTEGRATIONS:
            raise ValueError(f"integration must be one of {INTEGRATIONS}, got {integration!r}")
        vals = (alpha, beta, phi, p_hat, q_hat, r_hat) + (() if theta is None else (theta,))
        if not all(math.isfinite(v) for v in vals):
            raise ValueError("non-finite input to the aerodynamic model")
        if theta is None:
            theta = alpha
        if not (h_over_c > 0):
            raise ValueError(f"h/c must be > 0 (or inf for free air), got {h_over_c!r}")
        if math.isfinite(h_over_c) and math.log(h_over_c) < self.log_h[0] - 1e-12:
            raise ValueError(f"h/c = {h_over_c:g} is below the database's lowest height {math.exp(self.log_h[0]):g}")
        k = self._k[integration]
        out = _evaluate(self.stack, self.log_h, self._free, self._offsets, k[0], k[1], float(h_over_c), alpha,
                        beta, theta, phi, p_hat, q_hat, r_hat, self.b, self.c, self._qs, model == "paper",
                        attitude_effect, quasi_steady, self._att, self._thetas, self._phis, self._dest, self._r_hp)
        return dict(zip(_KEYS, out.tolist()))
