"""The sharp edges' vortex lift in the database (`aerodb.tensors.vortex_lift_forms`, the edge
integration): the flown model against the steady solver's suction analogy at the nodes, off them,
against Polhamus at the issue's state, and only where the edge is swept enough."""

import json
import math
import sys
from pathlib import Path

import numpy as np
import pytest

from aerodb.database import build_database
from aerodb.model import Model
from pipelines.validation.polhamus import analogy_CL, polhamus_constants
from vlm import FlightCondition, SteadySettings, delta_wing, geometry_from_text, ground_from_attitude, solve_steady

sys.path.append(str(Path(__file__).parent))
from test_model import _random_states  # noqa: E402

SWEEP = math.radians(70.0)
HEIGHTS = [0.3, 0.4, 0.55, 0.8, 1.2, 2.0, 4.0]


@pytest.fixture(scope="module")
def sharp_delta():
    """A 70-deg sharp delta (AR 1.456, 8 x 12 cosine), its database (HEIGHTS, the default attitude
    and free-stream-wake nodes, h at the trailing edge) and model."""
    import dataclasses

    lat = delta_wing(aspect_ratio=4 * math.tan(math.pi / 2 - SWEEP), n_chord=8, n_span=12)
    lat = dataclasses.replace(lat, sharp_leading_edge=(True,))
    ds = build_database(lat, HEIGHTS, "trailing_edge")
    return lat, ds, Model.from_dataset(ds)


def _separated(lat, h, alpha, theta, phi, beta=0.0, rates=(0.0, 0.0, 0.0), wake="freestream"):
    ref = lat.reference
    v = 10.0
    om = (rates[0] * v / ref.b, rates[1] * v / ref.c_ref, rates[2] * v / ref.b)
    g = None if math.isinf(h) else ground_from_attitude(lat, h * ref.c_ref, theta, phi, "trailing_edge")
    return solve_steady(lat, FlightCondition(v, alpha, beta, om, (0.0, 0.0, 0.0)), g,
                        SteadySettings(wake_direction=wake, le_separation="suction_analogy")).coefficients["edge"]


def test_at_the_nodes_the_vortex_lift_is_the_solvers_suction_analogy(sharp_delta):
    """At a height node and attitude node (pitch 4, roll -5 deg: mirrored), frozen, body-x wake, in
    sideslip and with rates: the flown (edge) model is the steady solver with Polhamus' analogy to
    1e-10; the database says every strip of the edge has it."""
    lat, ds, model = sharp_delta
    assert ds.attrs["vortex_lift"] == 1
    assert json.loads(ds.attrs["leading_edges"])["delta"]["vortex_lift_strips"] == [12, 12]
    rad = math.radians
    worst = 0.0
    for alpha, beta, rates in ((8.0, 0.0, (0, 0, 0)), (12.0, 3.0, (0.04, -0.05, 0.03))):
        m = model.coefficients(0.8, rad(alpha), rad(beta), theta=rad(4.0), phi=rad(-5.0), p_hat=rates[0],
                               q_hat=rates[1], r_hat=rates[2], quasi_steady=True, integration="edge", wake="body_x")
        s = _separated(lat, 0.8, rad(alpha), rad(4.0), rad(-5.0), rad(beta), rates, "body_x")
        worst = max(worst, max(abs(m[k] - s[k]) for k in ("CL", "CD", "CY", "Cl", "Cm", "Cn")))
    assert worst < 1e-10


def test_off_the_nodes_the_vortex_lift_follows_the_solver(sharp_delta):
    """30 random states of the envelope (alpha 4 to 14 deg: lifting, where the analogy is one
    quadratic form), frozen, free-stream wake: CL within 1%, Cm within 0.004 of the solver with the
    analogy (the vortex lift carries no free-stream-wake correction: its share of the difference)."""
    lat, ds, model = sharp_delta
    e_cl, e_cm = [], []
    for h, a, b, th, ph, r in _random_states(ds, 30, 11):
        if a < math.radians(4.0):
            continue
        m = model.coefficients(h, a, b, theta=th, phi=ph, p_hat=r[0], q_hat=r[1], r_hat=r[2], quasi_steady=True,
                               integration="edge")
        s = _separated(lat, h, a, th, ph, b, r)
        e_cl.append(abs(m["CL"] / s["CL"] - 1))
        e_cm.append(abs(m["Cm"] - s["Cm"]))
    print(f"{len(e_cl)} states: worst CL {100 * max(e_cl):.3f}%, worst Cm {max(e_cm):.2e}")
    assert max(e_cl) < 0.01 and max(e_cm) < 4e-3


def test_the_flown_sharp_delta_has_polhamus_lift(sharp_delta):
    """The issue's state: a 70-deg sharp delta at 15 deg in free air, level, as the flight model
    flies it (edge integration, free-stream wake): CL within 10% of Polhamus' analogy with Kp and
    Kv from the lattice (`pipelines.validation.polhamus`, which meets his experiments within 10%);
    the attached edge integration (no suction, no vortex lift) is 30% below."""
    lat, _, model = sharp_delta
    a = math.radians(15.0)
    kp, kv = polhamus_constants(lat, SWEEP, math.radians(2.0))
    ref = float(analogy_CL(a, kp, kv))
    flown = model.coefficients(math.inf, a, integration="edge")["CL"]
    attached = model.coefficients(math.inf, a, integration="pressure_jump")["CL"]
    print(f"Kp {kp:.3f}, Kv {kv:.3f}: Polhamus CL {ref:.4f}, flown {flown:.4f} ({100 * (flown / ref - 1):+.2f}%), "
          f"attached {attached:.4f}")
    assert flown == pytest.approx(ref, rel=0.10) and attached < 0.8 * ref


def test_a_sharp_edge_swept_less_than_45_deg_gains_no_vortex_lift():
    """A sharp rectangular plate (sweep 0) keeps no suction and gains no vortex lift (no stable
    vortex over it): its database holds no vortex families, and says so per surface."""
    plate = geometry_from_text('[[surface]]\nname = "plate"\nn_chord = 4\nn_span = 4\nedge = "sharp"\n'
                               '[[surface.section]]\nleading_edge = [0.0, 0.0, 0.0]\nchord = 1.0\n'
                               '[[surface.section]]\nleading_edge = [0.0, 2.0, 0.0]\nchord = 1.0\n', "plate.toml")
    ds = build_database(plate, [0.5, 1.0, 2.0, 4.0], "trailing_edge", pitch_nodes=None, roll_nodes=None,
                        wake_nodes=None)
    assert ds.attrs["vortex_lift"] == 0 and "KV_F" not in ds
    assert json.loads(ds.attrs["leading_edges"])["plate"]["vortex_lift_strips"] == [0, 8]
    m = Model.from_dataset(ds)
    a = math.radians(6.0)
    assert m.coefficients(1.0, a, integration="edge")["CL"] == m.coefficients(1.0, a, integration="pressure_jump")["CL"]
    assert not np.isnan(m.coefficients(1.0, a, integration="edge")["CD"])


def test_the_jsbsim_program_writes_the_vortex_lift(sharp_delta):
    """The JSBSim export's program (edge integration) at states of the envelope, no controls, no
    viscous drag: the model's loads about the c.g. to 1e-12 of q S (q S c_ref), the vortex lift's
    sign included (a state below zero lift among them)."""
    from flightsim.jsbsim_export import FT, LBF, RHO_SLUG_FT3, model_program
    from flightsim.vehicle import Controls, Vehicle

    import frames

    _, _, model = sharp_delta
    cg = np.array([-0.6, 0.0, 0.0])
    vehicle = Vehicle("delta", 100.0, cg, 1.0, np.diag([1.0, 1.0, 2.0]), 1000.0, 0.8, 0.0,
                      Controls(np.zeros((6, 6)), math.radians(20.0), (0.0, 1.0)))
    prog = model_program(model, vehicle, density=1.225, integration="edge")
    rad = math.radians
    states = [(20.0, rad(a), rad(b), rad(t), rad(p), h) for a, b, t, p, h in
              ((10.0, 2.0, 8.0, 3.0, 0.9), (-2.0, -3.0, -2.0, -4.0, 1.7), (14.0, 0.0, 12.0, 0.0, 3.0))]
    for v, a, b, th, ph, hc in states:
        vb = frames.body_velocity(v, a, b)
        om = np.array([0.05, -0.1, 0.04])
        lam = frames.ground_normal(th, ph)
        h_cg = hc * model.c + float(np.dot(model.height_point - cg, lam))
        inp = {f"velocities/{k}-aero-fps": vb[i] / FT for i, k in enumerate("uvw")}
        inp.update({f"velocities/{k}-aero-rad_sec": om[i] for i, k in enumerate("pqr")})
        inp.update({"attitude/theta-rad": th, "attitude/phi-rad": ph, "position/h-agl-ft": h_cg / FT,
                    "atmosphere/rho-slugs_ft3": 1.225 / RHO_SLUG_FT3, "fcs/elevator-pos-rad": 0.0,
                    "fcs/left-aileron-pos-rad": 0.0, "fcs/rudder-pos-rad": 0.0, "aero/alpha-rad": a,
                    "aero/beta-rad": b})
        env = prog.evaluate(inp)
        # a component zero by construction (a flat plate's pressure jump has no x force) is not written
        fj = np.array([env.get(f"aero/wig/total-F{k}-lbs", 0.0) for k in "xyz"]) * LBF
        qj = np.array([env.get(f"aero/wig/total-Q{k}-lbsft", 0.0) for k in "xyz"]) * LBF * FT
        ld = model.loads(vb, om, lam, hc * model.c, about=cg, integration="edge")
        qs = 0.5 * 1.225 * v * v * model.S
        assert np.abs(fj - ld.F_b).max() < 1e-12 * qs and np.abs(qj - ld.Q_b).max() < 1e-12 * qs * model.c
