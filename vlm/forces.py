"""Force integrations on a vortex-ring lattice, coefficients, Trefftz-plane drag.

Two integrations, side by side (DESIGN.md), and the one the geometry's edges call for:

- pressure jump: each ring's bound segments carry that ring's Gamma; their
  Kutta-Joukowski forces rho Gamma (V x dl) are projected on the ring normal,
  ring by ring (Katz & Plotkin's dp A n; the normal force has no leading-edge
  suction). The rear segment of a trailing-edge ring is shed (its vortex
  continues into the wake) and carries no bound force.
- full Kutta-Joukowski: the same segment forces, not projected (with suction).
- edge (the one a vehicle flies): each ring's pressure-jump force plus its surface's
  suction efficiency times the ring's in-plane (suction) part, KJ - PJ: a rounded leading edge
  (`edge = "rounded"`, efficiency eta in [0, 1], 1 by default) keeps eta of its suction, a sharp
  one (`edge = "sharp"`) none, and with the leading edges separated gets the suction analogy's
  vortex lift instead. On a lattice of rounded surfaces at eta = 1 it is the full KJ force, on one
  of sharp surfaces the pressure jump, bit for bit.

V is the local velocity at the segment midpoints (kinematic plus induced by
lattice, wake and images), or the kinematic velocity alone for the linearised
forces. Moments are taken about a stated point.

Contents
--------
- `Loads`: force and moment [N, N m] of one integration, and coefficients.
- `integrate_rings(lattice, gamma, seg_velocity, rho, moment_point, dgamma_dt)`;
  `integrate_rings_bilinear(...)`: the same for many strength sets and velocity fields at once;
  `integrate_edge(...)`: the edge integration; `suction_weights(lattice)`: its per-ring weights.
- `leading_edge_suction(lattice, gamma, seg_velocity, rho)`: the in-plane force of
  each strip along the normal of its sharp leading edge (Lamar's suction distribution);
  `suction_forms(...)`: the same for every pair of strength sets and velocity fields;
  `edge_strips(lattice)`: the sharp edges' strips and the map from ring forces to their suction.
- `suction_analogy(lattice, gamma, seg_velocity, rho, moment_point)`: Polhamus'
  leading-edge-separated loads: the suction rotated onto the wing's normal.
- `coefficients(loads, ...)` (wind axes from `frames`).
- `trefftz_drag(...)`: induced drag from the Trefftz plane, images included.
- `segment_midpoints(lattice)`, `segment_strengths(lattice, gamma)`: the unique segments'
  midpoints and net strengths; `add_loads(a, b)`: two loads summed.
- `EdgeSuction`: a lattice's strip suction (`leading_edge_suction`'s result);
  `with_le_separation(model, ...)`: the two integrations with the leading-edge model applied;
  `checked_le_model(value, allowed, where)`: a leading-edge model's name checked;
  `MIN_ANALOGY_SWEEP_DEG`: the least leading-edge sweep the analogy takes.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from frames import wind_coefficients

from .errors import InputError


@dataclass(frozen=True)
class Loads:
    """Aerodynamic force and moment of one integration, body axes.

    force : (3,) [N]; moment : (3,) [N m] about `moment_point` (3,) [m].
    """

    force: np.ndarray
    moment: np.ndarray
    moment_point: np.ndarray

    def about(self, point) -> "Loads":
        """The same loads with the moment transferred to another point [m]."""
        p = np.asarray(point, float)
        return Loads(self.force, self.moment + np.cross(self.moment_point - p, self.force), p)


def coefficients(loads: Loads, reference, speed: float, alpha: float, beta: float, rho: float) -> dict:
    """Coefficients of `loads`: wind-axis CL, CD, CY; body-axis Cx, Cy, Cz; Cl, Cm, Cn.

    CL = -F . z_w / (q S) (lift up), CD = -F . x_w / (q S), CY = F . y_w / (q S);
    moments about the reference moment point, Cl = L / (q S b), Cm = M / (q S c_ref),
    Cn = N / (q S b), q = rho V^2 / 2.
    """
    ld = loads.about(reference.moment_point)
    qs = 0.5 * rho * speed * speed * reference.S
    return wind_coefficients(ld.force, ld.moment, alpha, beta, qs, reference.b, reference.c_ref)


def segment_midpoints(lattice) -> np.ndarray:
    """Midpoints (S, 3) of the lattice's unique segments [m]."""
    return 0.5 * (lattice.seg_a + lattice.seg_b)


def segment_strengths(lattice, gamma) -> np.ndarray:
    """Net circulation (S,) [m^2/s] of each unique segment a -> b: the sum of the strengths of the
    rings that share it, each with the sign of its direction along the segment; gamma (N, K), K
    strength sets: (S, K)."""
    gamma = np.asarray(gamma, float)
    if gamma.ndim == 2:
        return np.stack([segment_strengths(lattice, g) for g in gamma.T], axis=1)
    g = gamma[:, None] * lattice.ring_segment_sign
    return np.bincount(lattice.ring_segments.reshape(-1), weights=g.reshape(-1), minlength=len(lattice.seg_a))


def integrate_rings(lattice, gamma, seg_velocity, rho: float, moment_point,
                    dgamma_dt=None) -> tuple[Loads, Loads]:
    """Pressure-jump and full Kutta-Joukowski loads of ring strengths `gamma` (N,) [m^2/s].

    Parameters
    ----------
    seg_velocity : (S, 3) air velocity relative to the body at the unique
        segment midpoints [m/s].
    dgamma_dt : (N,) or None; when given, the unsteady Bernoulli term -rho dGamma/dt A n
        per ring (at the collocation point; the sign of the lift of a positive Gamma)
        is added to both integrations.

    Returns
    -------
    (pressure_jump, kutta_joukowski) : `Loads` about `moment_point`.
    """
    mp = np.asarray(moment_point, float)
    f, fp, r = _ring_forces(lattice, gamma, seg_velocity, rho, mp)
    kj_f, kj_m = f.sum(axis=0), _moment_sum(r, f)
    pj_f, pj_m = fp.sum(axis=0), _moment_sum(r, fp)
    if dgamma_dt is not None:
        fu, mu = _unsteady_term(lattice, dgamma_dt, rho, mp)
        kj_f, kj_m, pj_f, pj_m = kj_f + fu, kj_m + mu, pj_f + fu, pj_m + mu
    return Loads(pj_f, pj_m, mp), Loads(kj_f, kj_m, mp)


def suction_weights(lattice) -> np.ndarray:
    """(N,) the share of each ring's suction (its KJ - PJ force) the edge integration keeps: its
    surface's suction efficiency for a rounded leading edge, 0 for a sharp one."""
    eff = lattice.suction_efficiency or (1.0,) * len(lattice.sharp_leading_edge)
    eta = np.array([0.0 if sharp else e for sharp, e in zip(lattice.sharp_leading_edge, eff)])
    return eta[lattice.surface]


def integrate_edge(lattice, gamma, seg_velocity, rho: float, moment_point, dgamma_dt=None) -> Loads:
    """The edge integration's loads (module docstring): per ring PJ + w (KJ - PJ), w =
    `suction_weights` (attached flow; `with_le_separation` adds the sharp edges' vortex lift)."""
    mp = np.asarray(moment_point, float)
    f, fp, r = _ring_forces(lattice, gamma, seg_velocity, rho, mp)
    w = np.repeat(suction_weights(lattice), 4)[:, None]  # (4N, 1): the ring's four segments
    fe = fp + w * (f - fp)
    ld = Loads(fe.sum(axis=0), _moment_sum(r, fe), mp)
    if dgamma_dt is not None:
        fu, mu = _unsteady_term(lattice, dgamma_dt, rho, mp)
        ld = Loads(ld.force + fu, ld.moment + mu, mp)
    return ld


def _ring_forces(lattice, gamma, seg_velocity, rho, mp):
    """Per bound segment (4N, 3): the KJ force, its pressure-jump part (on the ring normal) and
    the arm from mp."""
    f = _segment_forces(lattice, np.asarray(gamma, float), seg_velocity, rho)   # (N, 4, 3)
    n = lattice.ring_normal
    fp = np.einsum("rsk,rk->rs", f, n)[..., None] * n[:, None, :]
    r = (segment_midpoints(lattice)[lattice.ring_segments] - mp).reshape(-1, 3)
    return f.reshape(-1, 3), fp.reshape(-1, 3), r


def _unsteady_term(lattice, dgamma_dt, rho, mp):
    """The unsteady Bernoulli force -rho dGamma/dt A n (summed) and its moment about mp: positive
    Gamma lifts along -n (n points down on a wing), and so does a growing Gamma."""
    fu = -rho * np.asarray(dgamma_dt, float)[:, None] * lattice.ring_area[:, None] * lattice.ring_normal
    return fu.sum(axis=0), _moment_sum(lattice.collocation - mp, fu)


def _cross(a, b):
    """a x b over the last axis (numpy's cross takes twice as long on these small arrays)."""
    out = np.empty(np.broadcast_shapes(a.shape, b.shape))
    ax, ay, az = a[..., 0], a[..., 1], a[..., 2]
    bx, by, bz = b[..., 0], b[..., 1], b[..., 2]
    np.subtract(ay * bz, az * by, out=out[..., 0])
    np.subtract(az * bx, ax * bz, out=out[..., 1])
    np.subtract(ax * by, ay * bx, out=out[..., 2])
    return out


def _moment_sum(r, f):
    """Sum over rows of r x f, (M, 3) each, as three dot products."""
    return np.array([r[:, 1] @ f[:, 2] - r[:, 2] @ f[:, 1], r[:, 2] @ f[:, 0] - r[:, 0] @ f[:, 2],
                     r[:, 0] @ f[:, 1] - r[:, 1] @ f[:, 0]])


def integrate_rings_bilinear(lattice, gammas, seg_velocities, rho: float, moment_point) -> dict:
    """`integrate_rings` for every pair of m strength sets and k velocity fields at once.

    The bound Kutta-Joukowski force rho Gamma V x dl is bilinear in (Gamma, V), so the loads of
    strengths gammas[:, a] (N, m) in the velocity field seg_velocities[b] (k, S, 3) are arrays
    (m, k, 3): {"pj_force", "pj_moment", "kj_force", "kj_moment"} about `moment_point`, equal to
    m * k calls of `integrate_rings` (without dGamma/dt) to round-off; and "edge_force",
    "edge_moment" of `integrate_edge`.
    """
    g = np.asarray(gammas, float)
    w = np.asarray(seg_velocities, float)
    idx = lattice.ring_segments
    dl = (lattice.seg_b - lattice.seg_a)[idx] * lattice.ring_segment_sign[..., None]
    dl = np.where(lattice.shed[..., None], 0.0, dl)
    c = np.cross(w[:, idx], dl[None])                       # (k, N, 4, 3): V x dl per segment
    n = lattice.ring_normal
    r = segment_midpoints(lattice)[idx] - np.asarray(moment_point, float)
    kj_f = c.sum(axis=2)                                    # (k, N, 3): each ring's force per unit strength
    cs = np.einsum("krsj,rj->krs", c, n)                    # normal part of each segment's force
    pj_f = cs.sum(axis=2)[..., None] * n                    # (k, N, 3)
    kj_m = np.cross(r[None], c).sum(axis=2)                 # (k, N, 3)
    pj_m = np.einsum("krs,rsj->krj", cs, np.cross(r, n[:, None, :]))
    nk, nr = c.shape[0], c.shape[1]

    def contract(gam, per_ring):  # sum_r gam[r, a] per_ring[k, r, j] -> (a, k, 3), one matrix product
        return rho * (gam.T @ per_ring.transpose(1, 0, 2).reshape(nr, 3 * nk)).reshape(-1, nk, 3)

    out = {"kj_force": contract(g, kj_f), "kj_moment": contract(g, kj_m),
           "pj_force": contract(g, pj_f), "pj_moment": contract(g, pj_m)}
    # the edge integration: per ring PJ + w (KJ - PJ)
    w = suction_weights(lattice)[None, :, None]
    out["edge_force"] = contract(g, pj_f + w * (kj_f - pj_f))
    out["edge_moment"] = contract(g, pj_m + w * (kj_m - pj_m))
    return out


def add_loads(a: Loads, b: Loads) -> Loads:
    """Sum of two loads (b's moment transferred to a's point)."""
    b = b.about(a.moment_point)
    return Loads(a.force + b.force, a.moment + b.moment, a.moment_point)


def checked_le_model(value, allowed, where: str):
    """The leading-edge model `value` if it is one of `allowed` (None: attached; False reads as
    None, the natural "off"), else InputError naming `where`."""
    if value is False:
        return None
    if value not in allowed:
        raise InputError(f"{where}: le_separation must be one of {', '.join(map(repr, allowed))}, got {value!r}")
    return value


def with_le_separation(model, lattice, gamma, seg_velocity, rho: float, pj: Loads, kj: Loads) -> tuple[Loads, Loads]:
    """The loads (pj, kj) of attached flow, or with the leading edges separated under `model`
    ("suction_analogy": `suction_analogy` added to both; None: unchanged)."""
    if model != "suction_analogy":
        return pj, kj
    dpj, dkj = suction_analogy(lattice, gamma, seg_velocity, rho, pj.moment_point)
    return add_loads(pj, dpj), add_loads(kj, dkj)


def _segment_forces(lattice, gamma, seg_velocity, rho):
    """Kutta-Joukowski forces (N, 4, 3) rho Gamma V x dl of the rings' bound segments [N]."""
    idx = lattice.ring_segments
    dl = (lattice.seg_b - lattice.seg_a)[idx] * lattice.ring_segment_sign[..., None]
    f = rho * np.asarray(gamma, float)[:, None, None] * _cross(seg_velocity[idx], dl)
    f[lattice.shed] = 0.0
    return f


#: least leading-edge sweep [deg] the suction analogy is applied to
MIN_ANALOGY_SWEEP_DEG = 45.0


@dataclass(frozen=True)
class EdgeSuction:
    """Leading-edge suction of each strip of the sharp-edged surfaces.

    ring : (T,) leading-edge ring of the strip; force : (T,) suction [N], acting along
    `direction`; direction : (T, 3) unit in-plane normal of the leading edge, pointing
    forward out of the wing; normal : (T, 3) unit normal of the leading-edge ring;
    point : (T, 3) midpoint of the leading-edge segment [m], where the suction acts;
    sweep_deg : (T,) sweep of the edge from the body y axis, in the ring's plane [deg].
    """

    ring: np.ndarray
    force: np.ndarray
    direction: np.ndarray
    normal: np.ndarray
    point: np.ndarray
    sweep_deg: np.ndarray


def leading_edge_suction(lattice, gamma, seg_velocity, rho: float) -> EdgeSuction:
    """Suction of each strip along its sharp leading edge (body axes, SI).

    A vortex lattice carries the leading-edge singularity's suction as the
    in-plane part of its bound segments' Kutta-Joukowski forces, spread over the
    strip (Lamar, NASA TN D-7921, 1975). The strip's thrust (that in-plane
    force along the body x axis, laid in the ring's plane) divided by the cosine
    of the local sweep is its suction, normal to the edge: the chordwise segments
    carry in-plane side forces of their own (normalwash across a streamwise
    vortex), which the thrust leaves out and a projection on the edge normal,
    nearly spanwise on a slender wing, would not (26% more suction on the AR-1
    delta). Edges within 3 deg of streamwise, and strips of surfaces whose leading
    edge is rounded (`sharp_leading_edge` False: a file's edge = "rounded"), carry none.
    """
    f = _segment_forces(lattice, gamma, seg_velocity, rho).sum(axis=1)
    geo, project = edge_strips(lattice)
    return EdgeSuction(geo["ring"], project(f), geo["direction"], geo["normal"], geo["point"], geo["sweep_deg"])


def edge_strips(lattice):
    """The strips of the sharp leading edges (`leading_edge_suction`): their geometry {"ring",
    "direction", "normal", "point", "sweep_deg"} and the map from ring forces (..., N, 3) to the
    strips' suction (..., T) [N] (linear: it takes the bilinear forces of many strength sets too)."""
    n = lattice.ring_normal
    sharp = np.array(lattice.sharp_leading_edge, bool)[lattice.surface]
    key = lattice.surface.astype(np.int64) * (int(lattice.span_index.max()) + 1) + lattice.span_index
    le = np.flatnonzero((lattice.chord_index == 0) & sharp)
    order = np.argsort(key[le])
    ks = key[le][order]
    sel = np.isin(key, ks)
    strip = order[np.searchsorted(ks, key[sel])]
    a, b = lattice.corners[le, 0], lattice.corners[le, 1]
    t = np.cross(b - a, n[le])
    t /= np.linalg.norm(t, axis=1)[:, None]
    # forward: from the ring's collocation point towards its front segment
    t *= np.sign(np.einsum("rk,rk->r", t, 0.5 * (a + b) - lattice.collocation[le]))[:, None]
    # body x laid in the ring's plane: the thrust direction
    ex = np.array([1.0, 0.0, 0.0]) - n[le][:, 0:1] * n[le]
    ex /= np.linalg.norm(ex, axis=1)[:, None]
    cos_sweep = np.einsum("rk,rk->r", t, ex)
    ok = cos_sweep > math.sin(math.radians(3.0))
    # each ring's thrust (its in-plane force along ex of its strip), summed per strip
    ring_ex = np.zeros_like(n)
    ring_ex[np.flatnonzero(sel)] = ex[strip]

    def project(f):
        f = np.asarray(f, float)
        f_plane = f - np.einsum("...rk,rk->...r", f, n)[..., None] * n
        thrust = np.einsum("...rk,rk->...r", f_plane, ring_ex)[..., sel]
        total = np.zeros(thrust.shape[:-1] + (len(le),))
        np.add.at(total, (Ellipsis, strip), thrust)
        return np.where(ok, total / np.where(ok, cos_sweep, 1.0), 0.0)

    geo = {"ring": le, "direction": t, "normal": n[le], "point": 0.5 * (a + b),
           "sweep_deg": np.degrees(np.arccos(np.clip(cos_sweep, -1.0, 1.0)))}
    return geo, project


def suction_forms(lattice, gammas, seg_velocities, rho: float):
    """`leading_edge_suction` for every pair of m strength sets gammas (N, m) and k velocity
    fields seg_velocities (k, S, 3) at once (the suction is bilinear in them): the strips'
    geometry (as `edge_strips`) and the suction (m, k, T) [N]."""
    g = np.asarray(gammas, float)
    w = np.asarray(seg_velocities, float)
    idx = lattice.ring_segments
    dl = (lattice.seg_b - lattice.seg_a)[idx] * lattice.ring_segment_sign[..., None]
    dl = np.where(lattice.shed[..., None], 0.0, dl)
    c = np.cross(w[:, idx], dl[None]).sum(axis=2)               # (k, N, 3): V x dl per ring
    f = rho * g.T[:, None, :, None] * c[None]                   # (m, k, N, 3)
    geo, project = edge_strips(lattice)
    return geo, project(f)


def suction_analogy(lattice, gamma, seg_velocity, rho: float, moment_point) -> tuple[Loads, Loads]:
    """Increments (pressure jump, Kutta-Joukowski) of Polhamus' leading-edge-separated loads [N, N m].

    Polhamus' analogy (NASA TN D-3767, 1966): with a sharp leading edge the flow
    separates into a vortex whose normal force equals the suction that attached
    flow would have had there. Each strip's suction (`leading_edge_suction`,
    negative values, an aft-pointing in-plane force, taken as none) is rotated onto
    the leading-edge ring's normal, on the side of the strip's own normal load,
    and acts at the edge. The pressure-jump integration has no suction and gains
    this normal force; the Kutta-Joukowski one also loses the suction itself.
    Evaluated with the instantaneous suction, the vortex lift follows the attached
    solution without lag (quasi-steady vortex), ground images included. Validated
    in symmetric flight only: in sideslip each edge keeps its own suction (AR-1
    delta, beta 5 deg: the lattice gives the leeward edge about 1% more, so the
    vortex lift lowers |Cl| by 2%; experiments on deltas show the windward vortex
    gaining, not checked here). The Kutta-Joukowski integration loses each strip's
    suction along the edge normal; the rest of its in-plane force (side forces of
    the chordwise segments) stays.

    The analogy holds where the separated sheet rolls up into a vortex that stays
    over the wing: highly swept sharp edges (validated here on deltas of 63 and
    76 deg sweep). A sharp edge swept less than `MIN_ANALOGY_SWEEP_DEG` is refused
    (InputError) rather than given a vortex lift it would not have; mark that
    surface's leading edge rounded, or run attached flow.
    """
    es = leading_edge_suction(lattice, gamma, seg_velocity, rho)
    low = es.sweep_deg < MIN_ANALOGY_SWEEP_DEG
    if np.any(low):
        k = int(np.argmin(es.sweep_deg))
        name = lattice.surface_names[int(lattice.surface[es.ring[k]])]
        raise InputError(
            f"leading-edge separation (suction analogy) needs sharp edges swept {MIN_ANALOGY_SWEEP_DEG:g} deg or "
            f"more; surface {name!r} has a sharp leading edge swept {es.sweep_deg[k]:.1f} deg: mark it rounded "
            "(edge = \"rounded\" in its geometry file) or run attached flow")
    s = np.maximum(es.force, 0.0)
    # the strip's normal load lifts along -n for a positive leading-edge ring strength
    side = -np.sign(np.asarray(gamma, float)[es.ring])[:, None] * es.normal
    f_v = s[:, None] * side
    f_s = s[:, None] * es.direction
    r = es.point - np.asarray(moment_point, float)
    mp = np.asarray(moment_point, float)
    pj = Loads(f_v.sum(axis=0), np.cross(r, f_v).sum(axis=0), mp)
    kj = Loads((f_v - f_s).sum(axis=0), np.cross(r, f_v - f_s).sum(axis=0), mp)
    return pj, kj


def trefftz_drag(lattice, gamma, wake_direction, ground, rho: float, speed: float) -> float:
    """Induced drag [N] from the Trefftz plane, with the ground image.

    The trailing vortices leave the trailing-edge nodes along `wake_direction`
    (unit, downstream) with strength Gamma(port strip) - Gamma(starboard strip);
    far downstream they are infinite lines, their images (strength -G) are the
    lines through the reflected nodes. D_i = rho/2 sum_j Gamma_j (w_j . n_j) ds_j
    over the trailing-edge strips, w_j the induced velocity at the strip's
    midpoint in the Trefftz plane, n_j = s_j x e_w the strip's normal.

    Raises
    ------
    InputError : a wake that is not parallel to the ground (no Trefftz plane).
    """
    e = np.asarray(wake_direction, float)
    e = e / np.linalg.norm(e)
    g_te = np.asarray(gamma, float)[lattice.te_ring]
    if ground is not None:
        lam = np.asarray(ground.lam, float)
        if abs(lam @ e) > 1e-9 * np.linalg.norm(lam):
            raise InputError("Trefftz-plane drag needs a wake parallel to the ground (level flight)")
    # trailing lines at every strip edge: strength G along e at each node
    nodes, strength = [], []
    port, star = lattice.te_port, lattice.te_starboard
    for k in range(len(g_te)):
        nodes.append(port[k]); strength.append(-g_te[k])
        nodes.append(star[k]); strength.append(g_te[k])
    nodes = np.array(nodes)
    strength = np.array(strength)
    if ground is not None:
        nodes = np.concatenate([nodes, ground.images(nodes)])
        strength = np.concatenate([strength, -strength])
    mid = 0.5 * (port + star)
    ds = star - port
    # project onto the Trefftz plane
    def perp(v):
        return v - (v @ e)[..., None] * e
    rho_v = perp(mid[:, None, :] - nodes[None, :, :])
    r2 = np.sum(rho_v * rho_v, axis=-1)
    with np.errstate(divide="ignore", invalid="ignore"):
        w = strength[None, :, None] * np.cross(e, rho_v) / (2 * math.pi * r2[..., None])
    w = np.where((r2 > 1e-24)[..., None], w, 0.0).sum(axis=1)
    ds_p = perp(ds)
    n = np.cross(ds_p, e)
    return float(0.5 * rho * np.sum(g_te * np.einsum("jk,jk->j", w, n)))
