"""The paper's Fig. 2 claim judged on our numbers: its Lagrange model against the unsteady lattice
along the descents of the Nuhait-Mook and Chang-Muirhead deltas, and the march's time-step
convergence on them.

The paper says of its model against the unsteady vortex lattice that the difference is "always
less than 6%" (`LAGRANGE_TOLERANCE`). The published curves themselves are not available here
(../shared/validation/README.md): the reference is our own march (`pipelines.studies.fig2`), and
the models are the paper's (first order in attitude) and the full one of `aerodb.model`.

Contents
--------
- `LAGRANGE_TOLERANCE`, `lagrange_checks(name, comparison)`: the claim per case, variant and model.
- `validate_case(name, ...)`: a case marched, its wings' databases built, both models compared:
  a `CaseResult` (the case's rows with the models', the comparison, the checks).
- `TIME_STEP_TOLERANCES`, `time_step_checks(name, coarse, fine)`: CL and the sink-rate effect at
  h/c 0.5 between two time steps.
"""

from __future__ import annotations

from ..results import CaseResult, Check
from ..studies import fig2

#: the paper's claim: its model within 6% of the unsteady lattice (largest difference over the range)
LAGRANGE_TOLERANCE = 0.06
#: halving the time step may move the descent's CL at h/c 0.5 by this much, and the sink-rate effect
#: (a rate, converging more slowly: the shed vortex lags a step) by this much, per flow
TIME_STEP_TOLERANCES = {"CL": 0.01, "attached": 0.06, "le_separated": 0.08}


def lagrange_checks(name: str, comparison: list[dict]) -> list[Check]:
    """The 6% claim for each variant (static, dynamic) and model of a case: the largest of the
    compared coefficients over its wings (Fig. 2a compares the lift, 2b-d and 2e-g CL, CD, Cm)."""
    keys = ("CL",) if fig2.PRESETS[name]["quantity"] == "delta_CL" else ("CL", "CD", "Cm")
    lo, hi = fig2.COMPARE_H_OVER_C
    out = []
    for variant in ("static", "dynamic"):
        for m in fig2.MODELS:
            sel = [c for c in comparison if c["variant"] == variant and c["model"] == m]
            if not sel:
                continue
            worst = {k: max(c[k] for c in sel) for k in keys}
            what = "static" if variant == "static" else f"descent gamma {sel[0]['gamma_deg']:g} deg"
            who = "the paper's" if m == "paper" else "the full"
            out.append(Check.below(
                f"Fig. {name}, {what}: {who} Lagrange model against the march in {', '.join(keys)}, h/c {lo:g}-{hi:g}",
                max(worst.values()), LAGRANGE_TOLERANCE, unit="%", source="the paper's claim",
                shown="; ".join(f"{k} {100 * v:.2f}%" for k, v in worst.items()),
                why="largest |model - march| over the range, over the largest |march| there"))
    return out


def validate_case(name: str, n_chord=16, n_span=32, steps_per_chord=32.0, flows=tuple(fig2.FLOWS),
                  progress=None) -> CaseResult:
    """A Fig. 2 case (`fig2.run_case`) with the Lagrange models along its attached rows
    (`fig2.lagrange_rows`, each wing's database built at the same lattice) and the claim judged."""
    res = fig2.run_case(name, n_chord=n_chord, n_span=n_span, steps_per_chord=steps_per_chord, flows=flows,
                        progress=progress)
    rows = res["rows"] + fig2.lagrange_rows(res, n_chord, n_span)
    comparison = fig2.lagrange_comparison(rows)
    return CaseResult({**res, "rows": rows, "comparison": comparison}, lagrange_checks(name, comparison))


def time_step_checks(name: str, coarse: dict, fine: dict, at: str = "0.5") -> list[Check]:
    """CL and the sink-rate effect at h/c `at` of two `fig2.run_case` results, the second at half
    the time step: each flow's relative change against `TIME_STEP_TOLERANCES`."""
    out = []
    for e1, e2 in zip(coarse["sink_rate_effect"], fine["sink_rate_effect"]):
        flow, ar, gd = e2["flow"], e2["aspect_ratio"], e2["gamma_deg"]
        where = f"Fig. {name}, AR {ar:g}, gamma {gd:g} deg, {flow.replace('_', ' ')}, h/c {at}"
        d1, d2 = e1["dynamic"][at], e2["dynamic"][at]
        s1, s2 = e1["dynamic_minus_quasi_steady"][at], e2["dynamic_minus_quasi_steady"][at]
        out.append(Check.below(f"{where}: descent CL, time step halved", abs(d2 / d1 - 1.0),
                               TIME_STEP_TOLERANCES["CL"], unit="%", reference=d2,
                               shown=f"{d1:.5f} -> {d2:.5f}"))
        out.append(Check.below(f"{where}: sink-rate effect, time step halved", abs(s2 / s1 - 1.0),
                               TIME_STEP_TOLERANCES[flow], unit="%", reference=s2,
                               shown=f"{s1:+.5f} -> {s2:+.5f}", why="a rate: it converges more slowly than CL"))
    return out
