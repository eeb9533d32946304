"""The full model's sink-rate terms against the time-marched Fig. 2b descent (8 x 16 lattice)."""

import pytest

from pipelines.sink_rate import sink_rate_evidence

pytestmark = pytest.mark.slow


def test_sink_rate_terms_follow_the_march():
    """Dynamic minus quasi-steady CL of the march (32 steps per chord) against the full model's
    sink-rate terms (height derivative with the lag of the shed wake, at the descent's pitch): within
    20% at h/c 0.5 and 1 (measured +13% and +17%); the paper's terms (the wake moving with the body,
    first order in attitude) are further off (+65%, +76%). All positive: the ground lifts more as it
    comes nearer."""
    rows = sink_rate_evidence(n_chord=8, n_span=16, heights=(0.5, 1.0))["rows"]
    for r in rows:
        s, f, p = (r["solver_dynamic_minus_quasi_steady"], r["full_model_sink_rate_terms"],
                   r["paper_model_sink_rate_terms"])
        print(f"h/c {r['h_over_c']}: march {s:+.5f}, full model {f:+.5f} ({f / s:.3f}), paper {p:+.5f} ({p / s:.3f})")
        assert s > 0 and f > 0 and abs(f / s - 1) < 0.2 and abs(p / s - 1) > abs(f / s - 1)
