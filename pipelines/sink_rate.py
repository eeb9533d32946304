"""Evidence on the sink-rate terms: the database model against the time-marched descent.

For the Fig. 2b descent (AR-1.456 delta, alpha 10 deg to the path, gamma = -20
deg, theta = -10 deg, h at the trailing edge; attached flow, prescribed wake),
the solver's sink-rate effect is dynamic minus quasi-steady CL (`pipelines.fig2`);
the model's is its coefficient minus the same with `quasi_steady=True`: for the
full model the -dh/dt Ms^T nu and -dh/dt Mas^T nu terms (height derivative with
the lag of the shed wake, `aerodb.tensors.sink_rate_tensors`, sampled at the
descent's pitch), for the paper's model -dh/dt (Mh + Hh dlam)^T nu (the wake
moving with the body, first order in attitude). The test asserts the full
model within 20% of the march at h/c 0.5 and 1.
"""

from __future__ import annotations

import math

import numpy as np

from aerodb.database import build_database
from aerodb.model import Model
from vlm import delta_wing

from . import fig2


def sink_rate_evidence(n_chord=16, n_span=32, heights=(0.5, 0.7, 1.0, 1.5), progress=None) -> dict:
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
    return {"case": "2b descent, alpha 10 deg to the path, gamma -20 deg, theta -10 deg, h at the trailing edge",
            "rows": rows}


def render(out: dict) -> str:
    """The text table of `sink_rate_evidence`."""
    lines = [out["case"], "sink-rate effect on CL: the march's dynamic minus quasi-steady, the models' sink-rate terms",
             f"{'h/c':>6} {'march':>10} {'full model':>11} {'ratio':>6} {'paper model':>12} {'ratio':>6}"]
    for r in out["rows"]:
        s_ = r["solver_dynamic_minus_quasi_steady"]
        f_, p_ = r["full_model_sink_rate_terms"], r["paper_model_sink_rate_terms"]
        lines.append(f"{r['h_over_c']:6.3g} {s_:+10.5f} {f_:+11.5f} {f_ / s_:6.2f} {p_:+12.5f} {p_ / s_:6.2f}")
    return "\n".join(lines)
