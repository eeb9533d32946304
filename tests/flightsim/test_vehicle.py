"""The reference vehicle: its flight data as the paper gives them, and the free-air derivatives it was
chosen for at its 40 m/s trim; Table 2 in ground effect as the comparison (not a fit)."""

import math
from pathlib import Path

import numpy as np
import pytest

from flightsim.vehicle import CONTROL_COEFFICIENTS, CONTROL_TERMS, G0, VehicleError, load_vehicle, paper_inertia
from pipelines.studies.derivatives import PAPER_TABLE2
from pipelines.regen import read_vehicle_file

ROOT = Path(__file__).resolve().parents[2]
FILE = ROOT / "data" / "reference_vehicle.toml"


@pytest.fixture(scope="module")
def vehicle():
    return load_vehicle(FILE)


def test_flight_data_are_the_papers(vehicle, vehicle_lattice):
    assert vehicle.weight == 9806.0 and vehicle.mass == pytest.approx(9806.0 / G0)
    ref = vehicle_lattice.reference
    assert (ref.S, ref.b, ref.c_ref) == (16.0, 6.8, pytest.approx(16.0 / 6.8, rel=1e-15))
    np.testing.assert_allclose(vehicle.inertia, paper_inertia(vehicle.mass, 6.8, 6.0), rtol=1e-12)
    assert (vehicle.max_power, vehicle.efficiency, vehicle.CD_f) == (200e3, 0.82, 0.047)
    np.testing.assert_array_equal(vehicle.cg, ref.moment_point)
    c = vehicle.controls
    assert c.max_deflection == pytest.approx(math.radians(25.0)) and c.throttle == (0.0, 1.0)
    eq27 = {("Cx", "de2"): -0.029, ("Cx", "dr2"): -0.0493, ("Cx", "da2"): -0.113, ("Cy", "dr"): 0.157,
            ("Cz", "de"): -0.32, ("Cz", "dr2"): -0.0112, ("Cz", "da2"): 0.1352, ("Cl", "da"): -0.07,
            ("Cl", "dr"): 0.04, ("Cm", "de"): -0.923, ("Cm", "da2"): 0.20, ("Cm", "dr2"): -0.0055,
            ("Cn", "da"): 0.0035, ("Cn", "dr"): -0.072}
    for i, coef in enumerate(CONTROL_COEFFICIENTS):
        for k, term in enumerate(CONTROL_TERMS):
            assert c.matrix[i, k] == eq27.get((coef, term), 0.0), (coef, term)
    # the signs of eq. 27: elevator trailing edge down lifts and pitches nose down; right aileron
    # down rolls left; rudder trailing edge left pushes the tail to starboard and yaws nose left
    d = c.increments(math.radians(5), 0.0, 0.0)
    assert d[2] < 0 and d[4] < 0
    assert c.increments(0.0, math.radians(5), 0.0)[3] < 0
    r = c.increments(0.0, 0.0, math.radians(5))
    assert r[1] > 0 and r[5] < 0 and r[3] > 0
    assert vehicle.as_dict()["mass_kg"] == pytest.approx(999.9337, abs=1e-4)


def _trim_alpha(ctx, h_over_c):
    from flightsim.trim import trim_level

    return trim_level(ctx.flight, 40.0, h_over_c * ctx.c).alpha


def test_free_air_derivatives_are_table_2_at_the_trim(vehicle_lattice, vehicle_derivatives, shipped_vehicle):
    """The file was chosen for these (docs/notes/reference-vehicle-search.md): at the 40 m/s level
    trim in free air (the shipped database's), the file's steady lattice (edge integration) gives
    CL_alpha and Cm_alpha within 10% of Table 2 (3.47, -0.70), and the database's model the
    lattice's within 0.5%; Cm_q is compared in the report under the paper's definition, q c/V."""
    from pipelines.studies.vehicle import model_derivatives

    a = _trim_alpha(shipped_vehicle, math.inf)
    d = vehicle_derivatives(math.inf, a)
    m = model_derivatives(shipped_vehicle, math.inf, a)
    print(f"free air, alpha {math.degrees(a):.3f} deg: CL_alpha {d['CL_alpha']:.4f} (model {m['CL_alpha']:.4f}), "
          f"Cm_alpha {d['Cm_alpha']:.4f} (model {m['Cm_alpha']:.4f}), Cm_q {d['Cm_q']:.3f} per q c/V")
    t = PAPER_TABLE2["inf"]
    for k in ("CL_alpha", "Cm_alpha"):
        assert d[k] == pytest.approx(t[k], rel=0.10), k
        assert m[k] == pytest.approx(d[k], rel=0.005), k


#: the heights of the in-ground-effect check (h/c of the c.g.)
GROUND_HEIGHTS = (1.0, 0.4)


@pytest.mark.slow  # 18 steady solves of the 2352-ring lattice
def test_in_ground_effect_table_2_is_the_comparison_and_irodov_holds(vehicle_derivatives, shipped_vehicle):
    """At the 40 m/s level trim at h/c 1 and 0.4 (not fitted) the lattice's derivatives as the
    report compares them: ground effect grows toward the ground (CL_alpha and |CL_h| larger at
    0.4, CL_h < 0), Irodov's X_h - X_alpha > 0 at both, and the database's model the lattice's
    within 1% (CL_alpha, Cm_alpha) and 0.01 chords (the margin)."""
    from pipelines.studies.vehicle import model_derivatives

    d, m = {}, {}
    for h in GROUND_HEIGHTS:
        a = _trim_alpha(shipped_vehicle, h)
        d[h], m[h] = vehicle_derivatives(h, a), model_derivatives(shipped_vehicle, h, a)
        t = PAPER_TABLE2[str(h)]
        print(f"h/c {h}, alpha {math.degrees(a):.3f}: CL_alpha {d[h]['CL_alpha']:.3f} ({t['CL_alpha']}), CL_h "
              f"{d[h]['CL_h']:.4f} ({t['CL_h']}), Cm_alpha {d[h]['Cm_alpha']:.3f} ({t['Cm_alpha']}), Cm_h "
              f"{d[h]['Cm_h']:.4f} ({t['Cm_h']}), Cm_q {d[h]['Cm_q']:.3f} per q c/V ({t['Cm_q']}), Irodov "
              f"{d[h]['X_h_minus_X_alpha']:+.4f} (model {m[h]['X_h_minus_X_alpha']:+.4f})")
        for k in ("CL_alpha", "Cm_alpha"):
            assert m[h][k] == pytest.approx(d[h][k], rel=0.01), (h, k)
        assert abs(m[h]["X_h_minus_X_alpha"] - d[h]["X_h_minus_X_alpha"]) < 0.01, h
        assert d[h]["X_h_minus_X_alpha"] > 0.0, h
    assert d[0.4]["CL_alpha"] > d[1.0]["CL_alpha"] and d[0.4]["CL_h"] < d[1.0]["CL_h"] < 0.0


@pytest.mark.parametrize("edit, words", [
    (("weight_N = 9806.0", "weigth_N = 9806.0"), "unknown key 'weigth_N'; did you mean 'weight_N'?"),
    (("weight_N = 9806.0", "weight_N = -1.0"), "weight_N must be > 0"),
    (("cg = [-2.0517, 0.0, -0.1]       #", "cg = [-1.5, 0.0, -0.1]       #"), "differs from [reference] moment_point"),
    (("inertia_kg_m2 = [924.7387028190054", "inertia_kg_m2 = [-924.7387028190054"), "positive definite"),
    (("efficiency = 0.82", "efficiency = 1.82"), "0 < efficiency <= 1"),
    (("[controls.Cm]\nde = -0.923", "[controls.Cm]\nd_e = -0.923"), "[controls.Cm]: unknown key 'd_e'"),
    (("throttle = [0.0, 1.0]", "throttle = [0.0]"), "throttle must be 2 numbers"),
    (("[drag]\nCD_f = 0.047", "[drag]\nCDf = 0.047"), "did you mean 'CD_f'?"),
])
def test_a_bad_vehicle_file_is_refused_by_name(tmp_path, edit, words):
    text = FILE.read_text()
    assert edit[0] in text
    bad = tmp_path / "bad.toml"
    bad.write_text(text.replace(edit[0], edit[1], 1))
    with pytest.raises(VehicleError) as exc:  # the vehicle file as the database pipeline reads it
        read_vehicle_file(bad)
    assert words in str(exc.value)


def test_the_geometry_commands_read_a_vehicle_file_as_geometry():
    from vlm import load_geometry

    lat = load_geometry(FILE)
    assert lat.surface_names == ("wing", "fin", "tailplane") and lat.notes == ()


def test_a_database_of_another_vehicle_is_refused_by_name(vehicle, delta_db):
    """The delta wing's database under the reference vehicle's mass and controls: refused, both
    names in the message (a database of another schema is refused by aerodb.store.load)."""
    from flightsim.dynamics import DatabaseAerodynamics, FlightModel

    _, _, _, model = delta_db
    with pytest.raises(ValueError, match=r"vehicle 'reference_vehicle' cannot fly on the database of 'delta"):
        FlightModel(vehicle, DatabaseAerodynamics(model, vehicle.cg))
