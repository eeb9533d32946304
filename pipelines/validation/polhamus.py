"""Flat sharp-edged deltas in free air against Polhamus' experiments (NASA TN D-3767, 1966, Fig.
12, digitized in data/validation/): the steady lattice's potential lift and leading-edge suction,
turned into vortex lift by his suction analogy.

Kp = CL / (sin a cos^2 a) and Kv = C_T / (cos Lambda sin^2 a) at a small alpha, C_T the lattice's
leading-edge thrust (the full Kutta-Joukowski minus the pressure-jump force along body x: Lamar's
way of taking the suction from a vortex lattice); CL = Kp sin a cos^2 a + Kv cos a sin^2 a.

Contents
--------
- `TOLERANCE`, `KV_RANGE`: the criteria of the checks.
- `read_polhamus(path)`: the measured (alpha_deg, CL) per aspect ratio.
- `analogy_CL(alpha, Kp, Kv)`, `polhamus_constants(lattice, sweep, alpha_small)`.
- `polhamus_delta(...)`: the case, a `CaseResult` with its checks (`polhamus_checks`).
- `POLHAMUS_FILE`: the data file, under data/.
"""

from __future__ import annotations

import csv
import math
from pathlib import Path

import numpy as np

from vlm import FlightCondition, delta_wing, solve_steady

from ..paths import data_dir
from ..results import CaseResult, Check

POLHAMUS_FILE = "validation/polhamus1966_delta_CL_oge.csv"
#: the analogy's CL against every measured point from 8 to 15 deg
TOLERANCE = 0.10
#: Polhamus' Fig. 6 gives Kv 3.1-3.4 for slender deltas (about pi)
KV_RANGE = (3.0, 3.5)
REFERENCE = "Polhamus, NASA TN D-3767 (1966), Fig. 12, experiments (digitized)"


def read_polhamus(path: Path | None = None) -> dict[float, np.ndarray]:
    """Measured (alpha_deg, CL) per aspect ratio, without the digitizer's origin clicks."""
    path = path or data_dir() / POLHAMUS_FILE
    rows = [r for r in csv.reader(line for line in path.open() if not line.startswith("#"))]
    out: dict[float, list] = {}
    for ar, a, cl in (map(float, r) for r in rows[1:] if r):
        if abs(a) < 1e-6 and abs(cl) < 1e-6:
            continue
        out.setdefault(ar, []).append((a, cl))
    return {k: np.array(sorted(v)) for k, v in out.items()}


def analogy_CL(alpha, Kp: float, Kv: float):
    """Polhamus' suction analogy: CL = Kp sin a cos^2 a + Kv cos a sin^2 a (alpha [rad])."""
    a = np.asarray(alpha, float)
    return Kp * np.sin(a) * np.cos(a) ** 2 + Kv * np.cos(a) * np.sin(a) ** 2


def polhamus_constants(lattice, sweep: float, alpha_small: float, speed: float = 10.0) -> tuple[float, float]:
    """Polhamus' Kp and Kv of a delta lattice (leading-edge sweep [rad]) from one steady solve at a
    small alpha [rad]: Kp = CL / (sin a cos^2 a), Kv = C_T / (cos sweep sin^2 a)."""
    res = solve_steady(lattice, FlightCondition(speed, alpha_small))
    Kp = res.coefficients["pressure_jump"]["CL"] / (math.sin(alpha_small) * math.cos(alpha_small) ** 2)
    Kv = res.CS_suction / (math.cos(sweep) * math.sin(alpha_small) ** 2)
    return Kp, Kv


def polhamus_delta(aspect_ratios=(0.5, 1.0, 2.0), n_chord=16, n_span=32, alpha_small_deg=2.0,
                   alpha_range=(8.0, 15.0), speed=10.0) -> CaseResult:
    """Kp, Kv of the attached-flow lattice (n_chord x n_span, cosine) of each delta, the analogy's
    CL against the measured points within alpha_range [deg], and the lattice's attached CL over
    0-25 deg ("lattice_curve"). Checks: the analogy within `TOLERANCE` of every point; Kv within
    `KV_RANGE`; Kp below slender-wing theory (pi AR / 2, its AR -> 0 limit); the attached lattice
    below every measured point (the vortex lift is missing there)."""
    data = read_polhamus()
    a_s = math.radians(alpha_small_deg)
    out = {"reference": REFERENCE, "lattice": {"n_chord": n_chord, "n_span": n_span, "spacing": "cosine"},
           "wings": [], "alpha_range_deg": list(alpha_range)}
    for ar in aspect_ratios:
        lat = delta_wing(aspect_ratio=ar, n_chord=n_chord, n_span=n_span)
        sweep = math.atan(4.0 / ar)
        Kp, Kv = polhamus_constants(lat, sweep, a_s, speed)
        pts = data[ar]
        sel = pts[(pts[:, 0] >= alpha_range[0]) & (pts[:, 0] <= alpha_range[1])]
        rows = []
        for a_deg, cl in sel:
            cl_an = float(analogy_CL(math.radians(a_deg), Kp, Kv))
            cl_att = float(Kp * math.sin(math.radians(a_deg)) * math.cos(math.radians(a_deg)) ** 2)
            rows.append({"alpha_deg": float(a_deg), "CL_measured": float(cl), "CL_analogy": cl_an,
                         "CL_attached": cl_att, "rel_error_analogy": cl_an / cl - 1})
        a_sweep = np.arange(0.0, 25.01, 2.5)
        cl_lattice = [solve_steady(lat, FlightCondition(speed, math.radians(x))).coefficients["pressure_jump"]["CL"]
                      for x in a_sweep]
        out["wings"].append({"aspect_ratio": ar, "sweep_deg": math.degrees(sweep), "Kp": Kp,
                             "Kp_slender": 0.5 * math.pi * ar, "Kp_over_slender": Kp / (0.5 * math.pi * ar),
                             "Kv": Kv, "points": rows,
                             "lattice_curve": {"alpha_deg": a_sweep.tolist(), "CL": [float(c) for c in cl_lattice]}})
    return CaseResult(out, polhamus_checks(out))


def polhamus_checks(out: dict) -> list[Check]:
    """The checks of a `polhamus_delta` result (see there)."""
    ars = ", ".join(f"{w['aspect_ratio']:g}" for w in out["wings"])
    pts = [p for w in out["wings"] for p in w["points"]]
    lo, hi = out["alpha_range_deg"]
    worst = max(abs(p["rel_error_analogy"]) for p in pts)
    kv = [w["Kv"] for w in out["wings"]]
    return [
        Check.below(f"Polhamus deltas AR {ars}, alpha {lo:g}-{hi:g} deg: CL by the suction analogy", worst, TOLERANCE,
                    unit="%", source=out["reference"], why=f"largest |CL / CL measured - 1| over {len(pts)} points"),
        Check.within(f"Polhamus deltas AR {ars}: the lattice's vortex-lift constant Kv", _nearest_bound(kv, *KV_RANGE),
                     *KV_RANGE, source="Polhamus' Fig. 6: 3.1-3.4, about pi", shown=", ".join(f"{k:.3f}" for k in kv),
                     why="the wing's Kv nearest a bound (or beyond one)"),
        Check.below(f"Polhamus deltas AR {ars}: Kp below slender-wing theory pi AR / 2",
                    max(w["Kp_over_slender"] for w in out["wings"]), 1.0, source="R. T. Jones, NACA Rep. 835",
                    shown=", ".join(f"{w['Kp_over_slender']:.3f}" for w in out["wings"]),
                    why="Kp / (pi AR / 2); slender-wing theory is the AR -> 0 limit"),
        Check.below(f"Polhamus deltas AR {ars}: the attached-flow lattice below every measured point",
                    max(p["CL_attached"] / p["CL_measured"] for p in pts), 1.0, source=out["reference"],
                    why="the largest CL attached / CL measured: the vortex lift is what attached flow lacks"),
    ]


def _nearest_bound(values, lo, hi) -> float:
    """The value of `values` that lies farthest beyond [lo, hi], or nearest a bound when all lie
    within: the one a range check judges."""
    return min(values, key=lambda v: min(v - lo, hi - v))
