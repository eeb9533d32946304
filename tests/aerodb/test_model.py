"""The database model against the solver: at samples to round-off, between samples, and the
paper's model in level flight (16 x 32 cosine delta, h at the trailing edge)."""

import math

import numpy as np

import pytest

from aerodb.database import build_database
from aerodb.model import Model
from vlm import FlightCondition, SteadySettings, delta_wing, ground_from_attitude, solve_steady

H = [0.1, 0.15, 0.2, 0.25, 0.35, 0.5, 0.6, 0.85, 1.0, 1.2, 1.7, 2.0, 2.4, 3.5, 5.0, 8.0, 13.0, 25.0, 50.0]  # no node at 0.3, 0.7, 1.4
BODY_X = SteadySettings(wake_direction="body_x")


@pytest.fixture(scope="module")
def setup():
    lat = delta_wing(aspect_ratio=1.456, n_chord=16, n_span=32)
    ds = build_database(lat, H, "trailing_edge")
    return lat, ds, Model.from_dataset(ds), Model.from_dataset(ds, use_fits=False)


def _solver(lat, h, alpha, theta, phi, beta=0.0, rates_hat=(0.0, 0.0, 0.0), integration="pressure_jump"):
    v = 10.0
    ref = lat.reference
    rates = (rates_hat[0] * v / ref.b, rates_hat[1] * v / ref.c_ref, rates_hat[2] * v / ref.b)
    g = ground_from_attitude(lat, h, theta, phi, "trailing_edge")
    return solve_steady(lat, FlightCondition(v, alpha, beta, rates, (0.0, 0.0, 0.0)), g, BODY_X).coefficients[
        integration]


@pytest.mark.parametrize("integration", ["pressure_jump", "kutta_joukowski"])
def test_full_model_at_samples_is_the_solver(setup, integration):
    """At a sampled configuration (lambda0, frozen) the full model is the solver, rates and sideslip
    included (Cl_r, Cn_p through K), to 1e-10."""
    lat, ds, _, exact = setup
    h = 0.85  # a sample
    for alpha, beta, rates in ((2.0, 0.0, (0, 0, 0)), (10.0, 4.0, (0.06, -0.12, 0.05))):
        a, b = math.radians(alpha), math.radians(beta)
        m = exact.coefficients(h, a, b, theta=0.0, p_hat=rates[0], q_hat=rates[1], r_hat=rates[2],
                               quasi_steady=True, integration=integration)
        s = _solver(lat, h, a, 0.0, 0.0, b, rates, integration)
        diff = max(abs(m[k] - s[k]) for k in ("CL", "CD", "CY", "Cl", "Cm", "Cn"))
        print(f"{integration} alpha {alpha} beta {beta} rates {rates}: largest difference {diff:.1e}")
        assert diff < 1e-10


def test_full_model_between_samples(setup):
    """h/c 0.3, 0.7, 1.4 (between fit nodes), theta = phi = 2.5 deg, alpha 2-12 deg: within 0.5% in
    CL and CD and 0.005 c in centre of pressure of the solver with the local velocity."""
    lat, ds, model, _ = setup
    th = ph = math.radians(2.5)
    for h in (0.3, 0.7, 1.4):
        for alpha in (2.0, 7.0, 12.0):
            a = math.radians(alpha)
            m = model.coefficients(h, a, theta=th, phi=ph, quasi_steady=True)
            s = _solver(lat, h, a, th, ph)
            dcl, dcd = m["CL"] / s["CL"] - 1, m["CD"] / s["CD"] - 1
            dcp = m["Cm"] / m["CL"] - s["Cm"] / s["CL"]
            print(f"h/c {h} alpha {alpha}: CL {100 * dcl:+.3f}%  CD {100 * dcd:+.3f}%  x_cp {dcp:+.5f} c")
            assert abs(dcl) < 5e-3 and abs(dcd) < 5e-3 and abs(dcp) < 5e-3


def test_paper_model_in_level_flight(setup):
    """The paper's F_3/Q_3 (first order in lambda, Nw for r_ac) against the solver's pressure-jump
    force with the local velocity, level flight theta = alpha: within 1.5% in CL for h/c >= 0.5 and
    4% at h/c = 0.25 (a prototype measured 0.9% and 3.0%)."""
    lat, ds, model, _ = setup
    worst = {}
    for h in (0.25, 0.5, 1.0, 2.0):
        row = []
        for alpha in (2.0, 4.0, 6.0, 8.0, 10.0, 12.0):
            a = math.radians(alpha)
            m = model.coefficients(h, a, model="paper")
            s = _solver(lat, h, a, a, 0.0)
            assert m["gamma"] == pytest.approx(0.0, abs=1e-12)   # level flight
            row.append(m["CL"] / s["CL"] - 1)
        worst[h] = max(abs(x) for x in row)
        print(f"h/c {h}: paper CL - solver, alpha 2..12: " + " ".join(f"{100 * x:+.2f}%" for x in row))
    assert worst[0.25] < 0.04
    assert all(worst[h] < 0.015 for h in (0.5, 1.0, 2.0))
    # without the attitude effect (H = 0, the paper's dashed curves) the model is further off at h/c 0.25
    a = math.radians(10.0)
    s = _solver(lat, 0.25, a, a, 0.0)["CL"]
    assert abs(model.coefficients(0.25, a, model="paper", attitude_effect=False)["CL"] / s - 1) > worst[0.25]


def test_flight_path_angle_is_returned(setup):
    _, _, model, _ = setup
    a = math.radians(8.0)
    m = model.coefficients(1.0, a, theta=0.0)
    assert m["gamma"] == pytest.approx(-a, abs=1e-12)      # nose level, alpha 8 deg: descending at 8 deg
    with pytest.raises(ValueError, match="below the database's lowest height"):
        model.coefficients(0.05, a)
    with pytest.raises(ValueError, match="non-finite"):
        model.coefficients(1.0, math.nan)


def test_attitude_nodes_replace_the_first_order_expansion(tmp_path):
    """With pitch and roll nodes in the database the full model interpolates the sampled tensors and K:
    level flight at alpha = theta = 12 deg, h/c 0.25 (a node), and theta = phi = 2.5 deg between nodes
    agree with the solver within 0.1% in CL, where the first-order expansion misses by more."""
    from aerodb import store

    lat = delta_wing(aspect_ratio=1.456, n_chord=8, n_span=16)
    hs = [0.2, 0.25, 0.35, 0.5, 0.7, 1.0, 2.0, 4.0, 8.0, 16.0, 50.0]
    ds = build_database(lat, hs, "trailing_edge", pitch_nodes=np.radians([0.0, 4.0, 8.0, 12.0]),
                        roll_nodes=np.radians([-5.0, 0.0, 5.0]))
    ds = store.load(store.write(ds, tmp_path / "att.h5"))
    sampled = Model.from_dataset(ds)
    first = Model.from_dataset(ds.drop_vars([v for v in ds.data_vars if v.endswith("_att")]))
    a = math.radians(12.0)
    for h, th, ph in ((0.25, a, 0.0), (0.35, math.radians(2.5), math.radians(2.5))):
        s = _solver(lat, h, a, th, ph)["CL"]
        e_att = sampled.coefficients(h, a, theta=th, phi=ph, quasi_steady=True)["CL"] / s - 1
        e_1st = first.coefficients(h, a, theta=th, phi=ph, quasi_steady=True)["CL"] / s - 1
        print(f"h/c {h} theta {math.degrees(th):.1f} phi {math.degrees(ph):.1f}: attitude nodes "
              f"{100 * e_att:+.3f}%, first order {100 * e_1st:+.3f}%")
        assert abs(e_att) < 1e-3 and abs(e_att) < abs(e_1st)
