"""Leading-edge separation of the unsteady lattice against Polhamus' measured deltas. Slow."""

import pytest

pytestmark = pytest.mark.slow


def test_le_separation_meets_polhamus_within_12_percent(tmp_path):
    """Issue 3's must-show: the unsteady march with the suction analogy (16 x 32 uniform, free wake,
    2 chords from the steady start, free air) gives CL within 12% of Polhamus' measured points for the
    AR-1 delta at 5-20 deg and the AR-2 delta at 6-15 deg, within 0.5% of the steady solver with the
    analogy (the free wake settles close to the rigid one), while attached flow stays below the data."""
    from pipelines.validation import le_separation_delta

    out = le_separation_delta(figure=tmp_path / "le.png", csv_path=tmp_path / "le.csv")
    for r in out["rows"]:
        print(f"AR {r['aspect_ratio']:g} {r['alpha_deg']:4.1f} deg: CL {r['CL']:.4f} measured {r['CL_measured']:.4f} "
              f"({100 * r['rel_error']:+.1f}%), attached {r['CL_attached']:.4f}")
        assert r["within_tolerance"] and abs(r["rel_error"]) < 0.12
        assert r["CL"] == pytest.approx(r["CL_steady_analogy"], rel=5e-3)
        assert r["CL_max"] - r["CL_min"] < 1e-3 * r["CL"]
        assert r["CL_attached"] < r["CL_measured"]
    assert {r["aspect_ratio"] for r in out["rows"]} == {1.0, 2.0}
    assert min(r["alpha_deg"] for r in out["rows"]) <= 6.0 and max(r["alpha_deg"] for r in out["rows"]) >= 20.0
    assert (tmp_path / "le.png").stat().st_size > 20_000
