"""Fig. 2 descents (the paper's validation cases): time-step convergence and outputs. Slow."""

import pytest

from pipelines.reports.fig2 import write_case
from pipelines.studies import fig2
from pipelines.validation.fig2 import time_step_checks

pytestmark = pytest.mark.slow


def test_fig2b_preset_converged_and_written(tmp_path):
    """Fig. 2b on a coarse lattice, attached and leading-edge separated: halving the time step (16 to
    32 steps per chord) changes CL at h/c = 0.5 and the sink-rate effect itself, a rate effect, within
    the validation's tolerances (measured 4.2% attached with the second-order dGamma/dt, 8.7% with
    the first-order one; 5.7% separated); separation adds lift at every height; the CSVs and figure
    are written; the sink-rate effect is reported with its sign for both flows."""
    kw = dict(n_chord=8, n_span=16, h_start=1.5)
    r1 = fig2.run_case("2b", steps_per_chord=16, **kw)
    r2 = fig2.run_case("2b", steps_per_chord=32, **kw)
    assert [e["flow"] for e in r2["sink_rate_effect"]] == ["attached", "le_separated"]
    checks = time_step_checks("2b", r1, r2)
    for c in checks:
        print(f"{'pass' if c.passed else 'FAIL'}  {c.name}: {c.measured_text} ({c.tolerance_text})")
    assert len(checks) == 4 and all(c.passed for c in checks)
    assert all(e["dynamic_minus_quasi_steady"]["0.5"] > 0 for e in r2["sink_rate_effect"])
    att, sep = r2["sink_rate_effect"]
    assert sep["dynamic"]["0.5"] - att["dynamic"]["0.5"] > 0.05
    stat = {f: sorted((r["h_over_c"], r["CL"]) for r in r2["rows"] if r["flow"] == f and r["variant"] == "static")
            for f in fig2.FLOWS}
    assert all(s[1] > a[1] for a, s in zip(stat["attached"], stat["le_separated"]))
    files = write_case(r2, tmp_path)
    assert {f.name for f in files} == {"fig2b_static.csv", "fig2b_quasi_steady.csv", "fig2b_dynamic.csv",
                                       "fig2b_static_le_separated.csv", "fig2b_quasi_steady_le_separated.csv",
                                       "fig2b_dynamic_le_separated.csv", "fig2b.png"}
    assert (tmp_path / "fig2b.png").stat().st_size > 20_000
    head = (tmp_path / "fig2b_dynamic.csv").read_text().splitlines()[:2]
    assert "flight path" in head[0] and "attached" in head[0] and head[1].startswith("aspect_ratio,gamma_deg,theta_deg")
    assert "suction analogy" in (tmp_path / "fig2b_dynamic_le_separated.csv").read_text().splitlines()[0]
