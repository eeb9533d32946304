"""The reference paper's Fig. 2 cases: delta wings descending toward the ground.

Each case runs three ways (../shared/validation/README.md):
- static: steady solutions at each height, gamma = 0, theta = alpha;
- quasi-steady: steady solutions at each height at the descent's own attitude
  theta = alpha + gamma, free-stream wake (along the flight path);
- dynamic: the time-marched descent (prescribed wake, steady start).
The headline of each case is dynamic minus quasi-steady: the sink-rate effect alone.
Each variant runs twice: attached flow, and with the flow separated at the sharp
leading edges (Polhamus' suction analogy, `le_separation="suction_analogy"`, the
model validated against Polhamus' deltas: 3.4-7.6% above his points).

Presets read alpha as the paper does, to the flight path (theta = alpha +
gamma); `convention="pitch-to-ground"` reads the quoted angle as theta.
Reference chord: the root chord; moments about the apex.

Contents
--------
- `PRESETS`: the case table; `FLOWS`: the flows each variant runs in; `SUMMARY_HEIGHTS`.
- `run_case(name, ...)`: the three variants as rows, and the sink-rate effect at the summary heights.
- `case_database(name, aspect_ratio, ...)`: the apparent-mass database of one Fig. 2 wing.
- `lagrange_rows(result, ...)`: the paper's and the full Lagrange model along a case's rows;
  `lagrange_comparison(rows)`: their largest differences from the march (`MODELS`, over
  `COMPARE_H_OVER_C`); `pipelines.validation.fig2` judges them.

Its CSVs and figure: `pipelines.reports.fig2`.
"""

from __future__ import annotations

import math

import numpy as np

from vlm import FlightCondition, SteadySettings, delta_wing, ground_at_h_over_c, solve_steady
from vlm.unsteady import Kinematics, UnsteadySettings, march

PRESETS = {
    "2a": {"aspect_ratios": (1.456,), "alpha_deg": 22.1, "gammas_deg": (-10.0,), "height_at": "root_chord_midpoint",
           "quantity": "delta_CL", "title": "Fig. 2a: delta AR 1.456, alpha 22.1 deg, gamma -10 deg"},
    "2b": {"aspect_ratios": (1.456,), "alpha_deg": 10.0, "gammas_deg": (0.0, -20.0), "height_at": "trailing_edge",
           "quantity": "CL_CD_Cm", "title": "Fig. 2b-d: delta AR 1.456, alpha 10 deg, gamma 0 and -20 deg"},
    "2e": {"aspect_ratios": (1.456, 1.072, 0.705), "alpha_deg": 10.0, "gammas_deg": (-20.0,),
           "height_at": "trailing_edge", "quantity": "CL_CD_Cm",
           "title": "Fig. 2e-g: deltas AR 1.456, 1.072, 0.705, alpha 10 deg, gamma -20 deg"},
}


#: heights [h/c] of the headline numbers (dynamic minus quasi-steady)
SUMMARY_HEIGHTS = (0.5, 1.0)


def _heights(h_start, h_end, summary_heights=SUMMARY_HEIGHTS, n=24):
    """Steady heights: geometric from start to end, plus the summary heights (so that the headline
    compares with a quasi-steady solution there, not an interpolation between two)."""
    lo, hi = sorted((h_start, h_end))
    extra = [h for h in summary_heights if lo < h < hi]
    return np.array(sorted(set(np.geomspace(h_start, h_end, n)) | set(extra)), float)[::-1]


#: the flows each variant runs in: the leading-edge model of each and its label
FLOWS = {"attached": (None, "attached flow"),
         "le_separated": ("suction_analogy", "leading edges separated (suction analogy)")}


def run_case(name: str, n_chord=16, n_span=32, steps_per_chord=32.0, h_start=3.0, h_end=0.4,
             convention="path", speed=10.0, progress=None, flows=tuple(FLOWS),
             summary_heights=None) -> dict:
    """Rows of (flow, variant, AR, gamma, h/c, CL, CD, Cm) for the three variants of a preset,
    in each of `flows` (default: attached and leading-edge separated), and the headline
    dynamic minus quasi-steady CL at `summary_heights` [h/c] (`sink_rate_effect`; default:
    those of SUMMARY_HEIGHTS within the descent; given ones must lie within it).

    The headline, dynamic minus quasi-steady CL, is a rate effect and converges in the time
    step more slowly than CL itself (the shed vortex lags a step). Fig. 2b, attached,
    h/c = 0.5, 16 / 32 / 64 steps per chord: headline +0.00295 / +0.00336 / +0.00349
    (differences falling 3.2 times a halving, so about +0.00355 in the limit), while CL
    moves by 0.1-0.2%; hence 32 steps per chord by default (about 5% below the limit)."""
    if name not in PRESETS:
        raise ValueError(f"unknown Fig. 2 case {name!r}; valid: {', '.join(PRESETS)}")
    unknown = [f for f in flows if f not in FLOWS]
    if unknown or not flows:
        raise ValueError(f"Fig. 2 flows must be some of {', '.join(FLOWS)}, got {flows!r}")
    lo, hi = sorted((h_start, h_end))
    if summary_heights is None:
        summary_heights = tuple(h for h in SUMMARY_HEIGHTS if lo <= h <= hi)
    outside = [h for h in summary_heights if not lo <= h <= hi]
    if outside:
        raise ValueError(f"summary heights {outside} lie outside the descent h/c {lo:g}-{hi:g}")
    if len({f"{h:g}" for h in summary_heights}) != len(summary_heights):
        raise ValueError(f"summary heights must differ in their first 6 digits, got {summary_heights!r}")
    p = PRESETS[name]
    quoted = math.radians(p["alpha_deg"])
    rows = []
    summary = []
    for ar in p["aspect_ratios"]:
        lat = delta_wing(aspect_ratio=ar, n_chord=n_chord, n_span=n_span, chord_spacing="uniform",
                         span_spacing="cosine")
        for flow in flows:
            model = FLOWS[flow][0]
            settings = SteadySettings(le_separation=model)
            free = solve_steady(lat, FlightCondition(speed, quoted), settings=settings).coefficients["pressure_jump"]
            for gd in p["gammas_deg"]:
                g = math.radians(gd)
                theta = quoted + g if convention == "path" else quoted
                alpha = theta - g
                base = {"flow": flow, "aspect_ratio": ar, "gamma_deg": gd, "theta_deg": math.degrees(theta),
                        "alpha_deg": math.degrees(alpha)}

                def row(variant, h, c):
                    return {**base, "variant": variant, "h_over_c": h, "CL": c["CL"], "CD": c["CD"], "Cm": c["Cm"],
                            "CL_inf": free["CL"]}

                def steady(h, pitch):
                    return solve_steady(lat, FlightCondition(speed, alpha),
                                        ground_at_h_over_c(lat, h, pitch, 0.0, p["height_at"]),
                                        settings).coefficients["pressure_jump"]

                for h in _heights(h_start, h_end, summary_heights):
                    rows.append(row("static", h, steady(h, alpha)))
                    if gd != 0.0:
                        rows.append(row("quasi_steady", h, steady(h, theta)))
                if gd != 0.0:
                    c = lat.reference.c_ref  # the presets' heights are over the root chord
                    kin = Kinematics(speed, g, theta, h_start=h_start * c, h_end=h_end * c,
                                     height_point=p["height_at"])
                    res = march(lat, kin, UnsteadySettings(steps_per_chord=steps_per_chord, le_separation=model),
                                progress=progress)
                    rows.extend(row("dynamic", rec["h_over_c"], rec) for rec in res.series)
                    summary.append(_sink_rate_effect(rows, ar, gd, flow, summary_heights))
    return {"case": name, "preset": p, "convention": convention, "rows": rows, "sink_rate_effect": summary,
            "lattice": {"n_chord": n_chord, "n_span": n_span, "chord_spacing": "uniform", "span_spacing": "cosine",
                        "steps_per_chord": steps_per_chord},
            "reference": {"c_ref": "root chord", "moment_point": "apex", "height_point": p["height_at"]}}


#: the Lagrange models compared with the march (the paper's, and the full one of `aerodb.model`)
MODELS = ("paper", "full")
#: the heights of the comparison (the paper's Fig. 2 range)
COMPARE_H_OVER_C = (0.4, 3.0)


def case_database(name: str, aspect_ratio: float, n_chord=16, n_span=32, progress=None):
    """The apparent-mass database of one Fig. 2 wing (the march's lattice and height point): pitch
    nodes at the case's static and descent pitch (and 0), the free-stream-wake correction at its
    angle of attack, heights from the lowest of the descent to h/c 50 (over the root chord)."""
    from aerodb.database import build_database

    p = PRESETS[name]
    a = p["alpha_deg"]
    pitches = sorted({0.0, a} | {a + g for g in p["gammas_deg"]})
    nodes = sorted(set(pitches) | {pitches[0] - 4.0, pitches[-1] + 4.0})
    lat = delta_wing(aspect_ratio=aspect_ratio, n_chord=n_chord, n_span=n_span, chord_spacing="uniform",
                     span_spacing="cosine")
    grid = sorted(set(np.round(np.geomspace(COMPARE_H_OVER_C[0], COMPARE_H_OVER_C[1], 10), 6)) | {5.0, 10.0, 20.0, 50.0})
    return lat, build_database(lat, grid, p["height_at"], pitch_nodes=np.radians(nodes), roll_nodes=[0.0],
                               wake_nodes=(np.radians([a - 8.0, a, a + 8.0]), [0.0]),
                               wake_pitch_nodes=np.radians(pitches), name=f"delta AR {aspect_ratio:g} ({name})",
                               progress=progress)


def lagrange_rows(result: dict, n_chord=16, n_span=32, progress=None) -> list[dict]:
    """The Lagrange model's rows along a `run_case` result's static and dynamic (attached) rows:
    variant "model_<paper|full>_<static|dynamic>" at the march's heights within COMPARE_H_OVER_C,
    from each wing's database (`case_database`); the model is attached, potential flow."""
    from aerodb.model import Model

    name = result["case"]
    out = []
    for ar in PRESETS[name]["aspect_ratios"]:
        _, ds = case_database(name, ar, n_chord, n_span, progress)
        model = Model.from_dataset(ds)
        for r in result["rows"]:
            if r["flow"] != "attached" or r["aspect_ratio"] != ar or r["variant"] not in ("static", "dynamic"):
                continue
            if not COMPARE_H_OVER_C[0] - 1e-9 <= r["h_over_c"] <= COMPARE_H_OVER_C[1] + 1e-9:
                continue
            alpha = math.radians(r["alpha_deg"])
            theta = alpha if r["variant"] == "static" else math.radians(r["theta_deg"])
            for m in MODELS:
                c = model.coefficients(max(r["h_over_c"], COMPARE_H_OVER_C[0]), alpha, theta=theta, model=m)
                out.append({**r, "variant": f"model_{m}_{r['variant']}", "CL": c["CL"], "CD": c["CD"],
                            "Cm": c["Cm"]})
    return out


def lagrange_comparison(rows: list[dict]) -> list[dict]:
    """The largest difference of each Lagrange model from the march over COMPARE_H_OVER_C, per wing,
    descent and variant (static, dynamic), in CL, CD and Cm: max |model - march| over the largest
    |march| of the range (a fraction), the paper's "always less than 6%"."""
    out = []
    first_gamma = {}
    for r in rows:
        first_gamma.setdefault(r["aspect_ratio"], r["gamma_deg"])
    # the static rows repeat for every descent of a case: compare them once
    keys = sorted({(r["aspect_ratio"], r["gamma_deg"], r["variant"].split("_")[1], r["variant"].split("_")[2])
                   for r in rows if r["variant"].startswith("model_")
                   and (r["variant"].endswith("dynamic") or r["gamma_deg"] == first_gamma[r["aspect_ratio"]])})
    for ar, gd, m, v in keys:
        model = {round(r["h_over_c"], 9): r for r in rows
                 if r["variant"] == f"model_{m}_{v}" and r["aspect_ratio"] == ar and r["gamma_deg"] == gd}
        march = [r for r in rows if r["variant"] == v and r["flow"] == "attached" and r["aspect_ratio"] == ar
                 and r["gamma_deg"] == gd and round(r["h_over_c"], 9) in model]
        row = {"aspect_ratio": ar, "gamma_deg": 0.0 if v == "static" else gd, "model": m, "variant": v,
               "points": len(march)}
        for k in ("CL", "CD", "Cm"):
            scale = max(abs(r[k]) for r in march)
            row[k] = max(abs(model[round(r["h_over_c"], 9)][k] - r[k]) for r in march) / scale
        out.append(row)
    return out


def _sink_rate_effect(rows, ar, gd, flow="attached", at=SUMMARY_HEIGHTS):
    """Dynamic minus quasi-steady CL at chosen heights (interpolated in h/c)."""
    out = {"flow": flow, "aspect_ratio": ar, "gamma_deg": gd}
    for v in ("dynamic", "quasi_steady"):
        sel = sorted((r["h_over_c"], r["CL"]) for r in rows
                     if r["variant"] == v and r["aspect_ratio"] == ar and r["gamma_deg"] == gd and r["flow"] == flow)
        hh, cl = np.array(sel).T
        out[v] = {f"{h:g}": float(np.interp(h, hh, cl)) for h in at}
    out["dynamic_minus_quasi_steady"] = {k: out["dynamic"][k] - out["quasi_steady"][k] for k in out["dynamic"]}
    return out
