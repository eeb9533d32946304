"""Steady lattice against experiments (Polhamus 1966) and textbook theory; the unsteady solver's
experimental leading-edge sheets against the same experiments.

References: Polhamus, NASA TN D-3767 (1966), Fig. 12 (data/validation/);
Prandtl lifting line by Glauert's series with R. T. Jones' edge-velocity
correction (Pearson & Jones, NACA Rep. 635, 1938); Wieselsberger (1922) ground
factor 1 - sigma. Implementations of the theories: pipelines/theory.py.
"""

import math

import numpy as np
import pytest

from pipelines.theory import lifting_line_rectangular, wieselsberger_factor
from pipelines.validation import ground_induced_drag, polhamus_delta, rotary_damping

pytestmark = pytest.mark.slow


@pytest.fixture(scope="module")
def polhamus(tmp_path_factory):
    fig = tmp_path_factory.mktemp("fig") / "polhamus.png"
    return polhamus_delta(figure=fig)


def test_potential_lift_constant_below_slender_theory(polhamus):
    """Kp < pi AR / 2 and Kp / (pi AR / 2) falls as AR grows (slender-wing theory is the AR -> 0 limit)."""
    ratios = [w["Kp_over_slender"] for w in polhamus["wings"]]
    print("Kp:", [round(w["Kp"], 4) for w in polhamus["wings"]], "Kp / (pi AR/2):", [round(r, 4) for r in ratios])
    assert all(r < 1 for r in ratios)
    assert ratios[0] > ratios[1] > ratios[2]


def test_vortex_lift_constant_near_pi(polhamus):
    """Polhamus' Kv from the lattice's leading-edge suction is about pi for slender deltas (his Fig. 6: 3.1-3.4)."""
    for w in polhamus["wings"]:
        assert 3.0 < w["Kv"] < 3.5


def test_suction_analogy_matches_experiment(polhamus):
    """CL = Kp sin a cos^2 a + Kv cos a sin^2 a within 10% of every measured point, 8 <= alpha <= 15 deg;
    the attached-flow lattice stays below the data."""
    worst = 0.0
    for w in polhamus["wings"]:
        assert len(w["points"]) >= 2
        for p in w["points"]:
            print(f"AR {w['aspect_ratio']}: alpha {p['alpha_deg']:5.2f}  CL exp {p['CL_measured']:.4f}  "
                  f"analogy {p['CL_analogy']:.4f} ({100 * p['rel_error_analogy']:+.1f}%)  attached {p['CL_attached']:.4f}")
            worst = max(worst, abs(p["rel_error_analogy"]))
            assert abs(p["rel_error_analogy"]) < 0.10
            assert p["CL_attached"] < p["CL_measured"]
    print("largest |error| of the analogy:", worst)


def test_polhamus_figure_written(polhamus):
    import os
    assert os.path.getsize(polhamus["figure"]) > 20_000


def test_lifting_line_reference_sane():
    """Glauert's series reproduces the elliptic-wing-like CL_alpha = 2 pi / (1 + 2/AR (1 + tau)) range."""
    cla = lifting_line_rectangular(6.0, "lift", edge_correction=False)
    assert 2 * math.pi / (1 + 2 / 6 * 1.2) < cla < 2 * math.pi / (1 + 2 / 6)


def test_rotary_damping_against_lifting_line():
    """Roll damping (about the centre line) and pitch damping (about the leading edge) of a rectangular
    AR-6 wing: independent of the rate step to 0.1%, within 10% of lifting line with Jones' correction."""
    r = rotary_damping()
    ll = r["lifting_line"]
    base = r["rows"][1]
    for row in r["rows"]:
        for k in ("Cl_p", "CL_q", "Cm_q"):
            assert row[k] == pytest.approx(base[k], rel=1e-3)
    for k in ("Cl_p", "CL_q", "Cm_q"):
        print(f"{k}: lattice {base[k]:.4f}  lifting line {ll[k]:.4f}  ({100 * (base[k] / ll[k] - 1):+.1f}%)")
        assert base[k] == pytest.approx(ll[k], rel=0.10)
    assert base["Cl_p"] < 0 and base["Cm_q"] < 0


def test_ground_induced_drag_follows_wieselsberger():
    """Rectangular AR-8 wing: CDi(h)/CDi(inf) at equal CL within 10% of 1 - sigma for h/b in [0.1, 0.5]."""
    r = ground_induced_drag()
    for row in r["rows"]:
        print(f"h/b {row['h_over_b']:.2f}: lattice {row['CDi_ratio']:.4f}  Wieselsberger {row['wieselsberger']:.4f} "
              f"({100 * row['rel_error']:+.1f}%)")
        assert abs(row["rel_error"]) < 0.10
    assert float(wieselsberger_factor(0.1)) == pytest.approx(0.5151, abs=1e-4)


def test_le_separation_validation_table(tmp_path):
    """The leading-edge-separation validation with the experimental sheets on a small case (AR-1 delta,
    8 x 16, 15 deg, 3 chords): its measured CL is Polhamus' points interpolated, the sheets' lift lies
    above the attached lattice's by at least half the suction analogy's vortex lift, and the CSV and
    figure are written."""
    from pipelines.validation import le_separation_delta, read_polhamus
    from vlm import InputError

    out = le_separation_delta(cases=((1.0, (15.0,)),), n_chord=8, n_span=16, chords=3.0, steps_per_chord=8.0,
                              figure=tmp_path / "le.png", csv_path=tmp_path / "le.csv", model="free_sheets")
    (r,) = out["rows"]
    pts = read_polhamus()[1.0]
    assert r["CL_measured"] == pytest.approx(np.interp(15.0, pts[:, 0], pts[:, 1]), rel=1e-12)
    print(f"CL {r['CL']:.4f} (min {r['CL_min']:.4f}, max {r['CL_max']:.4f}), attached {r['CL_attached']:.4f}, "
          f"analogy {r['CL_analogy_closed_form']:.4f}, measured {r['CL_measured']:.4f}")
    assert r["CL_min"] <= r["CL"] <= r["CL_max"]
    assert r["CL"] - r["CL_attached"] > 0.5 * (r["CL_analogy_closed_form"] - r["CL_attached"]) > 0
    lines = (tmp_path / "le.csv").read_text().splitlines()
    assert lines[0].startswith("aspect_ratio,alpha_deg,CL,") and len(lines) == 2
    assert (tmp_path / "le.png").stat().st_size > 20_000
    assert not list(tmp_path.glob("*.tmp"))
    with pytest.raises(InputError, match="chords"):
        le_separation_delta(cases=((1.0, (15.0,)),), chords=0.5)
    with pytest.raises(InputError, match="model"):
        le_separation_delta(cases=((1.0, (15.0,)),), model="bubble")
