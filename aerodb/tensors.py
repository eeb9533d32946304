"""Apparent-mass tensors of one configuration from the unit-velocity potentials.

Generalised velocity nu = (u, v, w, p, q, r) in body axes (DESIGN.md). With a
rigid wake straight along body -x (truncated where it meets the ground; the
image closes it) the flow is linear in nu: six unit problems, one LU
factorisation, give the ring strengths Gamma_i per unit nu_i
([m] for translations, [m^2] for rotations about the tensor origin r_o).

Tensors (first index the unit problem i, last the direction j; SI units,
kg for the u, v, w rows and kg m for the p, q, r rows):

- M_ij  = rho sum_rings Gamma_i (A n)_j                   body impulse P = M^T nu
- Ma_ij = rho sum_rings Gamma_i [(1/3) loop x (x x dl)]_j  body angular impulse about r_o
- Mw_ij = rho sum_strips Gamma_i,TE (ds x e_w)_j           impulse of a unit wake length
- Nw_ij = rho sum_strips Gamma_i,TE [(r_s - r_o) x (ds x e_w)]_j   its moment about r_o

ds is the rear segment of each trailing-edge strip from port to starboard,
r_s its midpoint, e_w = (-1, 0, 0) the wake direction. Steady, omega = 0:
F = -u Mw^T nu and Q(r_o) = -v x (M^T nu) - u Nw^T nu equal the solver's
linearised pressure-jump force on a planar lattice (the bookkeeping identity).

Contents
--------
- `Configuration`: lattice, ground (or None), tensor origin, rho.
- `UnitSolution` / `unit_solution(config)`: the six unit problems.
- `apparent_mass(unit)`: dict of M, Mw, Nw as (6, 3) arrays.
- `tensor_force(tensors, nu)`: the steady tensor model's F and Q(r_o).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from vlm.ground import Ground
from vlm.steady import SteadySettings, SteadySystem, assemble

BODY_X_WAKE = np.array([-1.0, 0.0, 0.0])
LABELS_I = ("u", "v", "w", "p", "q", "r")
LABELS_J = ("x", "y", "z")


@dataclass(frozen=True)
class Configuration:
    """One configuration of the database: lattice, ground (None: free air), tensor origin [m], rho [kg/m^3]."""

    lattice: object
    ground: Ground | None
    origin: tuple = (0.0, 0.0, 0.0)
    rho: float = 1.225
    settings: SteadySettings = SteadySettings(wake_direction="body_x")


@dataclass
class UnitSolution:
    """Ring strengths (N, 6) of the six unit problems and the factorised system."""

    config: Configuration
    system: SteadySystem
    gamma: np.ndarray


def unit_solution(config: Configuration) -> UnitSolution:
    """Solve the six unit problems of a configuration with one LU factorisation."""
    system = assemble(config.lattice, config.ground, BODY_X_WAKE, config.settings)
    gamma = system.solve(system.rhs_unit(config.origin))
    return UnitSolution(config, system, gamma)


def apparent_mass(unit: UnitSolution) -> dict:
    """M, Mw, Nw (6, 3) of a unit solution [kg, kg m rows]."""
    lat = unit.system.lattice
    rho = unit.config.rho
    g = unit.gamma
    area = (lat.ring_area[:, None] * lat.ring_normal)
    m = rho * g.T @ area
    ds = lat.te_starboard - lat.te_port
    nds = np.cross(ds, unit.system.wake.direction)
    g_te = g[lat.te_ring]
    mw = rho * g_te.T @ nds
    r_s = 0.5 * (lat.te_starboard + lat.te_port) - np.asarray(unit.config.origin, float)
    nw = rho * g_te.T @ np.cross(r_s, nds)
    return {"M": m, "Mw": mw, "Nw": nw, "Ma": rho * g.T @ ring_angular_impulse(lat, unit.config.origin)}


def ring_angular_impulse(lattice, origin) -> np.ndarray:
    """(N, 3) angular impulse per unit circulation of each ring about origin, (1/3) loop x (x x dl) [m^3].

    Exact for straight segments: int_0^1 x (x . d) - d (x . x) dt with x = a + t d
    is a (a.d + d.d/2) - d (a.a + a.d/2).
    """
    c = lattice.corners - np.asarray(origin, float)
    a = c
    d = np.roll(c, -1, axis=1) - c
    ad = np.einsum("rsk,rsk->rs", a, d)
    dd = np.einsum("rsk,rsk->rs", d, d)
    aa = np.einsum("rsk,rsk->rs", a, a)
    seg = a * (ad + 0.5 * dd)[..., None] - d * (aa + 0.5 * ad)[..., None]
    return seg.sum(axis=1) / 3.0


def tensor_force(tensors: dict, nu) -> tuple[np.ndarray, np.ndarray]:
    """Steady tensor model at omega = 0 with the body-x wake: F = -u Mw^T nu,
    Q(r_o) = -v x (M^T nu) - u Nw^T nu [N, N m]."""
    nu = np.asarray(nu, float)
    u = nu[0]
    impulse = tensors["M"].T @ nu
    f = -u * tensors["Mw"].T @ nu
    q = -np.cross(nu[:3], impulse) - u * tensors["Nw"].T @ nu
    return f, q


FAMILIES = ("M", "Mw", "Nw", "Ma")
ATTITUDE = {"M": "H", "Mw": "Hw", "Nw": "HNw", "Ma": "Ha"}


def _at(config: Configuration, lam=None, h=None) -> dict:
    g = config.ground
    g2 = Ground(tuple(lam) if lam is not None else g.lam, float(h) if h is not None else g.h, g.height_point,
                g.height_point_name)
    return apparent_mass(unit_solution(Configuration(config.lattice, g2, config.origin, config.rho,
                                                     config.settings)))


def tensor_families(config: Configuration, h_step: float = 1e-2, lam_step: float = 1e-2,
                    unit: UnitSolution | None = None) -> dict:
    """M, Mw, Nw at a configuration and their derivatives by central differences.

    Height derivatives `Mh`, `Mwh`, `Nwh` = d/dh [per m] at constant lambda (the
    wake moves with the body); attitude derivatives `H`, `Hw`, `HNw` (6, 3, 3) =
    d/dlambda_k at constant height of the height point, through the homogeneous
    extension of the ground plane {lambda . (r - r_h) = h} to non-unit lambda
    (so d/dlambda_z = -h d/dh exactly). Steps are relative: h_step * h and
    lam_step. Free air (ground None) has no derivatives.
    """
    base = apparent_mass(unit if unit is not None else unit_solution(config))
    out = dict(base)
    if config.ground is None:
        return out
    g = config.ground
    lam = np.asarray(g.lam, float)
    dh = h_step * g.h
    up, down = _at(config, h=g.h + dh), _at(config, h=g.h - dh)
    for f in FAMILIES:
        out[f + "h"] = (up[f] - down[f]) / (2 * dh)
    for hname in ATTITUDE.values():
        out[hname] = np.zeros((6, 3, 3))
    for k in range(3):
        e = np.zeros(3)
        e[k] = lam_step
        p, m = _at(config, lam=lam + e), _at(config, lam=lam - e)
        for f, hname in ATTITUDE.items():
            out[hname][:, :, k] = (p[f] - m[f]) / (2 * lam_step)
    return out


def remainder(unit: UnitSolution, moment_point=None) -> dict:
    """Remainder tensors K (6, 6, 3): solver force minus steady tensor model, as quadratic forms.

    With the body-x wake every solver force with the local velocity is an exact
    quadratic form in nu: Gamma and the induced velocity are linear in nu. For
    each integration ("pressure_jump", "kutta_joukowski") K_F and K_Q (moment about the
    tensor origin) are symmetric in (i, i2), and at this configuration
    F = -u Mw^T nu + nu_i nu_i2 K_F[i, i2] (likewise Q with -v x M^T nu - u Nw^T nu)
    reproduce the solver to round-off, rate terms, backwash and suction included.
    """
    from vlm.forces import integrate_rings_bilinear, segment_midpoints

    lat = unit.system.lattice
    origin = np.asarray(unit.config.origin, float)
    rho = unit.config.rho
    mids = segment_midpoints(lat)
    rel = mids - origin
    v_unit = []
    for i in range(6):
        if i < 3:
            vk = np.broadcast_to(-np.eye(3)[i], mids.shape)
        else:
            vk = -np.cross(np.eye(3)[i - 3], rel)
        v_unit.append(vk + unit.system.velocity(mids, unit.gamma[:, i]))
    out = {}
    t = apparent_mass(unit)
    tf = np.zeros((6, 6, 3))
    tq = np.zeros((6, 6, 3))
    for i in range(6):  # the tensor model's bilinear form, symmetrised
        tf[0, i] -= 0.5 * t["Mw"][i]
        tf[i, 0] -= 0.5 * t["Mw"][i]
        tq[0, i] -= 0.5 * t["Nw"][i]
        tq[i, 0] -= 0.5 * t["Nw"][i]
        for a in range(3):
            c = -np.cross(np.eye(3)[a], t["M"][i])
            tq[a, i] += 0.5 * c
            tq[i, a] += 0.5 * c
    bil = integrate_rings_bilinear(lat, unit.gamma, np.stack(v_unit), rho, origin)
    for name, key in (("pressure_jump", "pj"), ("kutta_joukowski", "kj")):
        bf, bq = bil[key + "_force"], bil[key + "_moment"]
        out[name] = {"K_F": 0.5 * (bf + bf.transpose(1, 0, 2)) - tf,
                     "K_Q": 0.5 * (bq + bq.transpose(1, 0, 2)) - tq}
    return out


def model_force(tensors: dict, k: dict | None, nu) -> tuple[np.ndarray, np.ndarray]:
    """Steady tensor model plus the remainder quadratic form: (F, Q about the tensor origin)."""
    f, q = tensor_force(tensors, nu)
    if k is not None:
        nu = np.asarray(nu, float)
        f = f + np.einsum("i,k,ikj->j", nu, nu, k["K_F"])
        q = q + np.einsum("i,k,ikj->j", nu, nu, k["K_Q"])
    return f, q
