"""The reference vehicle flies where issue 29 asks (on the shipped database, which
tests/pipelines/test_vehicle_report.py keeps current with data/reference_vehicle.toml: an edit of
the file that breaks one of these fails here once the database is regenerated, and fails there
until it is)."""

import math

import numpy as np
import pytest

from flightsim.trim import TrimError, trim_level
from pipelines.studies.derivatives import PAPER_TABLE2


@pytest.fixture(scope="module")
def ctx(shipped_vehicle):
    return shipped_vehicle


def test_the_free_air_trim_at_40_m_s_is_inside_the_design_bounds(ctx):
    """Level flight at 40 m/s in free air: alpha 3 to 8 deg, elevator within +-6 deg, throttle at
    most 0.35; at that alpha CL_alpha and Cm_alpha within 10% of Table 2 (3.47, -0.70)."""
    from pipelines.studies.vehicle import model_derivatives

    t = trim_level(ctx.flight, 40.0, math.inf)
    alpha, de, thr = math.degrees(t.alpha), math.degrees(t.controls[0]), float(t.controls[3])
    d = model_derivatives(ctx, math.inf, t.alpha)
    print(f"alpha {alpha:.3f} deg, elevator {de:.3f} deg, throttle {thr:.4f}; CL_alpha {d['CL_alpha']:.4f}, "
          f"Cm_alpha {d['Cm_alpha']:.4f}")
    assert t.success and 3.0 <= alpha <= 8.0 and abs(de) <= 6.0 and 0.0 <= thr <= 0.35
    for k in ("CL_alpha", "Cm_alpha"):
        assert d[k] == pytest.approx(PAPER_TABLE2["inf"][k], rel=0.10), k


def test_the_free_air_lift_to_drag_maximum_is_the_papers(ctx):
    """L/D = CL / (CD + CD_f) as flown, level flight in free air, alpha 0 to 16 deg: its maximum
    between 6.5 and 8 (the paper's Fig. 4: about 7)."""
    ld = [c["CL"] / (c["CD"] + ctx.vehicle.CD_f) for c in
          (ctx.coefficients(math.inf, math.radians(a)) for a in np.arange(0.0, 16.01, 0.25))]
    print(f"L/D max {max(ld):.3f} at alpha {0.25 * int(np.argmax(ld)):.2f} deg")
    assert 6.5 <= max(ld) <= 8.0


def test_it_trims_level_at_h_c_1_from_30_to_65_m_s_but_not_at_70(ctx):
    """Level trims at h/c 1 from 30 to 65 m/s every 5, each inside the deflection and throttle limits
    (`trim_level` refuses any other); not at 70 m/s, which needs more power than Table 1's 200 kW
    with CD_f 0.047 (the viscous drag alone takes 192.7 kW: docs/notes/reference-vehicle-search.md)."""
    for v in range(30, 70, 5):
        t = trim_level(ctx.flight, float(v), ctx.c)
        assert t.success and np.max(np.abs(t.fun)) < 1e-6, v
    with pytest.raises(TrimError):
        trim_level(ctx.flight, 70.0, ctx.c)


#: where the reference vehicle is not height-stable (issue 29, not met): its level trims at 45 to 65
#: m/s below h/c 0.45 with the body pitched down by more than NOSE_DOWN_DEG
NOSE_DOWN_DEG, LOW_H_OVER_C = -3.5, 0.45


@pytest.fixture(scope="module")
def irodov_rows(ctx):
    from pipelines.studies.vehicle import irodov_judged, irodov_map

    return irodov_judged(irodov_map(ctx, speeds=tuple(float(v) for v in range(35, 71, 5))))


def test_irodov_holds_at_every_trimmed_state_up_to_h_c_2_but_the_nose_down_ones_near_the_ground(irodov_rows):
    """X_h - X_alpha > 0 at the level trim of every speed from 35 to 70 m/s at every database height
    up to h/c 2 where the vehicle trims (`irodov_map`, the vehicle report's check), except where the
    trim pitches the body down by more than 3.5 deg below h/c 0.45 (45 to 65 m/s): there the wing
    flies near zero angle to the ground and its pitch stiffness falls (Cm_alpha -0.30 at 60 m/s, h/c
    0.21, against -0.74 in free air) while the height's centre moves aft: the margin is negative at
    15 of the 16 such states (of 74; least -0.59 at 65 m/s and the lowest height). An edit of the
    vehicle file that makes the margin fail anywhere else fails here; one that cures the nose-down
    states fails the last assertion, to be turned into the issue's full criterion."""
    rows = irodov_rows
    nose_down = [r for r in rows if r["alpha_deg"] < NOSE_DOWN_DEG and r["h_over_c"] < LOW_H_OVER_C]
    others = [r for r in rows if r not in nose_down]
    least = min(others, key=lambda r: r["X_h_minus_X_alpha"])
    print(f"{len(rows)} trimmed states; elsewhere least {least['X_h_minus_X_alpha']:+.4f} at {least['speed']:g} m/s, "
          f"h/c {least['h_over_c']:.3g}; nose down near the ground: {len(nose_down)}, "
          f"{sum(r['X_h_minus_X_alpha'] <= 0 for r in nose_down)} negative")
    assert len(rows) >= 70 and min(r["h_over_c"] for r in rows) < 0.2
    assert least["X_h_minus_X_alpha"] > 0.0
    assert sum(r["X_h_minus_X_alpha"] < 0.0 for r in nose_down) >= 10


def test_the_negative_margins_are_a_divergence_of_the_linear_model(ctx):
    """Where Irodov's margin is clearly negative the linearised 6-DOF model at the trim has a real
    unstable symmetric root (60 m/s, h/c 0.21: a height-and-pitch divergence doubling in 0.2 s);
    where it is positive, at the same speed higher up (h/c 0.51), every symmetric root is stable."""
    from flightsim.stability import linearise, modes

    hs = [float(h) for h in ctx.ds["h_over_c"].values[::-1] if h <= 0.6]
    guess, found = None, {}
    for h in hs:  # down from h/c 0.6, each trim starting the next (as the map)
        t = trim_level(ctx.flight, 60.0, h * ctx.c, guess=guess)
        guess = t.x
        found[round(h, 2)] = t
    worst = []
    for h, t in ((0.21, found[0.21]), (0.51, found[0.51])):
        a, _ = linearise(ctx.flight, t.state, t.controls)
        sym = [m for m in modes(a) if m.symmetric and not m.name.startswith("neutral")]
        worst.append(max(m.eigenvalue.real for m in sym))
        print(f"h/c {h}: alpha {math.degrees(t.alpha):.2f} deg, largest symmetric real part {worst[-1]:+.3f} 1/s")
    assert worst[0] > 1.0 and worst[1] < 0.0
