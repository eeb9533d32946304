"""Attitude nodes near the ground (the vehicle's envelope reaches below where its whole attitude box
clears): nodes within the clearance margin are not solved but filled to first order about level
attitude, the model refuses states within the margin, sparse node heights carry increments over
the dense level samples, float32 node data (coarse reference vehicle, h at the c.g.)."""

import math

import numpy as np
import pytest

import frames
from aerodb.database import SLOPE_AXES, build_database, lowest_height, plan_database
from aerodb.errors import EnvelopeError
from aerodb.model import Model
from conftest import DATA
from vlm import FlightCondition, SteadySettings, ground_from_attitude, load_geometry, solve_steady

HEIGHTS = [0.17, 0.25, 0.4, 1.0, 1.3, 1.7, 2.2, 2.9, 3.8]
OPTIONS = dict(pitch_nodes=np.radians([-4.0, 0.0, 8.0]), roll_nodes=np.radians([0.0, 8.0]),
               wake_nodes=(np.radians([-4.0, 8.0]), np.radians([0.0, 10.0])), wake_pitch_nodes=np.radians([-4.0, 8.0]),
               margin_over_c=0.04, attitude_heights="sparse", precision="float32")


@pytest.fixture(scope="module")
def low_db(vehicle):
    lat = load_geometry(DATA / "reference_vehicle.toml", n_chord=4, n_span=6)
    plan = plan_database(lat, HEIGHTS, "cg", origin=tuple(vehicle.cg), **OPTIONS)
    ds = build_database(lat, HEIGHTS, "cg", origin=tuple(vehicle.cg), name=vehicle.name, **OPTIONS)
    return lat, plan, ds, Model.from_dataset(ds)


def _solver(lat, h, alpha, theta, phi):
    g = ground_from_attitude(lat, h * lat.reference.c_ref, theta, phi, "cg")
    return solve_steady(lat, FlightCondition(10.0, alpha, 0.0, (0.0, 0.0, 0.0), (0.0, 0.0, 0.0)), g,
                        SteadySettings(wake_direction="freestream")).coefficients["pressure_jump"]


def test_nodes_within_the_margin_are_not_solved(low_db):
    """Every attitude task clears the ground by the margin; every node that would not is absent,
    and each height with such nodes has its three attitude-slope tasks; sparse node heights."""
    lat, plan, ds, _ = low_db
    assert plan.hs_att.tolist() == [0.17, 0.25, 0.4, 1.0, 1.7, 2.9, 3.8]
    c = lat.reference.c_ref
    att = [t for t in plan.tasks() if t[0] == "attitude"]
    for _, n, a, b in att:
        assert plan.hs[n] >= lowest_height(lat, "cg", (plan.thetas[a],) * 2, (plan.phis[b],) * 2, 0.04)
    missing = int((~plan.sampled).sum())
    assert missing > 0 and len(att) + missing + len(plan.hs_att) == plan.sampled.size + 0 * c
    slopes = [t for t in plan.tasks() if t[0] == "slope"]
    rows = [m for m in range(len(plan.att_index)) if not plan.sampled[m].all()]
    assert len(slopes) == 3 * len(rows) and {t[2] for t in slopes} == set(SLOPE_AXES[:3])
    assert ds["attitude_sampled"].values.sum() == plan.sampled.sum()
    assert all(ds[v].dtype == np.float32 for v in ds.data_vars if v.endswith("_att") or v.startswith("dK_"))


def test_first_order_fill_near_level_agrees_with_the_solver(low_db):
    """At h/c 0.25 only level attitude (and a few nodes) is solved: small pitch and roll that clear
    the margin follow the solver within 1.5% in CL and 0.005 in Cm and Cl, from the first-order fill
    (level value plus the attitude slopes). (At h/c 0.17 no attitude within 2 deg of level clears
    the margin: the wing root's trailing edge hangs 0.35 m below the c.g.)"""
    lat, plan, ds, model = low_db
    pts = lat.all_points() - np.array(lat.reference_points["cg"])
    c = lat.reference.c_ref
    worst = {"CL": 0.0, "Cm": 0.0, "Cl": 0.0}
    for h, th_deg, ph_deg in ((0.25, 0.5, 0.2), (0.25, 1.0, 0.5), (0.25, 2.0, -0.3)):
        th, ph = math.radians(th_deg), math.radians(ph_deg)
        assert h * c - np.max(pts @ frames.ground_normal(th, ph)) > 0.04 * c  # inside the envelope
        m = model.coefficients(h, th, 0.0, theta=th, phi=ph, quasi_steady=True)
        s = _solver(lat, h, th, th, ph)
        worst["CL"] = max(worst["CL"], abs(m["CL"] / s["CL"] - 1))
        worst["Cm"] = max(worst["Cm"], abs(m["Cm"] - s["Cm"]))
        worst["Cl"] = max(worst["Cl"], abs(m["Cl"] - s["Cl"]))
    print("near-ground fill against the solver:", {k: f"{v:.2e}" for k, v in worst.items()})
    assert worst["CL"] < 0.015 and worst["Cm"] < 0.005 and worst["Cl"] < 0.005


def test_sparse_node_heights_carry_increments(low_db):
    """h/c 1.3 is a level sample but not a node height: at the attitude node (8, 8) deg the model
    (level spline plus the increment interpolated between h/c 1 and 1.7) is the solver within 0.1% in
    CL and 2e-4 in Cl (the filled nodes below h/c 1 do not reach it)."""
    lat, _, _, model = low_db
    th = ph = math.radians(8.0)
    m = model.coefficients(1.3, th, 0.0, theta=th, phi=ph, quasi_steady=True, wake="body_x")
    g = ground_from_attitude(lat, 1.3 * lat.reference.c_ref, th, ph, "cg")
    s = solve_steady(lat, FlightCondition(10.0, th, 0.0, (0.0, 0.0, 0.0), (0.0, 0.0, 0.0)), g,
                     SteadySettings(wake_direction="body_x")).coefficients["pressure_jump"]
    err = abs(m["CL"] / s["CL"] - 1)
    print(f"h/c 1.3, pitch 8, roll 8 deg: CL {m['CL']:.5f} against {s['CL']:.5f} ({err:.1e}), "
          f"Cl {m['Cl']:.5f} against {s['Cl']:.5f}")
    assert err < 1e-3 and abs(m["Cl"] - s["Cl"]) < 2e-4


def test_states_within_the_margin_are_refused(low_db):
    """Clear of the ground but nearer than the margin: an envelope error naming the clearance."""
    lat, _, _, model = low_db
    lam = frames.ground_normal(0.0, math.radians(2.0))
    pts = lat.all_points() - np.array(lat.reference_points["cg"])
    h = float(np.max(pts @ lam)) + 0.02 * lat.reference.c_ref  # 0.02 c above the ground
    with pytest.raises(EnvelopeError, match="clearance of lattice point"):
        model.loads(np.array([40.0, 0.0, 0.0]), np.zeros(3), lam, h)
