"""`wig trim`, `wig stability`, `wig simulate` on the shipped database (the default `--db`):
one JSON object each, figures, and refusals of a database that is not a vehicle's."""

import math

import pytest


def test_stability_tracks_the_root_locus_and_plots_it(tmp_path, wig):
    run = wig("stability", "--speed", "40", "--h-over-c", "20", "4", "2", "1", "--json",
               "--plot", str(tmp_path / "rl.png"))
    assert run.returncode == 0, run.stderr
    out = run.json()
    assert out["inputs"]["db"].endswith("reference_vehicle.h5") and len(out["rows"]) == 4
    assert out["inputs"]["h_measured_at"] == "cg"
    names = {br["name"] for br in out["branches"] if len(br["points"]) == 4}
    assert {"phugoid", "short period", "Dutch roll"} <= names
    assert (tmp_path / "rl.png").stat().st_size > 10_000


def test_simulate_a_pitch_rate_disturbance(tmp_path, wig):
    """The paper's Fig. 14 case: 0.8 rad/s of pitch rate on the 40 m/s trim at h0/c 2: the
    vehicle climbs, alpha rises first and the run lasts its 4 s without leaving the envelope."""
    run = wig("simulate", "--speed", "40", "--h-over-c", "2", "--pitch-rate", "0.8", "--time", "4",
               "--json", "--plot", tmp_path / "h.png")
    assert run.returncode == 0, run.stderr
    row = run.json()["rows"][0]
    assert row["end"] == "t_end" and row["t_end"] == pytest.approx(4.0)
    h0 = 2.0 * 16.0 / 6.8
    assert row["h_cg"][0] == pytest.approx(h0) and max(row["h_cg"]) > h0 + 0.5
    assert max(row["alpha"]) > row["alpha"][0] + math.radians(2.0)
    assert (tmp_path / "h.png").stat().st_size > 10_000


def test_a_database_without_flight_data_is_refused_by_name(tmp_path, delta_db, wig):
    _, _, path, _ = delta_db
    run = wig("trim", "--db", path, "--speed", "40")
    assert run.returncode == 2 and "carries no vehicle flight data" in run.stderr
    assert len(run.stderr.strip().splitlines()) == 1
    other = tmp_path / "x.h5"
    other.write_bytes(b"not a database")
    run = wig("stability", "--db", other, "--speed", "40", "--h-over-c", "2")
    assert run.returncode == 2 and "not a readable HDF5 database" in run.stderr
