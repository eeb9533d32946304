"""Apparent-mass tensors: the bookkeeping identity against the solver's linearised
pressure-jump force, the rate rows, and the symmetry zeros (DESIGN.md conventions)."""

import math

import numpy as np
import pytest

from aerodb.tensors import Configuration, apparent_mass, tensor_force, unit_solution
from vlm import delta_wing, ground_from_attitude
from vlm.forces import integrate_rings, segment_midpoints

RHO = 1.225


@pytest.fixture(scope="module")
def delta():
    return delta_wing(aspect_ratio=1.456, n_chord=12, n_span=24)


def _linearised(lat, gamma, nu, origin):
    """The solver's linearised pressure-jump loads (kinematic velocity only) about origin."""
    mids = segment_midpoints(lat)
    v_kin = -(nu[:3] + np.cross(nu[3:], mids - origin))
    pj, _ = integrate_rings(lat, gamma, v_kin, RHO, origin)
    return pj.force, pj.moment


CASES = [(h, th, ph, hp) for h in (0.25, 0.7, 2.0) for th, ph in ((5.0, 0.0), (-5.0, 5.0), (2.0, -5.0))
         for hp in ("trailing_edge", "root_chord_midpoint")]


@pytest.mark.parametrize("h, theta, phi, hp", CASES)
def test_bookkeeping_identity(delta, h, theta, phi, hp):
    """F = -u Mw^T nu, Q = -v x (M^T nu) - u Nw^T nu equal the linearised pressure-jump force and
    moment to 1e-10 of |F| and |Q| / c_ref (planar wing, beta = 0, no rates), alpha 2-12 deg."""
    g = ground_from_attitude(delta, h, math.radians(theta), math.radians(phi), hp)
    origin = np.array(delta.reference_points["apex"])
    unit = unit_solution(Configuration(delta, g, tuple(origin), RHO))
    t = apparent_mass(unit)
    worst = 0.0
    for alpha in (2.0, 7.0, 12.0):
        a = math.radians(alpha)
        nu = 10.0 * np.array([math.cos(a), 0.0, math.sin(a), 0.0, 0.0, 0.0])
        f_s, q_s = _linearised(delta, unit.gamma @ nu, nu, origin)
        f_t, q_t = tensor_force(t, nu)
        ef = np.max(np.abs(f_t - f_s)) / np.linalg.norm(f_s)
        eq = np.max(np.abs(q_t - q_s)) / (np.linalg.norm(q_s) / delta.reference.c_ref)
        worst = max(worst, ef, eq)
        assert ef < 1e-10 and eq < 1e-10
    print(f"h/c {h} theta {theta} phi {phi} at {hp}: worst relative difference {worst:.2e}")


def test_rate_rows_reproduce_pitch_and_roll_derivatives(delta):
    """Rotation centre in the wing plane: the q and p rows of M, Mw, Nw give the linearised
    pressure-jump CL_q, Cm_q and Cl_p to 1e-10; Cl_r needs the remainder tensor K (not here)."""
    g = ground_from_attitude(delta, 0.5, math.radians(8.0), 0.0, "trailing_edge")
    origin = np.array(delta.reference_points["apex"])
    unit = unit_solution(Configuration(delta, g, tuple(origin), RHO))
    t = apparent_mass(unit)
    a = math.radians(8.0)
    nu0 = 10.0 * np.array([math.cos(a), 0.0, math.sin(a), 0.0, 0.0, 0.0])
    for k in (3, 4):
        d = np.zeros(6)
        d[k] = 0.3
        fs = [_linearised(delta, unit.gamma @ (nu0 + s * d), nu0 + s * d, origin) for s in (1, -1)]
        ft = [tensor_force(t, nu0 + s * d) for s in (1, -1)]
        dfs, dqs = (fs[0][0] - fs[1][0]) / 0.6, (fs[0][1] - fs[1][1]) / 0.6
        dft, dqt = (ft[0][0] - ft[1][0]) / 0.6, (ft[0][1] - ft[1][1]) / 0.6
        scale_f = np.linalg.norm(dfs) + 1e-300
        scale_q = np.linalg.norm(dqs)
        assert np.max(np.abs(dft - dfs)) < 1e-10 * max(scale_f, scale_q)
        assert np.max(np.abs(dqt - dqs)) < 1e-10 * scale_q
        assert scale_q > 0


def test_symmetry_zeros(delta):
    """Reflection y -> -y: components with an odd count of lateral indices (v, p, r rows; y force
    column; x and z moment columns of Nw) vanish for a symmetric wing over a level ground."""
    g = ground_from_attitude(delta, 0.5, math.radians(6.0), 0.0, "trailing_edge")
    t = apparent_mass(unit_solution(Configuration(delta, g, tuple(delta.reference_points["apex"]), RHO)))
    lateral_i = np.array([0, 1, 0, 1, 0, 1])
    for name in ("M", "Mw", "Nw"):
        lateral_j = np.array([1, 0, 1]) if name == "Nw" else np.array([0, 1, 0])
        odd = (lateral_i[:, None] + lateral_j[None, :]) % 2 == 1
        a = t[name]
        big = np.max(np.abs(a))
        print(name, "largest odd component / largest:", np.max(np.abs(a[odd])) / big)
        assert np.max(np.abs(a[odd])) < 1e-12 * big
    assert t["M"][2, 2] > 0 and t["Mw"][2, 2] > 0   # apparent mass and wake impulse of heave are positive
    # the even couplings are there: pitch-heave and the pitching moment of the heave wake impulse
    assert abs(t["M"][4, 2]) > 1e-3 * t["M"][2, 2] and abs(t["Nw"][2, 1]) > 1e-3 * t["Mw"][2, 2]


def _local_loads(lat, unit, nu, origin):
    mids = segment_midpoints(lat)
    v = -(nu[:3] + np.cross(nu[3:], mids - origin)) + unit.system.velocity(mids, unit.gamma @ nu)
    return integrate_rings(lat, unit.gamma @ nu, v, RHO, origin)


def test_remainder_makes_the_model_exact_off_plane(delta):
    """Rotation centre off the wing plane, sideslip, all rates, tilted ground: the tensor model plus
    K reproduces both integrations of the solver with the local velocity to 1e-10."""
    from aerodb.tensors import model_force, remainder

    g = ground_from_attitude(delta, 0.4, math.radians(5.0), math.radians(3.0), "trailing_edge")
    origin = np.array(delta.reference_points["quarter_chord"]) + np.array([0.0, 0.0, 0.08])
    unit = unit_solution(Configuration(delta, g, tuple(origin), RHO))
    t, k = apparent_mass(unit), remainder(unit)
    nu = np.array([9.8, 0.7, 1.6, 0.3, -0.4, 0.2])
    for name, loads in zip(("pressure_jump", "kutta_joukowski"), _local_loads(delta, unit, nu, origin)):
        f, q = model_force(t, k[name], nu)
        assert np.max(np.abs(f - loads.force)) < 1e-10 * np.linalg.norm(loads.force)
        assert np.max(np.abs(q - loads.moment)) < 1e-10 * np.linalg.norm(loads.moment)


def test_yaw_damping_of_a_wing_with_fin():
    """Cn_r of the Lippisch-type vehicle (wing, fin, T-tail) from tensors + K equals the full
    Kutta-Joukowski integration, and the fin makes it damping (negative)."""
    from conftest import DATA

    from aerodb.tensors import model_force, remainder
    from vlm import load_geometry

    lat = load_geometry(DATA / "lippisch_wig.toml")
    cg = np.array(lat.reference_points["cg"])
    g = ground_from_attitude(lat, 0.8, math.radians(4.0), 0.0, "cg")
    unit = unit_solution(Configuration(lat, g, tuple(cg), RHO))
    t, k = apparent_mass(unit), remainder(unit)["kutta_joukowski"]
    a = math.radians(4.0)
    base = 20.0 * np.array([math.cos(a), 0.0, math.sin(a), 0.0, 0.0, 0.0])
    dr = 0.2
    n = []
    for s in (1, -1):
        nu = base + s * dr * np.eye(6)[5]
        f, q = model_force(t, k, nu)
        solver = _local_loads(lat, unit, nu, cg)[1]
        assert np.max(np.abs(q - solver.moment)) < 1e-10 * np.linalg.norm(solver.moment)
        n.append(q[2])
    qs = 0.5 * RHO * 400.0 * lat.reference.S
    cn_r = (n[0] - n[1]) / (2 * dr * lat.reference.b / 20.0) / (qs * lat.reference.b)
    print("Cn_r (per r b / V) of the vehicle:", cn_r)
    assert cn_r < 0


def test_symmetry_zeros_of_derivatives_and_remainders(delta):
    """Odd lateral count vanishes in H (lambda direction y lateral), Ma (axial: x, z lateral) and
    K (i, i2 unit problems; force y or moment x, z lateral)."""
    from aerodb.tensors import remainder, tensor_families

    g = ground_from_attitude(delta, 0.5, 0.0, 0.0, "trailing_edge")
    cfg = Configuration(delta, g, tuple(delta.reference_points["apex"]), RHO)
    fam = tensor_families(cfg)
    li = np.array([0, 1, 0, 1, 0, 1])
    force_j, moment_j = np.array([0, 1, 0]), np.array([1, 0, 1])
    checks = {
        "H": (li[:, None, None] + force_j[None, :, None] + force_j[None, None, :]) % 2 == 1,
        "Ma": (li[:, None] + moment_j[None, :]) % 2 == 1,
    }
    for name, odd in checks.items():
        a = fam[name]
        assert np.max(np.abs(a[odd])) < 1e-12 * np.max(np.abs(a)), name
    k = remainder(unit_solution(cfg))
    for integ, parts in k.items():
        for kk, j in (("K_F", force_j), ("K_Q", moment_j)):
            odd = (li[:, None, None] + li[None, :, None] + j[None, None, :]) % 2 == 1
            a = parts[kk]
            print(integ, kk, "odd / largest:", np.max(np.abs(a[odd])) / np.max(np.abs(a)))
            assert np.max(np.abs(a[odd])) < 1e-12 * np.max(np.abs(a))


def test_dihedral_wing_roll_coupling_is_restoring():
    """A delta with 5 deg dihedral: the roll attitude couples into the rolling moment (H over lambda_y)
    and the moment restores: rolled right wing down near the ground, the lower wing lifts more."""
    from aerodb.tensors import tensor_force

    lat = delta_wing(aspect_ratio=1.456, n_chord=8, n_span=16, dihedral=math.radians(5.0))
    origin = np.array(lat.reference_points["apex"])
    a = math.radians(6.0)
    nu = 10.0 * np.array([math.cos(a), 0.0, math.sin(a), 0.0, 0.0, 0.0])
    rolls = {}
    for phi in (-3.0, 3.0):
        g = ground_from_attitude(lat, 0.3, a, math.radians(phi), "trailing_edge")
        t = apparent_mass(unit_solution(Configuration(lat, g, tuple(origin), RHO)))
        rolls[phi] = tensor_force(t, nu)[1][0]
    fam = __import__("aerodb.tensors", fromlist=["tensor_families"]).tensor_families(
        Configuration(lat, ground_from_attitude(lat, 0.3, 0.0, 0.0, "trailing_edge"), tuple(origin), RHO))
    print("rolling moment at phi = -3, +3 deg:", rolls, " |H[w, x, y]|:", abs(fam["Nw"][2, 0]), abs(fam["H"][2, 2, 1]))
    assert rolls[3.0] < 0 < rolls[-3.0]
    assert abs(rolls[3.0] + rolls[-3.0]) < 1e-9 * abs(rolls[3.0])


def test_derivative_step_study(delta):
    """Height and attitude derivatives are independent of the difference step to 0.1% (steps 1e-2 and
    5e-3), and the homogeneous extension gives d/dlambda_z = -h d/dh."""
    from aerodb.tensors import tensor_families

    g = ground_from_attitude(delta, 0.5, 0.0, 0.0, "trailing_edge")
    cfg = Configuration(delta, g, tuple(delta.reference_points["apex"]), RHO)
    a, b = tensor_families(cfg, 1e-2, 1e-2), tensor_families(cfg, 5e-3, 5e-3)
    for k in ("Mh", "Mwh", "Nwh", "Mah", "H", "Hw", "HNw", "Ha"):
        change = np.max(np.abs(a[k] - b[k])) / np.max(np.abs(a[k]))
        print(k, "step change", f"{change:.1e}")
        assert change < 1e-3
    assert np.max(np.abs(a["H"][:, :, 2] + g.h * a["Mh"])) < 1e-3 * np.max(np.abs(a["Mh"])) * g.h
