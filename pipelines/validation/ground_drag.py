"""Induced drag in ground effect of a rectangular wing against Wieselsberger's factor: CDi(h) /
CDi(inf) at equal CL (Trefftz plane, image included), h at the root quarter-chord point.

Contents
--------
- `TOLERANCE`: the criterion of the check.
- `ground_induced_drag(...)`: the case, a `CaseResult`.
"""

from __future__ import annotations

import math

from vlm import FlightCondition, ground_from_attitude, rectangular_wing, solve_steady

from ..results import CaseResult, Check
from .theory import wieselsberger_factor

#: the lattice's ratio against 1 - sigma
TOLERANCE = 0.10
REFERENCE = "Wieselsberger (1922) / Prandtl: 1 - sigma, sigma = (1 - 1.32 h/b)/(1.05 + 7.4 h/b)"


def ground_induced_drag(aspect_ratio=8.0, h_over_b=(0.1, 0.15, 0.2, 0.3, 0.4, 0.5), n_chord=6, n_span=48,
                        alpha_deg=2.0, speed=10.0) -> CaseResult:
    """CDi(h)/CDi(inf) at equal CL of a rectangular wing (Trefftz plane, image included),
    h at the root quarter-chord point, level flight, against Wieselsberger's 1 - sigma."""
    lat = rectangular_wing(aspect_ratio=aspect_ratio, chord=1.0, n_chord=n_chord, n_span=n_span)
    a = math.radians(alpha_deg)
    flight = FlightCondition(speed, a)
    free = solve_steady(lat, flight)
    k_inf = free.trefftz_CDi() / free.coefficients["pressure_jump"]["CL"] ** 2
    rows = []
    for hb in h_over_b:
        r = solve_steady(lat, flight, ground_from_attitude(lat, hb * lat.reference.b, a, 0.0, "quarter_chord"))
        ratio = r.trefftz_CDi() / r.coefficients["pressure_jump"]["CL"] ** 2 / k_inf
        w = float(wieselsberger_factor(hb))
        rows.append({"h_over_b": hb, "CDi_ratio": ratio, "wieselsberger": w, "rel_error": ratio / w - 1})
    out = {"aspect_ratio": aspect_ratio, "alpha_deg": alpha_deg, "rows": rows, "reference": REFERENCE}
    worst = max(abs(r["rel_error"]) for r in rows)
    return CaseResult(out, [Check.below(
        f"Ground-effect induced drag against Wieselsberger, h/b {min(h_over_b):g}-{max(h_over_b):g}", worst, TOLERANCE,
        unit="%", source=REFERENCE, why=f"rectangular AR {aspect_ratio:g}: largest |CDi ratio / (1 - sigma) - 1|")])
