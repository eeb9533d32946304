"""Evidence on the sink-rate terms: the database model against the time-marched descent.

For the Fig. 2b descent (AR-1.456 delta, alpha 10 deg to the path, gamma = -20
deg, theta = -10 deg, h at the trailing edge; attached flow, prescribed wake),
the solver's sink-rate effect is dynamic minus quasi-steady CL (`pipelines.studies.fig2`);
the model's is its coefficient minus the same with `quasi_steady=True`: for the
full model the -dh/dt Ms^T nu and -dh/dt Mas^T nu terms (height derivative with
the lag of the shed wake, `aerodb.tensors.sink_rate_tensors`, sampled at the
descent's pitch), for the paper's model -dh/dt (Mh + Hh dlam)^T nu (the wake
moving with the body, first order in attitude). The test asserts the full
model within 20% of the march (`TOLERANCE`), and the paper's model further off.

Contents
--------
- `TOLERANCE`: the criterion of the full model's check.
- `sink_rate_evidence(n_chord, n_span, heights, progress)`: the case, a `CaseResult`.
"""

from __future__ import annotations

import math

import numpy as np

from aerodb.database import build_database
from aerodb.model import Model
from vlm import delta_wing

from ..results import CaseResult, Check
from ..studies import fig2

#: the full model's sink-rate terms against the march's dynamic minus quasi-steady CL
TOLERANCE = 0.20


def sink_rate_evidence(n_chord=16, n_span=32, heights=(0.5, 0.7, 1.0, 1.5), progress=None) -> CaseResult:
    """Rows of the march's and the models' sink-rate effect on CL at `heights` [h/c];
    progress(stage, k, n): stage "descent" (time steps) then "database" (unit problems)."""
    # the model's sink-rate terms are those of the attached (potential) flow; the solver's at the
    # presets' time step (its sink-rate effect converges more slowly than CL: `fig2.run_case`)
    case = fig2.run_case("2b", n_chord=n_chord, n_span=n_span, steps_per_chord=max(32.0, float(n_chord)),
                         flows=("attached",), summary_heights=heights,
                         progress=(lambda k, n, rec: progress("descent", k, n)) if progress else None)
    solver = case["sink_rate_effect"][0]["dynamic_minus_quasi_steady"]
    lat = delta_wing(aspect_ratio=1.456, n_chord=n_chord, n_span=n_span, chord_spacing="uniform",
                     span_spacing="cosine")
    grid = sorted(set(np.round(np.geomspace(0.3, 50, 18), 6)) | set(heights))
    # pitch nodes hold the descent's -10 deg; no roll, and the body-x wake (the difference of two
    # calls at the same state does not see the wake correction)
    ds = build_database(lat, grid, "trailing_edge", pitch_nodes=np.radians([-14.0, -10.0, -6.0, 0.0]),
                        roll_nodes=[0.0], wake_nodes=None,
                        progress=(lambda k, n, label: progress("database", k, n)) if progress else None)
    model = Model.from_dataset(ds)
    alpha, theta = math.radians(10.0), math.radians(-10.0)
    rows = []
    for h in heights:
        row = {"h_over_c": h, "solver_dynamic_minus_quasi_steady": solver[f"{h:g}"]}
        for name in ("full", "paper"):
            dyn = model.coefficients(h, alpha, theta=theta, model=name)
            frozen = model.coefficients(h, alpha, theta=theta, model=name, quasi_steady=True)
            row[f"{name}_model_sink_rate_terms"] = dyn["CL"] - frozen["CL"]
            row[f"{name}_model_sink_rate_terms_Cm"] = dyn["Cm"] - frozen["Cm"]
        row["model_sink_rate_terms"] = row["full_model_sink_rate_terms"]
        row["gamma_deg"] = math.degrees(dyn["gamma"])
        rows.append(row)
    out = {"case": "2b descent, alpha 10 deg to the path, gamma -20 deg, theta -10 deg, h at the trailing edge",
           "rows": rows}
    ratio = {r["h_over_c"]: r["full_model_sink_rate_terms"] / r["solver_dynamic_minus_quasi_steady"] for r in rows}
    paper = {r["h_over_c"]: r["paper_model_sink_rate_terms"] / r["solver_dynamic_minus_quasi_steady"] for r in rows}
    hs = ", ".join(f"{h:g}" for h in heights)
    return CaseResult(out, [
        Check.below(f"Sink-rate terms of the full model against the march, Fig. 2b at h/c {hs}",
                    max(abs(v - 1) for v in ratio.values()), TOLERANCE, unit="%",
                    source="the march's dynamic minus quasi-steady CL",
                    shown=", ".join(f"{100 * (v - 1):+.0f}% at {h:g}" for h, v in ratio.items())),
        Check.above(f"Sink-rate terms: the march's sign (the ground lifts more as it nears), h/c {hs}",
                    min(min(r["solver_dynamic_minus_quasi_steady"], r["full_model_sink_rate_terms"]) for r in rows),
                    0.0, why="the least of the march's and the full model's effect"),
        Check.above(f"Sink-rate terms: the paper's model further from the march than the full one, h/c {hs}",
                    min(abs(paper[h] - 1) - abs(ratio[h] - 1) for h in ratio), 0.0,
                    shown=", ".join(f"{100 * (v - 1):+.0f}% at {h:g}" for h, v in paper.items()),
                    why="the paper's terms move the wake with the body, first order in attitude")])
