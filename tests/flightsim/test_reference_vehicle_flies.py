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


#: where the reference vehicle is not height-stable (issue 29, not met): its level trims at 60 m/s
#: or more at the database's two lowest heights (h/c 0.165 and 0.207), nose down
FAST_SPEED, LOW_H_OVER_C = 60.0, 0.21


@pytest.fixture(scope="module")
def irodov_rows(ctx):
    from pipelines.studies.vehicle import irodov_judged, irodov_map

    return irodov_judged(irodov_map(ctx, speeds=tuple(float(v) for v in range(35, 71, 5))))


def test_irodov_holds_at_every_trimmed_state_up_to_h_c_2_but_the_fast_lowest_ones(irodov_rows):
    """X_h - X_alpha > 0 at the level trim of every speed from 35 to 70 m/s at every database height
    up to h/c 2 where the vehicle trims (`irodov_map`, the vehicle report's check: 77 states),
    except at 60 m/s or more at the two lowest heights (h/c 0.165, 0.207), where the trim pitches
    the body down 3.7 deg or more and the wing flies at about zero angle to the ground: its pitch
    stiffness falls and the height's centre moves aft, the margin negative at 5 of those 6 states
    (least -0.118 at 70 m/s, h/c 0.165). An edit of the vehicle file that makes the margin negative
    anywhere else fails here; one that cures those states fails the last assertion, to be turned
    into the issue's full criterion."""
    rows = irodov_rows
    fast_low = [r for r in rows if r["speed"] >= FAST_SPEED and r["h_over_c"] < LOW_H_OVER_C]
    others = [r for r in rows if r not in fast_low]
    least = min(others, key=lambda r: r["X_h_minus_X_alpha"])
    print(f"{len(rows)} trimmed states; elsewhere least {least['X_h_minus_X_alpha']:+.4f} at {least['speed']:g} m/s, "
          f"h/c {least['h_over_c']:.3g}; fast and lowest: {len(fast_low)}, "
          f"{sum(r['X_h_minus_X_alpha'] <= 0 for r in fast_low)} negative")
    assert len(rows) >= 70 and min(r["h_over_c"] for r in rows) < 0.2
    assert least["X_h_minus_X_alpha"] > 0.0
    assert all(r["alpha_deg"] < -3.0 for r in fast_low) and sum(r["X_h_minus_X_alpha"] < 0.0 for r in fast_low) >= 3


def test_the_negative_margins_are_a_divergence_of_the_linear_model(ctx):
    """Where Irodov's margin is negative the linearised 6-DOF model at the trim has a real unstable
    symmetric root (70 m/s, h/c 0.207: margin -0.038, +1.7 1/s); at the same height and 60 m/s
    (margin +0.030) every symmetric root is stable. (Irodov's criterion is static: above h/c 0.21 at
    55 to 70 m/s the phugoid of this vehicle oscillates unstably, up to +0.22 1/s at h/c 0.26,
    with a positive margin: docs/notes/reference-vehicle-search.md.)"""
    from flightsim.stability import linearise, modes

    hs = [float(h) for h in ctx.ds["h_over_c"].values[::-1] if 0.2 < h <= 0.6]
    worst = {}
    for v in (60.0, 70.0):
        guess = None
        for h in hs:  # down from h/c 0.6, each trim starting the next (as the map)
            try:
                t = trim_level(ctx.flight, v, h * ctx.c, guess=guess)
            except TrimError:
                continue  # above h/c 0.41 70 m/s needs more than full power
            guess = t.x
        a, _ = linearise(ctx.flight, t.state, t.controls)  # the last: h/c 0.207
        sym = [m for m in modes(a) if m.symmetric and not m.name.startswith("neutral")]
        worst[v] = max(sym, key=lambda m: m.eigenvalue.real)
        print(f"{v:g} m/s, h/c {h:.3g}: alpha {math.degrees(t.alpha):.2f} deg, {worst[v].name} "
              f"{worst[v].eigenvalue.real:+.3f} 1/s")
    assert worst[70.0].eigenvalue.real > 0.5 and worst[70.0].eigenvalue.imag == 0.0
    assert worst[60.0].eigenvalue.real < 0.0
