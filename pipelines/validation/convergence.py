"""Convergence of the solvers on the paper's delta: the steady lattice refined, and the march's
time step halved.

- Lattice: the steady AR-1.456 delta (cosine spacing) at alpha 10 deg, h/c 0.5 at the trailing
  edge, ground image included; Richardson's observed order from the three finest lattices (the
  spacing halved each time) and the finest lattice's error estimate d / (2^p - 1).
- Time step: the Fig. 2b descent's CL and its sink-rate effect (dynamic minus quasi-steady CL) at
  h/c 0.5; the sink-rate effect, a rate, converges more slowly than CL (the shed vortex lags a step).

Contents
--------
- `LATTICE_TOLERANCE`, `STEP_CL_TOLERANCE`, `STEP_SINK_TOLERANCE`: the criteria of the checks.
- `convergence(lattices, steps, n_chord, n_span)`: the case, a `CaseResult` ("lattice" rows
  [rings, CL, CD, Cm], "steps" rows [steps per chord, CL, sink-rate effect]).
"""

from __future__ import annotations

import math

from vlm import FlightCondition, delta_wing, ground_at_h_over_c, solve_steady

from ..results import CaseResult, Check
from ..studies import fig2

#: the finest lattice's Richardson error estimate in CL, CD, Cm
LATTICE_TOLERANCE = 0.02
#: the two finest time steps: the descent's CL, and its sink-rate effect
STEP_CL_TOLERANCE, STEP_SINK_TOLERANCE = 0.005, 0.15
ALPHA_DEG, H_OVER_C = 10.0, 0.5


def convergence(lattices, steps, n_chord: int, n_span: int) -> CaseResult:
    """The steady delta on each lattice (n_chord, n_span) of `lattices` (the spacing halved each
    time, at least three), and the Fig. 2b descent on the n_chord x n_span lattice at each of
    `steps` [steps per chord] (at least two)."""
    alpha, h = math.radians(ALPHA_DEG), H_OVER_C
    lat_rows = []
    for nc, ns in lattices:
        lat = delta_wing(aspect_ratio=1.456, n_chord=nc, n_span=ns)
        c = solve_steady(lat, FlightCondition(10.0, alpha), ground_at_h_over_c(lat, h, alpha, 0.0, "trailing_edge"))
        lat_rows.append([nc * ns, *(c.coefficients["pressure_jump"][k] for k in ("CL", "CD", "Cm"))])
    step_rows = []
    for spc in steps:
        res = fig2.run_case("2b", n_chord=n_chord, n_span=n_span, steps_per_chord=spc, flows=("attached",),
                            summary_heights=(h,))
        s = next(x for x in res["sink_rate_effect"] if x["gamma_deg"] == -20.0)
        step_rows.append([spc, s["dynamic"][f"{h:g}"], s["dynamic_minus_quasi_steady"][f"{h:g}"]])
    orders, errors = [], []
    for k in range(3):
        c1, c2, c3 = (r[1 + k] for r in lat_rows[-3:])
        order = math.log2(abs(c2 - c1) / abs(c3 - c2))
        orders.append(order)
        errors.append(abs(c3 - c2) / (2.0 ** order - 1.0) / abs(c3))
    d_cl = abs(step_rows[-2][1] / step_rows[-1][1] - 1)
    d_sink = abs(step_rows[-2][2] / step_rows[-1][2] - 1)
    checks = [
        Check.below(f"Lattice convergence: Richardson error of the finest lattice, CL, CD, Cm at h/c {h:g}",
                    max(errors), LATTICE_TOLERANCE, unit="%",
                    shown=", ".join(f"{k} {100 * e:.2f}% (order {o:.2f})" for k, e, o in zip(("CL", "CD", "Cm"), errors,
                                                                                            orders)),
                    why=f"{lat_rows[-1][0]} rings, the error estimate d / (2^p - 1) of the observed order p"),
        Check.below(f"Time-step convergence: the two finest steps, descent CL at h/c {h:g}", d_cl, STEP_CL_TOLERANCE,
                    unit="%", shown=f"{100 * d_cl:.3f}%"),
        Check.below(f"Time-step convergence: the two finest steps, sink-rate effect at h/c {h:g}", d_sink,
                    STEP_SINK_TOLERANCE, unit="%", shown=f"{100 * d_sink:.1f}%",
                    why="a rate: the shed vortex lags a step")]
    return CaseResult({"lattice": lat_rows, "steps": step_rows, "orders": orders, "errors": errors,
                       "n_chord": n_chord, "n_span": n_span}, checks)
