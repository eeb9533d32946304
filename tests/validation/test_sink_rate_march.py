"""The full model's sink-rate terms against the time-marched Fig. 2b descent (8 x 16 lattice)."""

import pytest

from pipelines.validation.sink_rate import sink_rate_evidence

pytestmark = pytest.mark.slow


def test_sink_rate_terms_follow_the_march():
    """Dynamic minus quasi-steady CL of the march (32 steps per chord) against the full model's
    sink-rate terms (height derivative with the lag of the shed wake, at the descent's pitch) at h/c
    0.5 and 1: within the validation's tolerance (measured +13% and +17%); the paper's terms (the
    wake moving with the body, first order in attitude) further off (+65%, +76%); all positive (the
    ground lifts more as it comes nearer). The validation's checks."""
    out = sink_rate_evidence(n_chord=8, n_span=16, heights=(0.5, 1.0))
    for r in out["rows"]:
        s, f, p = (r["solver_dynamic_minus_quasi_steady"], r["full_model_sink_rate_terms"],
                   r["paper_model_sink_rate_terms"])
        print(f"h/c {r['h_over_c']}: march {s:+.5f}, full model {f:+.5f} ({f / s:.3f}), paper {p:+.5f} ({p / s:.3f})")
    assert out.status == 0 and len(out.checks) == 3, out.message
