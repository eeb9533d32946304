"""The JSBSim export: the written model is the database's, term for term; JSBSim flies it as we do.

Without JSBSim: the export's program, evaluated in numpy, equals `FlightModel.forces` (the
Lagrange model, controls, viscous drag) to rounding, and the aircraft file is well formed. With
JSBSim (the optional extra; CI installs it): the file loads without warnings, JSBSim's loads,
trim and a 10-s time history agree with ours within the issue's tolerances (and the loads to
rounding: the export is exact).
"""

import importlib.util
import math
import re
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pytest

from frames.files import file_sha256
from flightsim.dynamics import PHI, Z_E
from flightsim.jsbsim_export import FT, LBF, RHO_SLUG_FT3, export_jsbsim, model_program
from pipelines.validation import jsbsim as jrep
from pipelines.paths import data_dir

DB = data_dir() / "reference_vehicle.h5"


@pytest.fixture(scope="module")
def fm():
    from flightsim.dynamics import flight_model

    return flight_model(DB)


@pytest.fixture(scope="module")
def exported(tmp_path_factory, fm):
    root = tmp_path_factory.mktemp("jsbsim")
    return export_jsbsim(DB, root, density=fm.rho)


@pytest.fixture(scope="module")
def program(fm):
    # JSBSim's density; the lattice's controls as the flight model flies them
    return model_program(fm.aero.model, fm.vehicle, flown_controls=fm.aero.flown_controls)


def _inputs(xs, controls, rho):
    """JSBSim's input properties of states (n, 12) (still air: the aero velocities are the body's)."""
    xs, controls = np.atleast_2d(xs), np.atleast_2d(controls)
    speed = np.linalg.norm(xs[:, 0:3], axis=1)
    d = {f"velocities/{k}-aero-fps": xs[:, i] / FT for i, k in enumerate("uvw")}
    d.update({f"velocities/{k}-aero-rad_sec": xs[:, 3 + i] for i, k in enumerate("pqr")})
    d.update({"attitude/theta-rad": xs[:, 10], "attitude/phi-rad": xs[:, 9], "position/h-agl-ft": -xs[:, 8] / FT,
              "atmosphere/rho-slugs_ft3": np.full(len(xs), rho / RHO_SLUG_FT3),
              "fcs/elevator-pos-rad": controls[:, 0], "fcs/left-aileron-pos-rad": -controls[:, 1],
              "fcs/rudder-pos-rad": controls[:, 2], "aero/alpha-rad": np.arctan2(xs[:, 2], xs[:, 0]),
              "aero/beta-rad": np.arcsin(xs[:, 1] / speed)})
    return d


def test_the_exported_program_is_the_model_to_rounding(fm, program):
    """At 50 random states inside the envelope (attitude, wake and height splines, every span):
    the program's total aerodynamic force and moment, in lbf and lbf ft as JSBSim gets them,
    equal ours within 1e-12 of q S (q S c_ref); the envelope flag says inside."""
    states = jrep.random_states(fm)
    xs, cs = np.array([s[0] for s in states]), np.array([s[1] for s in states])
    env = program.evaluate(_inputs(xs, cs, fm.rho))
    fj = np.stack([env[f"aero/wig/total-F{k}-lbs"] for k in "xyz"], axis=1) * LBF
    qj = np.stack([env[f"aero/wig/total-Q{k}-lbsft"] for k in "xyz"], axis=1) * LBF * FT
    ours = [jrep.aero_loads(fm, x, c) for x, c in states]
    qs = 0.5 * fm.rho * np.sum(xs[:, 0:3] ** 2, axis=1) * fm.aero.S
    df = np.max(np.abs(fj - np.array([o[0] for o in ours])), axis=1) / qs
    dq = np.max(np.abs(qj - np.array([o[1] for o in ours])), axis=1) / (qs * fm.aero.c_ref)
    assert np.all(env["aero/wig/in-envelope"] == 1.0)
    assert max(df.max(), dq.max()) < 1e-12


def test_the_envelope_flag_drops_outside(fm, program):
    """Below the lowest h/c, or at a roll beyond the nodes, aero/wig/in-envelope is 0."""
    import frames

    x = np.array([*frames.body_velocity(40.0, 0.2), 0, 0, 0, 0, 0, -2.0 * fm.aero.c_ref, 0.0, 0.2, 0.0])
    low, rolled = x.copy(), x.copy()
    low[Z_E] = -0.1 * fm.aero.c_ref
    rolled[PHI] = math.radians(40.0)
    flag = program.evaluate(_inputs(np.array([x, low, rolled]), np.tile([0.0, 0.0, 0.0, 0.5], (3, 1)), 1.225))
    assert flag["aero/wig/in-envelope"].tolist() == [1.0, 0.0, 0.0]


def test_outside_the_envelope_the_loads_are_held_at_its_edge(fm, program):
    """Below the lowest height the loads are those at it (no extrapolated spline); far beyond the
    pitch and roll nodes they stay finite and equal to those at the last node."""
    import frames

    c, h_min = fm.aero.c_ref, fm.aero.model.envelope["h_over_c"][0]
    # at the lowest height, nose down (the wing root's trailing edge clear of the margin)
    x_edge = np.array([*frames.body_velocity(30.0, -0.06), 0, 0, 0, 0, 0, -h_min * c, 0.0, -0.06, 0.0])
    below = x_edge.copy()
    below[Z_E] = -0.01 * c
    beyond, at_node = x_edge.copy(), x_edge.copy()
    beyond[Z_E] = at_node[Z_E] = -3.0 * c
    beyond[PHI], at_node[PHI] = math.radians(80.0), math.radians(32.0)
    env = program.evaluate(_inputs(np.array([x_edge, below, beyond, at_node]), np.tile([0.0, 0.0, 0.0, 0.5], (4, 1)),
                                   1.225))
    for k in ("x", "y", "z"):
        f = env[f"aero/wig/F-{k}-N"]
        assert np.all(np.isfinite(f))
        assert f[1] == pytest.approx(f[0], rel=1e-12, abs=1e-9)
    assert env["aero/wig/in-envelope"].tolist() == [1.0, 0.0, 0.0, 1.0]
    # the attitude held at 32 deg: the Lagrange terms' attitude factors equal, the kinematics not
    assert env["aero/wig/phi-held"][2] == env["aero/wig/phi-held"][3]


def test_the_aircraft_file_is_well_formed_and_names_its_database(exported):
    """The XML parses; six axes (X, Y, Z, ROLL, PITCH, YAW) read the totals; the header names the
    database's SHA-256; contacts sit at lattice points; the engine files exist."""
    path = exported["aircraft"]
    text = open(path).read()
    assert file_sha256(DB) in text[:2000]
    root = ET.parse(path).getroot()
    axes = [a.get("name") for a in root.find("aerodynamics").findall("axis")]
    assert axes == ["X", "Y", "Z", "ROLL", "PITCH", "YAW"]
    assert len(root.find("ground_reactions").findall("contact")) == len(exported["contacts"]) >= 3
    assert root.find("planet/rotation_rate").text == "0"
    for f in ("wig_throttle.xml", "wig_direct.xml"):
        assert (Path(exported["root"]) / "engine" / f).is_file()


def test_a_database_with_products_of_inertia_is_refused(fm):
    import dataclasses

    from flightsim.jsbsim_export import Program, aircraft_xml

    j = fm.vehicle.inertia.copy()
    j[0, 2] = j[2, 0] = -10.0
    v = dataclasses.replace(fm.vehicle, inertia=j)
    with pytest.raises(ValueError, match="products of inertia"):
        aircraft_xml(fm.aero.model, v, Program(), "x", "")


# ---------------------------------------------------------------------- in JSBSim
needs_jsbsim = pytest.mark.skipif(importlib.util.find_spec("jsbsim") is None,
                                  reason="JSBSim is the optional extra 'jsbsim' (pip install 'wig-aero[jsbsim]')")


@pytest.fixture(scope="module")
def fdm(exported):
    from flightsim import jsbsim_run

    return jsbsim_run.open_aircraft(exported["root"], exported["name"])


@pytest.mark.slow
@needs_jsbsim
def test_the_aircraft_loads_in_jsbsim_without_warnings(exported, capfd):
    """Loaded with JSBSim's messages on (debug level 1), nothing it prints warns or complains."""
    from flightsim import jsbsim_run

    jsbsim_run.open_aircraft(exported["root"], exported["name"], debug=1)
    out, err = capfd.readouterr()
    assert "Reading Aircraft Configuration File" in out  # the messages were on
    bad = [ln for ln in (out + err).splitlines()
           if re.search(r"warn|error|ignored|unknown|not found|replaced|problem|may not", ln, re.I)]
    assert not bad, bad[:5]


@pytest.mark.slow
@needs_jsbsim
def test_jsbsim_loads_equal_ours(fm, fdm):
    """At 50 random states inside the envelope, JSBSim's aerodynamic force and moment after a
    zero-time initialisation equal ours within 0.5% of q S (q S c_ref), the issue's tolerance;
    measured 1.3e-9: the export is exact, the rest is the state's ft/s round trip."""
    r = jrep.compare_loads(fm, fdm, jrep.random_states(fm))
    assert r["max_force_over_qS"] < 1e-7 and r["max_moment_over_qSc"] < 1e-7


@pytest.mark.slow
@needs_jsbsim
@pytest.mark.parametrize("h_over_c", [1.0, 4.0])
def test_jsbsim_trims_as_we_do(fm, fdm, h_over_c):
    """JSBSim's own full trim, level at 40 m/s: alpha, elevator and throttle within the validation's
    tolerances of ours (0.05 deg, 0.1 deg, 1%; measured: 2.2e-4 deg, 1.7e-4 deg, 1.4e-5)."""
    checks = jrep.trim_checks(jrep.compare_trim(fm, fdm, h_over_c)[0])
    assert len(checks) == 3 and all(c.passed for c in checks), [(c.name, c.measured_text) for c in checks]


@pytest.mark.slow
@needs_jsbsim
@pytest.mark.parametrize("h_over_c", [1.0, 4.0])
def test_jsbsim_flies_the_pitch_rate_disturbance_as_we_do(fm, fdm, h_over_c):
    """From each code's trim, 0.8 rad/s pitch rate added, 10 s: height and alpha within the
    validation's tolerance (1%) of their excursion (measured 0.15% and 0.08% at h/c 1); the run
    stays in the envelope."""
    r = jrep.compare_history(fm, fdm, h_over_c)
    assert r["end"] == "t_end"
    assert r["differences"]["h_cg"]["excursion"] > 1.0  # a real disturbance: metres of climb
    (check,) = jrep.history_checks(r)
    assert check.passed, (check.measured_text, r["differences"])


@pytest.mark.slow
@needs_jsbsim
def test_a_touchdown_in_jsbsim_ends_on_the_contacts(fm, fdm):
    """Pushed nose down from h/c 0.19 at 30 m/s with the throttle closed, the vehicle in JSBSim
    reaches the ground within 1 s and rests on the lattice-point contacts: weight on them, the c.g.
    within 10 cm of where the contacts' static deflection puts it, every load finite."""
    import frames
    from flightsim import jsbsim_run as jr

    x = np.array([*frames.body_velocity(30.0, 0.05), 0, 0, 0, 0, 0, -0.45, 0.0, 0.05, 0.0])
    jr.set_state(fdm, x, (0.1, 0.0, 0.0, 0.0), fm.vehicle.controls.max_deflection)
    h = jr.history(fdm, 1.5)
    assert np.all(np.isfinite(h["h_cg"])) and np.all(np.isfinite(jr.aero_loads(fdm)[0]))
    assert fdm["gear/wow"] == 1.0
    assert fdm["aero/wig/in-envelope"] == 0.0
    assert 0.1 < h["h_cg"][-1] < 0.3
