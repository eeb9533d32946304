"""Per-row failures, words that mean what they say, and states the model does not hold refused
before any integration: the flight commands on the shipped database."""

import math

import numpy as np
import pytest

from conftest import DATA


@pytest.mark.parametrize("speeds, bad", [(("40", "50", "5"), 5.0), (("2", "40"), 2.0)])
def test_an_untrimmable_speed_keeps_the_other_rows(speeds, bad, wig):
    """One speed without a trim is a row with its reason; the others are kept (table and JSON) and
    the exit status 3 says a row failed."""
    r = wig("trim", "--speed", *speeds, "--json")
    assert r.returncode == 3, r.stderr
    out = r.json()
    assert out["failed_rows"] == 1 and len(out["rows"]) == len(speeds)
    for row in out["rows"]:
        if row["speed"] == bad:
            assert "error" in row and row["error"]
        else:
            assert "error" not in row and -4 < row["alpha_deg"] < 20
    r = wig("trim", "--speed", *speeds)
    assert r.returncode == 3 and "no trim:" in r.stdout and "1 of" in r.stdout


def test_every_row_computed_exits_0(wig):
    r = wig("trim", "--speed", "40", "--json")
    assert r.returncode == 0 and r.json()["failed_rows"] == 0


def test_the_trim_table_gives_the_coefficients_that_fly():
    """CL, CD, Cm of a trim are the totals (controls and CD_f included): Cm is 0 and lift plus the
    thrust's share balance the weight; the clean database's values are beside them."""
    from flightsim.dynamics import flight_model
    from flightsim.trim import trim_level, trim_turn

    fm = flight_model(DATA / "reference_vehicle.h5")
    for speed in (40.0, 55.0):
        r = trim_level(fm, speed, math.inf)
        c, a = r.coefficients, r.alpha
        qs = 0.5 * fm.rho * speed ** 2 * fm.aero.S
        thrust = fm.vehicle.max_power * r.controls[3] * fm.vehicle.efficiency / r.state[0]
        w = fm.mass * 9.80665
        assert abs(c["Cm"]) < 1e-7 and abs(c["Cm_clean"]) > 0.01  # the elevator trims the clean moment
        assert c["CL"] * qs + thrust * math.sin(a) == pytest.approx(w, rel=1e-6)
        assert c["CD"] * qs == pytest.approx(thrust * math.cos(a), rel=1e-6)
    # in a steady turn the moments that fly balance the gyroscopic one, omega x J omega
    t = trim_turn(fm, 40.0, 2.0 * fm.aero.c_ref, math.radians(5.0))
    om = t.state[3:6]
    gyro = np.cross(om, fm.J @ om)
    qs = 0.5 * fm.rho * 40.0 ** 2 * fm.aero.S
    got = qs * np.array([t.coefficients["Cl"] * fm.aero.b, t.coefficients["Cm"] * fm.aero.c_ref,
                         t.coefficients["Cn"] * fm.aero.b])
    assert np.allclose(got, gyro, atol=1e-6 * fm.mass * 9.80665 * fm.aero.c_ref)
    assert abs(t.coefficients["Cm_clean"] - t.coefficients["Cm"]) > 1e-3  # the elevator's part (about 1 deg here)


@pytest.mark.parametrize("flag, value", [("--pitch-rate", "1e6"), ("--roll-rate", "40")])
def test_rates_beyond_the_model_are_refused_before_any_integration(flag, value, wig):
    r = wig("simulate", "--speed", "40", "--h-over-c", "2", flag, value)
    assert r.returncode == 2 and len(r.stderr.strip().splitlines()) == 1, r.stderr
    assert "beyond the quasi-steady rate terms" in r.stderr and flag in r.stderr


def test_the_flight_models_range_is_checked_by_name():
    from flightsim.dynamics import FlightRangeError, flight_model

    fm = flight_model(DATA / "reference_vehicle.h5")
    v, om = np.array([40.0, 0.0, 3.0]), np.array([0.0, 0.0, 0.0])
    assert fm.check_range(v, om) == pytest.approx(np.linalg.norm(v))
    for bad in (np.array([0.0, 7.0, 0.0]), np.array([6.0, 0.0, 0.0])):  # 7 x 3 m > 20 m/s; 6 x 3.4 m > 20 m/s
        with pytest.raises(FlightRangeError, match="more than 0.5 of the airspeed"):
            fm.check_range(v, bad)
    with pytest.raises(FlightRangeError, match="u > 0"):
        fm.check_range(np.array([-1.0, 0.0, 3.0]), om)
    # the check reads the lattice points' hull: the same fastest point as all of them
    import frames

    pts = fm.aero.model.points - fm.vehicle.cg
    assert len(fm._extremities) < len(pts) / 100
    for w in np.random.default_rng(3).normal(size=(50, 3)):
        assert frames.rotation_speed(w, fm._extremities)[0] == pytest.approx(frames.rotation_speed(w, pts)[0],
                                                                             rel=1e-12)


@pytest.mark.parametrize("real, word", [(1.5e-7, "neutral"), (-6.4e-8, "neutral"), (-6.5e-5, "stable"),
                                        (2e-6, "unstable")])
def test_a_root_within_the_neutral_rate_is_neutral(real, word):
    from flightsim.stability import NEUTRAL_RATE, stability_word

    assert NEUTRAL_RATE == 1e-6
    assert stability_word(real) == word


def test_the_height_root_far_from_the_ground_is_called_neutral(wig):
    """At h/c 100 the height root is +6.4e-8 1/s: "neutral", not "UNSTABLE"; the tolerance is printed."""
    r = wig("stability", "--speed", "40", "--h-over-c", "100", "--json")
    assert r.returncode == 0
    out = r.json()
    height = [m for m in out["rows"][0]["modes"] if m["name"] == "height"][0]
    assert abs(height["real"]) < 1e-6 and height["stability"] == "neutral"
    assert out["inputs"]["neutral_rate_1_s"] == 1e-6
    text = wig("stability", "--speed", "40", "--h-over-c", "100").stdout
    assert "neutral: |real part| <= 1e-06 1/s" in text
    assert [ln for ln in text.splitlines() if ln.strip().startswith("height")][0].rstrip().endswith("neutral")


@pytest.mark.parametrize("name, content, words", [
    ("fig4.csv", "x,y\n1,abc\n", "fig4.csv: reference curves need columns x, y"),
    ("fig2a.csv", "CL\n0.3\n", "fig2a.csv: no h_over_c column"),
])
def test_a_bad_reference_file_is_named_before_the_compute(name, content, words, tmp_path, wig):
    refs = tmp_path / "refs"
    refs.mkdir()
    (refs / name).write_text(content)
    for cmd in (("report", "vehicle", DATA / "reference_vehicle.h5"), ("report", "all", "--preset", "coarse")):
        r = wig(*cmd, "--reference", refs, "-o", tmp_path / "out")
        assert r.returncode == 2 and words in r.stderr, r.stderr
        assert not (tmp_path / "out").exists()  # refused before anything ran


@pytest.mark.parametrize("heights, bad", [(("0.1", "0.5", "1"), 1), (("0.5", "0.05"), 1)])
def test_a_height_that_touches_the_ground_keeps_the_finished_heights(heights, bad, tmp_path, wig):
    """h measured at the apex, alpha 10 deg: the trailing edge is 0.17 c lower, below the ground at
    h/c 0.1 and 0.05; that row says so, the others are solved (sweep-height dropped them all)."""
    png = tmp_path / "sweep.png"
    r = wig("sweep-height", "--n-chord", "4", "--n-span", "8", "--height-at", "apex", "--h-over-c", *heights,
            "--plot", png, "--json")
    assert r.returncode == 3, r.stderr
    out = r.json()
    assert out["failed_rows"] == bad and len(out["rows"]) == len(heights)
    for row in out["rows"]:
        if row["h_over_c"] < 0.17:
            assert "below the ground" in row["error"]
        else:
            assert "error" not in row and row["CL"] > 0.3
    assert png.read_bytes().startswith(b"\x89PNG")


def test_a_users_other_csv_in_the_reference_folder_is_left_alone(tmp_path):
    from pipelines.reports.vehicle_figures import check_reference_dir

    (tmp_path / "fig4.csv").write_text("x,y\n1,2\n")
    (tmp_path / "my_notes.csv").write_text("alpha_deg,CL\n4,0.3\n")
    assert check_reference_dir(tmp_path) == ["fig4.csv"]
