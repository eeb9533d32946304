"""The database model against the steady solver: exact at the nodes, within tolerance between them,
smooth across every node and range edge, SI loads about any point, and its refusals
(8 x 16 cosine delta AR 1.456, h at the trailing edge, the default database)."""

import math

import numpy as np
import pytest

import frames
from aerodb.errors import ContactError, EnvelopeError
from vlm import FlightCondition, SteadySettings, ground_from_attitude, solve_steady

LATERAL = ("CY", "Cl", "Cn")


def _solver(lat, h, alpha, theta, phi, beta=0.0, rates_hat=(0.0, 0.0, 0.0), integration="pressure_jump",
            wake="freestream"):
    v = 10.0
    ref = lat.reference
    rates = tuple(frames.dimensional_rates(rates_hat, v, ref.b, ref.c_ref))
    g = None if math.isinf(h) else ground_from_attitude(lat, h * ref.c_ref, theta, phi, "trailing_edge")
    return solve_steady(lat, FlightCondition(v, alpha, beta, rates, (0.0, 0.0, 0.0)), g,
                        SteadySettings(wake_direction=wake)).coefficients[integration]


@pytest.mark.parametrize("integration", ["pressure_jump", "kutta_joukowski"])
def test_model_at_nodes_is_the_solver(delta_db, integration):
    """At a sampled height and attitude node (pitch 4, roll -5 deg: a mirrored node), frozen, with the
    body-x wake the full model is the solver to 1e-10, rates and sideslip included; at a free-stream-
    wake node (pitch 4 deg, alpha 6 deg, beta -10 deg) it is the free-stream-wake solver to 1e-10."""
    lat, ds, _, model = delta_db
    h = float(ds["h_over_c"].values[5])
    th, ph = math.radians(4.0), math.radians(-5.0)
    worst = 0.0
    for alpha, beta, rates in ((2.0, 0.0, (0, 0, 0)), (10.0, 4.0, (0.06, -0.12, 0.05))):
        a, b = math.radians(alpha), math.radians(beta)
        m = model.coefficients(h, a, b, theta=th, phi=ph, p_hat=rates[0], q_hat=rates[1], r_hat=rates[2],
                               quasi_steady=True, integration=integration, wake="body_x")
        s = _solver(lat, h, a, th, ph, b, rates, integration, "body_x")
        worst = max(worst, max(abs(m[k] - s[k]) for k in ("CL", "CD", "CY", "Cl", "Cm", "Cn")))
    a, b, th = math.radians(6.0), math.radians(-10.0), math.radians(4.0)
    m = model.coefficients(h, a, b, theta=th, quasi_steady=True, integration=integration, q_hat=0.05)
    s = _solver(lat, h, a, th, 0.0, b, (0, 0.05, 0), integration)
    worst_fs = max(abs(m[k] - s[k]) for k in ("CL", "CD", "CY", "Cl", "Cm", "Cn"))
    print(f"{integration}: largest difference at attitude nodes {worst:.1e}, at a wake node {worst_fs:.1e}")
    assert worst < 1e-10 and worst_fs < 1e-10


def _random_states(ds, n, seed):
    rng = np.random.default_rng(seed)
    env = ds.attrs["envelope"]
    import json

    env = json.loads(env)
    lo = float(env["h_over_c"][0])
    out = []
    for _ in range(n):
        h = math.exp(rng.uniform(math.log(lo * 1.02), math.log(4.0))) if rng.uniform() < 0.9 else math.inf
        alpha = math.radians(rng.uniform(1.0, 14.0))
        beta = math.radians(rng.uniform(-8.0, 8.0))
        phi = math.radians(rng.uniform(-9.0, 9.0))
        theta = math.radians(rng.uniform(-3.0, 15.0))
        rates = tuple(rng.uniform(-0.05, 0.05, 3))
        out.append((h, alpha, beta, theta, phi, rates))
    return out


def test_model_within_tolerance_off_the_nodes(delta_db):
    """50 random states inside the envelope, off every node (h/c, alpha, beta, pitch, roll, rates):
    the full model (free-stream wake, frozen) against the free-stream-wake solver: CL within 0.3%,
    Cm within 0.002, CY, Cl, Cn within 2% of their scale over the set."""
    lat, ds, _, model = delta_db
    rows = []
    for h, a, b, th, ph, r in _random_states(ds, 50, 7):
        m = model.coefficients(h, a, b, theta=th, phi=ph, p_hat=r[0], q_hat=r[1], r_hat=r[2], quasi_steady=True)
        s = _solver(lat, h, a, th, ph, b, r)
        rows.append((m, s, (h, a, b, th, ph, r)))
    e_cl = [abs(m["CL"] / s["CL"] - 1) for m, s, _ in rows]
    e_cm = [abs(m["Cm"] - s["Cm"]) for m, s, _ in rows]
    k = int(np.argmax(e_cl))
    h, a, b, th, ph, r = rows[k][2]
    print(f"worst CL {100 * e_cl[k]:.3f}% at h/c {h:.3g}, alpha {math.degrees(a):.2f}, beta {math.degrees(b):.2f}, "
          f"pitch {math.degrees(th):.2f}, roll {math.degrees(ph):.2f} deg, rates-hat {np.round(r, 3)}")
    print(f"worst Cm difference {max(e_cm):.2e}")
    assert max(e_cl) < 3e-3 and max(e_cm) < 2e-3
    for key in LATERAL:
        scale = max(abs(s[key]) for _, s, _ in rows)
        if scale < 1e-12:  # the flat wing's pressure-jump yawing moment: zero in both
            assert max(abs(m[key]) for m, _, _ in rows) < 1e-12
            continue
        worst = max(abs(m[key] - s[key]) for m, s, _ in rows) / scale
        print(f"worst {key} difference {100 * worst:.3f}% of its scale {scale:.3g}")
        assert worst < 0.02


def _jumps(f, nodes, eps):
    """Largest jump of the one-sided derivatives of f (dict of arrays) at each node, over the local
    derivative: (|D+ - D-| / max(|D+|, |D-|)) per key."""
    worst = {}
    for x in nodes:
        f0, fm, fp = f(x), f(x - eps), f(x + eps)
        for key in f0:
            dm, dp = (f0[key] - fm[key]) / eps, (fp[key] - f0[key]) / eps
            scale = max(abs(dm), abs(dp))
            if scale == 0.0:
                continue
            j = abs(dp - dm) / scale
            if j > worst.get(key, (0.0, None))[0]:
                worst[key] = (j, x)
    return worst


def test_model_is_smooth_across_nodes_and_range_edges(delta_db):
    """Derivatives of CL, Cm, Cl in h/c, pitch, roll, alpha and sideslip have no jump larger than 2%
    of their local value at any node, at the top sample (the join to free air) and at roll 0 (the
    mirror); dCL/d(h/c) is continuous across the whole range (no hand-over between schemes)."""
    _, ds, _, model = delta_db
    keys = ("CL", "Cm", "Cl")
    base = dict(h=0.6, alpha=math.radians(7.0), beta=math.radians(3.0), theta=math.radians(5.0),
                phi=math.radians(4.0))

    def at(**kw):
        s = dict(base, **kw)
        c = model.coefficients(s["h"], s["alpha"], s["beta"], theta=s["theta"], phi=s["phi"], p_hat=0.02,
                               r_hat=-0.02)
        return {k: c[k] for k in keys}

    scans = {
        "h/c": (lambda x: at(h=x), list(ds["h_over_c"].values[1:]) + [60.0], 1e-5),
        "pitch": (lambda x: at(theta=x), list(ds["theta"].values[1:-1]), 1e-6),
        "roll": (lambda x: at(phi=x), [-0.0872664626, 0.0, 0.0872664626], 1e-6),
        "alpha": (lambda x: at(alpha=x), [ds["alpha_w"].values[1]], 1e-6),
        "sideslip": (lambda x: at(beta=x), [0.0], 1e-6),
    }
    for name, (f, nodes, eps) in scans.items():
        w = _jumps(f, nodes, eps)
        for key in keys:
            j, x = w.get(key, (0.0, None))
            print(f"{name}: worst jump of d{key} {100 * j:.3f}% at {x}")
            assert j < 0.02, (name, key, j, x)


def test_height_derivative_matches_the_solver(delta_db):
    """CL_h = dCL/d(h/c) at h/c 0.3 (level flight, alpha 8 deg) within 2% of the solver's own
    central difference (both free-stream wake)."""
    lat, _, _, model = delta_db
    a, h, d = math.radians(8.0), 0.3, 0.003
    m = (model.coefficients(h + d, a, quasi_steady=True)["CL"] - model.coefficients(h - d, a, quasi_steady=True)["CL"]) / (2 * d)
    s = (_solver(lat, h + d, a, a, 0.0)["CL"] - _solver(lat, h - d, a, a, 0.0)["CL"]) / (2 * d)
    print(f"CL_h at h/c 0.3: model {m:.5f}, solver {s:.5f} ({100 * (m / s - 1):+.2f}%)")
    assert abs(m / s - 1) < 0.02


def test_loads_in_si_about_any_point(delta_db):
    """Model.loads about a c.g. at 30 m/s and rho 1.0 equals `coefficients` (V = 1, about the tensor
    origin) moved there by hand to 1e-12; the vectorised call equals the scalar ones to 1e-15."""
    _, ds, _, model = delta_db
    cg = np.array([-0.55, 0.02, -0.03])
    speed, rho, c, b, S = 30.0, 1.0, model.c, model.b, model.S
    states = _random_states(ds, 12, 11)
    vs, oms, lams, hs, scalar = [], [], [], [], []
    for h, a, be, th, ph, r in states:
        om = frames.dimensional_rates(r, speed, b, c)
        v_o = frames.body_velocity(speed, a, be)
        v_cg = v_o + np.cross(om, cg - model.origin)
        lam = frames.ground_normal(th, ph)
        ld = model.loads(v_cg, om, lam, h * c, about=cg, rho=rho)
        co = model.coefficients(h, a, be, theta=th, phi=ph, p_hat=r[0], q_hat=r[1], r_hat=r[2])
        q = 0.5 * rho * speed ** 2 * S
        f = np.array([co["Cx"], co["Cy"], co["Cz"]]) * q
        m_o = np.array([co["Cl"] * b, co["Cm"] * c, co["Cn"] * b]) * q
        m_cg = m_o + np.cross(model.origin - cg, f)
        scale = np.abs(f).max()
        assert np.allclose(ld.F_b, f, rtol=0, atol=1e-12 * scale)
        assert np.allclose(ld.Q_b, m_cg, rtol=0, atol=1e-12 * scale * c)
        assert ld.gamma == pytest.approx(frames.flight_path_angle(v_cg, lam), abs=1e-14)
        # the kernel's wind axes are those of `frames`
        _, a_cg, b_cg = frames.wind_angles(v_cg)
        by_frames = frames.wind_coefficients(ld.F_b, ld.Q_b, a_cg, b_cg, 0.5 * rho * (v_cg @ v_cg) * S, b, c)
        assert all(abs(by_frames[k] - ld.coefficients[k]) < 1e-13 for k in by_frames)
        vs.append(v_cg), oms.append(om), lams.append(lam), hs.append(h * c), scalar.append(ld)
    many = model.loads(np.array(vs), np.array(oms), np.array(lams), np.array(hs), about=cg, rho=rho)
    for k, ld in enumerate(scalar):
        assert np.array_equal(many.F_b[k], ld.F_b) and np.array_equal(many.Q_b[k], ld.Q_b)
        assert many.coefficients["CL"][k] == ld.coefficients["CL"]
    big = 200  # the threaded kernel gives the same numbers
    rep = model.loads(np.repeat(np.array(vs), big, 0), np.repeat(np.array(oms), big, 0),
                      np.repeat(np.array(lams), big, 0), np.repeat(np.array(hs), big, 0), about=cg, rho=rho)
    assert np.allclose(rep.F_b[::big], many.F_b, rtol=1e-15, atol=0)


def test_paper_model_in_level_flight(delta_db):
    """The paper's F_3/Q_3 (first order in lambda, Nw for r_ac, body-x wake) against the body-x-wake
    solver's pressure-jump force, level flight theta = alpha: within 1.5% in CL for h/c >= 0.5 and 4%
    at h/c 0.25; without the attitude effect (H = 0, the paper's dashed curves) further off."""
    lat, _, _, model = delta_db
    worst = {}
    for h in (0.25, 0.5, 1.0, 2.0):
        row = []
        for alpha in (2.0, 6.0, 10.0, 14.0):
            a = math.radians(alpha)
            m = model.coefficients(h, a, model="paper")
            s = _solver(lat, h, a, a, 0.0, wake="body_x")
            assert m["gamma"] == pytest.approx(0.0, abs=1e-12)   # level flight
            row.append(m["CL"] / s["CL"] - 1)
        worst[h] = max(abs(x) for x in row)
        print(f"h/c {h}: paper CL - solver, alpha 2..14: " + " ".join(f"{100 * x:+.2f}%" for x in row))
    assert worst[0.25] < 0.04
    assert all(worst[h] < 0.015 for h in (0.5, 1.0, 2.0))
    a = math.radians(10.0)
    s = _solver(lat, 0.25, a, a, 0.0, wake="body_x")["CL"]
    assert abs(model.coefficients(0.25, a, model="paper", attitude_effect=False)["CL"] / s - 1) > worst[0.25]


def test_envelope_and_contact_are_refused_by_name(delta_db):
    _, ds, _, model = delta_db
    lo = float(ds["h_over_c"].values[0])
    a = math.radians(8.0)
    cases = [(dict(h_over_c=0.5 * lo, alpha=a), "h/c"),
             (dict(h_over_c=1.0, alpha=math.radians(25.0), theta=0.0), "alpha"),
             (dict(h_over_c=1.0, alpha=a, beta=math.radians(12.0)), "beta"),
             (dict(h_over_c=1.0, alpha=a, theta=math.radians(20.0)), "theta"),
             (dict(h_over_c=1.0, alpha=a, phi=math.radians(-11.0)), "phi")]
    for kw, name in cases:
        with pytest.raises(EnvelopeError, match=rf"^{name} = .* outside the database's envelope") as exc:
            model.coefficients(**kw)
        assert exc.value.variable == name
    # no roll in the envelope of this height is a silent fallback: phi = 1e-9 is interpolated, not dropped
    c0 = model.coefficients(0.5, a)["CL"]
    assert abs(model.coefficients(0.5, a, phi=1e-9)["CL"] - c0) < 1e-9
    # a wing tip below the ground: lattice point named, and the clearance says where
    lam = frames.ground_normal(0.0, math.radians(60.0))
    with pytest.raises(ContactError, match=r"ground contact: lattice point .* of surface 'delta' at \(-1, 0.364, 0\) m") as exc:
        model.loads(frames.body_velocity(10.0, a), np.zeros(3), lam, 0.1 * model.c)
    cl = model.clearance(0.1 * model.c, lam)
    assert cl["clearance"] < 0 and cl["index"] == exc.value.index and cl["surface"] == "delta"
    assert cl["point"][1] > 0          # rolled right wing down: the starboard tip touches
    with pytest.raises(ValueError, match="unit vector"):
        model.loads(frames.body_velocity(10.0, a), np.zeros(3), (0.0, 0.0, 1.1), 1.0)
    with pytest.raises(ValueError, match="non-finite"):
        model.coefficients(1.0, math.nan)


def test_wake_direction_report(delta_db):
    """The tensors' body-x wake against the free-stream wake of steady flight: the full model with
    the database's wake correction follows the free-stream-wake solver (CL within 0.5%, CY_beta,
    Cl_beta, Cn_beta (Kutta-Joukowski: the flat wing's pressure-jump Cn is zero) within 3%) at h/c
    0.5, 1 and free air, where the body-x wake misses Cl_beta by about 10%."""
    lat, _, _, model = delta_db
    a, db = math.radians(8.0), math.radians(2.0)

    def deriv(f, key):
        return (f(db)[key] - f(-db)[key]) / (2 * db)

    for h in (0.5, 1.0, math.inf):
        line = []
        for integ, keys in (("pressure_jump", ("CL", "Cm", "CY_beta", "Cl_beta")), ("kutta_joukowski", ("Cn_beta",))):
            for wake in ("freestream", "body_x"):
                mod = lambda b, w=wake: model.coefficients(h, a, b, quasi_steady=True, integration=integ, wake=w)
                sol = lambda b: _solver(lat, h, a, a, 0.0, b, integration=integ)
                for key in keys:
                    if key.endswith("_beta"):
                        mv, sv = deriv(mod, key[:2]), deriv(sol, key[:2])
                    else:
                        mv, sv = mod(0.0)[key], sol(0.0)[key]
                    err = mv / sv - 1
                    line.append(f"{key} {wake} {mv:.5f} vs {sv:.5f} ({100 * err:+.2f}%)")
                    if wake == "freestream":
                        assert abs(err) < (0.005 if key in ("CL",) else 0.03), (h, key, err)
        print(f"h/c {h}: " + "; ".join(line))


def test_apparent_mass_matrix_moves_with_the_reference_point(delta_db):
    """A (6, 6) about the tensor origin is [M | Ma] of the database at a node; about another point the
    fluid momentum A^T nu is the same impulse, its angular part moved by (r_o - r) x P."""
    _, ds, _, model = delta_db
    k = 6
    h = float(ds["h_over_c"].values[k]) * model.c
    a_o = model.apparent_mass(h, about=model.origin)
    assert np.allclose(a_o[:, :3], ds["M"].values[k], rtol=0, atol=1e-12)
    assert np.allclose(a_o[:, 3:], ds["Ma"].values[k], rtol=0, atol=1e-12)
    # at an attitude node (pitch 4 deg, roll 5 deg) the node's own tensors
    m = int(np.flatnonzero(ds["h_over_c_att"].values == ds["h_over_c"].values[k])[0])
    a_n = model.apparent_mass(h, frames.ground_normal(math.radians(4.0), math.radians(5.0)), about=model.origin)
    node = {"theta": math.radians(4.0), "phi": math.radians(5.0)}
    assert np.allclose(a_n[:, :3], ds["M_att"].isel(h_over_c_att=m).sel(node, method="nearest").values, atol=1e-12)
    assert np.allclose(a_n[:, 3:], ds["Ma_att"].isel(h_over_c_att=m).sel(node, method="nearest").values, atol=1e-12)
    assert not np.allclose(a_n, a_o, atol=1e-6)
    r = np.array([-0.6, 0.05, -0.02])
    a_r = model.apparent_mass(h, about=r)
    nu_r = np.array([10.0, 0.5, 1.2, 0.3, -0.2, 0.1])
    nu_o = nu_r.copy()
    nu_o[:3] += np.cross(nu_r[3:], model.origin - r)
    g_o, g_r = a_o.T @ nu_o, a_r.T @ nu_r
    assert np.allclose(g_r[:3], g_o[:3], rtol=1e-13)
    assert np.allclose(g_r[3:], g_o[3:] + np.cross(model.origin - r, g_o[:3]), rtol=1e-12, atol=1e-12)
