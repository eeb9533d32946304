"""The control families of the database (`aerodb.tensors.control_forms`, schema 2.4): the
linearised derivative against deflected solves, each control's mirror parity, the model's
increment against the steady solver with the panels deflected off the nodes, the mirror, C1 across
the nodes, and the refusals (a swept wing with a flap and an aileron, a fin with a rudder)."""

import json
import math

import numpy as np
import pytest

import frames
from aerodb.database import build_database, control_parity, plan_database
from aerodb.model import Model
from aerodb.tensors import Configuration, control_forms, solver_form, unit_solution
from vlm import ground_at_h_over_c
from vlm.geometry import geometry_from_text

WING = """
name = "controls"
[[surface]]
name = "wing"
mirrored = true
n_chord = 6
n_span = 8
edge = "rounded"
[[surface.control]]
name = "aileron"
hinge = 0.7
span = [0.5, 1.0]
gains = {aileron_gains}
[[surface.control]]
name = "flap"
hinge = 0.75
span = [0.0, 0.45]
[[surface.section]]
leading_edge = [0.0, 0.0, 0.0]
chord = 1.0
camber = "2408"
[[surface.section]]
leading_edge = [-0.3, 2.0, 0.1]
chord = 0.6
[[surface]]
name = "fin"
mirrored = false
n_chord = 4
n_span = 3
[[surface.control]]
name = "rudder"
hinge = 0.6
gains = [1.0, 1.0]
[[surface.section]]
leading_edge = [-1.1, 0.0, 0.0]
chord = 0.5
[[surface.section]]
leading_edge = [-1.3, 0.0, -0.6]
chord = 0.35
"""
HEIGHTS = [0.3, 0.4, 0.5, 0.7, 1.0, 1.5, 2.0, 4.0]
PITCH_DEG = [-4.0, 0.0, 4.0, 8.0]
ROLL_DEG = [0.0, 5.0, 10.0]


def lattice(aileron_gains="[-1.0, 1.0]"):
    return geometry_from_text(WING.format(aileron_gains=aileron_gains), "controls.toml")


@pytest.fixture(scope="module")
def control_db():
    """(lattice, Dataset, Model) of the wing, fin and three controls: heights HEIGHTS, attitude
    nodes PITCH_DEG x ROLL_DEG (roll mirrored), no wake nodes."""
    lat = lattice()
    ds = build_database(lat, HEIGHTS, "apex", pitch_nodes=np.radians(PITCH_DEG), roll_nodes=np.radians(ROLL_DEG),
                        wake_nodes=None, name="controls")
    return lat, ds, Model.from_dataset(ds)


@pytest.mark.parametrize("h_over_c", [math.inf, 0.5])
def test_control_forms_are_the_derivative_of_deflected_solves(h_over_c):
    """The linearised derivative (one more right-hand side per control) against central differences
    of the solver's quadratic forms with the panels deflected by +-1e-4 rad (two factorisations
    each), every integration: within 1e-7 of the largest entry (measured 4e-9: the differences'
    own error)."""
    lat = lattice()
    g = None if math.isinf(h_over_c) else ground_at_h_over_c(lat, h_over_c, 0.05, 0.03, "apex")
    origin = (0.1, 0.0, 0.0)
    forms = control_forms(unit_solution(Configuration(lat, g, origin)))
    eps = 1e-4
    for c, control in enumerate(lat.controls):
        plus, minus = (solver_form(unit_solution(Configuration(lat.deflected({control.name: s * eps}), g, origin)))
                       for s in (1.0, -1.0))
        for integ in plus:
            for key in ("B_F", "B_Q"):
                fd = (plus[integ][key] - minus[integ][key]) / (2 * eps)
                err = np.abs(forms[integ][key][c] - fd).max() / np.abs(fd).max()
                assert err < 1e-7, (control.name, integ, key, err)


def test_each_control_has_its_mirror_parity():
    """Equal gains on a mirrored surface: the mirror image of a deflection is itself (+1); opposite
    gains, and a rudder on a fin in the plane of symmetry: its negative (-1); unequal gains:
    neither, and a database cannot mirror its roll nodes (refused by name before any solve)."""
    assert control_parity(lattice()) == (-1, 1, -1)
    odd = lattice("[1.0, 0.5]")
    assert control_parity(odd) == (0, 1, -1)
    with pytest.raises(ValueError, match="'aileron' of this mirror-symmetric lattice are neither symmetric"):
        plan_database(odd, HEIGHTS, "apex")


def _solver_increment(lat, name, delta, hc, theta, phi, v, omega, origin, integration):
    g = None if math.isinf(hc) else ground_at_h_over_c(lat, hc, theta, phi, "apex")
    nu = np.concatenate([v, omega])
    loads = []
    for lt in (lat, lat.deflected({name: delta})):
        f = solver_form(unit_solution(Configuration(lt, g, tuple(origin))))[integration]
        loads.append(np.concatenate([np.einsum("i,k,ikj->j", nu, nu, f["B_F"]),
                                     np.einsum("i,k,ikj->j", nu, nu, f["B_Q"])]))
    return loads[1] - loads[0]


@pytest.mark.parametrize("state", [(0.62, 0.03, 0.07, 3.0, 2.0), (1.23, -0.02, -0.05, 6.0, -3.0),
                                   (math.inf, 0.0, 0.0, 4.0, 1.0)])
def test_model_increment_is_the_deflected_solver_off_the_nodes(control_db, state):
    """At states between the height and attitude nodes (h/c 0.62 and 1.23, pitch, roll, sideslip and
    rates; free air), frozen, body-x wake: the model's force and moment increment of a 2-deg
    deflection of each control within 1% of the steady solver's with the panels deflected
    (measured: at most 0.7%, at h/c 0.62: interpolation and the second order in delta), and the
    increment it reports (F_controls, Q_controls) is the difference of its loads to round-off."""
    lat, ds, model = control_db
    hc, th, ph, a_deg, b_deg = state
    origin = np.array(json.loads(ds.attrs["tensor_origin"]))
    v = frames.body_velocity(10.0, math.radians(a_deg), math.radians(b_deg))
    om, lam, h = np.array([0.1, -0.2, 0.15]), frames.ground_normal(th, ph), hc * lat.reference.c_ref
    delta = math.radians(2.0)
    for name in model.controls:
        for integ in ("pressure_jump", "edge"):
            kw = dict(about=origin, integration=integ, quasi_steady=True, wake="body_x")
            l0 = model.loads(v, om, lam, h, **kw)
            l1 = model.loads(v, om, lam, h, deflections={name: delta}, **kw)
            inc = np.concatenate([l1.F_b - l0.F_b, l1.Q_b - l0.Q_b])
            ref = _solver_increment(lat, name, delta, hc, th, ph, v, om, origin, integ)
            err = np.abs(inc - ref).max() / np.abs(ref).max()
            print(f"h/c {hc}: {name} {integ}: increment within {100 * err:.3f}%")
            assert err < 0.01, (name, integ, err)
            assert np.abs(np.concatenate([l1.F_controls, l1.Q_controls]) - inc).max() < 1e-12 * np.abs(inc).max() + 1e-14


def test_mirror_of_a_control_increment(control_db):
    """Off the nodes (h/c 0.62, roll +-4 deg): the aileron's (antisymmetric) rolling-moment increment
    is the same at +phi and -phi and its lift increment opposite; the flap's (symmetric) lift the
    same and rolling moment opposite: to round-off, through the mirrored roll nodes."""
    _, _, model = control_db
    out = {}
    for name in ("aileron", "flap"):
        for sign in (1.0, -1.0):
            c0 = model.loads(frames.body_velocity(10.0, math.radians(5.0)), np.zeros(3),
                             frames.ground_normal(math.radians(3.0), sign * math.radians(4.0)), 0.62,
                             integration="edge", deflections={name: math.radians(3.0)})
            out[name, sign] = (c0.F_controls, c0.Q_controls)
    (f_p, q_p), (f_m, q_m) = out["aileron", 1.0], out["aileron", -1.0]
    assert abs(q_p[0] - q_m[0]) < 1e-9 * abs(q_p[0]) and abs(f_p[2] + f_m[2]) < 1e-9 * abs(q_p[0])
    (f_p, q_p), (f_m, q_m) = out["flap", 1.0], out["flap", -1.0]
    assert abs(f_p[2] - f_m[2]) < 1e-9 * abs(f_p[2]) and abs(q_p[0] + q_m[0]) < 1e-9 * abs(f_p[2])


def _jumps(f, nodes, eps):
    worst = (0.0, None)
    for x in nodes:
        f0, fm, fp = f(x), f(x - eps), f(x + eps)
        dm, dp = (f0 - fm) / eps, (fp - f0) / eps
        scale = max(abs(dm), abs(dp))
        if scale > 0.0 and abs(dp - dm) / scale > worst[0]:
            worst = (abs(dp - dm) / scale, x)
    return worst


def test_control_increments_are_smooth_across_nodes(control_db):
    """The flap's pitching-moment and the aileron's rolling-moment increments (edge integration) have
    derivatives in h/c, pitch and roll with no jump larger than 2% of their local value at the
    nodes (heights from 0.7, where the scan's attitude clears the ground), at the top sample (the
    join to free air) and at roll 0 (the mirror)."""
    _, _, model = control_db
    c = model.c
    base = dict(h=1.2, theta=math.radians(5.0), phi=math.radians(4.0))

    def increment(name, k, **kw):
        s = dict(base, **kw)
        ld = model.loads(frames.body_velocity(10.0, math.radians(6.0), math.radians(2.0)), np.array([0.1, 0.05, -0.1]),
                         frames.ground_normal(s["theta"], s["phi"]), s["h"] * c, integration="edge",
                         deflections={name: 0.05})
        return ld.Q_controls[k]

    for name, k in (("flap", 1), ("aileron", 0)):
        scans = {"h/c": (lambda x: increment(name, k, h=x), HEIGHTS[3:] + [60.0], 1e-5),
                 "pitch": (lambda x: increment(name, k, theta=x), list(np.radians(PITCH_DEG[1:-1])), 1e-6),
                 "roll": (lambda x: increment(name, k, phi=x), list(np.radians([-5.0, 0.0, 5.0])), 1e-6)}
        for axis, (f, nodes, eps) in scans.items():
            j, x = _jumps(f, nodes, eps)
            print(f"{name}: {axis}: worst jump {100 * j:.3f}% at {x}")
            assert j < 0.02, (name, axis, j, x)


def test_deflections_are_checked_by_name(control_db):
    _, _, model = control_db
    v, lam = frames.body_velocity(10.0, 0.05), frames.ground_normal(0.05, 0.0)
    with pytest.raises(ValueError, match="holds no control 'elevator' \\(controls: aileron, flap, rudder\\)"):
        model.loads(v, np.zeros(3), lam, 1.0, deflections={"elevator": 0.1})
    with pytest.raises(ValueError, match="control 'flap': the deflection must be finite"):
        model.loads(v, np.zeros(3), lam, 1.0, deflections={"flap": math.nan})
    # the paper's model has no control families: a deflection changes nothing there
    a = model.loads(v, np.zeros(3), lam, 1.0, model="paper")
    b = model.loads(v, np.zeros(3), lam, 1.0, model="paper", deflections={"flap": 0.1})
    assert np.array_equal(a.F_b, b.F_b) and not np.any(b.F_controls)


AVL_WING = """AR20 flap and aileron
0.0
0 0 0.0
20.0 1.0 20.0
0.0 0.0 0.0
SURFACE
Wing
20 0.0 40 0.0
YDUPLICATE
0.0
SECTION
0.0 0.0 0.0 1.0 0.0
CONTROL
flap 1.0 0.7 0.0 0.0 0.0 1.0
SECTION
0.0 5.0 0.0 1.0 0.0
CONTROL
flap 1.0 0.7 0.0 0.0 0.0 1.0
CONTROL
aileron 1.0 0.75 0.0 0.0 0.0 -1.0
SECTION
0.0 10.0 0.0 1.0 0.0
CONTROL
aileron 1.0 0.75 0.0 0.0 0.0 -1.0
"""
WING20 = """
[reference]
S = 20.0
b = 20.0
c_ref = 1.0
moment_point = [0.0, 0.0, 0.0]
[[surface]]
name = "wing"
n_chord = 20
n_span = 40
chord_spacing = "uniform"
span_spacing = "uniform"
[[surface.control]]
name = "flap"
hinge = 0.7
span = [0.0, 0.5]
[[surface.control]]
name = "aileron"
hinge = 0.75
span = [0.5, 1.0]
gains = [-1.0, 1.0]
[[surface.section]]
leading_edge = [0.0, 0.0, 0.0]
chord = 1.0
[[surface.section]]
leading_edge = [0.0, 10.0, 0.0]
chord = 1.0
"""


def test_control_derivatives_in_free_air_are_avls(tmp_path):
    """The aspect-ratio-20 wing (chord 1 m, 20 x 40 uniform panels per half, as AVL's 20 x 40), a
    flap (hinge 0.7, inner half-span) and ailerons (hinge 0.75, outer half, antisymmetric), alpha 2
    deg: the free-air control derivatives of the database's families (Kutta-Joukowski, AVL's force
    integration) against AVL's (optvl 2.5.0) per rad, within 5%: measured CL_flap -0.23%, Cm_flap
    -0.14%, Cl_aileron -0.01%, Cn_aileron -0.2% (body axes), CD_flap +3% (a small second-order
    quantity, compared within 10%)."""
    optvl = pytest.importorskip("optvl")
    (tmp_path / "wing.avl").write_text(AVL_WING)
    avl = optvl.OVLSolver(geo_file=str(tmp_path / "wing.avl"))
    avl.set_variable("alpha", 2.0)
    avl.execute_run()
    ref = {k: v * 180.0 / math.pi for k, v in avl.get_control_stab_derivs().items()}  # AVL: per degree
    lat = geometry_from_text(WING20, "wing20.toml")
    forms = control_forms(unit_solution(Configuration(lat, None, (0.0, 0.0, 0.0))))["kutta_joukowski"]
    a = math.radians(2.0)
    nu = np.concatenate([frames.body_velocity(1.0, a), np.zeros(3)])
    ours = {}
    for c, control in enumerate(lat.controls):
        f, q = (np.einsum("i,k,ikj->j", nu, nu, forms[key][c]) for key in ("B_F", "B_Q"))
        ours[control.name] = frames.wind_coefficients(f, q, a, 0.0, 0.5 * 1.225 * 20.0, 20.0, 1.0)
    pairs = [("flap", "CL", 0.05), ("flap", "Cm", 0.05), ("flap", "CD", 0.10), ("aileron", "Cl", 0.05),
             ("aileron", "Cn", 0.05)]
    for name, key, tol in pairs:
        theirs = ref[f"d{key}/d{name}"]
        print(f"d{key}/d{name}: ours {ours[name][key]:.5f}, AVL {theirs:.5f} per rad ({100 * (ours[name][key] / theirs - 1):+.2f}%)")
        assert ours[name][key] == pytest.approx(theirs, rel=tol)
    assert abs(ours["aileron"]["CL"]) < 1e-12 and abs(ours["flap"]["Cl"]) < 1e-12
