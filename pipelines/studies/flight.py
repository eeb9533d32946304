"""Flight studies of a vehicle database: level trims and banked turns over speeds and heights, the
root locus against height, time histories from a trim plus a rate, and the paper's Figs. 10-15
with the attitude effect (H != 0, its solid lines) and without (H = 0, its dashed lines).

Heights here are those of the c.g. over c_ref (h/c inf: free air); a time history "from free
air" starts at h/c `FREE_AIR_H_OVER_C` (a state needs a finite height).

The figures of the study:
- Fig. 10: level trim (alpha, elevator, throttle) against speed at h/c 0.5, 1, 2 and free air;
- Fig. 11: the same at h/c 1, H != 0 against H = 0;
- Fig. 12: the truly banked turn at 5 deg/s, h/c 2, both cases;
- Fig. 13: the root locus at 40 m/s from h/c 50 to 0.6, both cases (modes tracked by eigenvector
  correlation);
- Figs. 14 and 15: 10 s after a pitch rate of 0.8 rad/s, and a roll rate of 0.2 rad/s, added to
  the level trim at 40 m/s from h0/c inf, 4, 2, 1.

Contents
--------
- `trim_rows(model, speeds, heights, turn_rate_deg)`: trims as rows, or why there is none.
- `simulate_case(model, speed, h_over_c, t_end, rates)`, `history_row(label, ds)`.
- `flight_report(db_path, progress)`: the study of Figs. 10-15, a `CaseResult`; `findings(...)`:
  the paper's findings read off it (not judged).
- The study's settings: `SPEEDS`, `FIG10_HEIGHTS`, `FIG11_HEIGHT`, `FIG12_HEIGHT`,
  `FIG12_TURN_DEG_S`, `LOCUS_SPEED`, `LOCUS_HEIGHTS`, `HISTORY_HEIGHTS`, `PITCH_RATE`,
  `ROLL_RATE`, `HISTORY_TIME`, `FREE_AIR_H_OVER_C`.
"""

from __future__ import annotations

import math

import numpy as np

from frames import Height
from flightsim.dynamics import OMEGA_B, flight_model

from ..progress import run_steps
from ..results import CaseResult

#: the starting h/c of a time history "from free air" (the state needs a finite height): far enough
#: that the ground's influence is below 1e-6
FREE_AIR_H_OVER_C = 1000.0
SPEEDS = (30.0, 35.0, 40.0, 45.0, 50.0, 55.0, 60.0, 65.0)
FIG10_HEIGHTS = (math.inf, 2.0, 1.0, 0.5)
FIG11_HEIGHT = 1.0
FIG12_HEIGHT, FIG12_TURN_DEG_S = 2.0, 5.0
LOCUS_SPEED = 40.0
LOCUS_HEIGHTS = tuple(float(h) for h in np.geomspace(50.0, 0.6, 30))
HISTORY_HEIGHTS = (math.inf, 4.0, 2.0, 1.0)
PITCH_RATE, ROLL_RATE, HISTORY_TIME = 0.8, 0.2, 10.0




def trim_rows(model, speeds, heights, turn_rate_deg=None) -> list[dict]:
    """The level trim (or, with turn_rate_deg, the truly banked turn) at every height (h/c of the
    c.g., inf: free air) and speed [m/s]: a row each with the unknowns in degrees, the throttle,
    CL, CD, Cm and the largest scaled residual, or the reason there is no trim ("error")."""
    from flightsim.trim import TrimError, trim_level, trim_turn

    c = model.aero.c_ref
    rows = []
    for h in heights:
        for v in speeds:
            row = {"speed": v, **Height(h, "cg").as_dict()}
            try:
                if turn_rate_deg:
                    r = trim_turn(model, v, h * c, math.radians(turn_rate_deg))
                    row.update({f"{n}_deg": math.degrees(x) for n, x in zip(r.names[:-1], r.x[:-1])})
                else:
                    r = trim_level(model, v, h * c)
                    row.update({"alpha_deg": math.degrees(r.alpha), "delta_e_deg": math.degrees(r.controls[0])})
                row.update({"throttle": float(r.controls[3]), **r.coefficients, "residual": float(max(abs(r.fun)))})
            except TrimError as exc:
                row["error"] = exc.reason
            rows.append(row)
    return rows


def simulate_case(model, speed, h_over_c, t_end, rates=(0.0, 0.0, 0.0)):
    """A time history from the level trim at speed [m/s] and h/c of the c.g., with the body rates
    (p, q, r) [rad/s] added at t = 0 and the trim controls held (the paper's Figs. 14-15); free air
    (h/c inf) starts at h/c FREE_AIR_H_OVER_C."""
    from flightsim.simulate import simulate
    from flightsim.trim import trim_level

    h = FREE_AIR_H_OVER_C if math.isinf(h_over_c) else h_over_c
    trim = trim_level(model, speed, h * model.aero.c_ref)
    x0 = trim.state.copy()
    x0[OMEGA_B] += np.asarray(rates, float)
    return trim, simulate(model, x0, trim.controls, t_end)


def history_row(label, ds) -> dict:
    """A time history (`flightsim.simulate` Dataset) as plain lists: the figure's and JSON's form."""
    return {"start": label, "end": ds.attrs["end"], "end_reason": ds.attrs.get("end_reason", ""),
            "time": ds["time"].values.tolist(),
            **{k: ds[k].values.tolist() for k in ("h_cg", "alpha", "beta", "phi", "theta", "p", "q", "r")}}


def findings(locus_on, locus_off, turn_rows) -> dict:
    """The paper's findings, checked on our numbers: where the phugoid and the spiral are
    unstable against height (with and without the attitude effect), where roll and spiral merge
    into the oscillating rolling pair, the Dutch roll's damping range, and the largest sideslip of
    the banked turn with H = 0."""
    from flightsim.stability import stability_word

    def unstable(locus, name):
        return [p["h_over_c"] for br in locus["branches"] for p in br["points"]
                if p["name"] == name and stability_word(p["real"]) == "unstable"]

    def named(locus, name):
        return [p["h_over_c"] for br in locus["branches"] for p in br["points"] if p["name"] == name]

    dr = [p for br in locus_on["branches"] for p in br["points"] if p["name"] == "Dutch roll"]
    flat = [r for r in turn_rows if r.get("case") == "H = 0" and "error" not in r]
    out = {}
    for key, locus in (("H", locus_on), ("H0", locus_off)):
        out[key] = {"phugoid_unstable_h_over_c": unstable(locus, "phugoid"),
                    "spiral_unstable_h_over_c": unstable(locus, "spiral"),
                    "oscillating_rolling_h_over_c": named(locus, "oscillating rolling")}
    out["dutch_roll_damping_range"] = ([min(-p["real"] / math.hypot(p["real"], p["imag"]) for p in dr),
                                        max(-p["real"] / math.hypot(p["real"], p["imag"]) for p in dr)] if dr else None)
    out["turn_H0_max_abs_beta_deg"] = max((abs(r["beta_deg"]) for r in flat), default=None)
    return out


def flight_report(db_path, progress=None) -> CaseResult:
    """The report's numbers: trims, root loci, time histories and the findings (see the module)."""
    on, off = flight_model(db_path), flight_model(db_path, attitude_effect=False)
    steps = [
        ("Fig. 10", lambda: trim_rows(on, SPEEDS, FIG10_HEIGHTS)),
        ("Fig. 11", lambda: [dict(r, case=case) for case, m in (("H != 0", on), ("H = 0", off))
                             for r in trim_rows(m, SPEEDS, (FIG11_HEIGHT,))]),
        ("Fig. 12", lambda: [dict(r, case=case) for case, m in (("H != 0", on), ("H = 0", off))
                             for r in trim_rows(m, SPEEDS, (FIG12_HEIGHT,), FIG12_TURN_DEG_S)]),
        ("Fig. 13", lambda: {case: _locus(m) for case, m in (("H", on), ("H0", off))}),
        ("Fig. 14", lambda: _histories(on, (0.0, PITCH_RATE, 0.0))),
        ("Fig. 15", lambda: _histories(on, (ROLL_RATE, 0.0, 0.0))),
    ]
    parts = run_steps(steps, progress)
    loci = parts["Fig. 13"]
    return CaseResult({"database": str(db_path), "vehicle": on.vehicle.name, "speeds": list(SPEEDS),
                       "h_measured_at": "cg",
                       "flown": on.aero.flown(),
                       "fig10": parts["Fig. 10"], "fig11": parts["Fig. 11"], "fig12": parts["Fig. 12"],
                       "fig13": {k: {"heights": v["heights"], "branches": v["branches"]} for k, v in loci.items()},
                       "fig14": parts["Fig. 14"], "fig15": parts["Fig. 15"],
                       "findings": findings(loci["H"], loci["H0"], parts["Fig. 12"])},
                      message="no check: the paper's findings are extracted here, not yet judged against its words")


def _locus(model):
    from flightsim.stability import root_locus

    rl = root_locus(model, LOCUS_SPEED, LOCUS_HEIGHTS)
    return {"heights": rl["heights"], "branches": rl["branches"], "trims": rl["trims"]}


def _histories(model, rates):
    runs = []
    for h in HISTORY_HEIGHTS:
        _, ds = simulate_case(model, LOCUS_SPEED, h, HISTORY_TIME, rates)
        runs.append(history_row("free air" if math.isinf(h) else f"h0/c {h:g}", ds))
    return runs
