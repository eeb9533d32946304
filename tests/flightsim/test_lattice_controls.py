"""The flight model on a database with control families (`flightsim.dynamics`, controls
"database"): the increments it flies are the database's, eq. 27 only for what the lattice does not
have, the paper's option keeps eq. 27, the JSBSim export writes the same, and every output says
which it flew. The vehicle: the reference vehicle with an elevator, ailerons and a rudder
(`conftest.vehicle_with_controls`), coarse."""

import math

import numpy as np
import pytest

import frames
from flightsim.dynamics import flight_model, level_state
from flightsim.jsbsim_export import FT, LBF, RHO_SLUG_FT3, model_program
from flightsim.trim import trim_level


@pytest.fixture(scope="module")
def fms(coarse_controls_db):
    return {c: flight_model(coarse_controls_db, controls=c) for c in ("database", "paper")}


def test_the_database_flies_its_controls_and_eq27_the_rest(fms):
    """Every deflection has its control in the lattice: the flown increments are the database
    model's (to round-off), none of eq. 27's; the paper's option flies eq. 27 alone."""
    fm, paper = fms["database"], fms["paper"]
    assert fm.aero.flown_controls == {0: "elevator", 1: "aileron", 2: "rudder"} and paper.aero.flown_controls == {}
    assert fm.aero.flown()["controls"] == {"delta_e": "database control 'elevator'",
                                           "delta_a": "database control 'aileron'",
                                           "delta_r": "database control 'rudder'"}
    x = level_state(40.0, 0.8 * fm.aero.c_ref, math.radians(6.0))
    x[4] = 0.05
    u = np.array([math.radians(-4.0), math.radians(3.0), math.radians(2.0), 0.4])
    _, _, ex = fm.forces(x, u)
    s = fm.aero
    ld = s.model.loads(x[0:3], x[3:6], frames.ground_normal(x[10], x[9]), s.height_point(-x[8], frames.ground_normal(x[10], x[9])),
                       about=fm.vehicle.cg, rho=fm.rho, integration="edge",
                       deflections={"elevator": u[0], "aileron": u[1], "rudder": u[2]})
    assert np.allclose(ex["controls"][0], ld.F_controls, rtol=0, atol=1e-9) and \
        np.allclose(ex["controls"][1], ld.Q_controls, rtol=0, atol=1e-9)
    assert np.allclose(ex["aero"][0] + ex["controls"][0], ld.F_b, rtol=0, atol=1e-9)
    _, _, exp = paper.forces(x, u)
    qs = exp["q_dyn"] * paper.aero.S
    assert np.allclose(exp["controls"][0], qs * paper.vehicle.controls.increments(*u[:3])[0:3], rtol=0, atol=1e-9)


def test_the_lattice_controls_have_eq27s_signs(fms):
    """Trailing edge down (delta_e > 0): more lift, nose down; right aileron down (delta_a > 0): roll
    left; trailing edge left (delta_r > 0): side force to starboard, nose left (eq. 27's signs), at a
    level state in ground effect."""
    fm = fms["database"]
    x = level_state(40.0, 0.8 * fm.aero.c_ref, math.radians(6.0))

    def inc(k):
        u = np.zeros(4)
        u[k] = math.radians(5.0)
        f, q = fm.forces(x, u)[2]["controls"]
        return f, q
    f, q = inc(0)
    assert f[2] < 0 and q[1] < 0        # lift (-z) up, pitching moment nose down
    f, q = inc(1)
    assert q[0] < 0                     # roll left
    f, q = inc(2)
    assert f[1] > 0 and q[2] < 0        # side force to starboard, yaw left


def test_a_level_trim_on_the_lattice_elevator(fms):
    """The level trim at 40 m/s, h/c 1 balances with the lattice's elevator: converged, its pitching
    moment about the c.g. zero, the elevator within the vehicle's limit."""
    fm = fms["database"]
    t = trim_level(fm, 40.0, 1.0 * fm.aero.c_ref)
    print(f"lattice elevator: alpha {math.degrees(t.x[0]):.2f} deg, delta_e {math.degrees(t.x[1]):.2f} deg, "
          f"throttle {t.x[2]:.3f}")
    tp = trim_level(fms["paper"], 40.0, 1.0 * fm.aero.c_ref)
    print(f"eq. 27: alpha {math.degrees(tp.x[0]):.2f} deg, delta_e {math.degrees(tp.x[1]):.2f} deg, "
          f"throttle {tp.x[2]:.3f}")
    assert t.success and abs(t.x[1]) < fm.vehicle.controls.max_deflection
    assert abs(fm.forces(t.state, t.controls)[1][1]) < 1e-6 * fm.mass * 9.8


def test_the_jsbsim_program_flies_the_database_controls(fms):
    """The export's program, evaluated in numpy at states with every control deflected, equals
    `FlightModel.forces` to 1e-12 of q S (q S c_ref): the control families written out exactly."""
    fm = fms["database"]
    prog = model_program(fm.aero.model, fm.vehicle, integration=fm.aero.integration,
                         flown_controls=fm.aero.flown_controls)
    rng = np.random.default_rng(3)
    xs, cs = [], []
    for _ in range(8):
        x = level_state(rng.uniform(30, 60), rng.uniform(0.9, 3.0) * fm.aero.c_ref, math.radians(rng.uniform(2, 10)))
        x[3:6] = rng.normal(0.0, 0.05, 3)
        xs.append(x)
        cs.append(np.concatenate([np.radians(rng.uniform(-10, 10, 3)), [0.5]]))
    xs, cs = np.array(xs), np.array(cs)
    speed = np.linalg.norm(xs[:, 0:3], axis=1)
    inp = {f"velocities/{k}-aero-fps": xs[:, i] / FT for i, k in enumerate("uvw")}
    inp.update({f"velocities/{k}-aero-rad_sec": xs[:, 3 + i] for i, k in enumerate("pqr")})
    inp.update({"attitude/theta-rad": xs[:, 10], "attitude/phi-rad": xs[:, 9], "position/h-agl-ft": -xs[:, 8] / FT,
                "atmosphere/rho-slugs_ft3": np.full(len(xs), fm.rho / RHO_SLUG_FT3),
                "fcs/elevator-pos-rad": cs[:, 0], "fcs/left-aileron-pos-rad": -cs[:, 1], "fcs/rudder-pos-rad": cs[:, 2],
                "aero/alpha-rad": np.arctan2(xs[:, 2], xs[:, 0]), "aero/beta-rad": np.arcsin(xs[:, 1] / speed)})
    env = prog.evaluate(inp)
    fj = np.stack([env[f"aero/wig/total-F{k}-lbs"] for k in "xyz"], axis=1) * LBF
    qj = np.stack([env[f"aero/wig/total-Q{k}-lbsft"] for k in "xyz"], axis=1) * LBF * FT
    for n, (x, c) in enumerate(zip(xs, cs)):
        f, q, ex = fm.forces(x, c)
        f = f - ex["thrust"] - ex["weight"]
        qs = ex["q_dyn"] * fm.aero.S
        assert np.abs(fj[n] - f).max() < 1e-12 * qs and np.abs(qj[n] - q).max() < 1e-12 * qs * fm.aero.c_ref


def test_the_vehicle_report_gives_the_control_derivatives_against_height(coarse_controls_db, tmp_path):
    """`wig report vehicle`'s control derivatives: every database height and free air for each
    control, with eq. 27's signs (elevator: lift up, nose down; aileron: roll left; rudder: side
    force to starboard, nose left), eq. 27's constants beside them, in the text and a figure."""
    from pipelines.reports.vehicle import control_lines
    from pipelines.reports.vehicle_figures import control_derivatives as draw
    from pipelines.studies.vehicle import VehicleContext, control_derivatives

    cd = control_derivatives(VehicleContext(coarse_controls_db, with_solver=False))
    assert set(cd["controls"]) == {"elevator", "aileron", "rudder"}
    assert {k: v["deflection"] for k, v in cd["eq27"].items()} == {"elevator": "delta_e", "aileron": "delta_a",
                                                                   "rudder": "delta_r"}
    for r in cd["controls"]["elevator"]:
        assert r["CL"] > 0 and r["Cm"] < 0
    for r in cd["controls"]["aileron"]:
        assert r["Cl"] < 0
    for r in cd["controls"]["rudder"]:
        assert r["CY"] > 0 and r["Cn"] < 0
    assert math.isinf(cd["controls"]["elevator"][-1]["h_over_c"]) and len(cd["controls"]["elevator"]) == 10
    text = "\n".join(control_lines(cd))
    assert "control derivatives per rad" in text and "eq. 27" in text
    assert draw(cd, tmp_path / "c.png").exists()
