"""`wig report vehicle`: Table 2 of the database model against the steady lattice it was built from,
the symmetry of the roll figure, the suction in the L/D, the figures and the one JSON object
(a coarse database of the reference vehicle: 4 x 6 panels per segment)."""

import json
import math
import shutil

import numpy as np
import pytest

from conftest import DATA
from pipelines.regen import regen
from pipelines.reports.vehicle_figures import write_all
from pipelines.reports.vehicle import render
from pipelines.studies.vehicle import vehicle_report


@pytest.fixture(scope="module")
def coarse_report(coarse_vehicle_db):
    return coarse_vehicle_db, vehicle_report(coarse_vehicle_db, with_solver=True, with_convergence=False)


def test_table2_of_the_model_is_the_lattice_it_was_built_from(coarse_report):
    """At h/c inf, 1 and 0.4, at the report's 40 m/s trim alpha (between the attitude nodes) the
    frozen model's CL_alpha, Cm_alpha and Cm_q are the steady lattice's within 1%, CL_h within 5%
    (central differences of both); the report's dynamic Cm_q (the pitch rate turning the ground
    normal) departs from the frozen one in ground effect only."""
    from pipelines.studies.derivatives import longitudinal_derivatives
    from pipelines.studies.vehicle import VehicleContext, database_lattice, model_derivatives

    db, r = coarse_report
    ctx = VehicleContext(db, with_solver=False)
    lat = database_lattice(ctx.ds)
    worst = {}
    for key, h in (("inf", math.inf), ("1.0", 1.0), ("0.4", 0.4)):
        a = math.radians(r["table2_alpha_deg"][key])
        s = longitudinal_derivatives(lat, h, a, height_point="cg", integration=ctx.integration)
        m = model_derivatives(ctx, h, a, quasi_steady=True)
        assert m is not None, key
        assert (r["table2"][key]["Cm_q"] == m["Cm_q"]) == (key == "inf"), key
        for k in ("CL_alpha", "Cm_alpha", "Cm_q") + (("CL_h",) if key != "inf" else ()):
            worst[(key, k)] = abs(m[k] / s[k] - 1)
    print({f"{h} {k}": f"{v:.2%}" for (h, k), v in worst.items()})
    assert max(v for (h, k), v in worst.items() if k != "CL_h") < 0.01
    assert max(v for (h, k), v in worst.items() if k == "CL_h") < 0.05
    assert all(r["table2"][k] is not None and r["table2_solver"][k] is not None for k in ("inf", "1.0", "0.4"))


def test_roll_figure_has_the_vehicle_symmetry(coarse_report):
    """Fig. 6: Cx, Cz, Cm even and Cy, Cl, Cn odd in roll (the model's mirrored roll nodes)."""
    _, r = coarse_report
    for s in r["figures_data"]["Fig. 6"]["series"]:
        phi = np.array(s["phi_deg"])
        assert phi.size > 10 and np.allclose(phi, -phi[::-1])
        for k, parity in (("Cx", 1), ("Cz", 1), ("Cm", 1), ("Cy", -1), ("Cl", -1), ("Cn", -1)):
            v = np.array(s[k])
            scale = max(np.max(np.abs(v)), 1e-12)
            assert np.max(np.abs(v - parity * v[::-1])) < 1e-9 * max(scale, 1.0), (s["h_over_c"], k)


def test_edge_suction_raises_the_lift_to_drag_ratio(coarse_report):
    """As flown (the reference vehicle's rounded edges' suction) L/D is larger than the pressure
    jump's at every symbol of Fig. 4 lifting CL 0.2 or more (the steady lattice, both integrations at
    the same point; the model's pressure-jump line where the database keeps it), and ground effect
    raises the flown L/D maximum above the free-air value below h/c 1. CL 0.2 is the weight at 70
    m/s; below it, at alpha -6 deg, the cambered wing's pressure jump (on the flat lattice's normals)
    gives 1% more."""
    _, r = coarse_report
    assert r["integration"] == "edge"
    symbols = [p for s in r["figures_data"]["Fig. 4"]["series"] for p in s["solver"] if p[1] >= 0.2]
    assert len(symbols) >= 10 and all(ld > ld_pj for _, _, ld, ld_pj in symbols)
    flown, pj = r["LD_max"], r["LD_max_pressure_jump"]
    for key in pj:
        assert pj[key] is None or flown[key]["LD"] > pj[key]["LD"], key
    low = [k for k in flown if k != "inf" and float(k) < 1.0 and flown[k] is not None]
    assert low and all(flown[k]["LD"] > flown["inf"]["LD"] for k in low)


def test_report_text_json_and_figures(coarse_report, tmp_path):
    """One strict JSON object; the text names Table 2's rows; nine PNG figures (the control
    derivatives' with them)."""
    db, r = coarse_report
    from frames.files import dumps

    assert json.loads(dumps(r))["vehicle"] == "reference_vehicle"
    out = render(r)
    assert "Table 2" in out and "paper" in out and "Irodov" in out
    paths = write_all(r, tmp_path / "fig")
    assert len(paths) == 9 and all(p.stat().st_size > 10_000 for p in paths)


def test_cli_refuses_a_missing_database(tmp_path, wig):
    run = wig("report", "vehicle", tmp_path / "none.h5")
    assert run.returncode == 2 and "not found" in run.stderr and len(run.stderr.strip().splitlines()) == 1


def test_the_shipped_database_is_current(tmp_path):
    """`wig regen data/reference_vehicle.toml` finds data/reference_vehicle.h5 current: no task to
    compute, the file left as it was (the README's first command relies on it)."""
    shipped = DATA / "reference_vehicle.h5"
    copy = tmp_path / "reference_vehicle.h5"
    shutil.copy(shipped, copy)
    rep = regen(DATA / "reference_vehicle.toml", copy, tmp_path / "cache", stop_after=0)
    assert not rep.written and rep.computed == 0
    assert copy.read_bytes() == shipped.read_bytes()
    assert shipped.stat().st_size < 2_500_000  # small enough to ship: 2.31 MB with three integrations


def test_irodov_is_judged_at_the_level_trims(coarse_report):
    """Irodov's check judges X_h - X_alpha at the level trim of 35 to 70 m/s at every database height
    up to h/c 2 (the map's rows), not at alpha 5 deg: each row's alpha is that speed's trim, its margin
    the model's derivatives there, and the verdict passes exactly when every judged margin is positive."""
    from flightsim.trim import trim_level
    from pipelines.studies.vehicle import IRODOV_CHECK, VehicleContext, irodov_judged, model_derivatives, vehicle_checks

    db, r = coarse_report
    ctx = VehicleContext(db, with_solver=False)
    judged = irodov_judged(r["irodov_map"])
    assert judged and {x["speed"] for x in judged} <= set(np.arange(35.0, 70.1, 5.0))
    assert max(x["h_over_c"] for x in judged) <= IRODOV_CHECK["top_h_over_c"]
    row = judged[len(judged) // 2]
    t = trim_level(ctx.flight, row["speed"], row["h_over_c"] * ctx.c)
    assert math.degrees(t.alpha) == pytest.approx(row["alpha_deg"], abs=1e-6)
    assert model_derivatives(ctx, row["h_over_c"], t.alpha)["X_h_minus_X_alpha"] == \
        pytest.approx(row["X_h_minus_X_alpha"], abs=1e-9)
    check = next(c for c in vehicle_checks(r) if c.name.startswith("Irodov"))
    assert check.passed == all(x["X_h_minus_X_alpha"] > 0 for x in judged)
    assert check.measured == min(x["X_h_minus_X_alpha"] for x in judged)
    # the alpha-5-deg curve is the design point: shown, not judged
    assert not any("alpha 5" in c.name and "Irodov" in c.name for c in vehicle_checks(r))
    assert "Irodov's criterion X_h - X_alpha > 0 at the level trim" in render(r)


def test_table2_is_judged_entry_by_entry_at_the_trim_alpha(coarse_report):
    """Thirteen checks: CL_alpha, Cm_alpha, Cm_q in free air and the five entries at h/c 1 and 0.4, each
    the model at the 40-m/s trim alpha against the paper within 10%, Cm_q per q c/V (the paper's
    nomenclature) with the per-q-c/(2V) reading shown beside it; a verdict is the criterion applied to
    the measured value, whatever today's vehicle gives."""
    from pipelines.studies.vehicle import TABLE2_TOLERANCE, table2_checks

    _, r = coarse_report
    checks = table2_checks(r)
    assert len(checks) == 13
    for c in checks:
        key = "inf" if "free air" in c.name else c.name.split("h/c ")[1].split(":")[0]
        entry = c.name.split(": ")[1].split(" ")[0]
        ours, paper = r["table2"][key][entry], r["table2_paper"][key][entry]
        assert c.measured == pytest.approx(abs(ours / paper - 1)) and c.passed == (c.measured < TABLE2_TOLERANCE)
        if entry == "Cm_q":
            assert "per q c/V" in c.name and f"{r['table2'][key]['Cm_q_per_qc_2V']:.3f}" in c.measured_text
