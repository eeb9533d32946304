"""Longitudinal derivatives of the paper's Table 2 from the steady lattice, and Irodov's criterion.

At a height h/c of the height point, level flight (pitch to the ground = alpha, no roll),
central differences of the steady solver (attached flow; the pressure-jump integration unless
another is asked: a vehicle's study asks for the one it flies, "edge"):

- CL_alpha, Cm_alpha [1/rad]: alpha +- d_alpha, the attitude to the ground moving with it
  (level flight, as the paper's Table 2);
- Cm_q [1/rad], q-hat = q c / V: pitch rate +- about the moment point (the c.g.);
- CL_h, Cm_h: d/d(h/c) at constant alpha (0 in free air);
- Irodov's criterion of height stability, X_h - X_alpha > 0 with X_alpha = Cm_alpha / CL_alpha
  and X_h = Cm_h / CL_h (the aerodynamic centres in pitch and in height, in chords, positive
  forward of the moment point here as Cm > 0 is nose up): the height centre must lie ahead
  of the pitch centre. Table 2 of the paper gives +0.109 at h/c 1.

Moments are about the lattice reference's moment point, on its c_ref.

Contents
--------
- `longitudinal_derivatives(lattice, h_over_c, alpha, height_point=...)`: the steady lattice's.
- `irodov(derivatives)`: X_h - X_alpha.
- `PAPER_TABLE2`, `X113_TABLE2`: the paper's Table 2 and the X-113 values it quotes.
"""

from __future__ import annotations

import math

from vlm import FlightCondition, SteadySettings, assemble, ground_at_h_over_c
from vlm.steady import solve_flight, wake_direction

#: the paper's Table 2 (per radian; CL_h = dCL/d(h/c); q-hat = q c / V): our vehicle's targets
PAPER_TABLE2 = {
    "inf": {"CL_alpha": 3.47, "CL_h": 0.0, "Cm_alpha": -0.70, "Cm_h": 0.0, "Cm_q": -4.20},
    "1.0": {"CL_alpha": 3.70, "CL_h": -0.042, "Cm_alpha": -0.73, "Cm_h": 0.0037, "Cm_q": -4.03},
    "0.4": {"CL_alpha": 4.02, "CL_h": -0.38, "Cm_alpha": -0.76, "Cm_h": 0.063, "Cm_q": -3.97},
}
#: the X-113 values Table 2 quotes from Staufenbiel (its Ref. 13)
X113_TABLE2 = {
    "inf": {"CL_alpha": 3.0, "CL_h": 0.0, "Cm_alpha": -0.68, "Cm_h": 0.0, "Cm_q": -4.44},
    "1.0": {"CL_alpha": 3.2, "CL_h": -0.035, "Cm_alpha": -0.70, "Cm_h": 0.003, "Cm_q": -4.44},
    "0.4": {"CL_alpha": 3.6, "CL_h": -0.35, "Cm_alpha": -0.73, "Cm_h": 0.055, "Cm_q": -4.44},
}


def longitudinal_derivatives(lattice, h_over_c: float, alpha: float = math.radians(5.0), *, height_point,
                             speed: float = 40.0, d_alpha: float = math.radians(0.5), d_q_hat: float = 0.01,
                             d_h_over_c: float | None = None, settings: SteadySettings = SteadySettings(),
                             integration: str = "pressure_jump") -> dict:
    """CL, Cm and the Table 2 derivatives at h/c of `height_point` (inf: free air) and alpha [rad],
    level flight, of the integration asked; d_h_over_c defaults to 2% of h/c. Returns a dict with "X_h_minus_X_alpha" (None
    in free air)."""
    ref = lattice.reference
    systems = {}  # the pitch-rate solves share the factorisation of their (h, alpha): same wake

    def c(h=h_over_c, a=alpha, q=0.0):
        if (h, a) not in systems:
            ground = None if math.isinf(h) else ground_at_h_over_c(lattice, h, a, 0.0, height_point)
            systems[h, a] = assemble(lattice, ground, wake_direction(FlightCondition(speed, a),
                                                                    settings.wake_direction), settings)
        flight = FlightCondition(speed, a, 0.0, (0.0, q * speed / ref.c_ref, 0.0), tuple(ref.moment_point))
        return solve_flight(systems[h, a], flight, settings).coefficients[integration]

    base = c()
    up, dn = c(a=alpha + d_alpha), c(a=alpha - d_alpha)
    qu, qd = c(q=d_q_hat), c(q=-d_q_hat)
    out = {"h_over_c": h_over_c, "alpha_deg": math.degrees(alpha), "CL": base["CL"], "Cm": base["Cm"],
           "CL_alpha": (up["CL"] - dn["CL"]) / (2 * d_alpha), "Cm_alpha": (up["Cm"] - dn["Cm"]) / (2 * d_alpha),
           "CL_q": (qu["CL"] - qd["CL"]) / (2 * d_q_hat), "Cm_q": (qu["Cm"] - qd["Cm"]) / (2 * d_q_hat)}
    if math.isinf(h_over_c):
        out.update({"CL_h": 0.0, "Cm_h": 0.0, "X_h_minus_X_alpha": None})
        return out
    dh = 0.02 * h_over_c if d_h_over_c is None else d_h_over_c
    hu, hd = c(h=h_over_c + dh), c(h=h_over_c - dh)
    out["CL_h"] = (hu["CL"] - hd["CL"]) / (2 * dh)
    out["Cm_h"] = (hu["Cm"] - hd["Cm"]) / (2 * dh)
    out["X_h_minus_X_alpha"] = irodov(out)
    return out


def irodov(d: dict) -> float:
    """X_h - X_alpha = Cm_h / CL_h - Cm_alpha / CL_alpha [chords]: > 0 is height-stable."""
    return d["Cm_h"] / d["CL_h"] - d["Cm_alpha"] / d["CL_alpha"]
