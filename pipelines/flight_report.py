"""The flight-mechanics report of a vehicle database (`wig report flight`): the paper's Figs. 10-15
for the database's vehicle, with the attitude effect (H != 0, the paper's solid lines) and
without (H = 0: lambda = lambda0, its dashed lines), and the paper's findings checked on them:

- Fig. 10: level trim (alpha, elevator, throttle) against speed at h/c 0.5, 1, 2 and free air;
- Fig. 11: the same at h/c 1, H != 0 against H = 0;
- Fig. 12: the truly banked turn at 5 deg/s, h/c 2, both cases (alpha, beta, phi, theta, the
  three controls, throttle);
- Fig. 13: the root locus at 40 m/s from h/c 50 to 0.6, both cases (modes tracked by eigenvector
  correlation);
- Figs. 14 and 15: 10 s after a pitch rate of 0.8 rad/s, and a roll rate of 0.2 rad/s, added to
  the level trim at 40 m/s from h0/c inf, 4, 2, 1.

h/c is the c.g.'s (the database's height point for a vehicle file); free air in a time history
starts at h/c `flight_cases.FREE_AIR_H_OVER_C`.

- `flight_report(db_path, progress)` -> dict (the `--json` object); `write_figures(result, out_dir)`;
  `render(result)` -> text.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from . import flight_cases as fc
from .progress import run_steps

SPEEDS = (30.0, 35.0, 40.0, 45.0, 50.0, 55.0, 60.0, 65.0)
FIG10_HEIGHTS = (math.inf, 2.0, 1.0, 0.5)
FIG11_HEIGHT = 1.0
FIG12_HEIGHT, FIG12_TURN_DEG_S = 2.0, 5.0
LOCUS_SPEED = 40.0
LOCUS_HEIGHTS = tuple(float(h) for h in np.geomspace(50.0, 0.6, 30))
HISTORY_HEIGHTS = (math.inf, 4.0, 2.0, 1.0)
PITCH_RATE, ROLL_RATE, HISTORY_TIME = 0.8, 0.2, 10.0


def findings(locus_on, locus_off, turn_rows) -> dict:
    """The paper's findings, checked on our numbers: where the phugoid and the spiral are
    unstable against height (with and without the attitude effect), where roll and spiral merge
    into the oscillating rolling pair, the Dutch roll's damping range, and the largest sideslip of
    the banked turn with H = 0."""
    def unstable(locus, name):
        return [p["h_over_c"] for br in locus["branches"] for p in br["points"] if p["name"] == name and p["real"] > 0]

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


def flight_report(db_path, progress=None) -> dict:
    """The report's numbers: trims, root loci, time histories and the findings (see the module)."""
    models = fc.database_flight_models(db_path)
    on, off = models[True], models[False]
    steps = [
        ("Fig. 10", lambda: fc.trim_rows(on, SPEEDS, FIG10_HEIGHTS)),
        ("Fig. 11", lambda: [dict(r, case=case) for case, m in (("H != 0", on), ("H = 0", off))
                             for r in fc.trim_rows(m, SPEEDS, (FIG11_HEIGHT,))]),
        ("Fig. 12", lambda: [dict(r, case=case) for case, m in (("H != 0", on), ("H = 0", off))
                             for r in fc.trim_rows(m, SPEEDS, (FIG12_HEIGHT,), FIG12_TURN_DEG_S)]),
        ("Fig. 13", lambda: {case: _locus(m) for case, m in (("H", on), ("H0", off))}),
        ("Fig. 14", lambda: _histories(on, (0.0, PITCH_RATE, 0.0))),
        ("Fig. 15", lambda: _histories(on, (ROLL_RATE, 0.0, 0.0))),
    ]
    parts = run_steps(steps, progress)
    loci = parts["Fig. 13"]
    return {"database": str(db_path), "vehicle": on.vehicle.name, "speeds": list(SPEEDS),
            "fig10": parts["Fig. 10"], "fig11": parts["Fig. 11"], "fig12": parts["Fig. 12"],
            "fig13": {k: {"heights": v["heights"], "branches": v["branches"]} for k, v in loci.items()},
            "fig14": parts["Fig. 14"], "fig15": parts["Fig. 15"],
            "findings": findings(loci["H"], loci["H0"], parts["Fig. 12"])}


def _locus(model):
    from flightsim.stability import root_locus

    rl = root_locus(model, LOCUS_SPEED, LOCUS_HEIGHTS)
    return {"heights": rl["heights"], "branches": rl["branches"], "trims": rl["trims"]}


def _histories(model, rates):
    runs = []
    for h in HISTORY_HEIGHTS:
        _, ds = fc.simulate_case(model, LOCUS_SPEED, h, HISTORY_TIME, rates)
        runs.append(fc.history_row("free air" if math.isinf(h) else f"h0/c {h:g}", ds))
    return runs


def write_figures(result, out_dir) -> list[Path]:
    """Figs. 10-15 of a `flight_report` result into out_dir."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    name = result["vehicle"]
    paths = [
        fc.plot_trim(result["fig10"], out / "fig10_level_trim.png", title=f"Fig. 10: level trim of {name}"),
        fc.plot_trim(result["fig11"], out / "fig11_attitude_effect.png", group=lambda r: r["case"],
                     title=f"Fig. 11: level trim of {name} at h/c {FIG11_HEIGHT:g}, H != 0 and H = 0"),
        fc.plot_trim(result["fig12"], out / "fig12_banked_turn.png", FIG12_TURN_DEG_S, group=lambda r: r["case"],
                     title=f"Fig. 12: truly banked turn at {FIG12_TURN_DEG_S:g} deg/s, h/c {FIG12_HEIGHT:g}"),
        fc.plot_root_locus(result["fig13"]["H"], out / "fig13_root_locus.png",
                           f"Fig. 13: root locus of {name} at {LOCUS_SPEED:g} m/s, H != 0"),
        fc.plot_root_locus(result["fig13"]["H0"], out / "fig13_root_locus_H0.png",
                           f"Fig. 13: root locus of {name} at {LOCUS_SPEED:g} m/s, H = 0"),
        fc.plot_histories(result["fig14"], out / "fig14_pitch_rate.png", "pitch",
                          f"Fig. 14: pitch rate {PITCH_RATE:g} rad/s added to the trim at {LOCUS_SPEED:g} m/s"),
        fc.plot_histories(result["fig15"], out / "fig15_roll_rate.png", "roll",
                          f"Fig. 15: roll rate {ROLL_RATE:g} rad/s added to the trim at {LOCUS_SPEED:g} m/s"),
    ]
    return paths


def render(result) -> str:
    """The trims' reach, the findings and the runs' ends as text."""
    def reach(rows):
        ok = [r["speed"] for r in rows if "error" not in r]
        return f"{min(ok):g}-{max(ok):g} m/s" if ok else "none"

    f = result["findings"]

    def heights(hs):
        if not hs:
            return "nowhere"
        return f"at h/c {hs[0]:.3g}" if len(set(hs)) == 1 else f"from h/c {max(hs):.3g} to {min(hs):.3g}"
    lines = [f"{result['database']}: flight mechanics of {result['vehicle']}", "",
             "level trim reached (Fig. 10): " + "; ".join(
                 f"{fc.height_label(h)} {reach([r for r in result['fig10'] if r['h_over_c'] == h])}"
                 for h in dict.fromkeys(r["h_over_c"] for r in result["fig10"])),
             f"banked turn at {FIG12_TURN_DEG_S:g} deg/s, h/c {FIG12_HEIGHT:g} (Fig. 12): H != 0 "
             f"{reach([r for r in result['fig12'] if r['case'] == 'H != 0'])}, H = 0 "
             f"{reach([r for r in result['fig12'] if r['case'] == 'H = 0'])}; largest sideslip with H = 0: "
             + ("-" if f["turn_H0_max_abs_beta_deg"] is None else f"{f['turn_H0_max_abs_beta_deg']:.3f} deg"),
             "", f"root locus at {LOCUS_SPEED:g} m/s, h/c 50 to 0.6 (Fig. 13):"]
    for key, label in (("H", "H != 0"), ("H0", "H = 0")):
        g = f[key]
        lines.append(f"  {label}: phugoid unstable {heights(g['phugoid_unstable_h_over_c'])}; spiral unstable "
                     f"{heights(g['spiral_unstable_h_over_c'])}; oscillating rolling {heights(g['oscillating_rolling_h_over_c'])}")
    if f["dutch_roll_damping_range"]:
        lo, hi = f["dutch_roll_damping_range"]
        lines.append(f"  Dutch roll damping ratio {lo:.3f} to {hi:.3f} over the heights (H != 0)")
    lines.append("")
    for key, what in (("fig14", f"pitch rate {PITCH_RATE:g} rad/s"), ("fig15", f"roll rate {ROLL_RATE:g} rad/s")):
        for r in result[key]:
            h = np.asarray(r["h_cg"])
            lines.append(f"{what} from {r['start']}: c.g. height {h.min() - h[0]:+.2f} / {h.max() - h[0]:+.2f} m, "
                         f"alpha {math.degrees(min(r['alpha'])):.2f} to {math.degrees(max(r['alpha'])):.2f} deg, "
                         f"phi to {math.degrees(max(np.abs(r['phi']))):.2f} deg; {r['end']}"
                         + (f" ({r['end_reason']})" if r["end"] != "t_end" else ""))
    return "\n".join(lines)
