"""Aerodynamic force and moment coefficients from the tensor database (Lagrange forces).

Inputs: h/c of the database's height point, alpha, beta, pitch theta and roll
phi to the ground [rad], dimensionless rates p-hat = p b/V, q-hat = q c/V,
r-hat = r b/V. The flight-path angle follows from v . lambda and is returned:
sin(gamma) = -v . lambda / V, the sink rate -dh/dt = V sin(-gamma).

Two models (DESIGN.md conventions: P = M^T nu, first index the unit problem):

- ``model="paper"``: the paper's eqs. F_3 and Q_3, first order in
  lambda - lambda0, with Nw in place of the paper's (r_ac - r_cg) x F:
      F = -[dh/dt (Mh + Hh dlam) + u (Mw + Hw dlam)]^T nu - [H dlam/dt]^T nu
          - omega x [(M + H dlam)^T nu]
      Q = -v x [(M + H dlam)^T nu] - u (Nw + HNw dlam)^T nu - dh/dt (Mah)^T nu
  with dlam = lambda - lambda0, dlam/dt = lambda x omega (a fixed Earth vertical
  seen from the rotating body), Hh = dH/dh. The last moment term (the height
  rate of the body angular impulse) is this project's: the paper's r_ac x F
  has no equivalent for it. ``attitude_effect=False`` sets H = 0 (the paper's
  dashed curves).
- ``model="full"`` (default, the corrected model): the steady tensor model plus
  the remainder quadratic form K of the chosen integration (backwash and
  sidewash of the images, rate terms, and for "kutta_joukowski" induced drag and
  suction), attitude to first order through H, Hw, HNw, and the sink-rate terms
      F = -u Mw_lam^T nu + K_F nu nu - dh/dt Mh^T nu - [H dlam/dt]^T nu
      Q = -v x (M_lam^T nu) - u Nw_lam^T nu + K_Q nu nu - dh/dt Mah^T nu.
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

from .tables import Tables

DENSE = 400
TENSORS = ("M", "Mw", "Nw", "Ma")
DERIV_H = ("Mh", "Mwh", "Nwh", "Mah")
ATT = ("H", "Hw", "HNw", "Ha")
INTEGRATIONS = ("pressure_jump", "kutta_joukowski")
LAMBDA0 = np.array([0.0, 0.0, 1.0])


def ground_normal(theta: float, phi: float) -> np.ndarray:
    return np.array([-math.sin(theta), math.sin(phi) * math.cos(theta), math.cos(phi) * math.cos(theta)])


class Model:
    """Database forces as plain arrays; `coefficients(...)` evaluates one condition."""

    def __init__(self, h_dense, stack, slices, shapes, free, S, b, c, rho, origin):
        self.log_h = np.log(h_dense)
        self.stack = stack
        self.slices = slices
        self.shapes = shapes
        self.free = free
        self.S, self.b, self.c, self.rho = S, b, c, rho
        self.origin = origin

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
        return cls(h_dense, stack, slices, shapes, free, float(ds.attrs["S"]), float(ds.attrs["b"]), c,
                   float(ds.attrs["rho"]), np.array(json.loads(ds.attrs["tensor_origin"])))

    def _row(self, h_over_c):
        if math.isinf(h_over_c):
            return None
        if not (math.isfinite(h_over_c) and h_over_c > 0):
            raise ValueError(f"h/c must be > 0 (or inf for free air), got {h_over_c!r}")
        x = math.log(h_over_c)
        lh = self.log_h
        if x < lh[0] - 1e-12:
            raise ValueError(f"h/c = {h_over_c:g} is below the database's lowest height {math.exp(lh[0]):g}")
        if x >= lh[-1]:
            return self.stack[-1]
        k = int(np.searchsorted(lh, x)) - 1
        k = max(k, 0)
        w = (x - lh[k]) / (lh[k + 1] - lh[k])
        return self.stack[k] * (1 - w) + self.stack[k + 1] * w

    def _get(self, row, name):
        if row is None:
            return self.free[name]
        return row[self.slices[name]].reshape(self.shapes[name])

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
        ca, sa, cb, sb = math.cos(alpha), math.sin(alpha), math.cos(beta), math.sin(beta)
        v = np.array([ca * cb, sb, sa * cb])  # V = 1 m/s: coefficients do not depend on V
        om = np.array([p_hat / self.b, q_hat / self.c, r_hat / self.b])
        nu = np.concatenate([v, om])
        lam = ground_normal(theta, phi)
        dlam = lam - LAMBDA0 if attitude_effect else np.zeros(3)
        hdot = -float(v @ lam)                 # dh/dt [m/s per m/s]
        gamma = math.asin(max(-1.0, min(1.0, hdot)))
        if quasi_steady:
            hdot = 0.0
        row = self._row(h_over_c)
        g = lambda n: self._get(row, n)  # noqa: E731
        m = g("M") + g("H") @ dlam
        mw = g("Mw") + g("Hw") @ dlam
        nw = g("Nw") + g("HNw") @ dlam
        lam_dot = np.zeros(3) if quasi_steady else np.cross(lam, om)
        u = v[0]
        p_imp = m.T @ nu
        f_att_rate = -(g("H") @ lam_dot).T @ nu if attitude_effect else np.zeros(3)
        if model == "paper":
            mh = g("Mh") + (g("Hh") @ dlam if attitude_effect else 0.0)
            f = -(hdot * mh + u * mw).T @ nu + f_att_rate - np.cross(om, p_imp)
            q = -np.cross(v, p_imp) - u * nw.T @ nu - hdot * g("Mah").T @ nu
        else:
            kf, kq = g(f"K_F_{integration}"), g(f"K_Q_{integration}")
            f = -u * mw.T @ nu + np.einsum("i,k,ikj->j", nu, nu, kf) - hdot * g("Mh").T @ nu + f_att_rate
            q = (-np.cross(v, p_imp) - u * nw.T @ nu + np.einsum("i,k,ikj->j", nu, nu, kq)
                 - hdot * g("Mah").T @ nu)
        qs = 0.5 * self.rho * self.S
        zw = np.array([-sa, 0.0, ca])
        yw = np.array([-ca * sb, cb, -sa * sb])
        return {"CL": float(-f @ zw / qs), "CD": float(-f @ v / qs), "CY": float(f @ yw / qs),
                "Cx": float(f[0] / qs), "Cy": float(f[1] / qs), "Cz": float(f[2] / qs),
                "Cl": float(q[0] / (qs * self.b)), "Cm": float(q[1] / (qs * self.c)),
                "Cn": float(q[2] / (qs * self.b)), "gamma": gamma}
