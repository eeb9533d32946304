"""Evidence on the sink-rate terms: the database model against the time-marched descent.

For the Fig. 2b descent (AR-1.456 delta, alpha 10 deg to the path, gamma = -20
deg, theta = -10 deg, h at the trailing edge; attached flow, prescribed wake),
the solver's sink-rate effect is dynamic minus quasi-steady CL (`pipelines.fig2`);
the model's is its full coefficient minus the same with `quasi_steady=True`
(the -dh/dt Mh^T nu and -dh/dt Mah^T nu terms). Both are reported with their
sign; nothing is asserted (../shared/validation/README.md: evidence to explain).
"""

from __future__ import annotations

import math

import numpy as np

from aerodb.database import build_database
from aerodb.model import Model
from vlm import delta_wing

from . import fig2


def sink_rate_evidence(n_chord=16, n_span=32, heights=(0.5, 0.7, 1.0, 1.5)) -> dict:
    # the model's sink-rate terms are those of the attached (potential) flow; the solver's at the
    # presets' time step (its sink-rate effect converges more slowly than CL: `fig2.run_case`)
    case = fig2.run_case("2b", n_chord=n_chord, n_span=n_span, steps_per_chord=max(32.0, float(n_chord)),
                         flows=("attached",), summary_heights=heights)
    solver = case["sink_rate_effect"][0]["dynamic_minus_quasi_steady"]
    lat = delta_wing(aspect_ratio=1.456, n_chord=n_chord, n_span=n_span, chord_spacing="uniform",
                     span_spacing="cosine")
    grid = sorted(set(np.round(np.geomspace(0.3, 50, 18), 6)) | set(heights))
    model = Model.from_dataset(build_database(lat, grid, "trailing_edge"))
    alpha, theta = math.radians(10.0), math.radians(-10.0)
    rows = []
    for h in heights:
        full = model.coefficients(h, alpha, theta=theta)
        frozen = model.coefficients(h, alpha, theta=theta, quasi_steady=True)
        rows.append({"h_over_c": h, "solver_dynamic_minus_quasi_steady": solver[f"{h:g}"],
                     "model_sink_rate_terms": full["CL"] - frozen["CL"], "gamma_deg": math.degrees(full["gamma"])})
    return {"case": "2b descent, alpha 10 deg to the path, gamma -20 deg, theta -10 deg, h at the trailing edge",
            "rows": rows}
