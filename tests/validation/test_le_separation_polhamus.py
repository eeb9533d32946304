"""Leading-edge separation of the unsteady lattice against Polhamus' measured deltas. Slow."""

import pytest

pytestmark = pytest.mark.slow


def test_le_separation_meets_polhamus(tmp_path):
    """The unsteady march with the suction analogy (16 x 32 uniform, free wake, 2 chords from the
    steady start, free air): CL within the validation's tolerance of Polhamus' measured points for
    the AR-1 delta at 5-20 deg and the AR-2 delta at 6-15 deg, settled, on the steady solver's
    analogy (the free wake settles close to the rigid one), attached flow below the data: its checks."""
    from pipelines.reports.validation import le_separation_figure
    from pipelines.validation.le_separation import le_separation_delta

    out = le_separation_delta()
    for r in out["rows"]:
        print(f"AR {r['aspect_ratio']:g} {r['alpha_deg']:4.1f} deg: CL {r['CL']:.4f} measured {r['CL_measured']:.4f} "
              f"({100 * r['rel_error']:+.1f}%), attached {r['CL_attached']:.4f}")
    for c in out.checks:
        print(f"{'pass' if c.passed else 'FAIL'}  {c.name}: {c.measured_text} ({c.tolerance_text})")
    assert out.status == 0 and len(out.checks) == 4, out.message
    assert all(r["within_tolerance"] for r in out["rows"])
    assert {r["aspect_ratio"] for r in out["rows"]} == {1.0, 2.0}
    assert min(r["alpha_deg"] for r in out["rows"]) <= 6.0 and max(r["alpha_deg"] for r in out["rows"]) >= 20.0
    assert le_separation_figure(out, tmp_path / "le.png").stat().st_size > 20_000
