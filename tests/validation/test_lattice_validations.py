"""Steady lattice against experiments (Polhamus 1966) and textbook theory; the unsteady solver's
experimental leading-edge sheets against the same experiments.

References: Polhamus, NASA TN D-3767 (1966), Fig. 12 (data/validation/);
Prandtl lifting line by Glauert's series with R. T. Jones' edge-velocity
correction (Pearson & Jones, NACA Rep. 635, 1938); Wieselsberger (1922) ground
factor 1 - sigma. Implementations of the theories: pipelines/validation/theory.py.
The tolerances are the validations' own (their checks); these tests read the verdicts.
"""

import math

import numpy as np
import pytest

from pipelines.reports.validation import polhamus_figure
from pipelines.validation.damping import rotary_damping
from pipelines.validation.ground_drag import ground_induced_drag
from pipelines.validation.polhamus import polhamus_delta
from pipelines.validation.theory import lifting_line_rectangular, wieselsberger_factor

pytestmark = pytest.mark.slow


def _holds(result):
    for c in result.checks:
        print(f"{'pass' if c.passed else 'FAIL'}  {c.name}: {c.measured_text} ({c.tolerance_text})")
    assert result.status == 0 and not result.failed, result.message


@pytest.fixture(scope="module")
def polhamus():
    return polhamus_delta()


def test_suction_analogy_matches_experiment(polhamus):
    """The suction analogy's CL within the validation's tolerance of every measured point, 8 <= alpha
    <= 15 deg; Kv about pi; Kp below slender-wing theory; the attached lattice below the data."""
    _holds(polhamus)
    assert all(len(w["points"]) >= 2 for w in polhamus["wings"])


def test_potential_lift_constant_falls_toward_slender_theory(polhamus):
    """Kp / (pi AR / 2) falls as AR grows (slender-wing theory is the AR -> 0 limit)."""
    ratios = [w["Kp_over_slender"] for w in polhamus["wings"]]
    print("Kp:", [round(w["Kp"], 4) for w in polhamus["wings"]], "Kp / (pi AR/2):", [round(r, 4) for r in ratios])
    assert ratios[0] > ratios[1] > ratios[2]


def test_polhamus_figure_written(polhamus, tmp_path):
    path = polhamus_figure(polhamus, tmp_path / "polhamus.png")
    assert path.stat().st_size > 20_000


def test_lifting_line_reference_sane():
    """Glauert's series reproduces the elliptic-wing-like CL_alpha = 2 pi / (1 + 2/AR (1 + tau)) range."""
    cla = lifting_line_rectangular(6.0, "lift", edge_correction=False)
    assert 2 * math.pi / (1 + 2 / 6 * 1.2) < cla < 2 * math.pi / (1 + 2 / 6)


def test_rotary_damping_against_lifting_line():
    """Roll damping (about the centre line) and pitch damping (about the leading edge) of a rectangular
    AR-6 wing: independent of the rate step, within the tolerance of lifting line with Jones' correction;
    both damp."""
    r = rotary_damping()
    _holds(r)
    base = r["rows"][1]
    assert base["Cl_p"] < 0 and base["Cm_q"] < 0


def test_ground_induced_drag_follows_wieselsberger():
    """Rectangular AR-8 wing: CDi(h)/CDi(inf) at equal CL within the tolerance of 1 - sigma for h/b in
    [0.1, 0.5]."""
    r = ground_induced_drag()
    _holds(r)
    assert float(wieselsberger_factor(0.1)) == pytest.approx(0.5151, abs=1e-4)


def test_le_separation_validation_table(tmp_path):
    """The leading-edge-separation validation with the experimental sheets on a small case (AR-1 delta,
    8 x 16, 15 deg, 3 chords): its measured CL is Polhamus' points interpolated, the sheets' lift lies
    above the attached lattice's by at least half the suction analogy's vortex lift, and the CSV and
    figure are written."""
    from pipelines.reports.validation import le_separation_figure, write_le_separation_csv
    from pipelines.validation.le_separation import le_separation_delta
    from pipelines.validation.polhamus import read_polhamus
    from vlm import InputError

    out = le_separation_delta(cases=((1.0, (15.0,)),), n_chord=8, n_span=16, chords=3.0, steps_per_chord=8.0,
                              model="free_sheets")
    le_separation_figure(out, tmp_path / "le.png")
    write_le_separation_csv(out, tmp_path / "le.csv")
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
