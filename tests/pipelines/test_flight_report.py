"""`wig report flight` on the shipped database: Figs. 10-15 with and without the attitude effect,
one strict JSON object, and the findings the note reports (checked, not forced: a change of the
model that moves them shows here)."""

import json
import math

import numpy as np
import pytest

from conftest import DATA
from pipelines.reports.flight import render, write_figures
from pipelines.studies.flight import flight_report


@pytest.fixture(scope="module")
def report():
    return flight_report(DATA / "reference_vehicle.h5")


def test_figures_and_one_json_object(report, tmp_path):
    from frames.files import dumps

    assert json.loads(dumps(report))["vehicle"] == "reference_vehicle"
    paths = write_figures(report, tmp_path)
    assert len(paths) == 7 and all(p.stat().st_size > 10_000 for p in paths)
    assert "root locus" in render(report)


def test_trims_balance_and_the_turn_with_h0_has_near_zero_sideslip(report):
    """Every trim that exists balances to 1e-8 (scaled); 40 m/s trims at every height of Fig. 10;
    the 5 deg/s turn with H = 0 keeps the sideslip below 0.5 deg (the paper: near zero; 0.32 deg,
    0.10 before issue 29's vehicle, which flew eq. 27's rudder and ailerons)."""
    for key in ("fig10", "fig11", "fig12"):
        ok = [r for r in report[key] if "error" not in r]
        assert ok and max(r["residual"] for r in ok) < 1e-8, key
    assert all("error" not in r for r in report["fig10"] if r["speed"] == 40.0)
    assert report["findings"]["turn_H0_max_abs_beta_deg"] < 0.5


def test_the_attitude_effect_stabilises_the_spiral_near_the_ground(report):
    """H = 0: the spiral stays unstable at every height of the locus (h/c 50 to 0.6); H != 0: stable
    below h/c 2 (the paper's finding). Roll and spiral no longer merge into the oscillating
    rolling pair above h/c 0.6 (issue 29's vehicle; the one before it did, at h/c 0.6)."""
    f = report["findings"]
    assert f["H0"]["spiral_unstable_h_over_c"] and min(f["H0"]["spiral_unstable_h_over_c"]) < 0.7
    assert min(f["H"]["spiral_unstable_h_over_c"]) > 1.5
    assert not f["H"]["oscillating_rolling_h_over_c"] and not f["H0"]["oscillating_rolling_h_over_c"]


def test_time_histories_out_of_ground_effect_agree(report):
    """Free air and h0/c 4 give the same pitch response within 0.1 deg of alpha (the ground is far);
    at h0/c 1 it differs; every run lasts its 10 s."""
    runs = {r["start"]: r for r in report["fig14"]}
    assert all(r["end"] == "t_end" and r["time"][-1] == pytest.approx(10.0) for r in report["fig14"] + report["fig15"])
    a_free, a4, a1 = (np.degrees(runs[k]["alpha"]) for k in ("free air", "h0/c 4", "h0/c 1"))
    assert np.max(np.abs(a_free - a4)) < 0.1 and np.max(np.abs(a_free - a1)) > 0.3
    assert math.degrees(max(runs["free air"]["alpha"])) > math.degrees(runs["free air"]["alpha"][0]) + 2.0
