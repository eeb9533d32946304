"""Rotary damping of a flat rectangular wing in free air against lifting-line theory: roll
damping Cl_p (about the centre line) and pitch damping CL_q, Cm_q (about the leading edge).

Contents
--------
- `TOLERANCE`, `STEP_TOLERANCE`: the criteria of the checks.
- `rotary_damping(...)`: the case, a `CaseResult`.
"""

from __future__ import annotations

import math

from vlm import FlightCondition, rectangular_wing, solve_steady

from ..results import CaseResult, Check
from .theory import lifting_line_rectangular

#: the lattice against lifting line with Jones' edge correction
TOLERANCE = 0.10
#: the derivative by central differences may change this much over the rate steps
STEP_TOLERANCE = 1e-3
REFERENCE = "lifting line (Glauert) with Jones' edge-velocity correction, NACA Rep. 635"
KEYS = ("Cl_p", "CL_q", "Cm_q")


def rotary_damping(aspect_ratio=6.0, n_chord=8, n_span=48, steps=(0.005, 0.01, 0.02), speed=10.0) -> CaseResult:
    """Roll damping Cl_p (about the centre line) and pitch damping CL_q, Cm_q (about the
    leading edge) of a flat rectangular wing in free air, by central differences over
    several rate steps, with the lifting-line values beside them.

    Rates dimensionless as in the paper: p-hat = p b / V, q-hat = q c / V. Pitching
    about the leading edge, the 3/4-chord point sees an extra incidence 0.75 q-hat:
    lifting line gives CL_q = 0.75 CL_alpha and Cm_q = -0.75 * 0.25 CL_alpha + Cm_q,c/4,
    with Cm_q,c/4 = -pi / (8 E) (thin-airfoil camber moment of the linear normal
    wash, with the same edge factor E).
    """
    lat = rectangular_wing(aspect_ratio=aspect_ratio, chord=1.0, n_chord=n_chord, n_span=n_span)
    ref = lat.reference
    le = lat.reference_points["apex"]
    ref_le = ref.with_moment_point(le, "leading_edge")
    rows = []
    for st in steps:
        p = st * speed / ref.b
        q = st * speed / ref.c_ref
        cp = [solve_steady(lat, FlightCondition(speed, 0.0, rates=(s * p, 0, 0), rotation_centre=ref.moment_point))
              .coefficients["pressure_jump"]["Cl"] for s in (1, -1)]
        cq = [solve_steady(lat, FlightCondition(speed, 0.0, rates=(0, s * q, 0), rotation_centre=le),
                           reference=ref_le).coefficients["pressure_jump"] for s in (1, -1)]
        rows.append({"step": st, "Cl_p": (cp[0] - cp[1]) / (2 * st),
                     "CL_q": (cq[0]["CL"] - cq[1]["CL"]) / (2 * st),
                     "Cm_q": (cq[0]["Cm"] - cq[1]["Cm"]) / (2 * st)})
    cla = lifting_line_rectangular(aspect_ratio, "lift")
    e = 1 + 1 / aspect_ratio
    theory = {"CL_alpha": cla, "Cl_p": lifting_line_rectangular(aspect_ratio, "roll"),
              "CL_q": 0.75 * cla, "Cm_q": -0.75 * 0.25 * cla - math.pi / (8 * e)}
    out = {"aspect_ratio": aspect_ratio, "lattice": {"n_chord": n_chord, "n_span": n_span},
           "rows": rows, "lifting_line": theory, "reference": REFERENCE}
    base = rows[len(rows) // 2]
    worst = max(abs(base[k] / theory[k] - 1) for k in KEYS)
    spread = max(abs(r[k] / base[k] - 1) for r in rows for k in KEYS)
    return CaseResult(out, [
        Check.below("Rotary damping Cl_p, CL_q, Cm_q against lifting line", worst, TOLERANCE, unit="%",
                    source=REFERENCE, shown=", ".join(f"{k} {100 * (base[k] / theory[k] - 1):+.1f}%" for k in KEYS),
                    why=f"rectangular AR {aspect_ratio:g}, {n_chord} x {n_span}, rate step {base['step']:g}"),
        Check.below("Rotary damping: independent of the rate step", spread, STEP_TOLERANCE, unit="%",
                    why=f"largest change over the steps {', '.join(f'{s:g}' for s in steps)}: a linear response")])
