"""The text of the vehicle study (`pipelines.studies.vehicle`): Table 2, the L/D maxima, Irodov's
criterion, the control derivatives and the lattice convergence. Its figures: `pipelines.reports.vehicle_figures`.

Contents
--------
- `render(result)`: the text a terminal shows; `control_lines(cd)`: its control derivatives;
  `irodov_lines(rows)`: Irodov's map at the level trims.
"""

from __future__ import annotations

import math

from ..studies.derivatives import irodov
from ..studies.vehicle import ALPHA_FIG_DEG, CONTROL_KEYS, IRODOV_CHECK, TABLE2_HEIGHTS, TABLE2_SPEED, irodov_judged


def _report_heights(rows) -> list:
    """The heights of a control's rows the text shows: about five, lowest and h/c 1 among them."""
    hs = [r["h_over_c"] for r in rows if not math.isinf(r["h_over_c"])]
    if len(hs) <= 5:
        return hs
    pick = {hs[0], min(hs, key=lambda h: abs(h - 1.0)), min(hs, key=lambda h: abs(h - 0.5)),
            min(hs, key=lambda h: abs(h - 2.0)), min(hs, key=lambda h: abs(h - 5.0))}
    return sorted(pick)


def render(result: dict) -> str:
    """Table 2, the L/D maxima, Irodov's criterion and the convergence study as text."""
    lines = [f"{result['database']}: aerodynamics of {result['vehicle']} (h at the {result['height_point']}, "
             f"c_ref {result['c_ref']:.4g} m, database from h/c {result['lowest_h_over_c']:g})", "",
             f"Table 2 at the level-trim alpha for {TABLE2_SPEED:g} m/s, and the model at alpha {ALPHA_FIG_DEG:g} deg "
             "(\"model 5\": the angle of the paper's figures, not judged); per rad, CL_h = dCL/d(h/c), q-hat = q c/V, "
             "Cm_q2V per q c/(2V)"]
    head = f"{'h/c':>5} {'source':>8} {'alpha':>6} {'CL_a':>7} {'CL_h':>8} {'Cm_a':>7} {'Cm_h':>8} {'Cm_q':>7} " \
           f"{'Cm_q2V':>7} {'Xh-Xa':>7}"
    lines.append(head)

    def f(v, w=7, p=3):
        return f"{'-':>{w}}" if v is None else f"{v:>{w}.{p}f}"
    for key in TABLE2_HEIGHTS:
        for src, tab in (("model", result["table2"]), ("lattice", result["table2_solver"]),
                         ("model 5", result["table2_alpha5"])):
            d = tab.get(key)
            if d is None:
                if src == "model":
                    lines.append(f"{key:>5} {src:>8}  outside the database")
                continue
            lines.append(f"{key:>5} {src:>8} {f(d['alpha_deg'], 6, 2)} {f(d['CL_alpha'])} {f(d['CL_h'], 8, 4)} "
                         f"{f(d['Cm_alpha'])} {f(d['Cm_h'], 8, 4)} {f(d['Cm_q'])} {f(d['Cm_q_per_qc_2V'])} "
                         f"{f(d['X_h_minus_X_alpha'])}")
        for src, tab in (("paper", result["table2_paper"]), ("X-113", result["table2_x113"])):
            d = tab[key]
            x = None if key == "inf" else irodov(d)
            lines.append(f"{key:>5} {src:>8} {'':>6} {f(d['CL_alpha'])} {f(d['CL_h'], 8, 4)} {f(d['Cm_alpha'])} "
                         f"{f(d['Cm_h'], 8, 4)} {'':>7} {f(d['Cm_q'])} {f(x)}")
    lines += ["", f"L/D max (CD with CD_f), level flight: as flown ({result['integration']} integration: the "
                  "database's leading edges) | pressure jump (no leading-edge suction); paper: about 7 out of ground "
                  "effect, above 12 at h/c 0.167"]
    for key, v in result["LD_max"].items():
        w = result["LD_max_pressure_jump"][key]
        rng = result["LD_alpha_range_deg"].get(key)
        if v is None and w is None:
            lines.append(f"  h/c {key:>6}: no lift inside the envelope" + (
                f" (alpha {rng[0]:g} to {rng[1]:g} deg reachable, lifting above the zero-lift angle only)" if rng else ""))
            continue
        lines.append(f"  h/c {key:>6}: " + " | ".join("-" if x is None else
                                                     f"{x['LD']:5.2f} at alpha {x['alpha_deg']:4.1f} deg" for x in (v, w)))
    if "irodov_map" in result:
        lines += [""] + irodov_lines(result["irodov_map"])
    bad = [r for r in result["irodov"] if r["X_h_minus_X_alpha"] is not None and r["X_h_minus_X_alpha"] <= 0]
    lines += [f"  at alpha {ALPHA_FIG_DEG:g} deg (the paper's figures' angle, not judged): positive at "
              f"{len(result['irodov']) - len(bad)} of {len(result['irodov'])} database heights"
              + (", negative at h/c " + ", ".join(f"{r['h_over_c']:.3g} ({r['X_h_minus_X_alpha']:+.3f})" for r in bad)
                 if bad else "")]
    if "control_derivatives" in result:
        lines += [""] + control_lines(result["control_derivatives"])
    if result.get("convergence"):
        lines += ["", f"lattice convergence of Table 2 (steady lattice, alpha {ALPHA_FIG_DEG:g} deg): largest change "
                      "against the finest lattice"]
        for row in result["convergence"]:
            lines.append(f"  x{row['refine']:<4g} {row['n_rings']:>5} rings: {row['largest_change_percent']:.2f}%")
    return "\n".join(lines)


def control_lines(cd: dict) -> list[str]:
    """The control derivatives (`pipelines.studies.vehicle.control_derivatives`) as text lines: a few
    heights and free air per control, eq. 27's constants beside them."""
    if not cd.get("controls"):
        return ["controls: the vehicle's lattice has none; eq. 27's constants are flown"]
    lines = [f"control derivatives per rad (the database's control families, level flight at the {TABLE2_SPEED:g}-m/s "
             f"trim alpha; * at alpha {ALPHA_FIG_DEG:g} deg where it does not trim), beside eq. 27's constants",
             f"  {'control':<10} {'h/c':>6} {'alpha':>6} " + " ".join(f"{k:>8}" for k in CONTROL_KEYS)]
    for name, rows in cd["controls"].items():
        shown = _report_heights(rows)
        for r in rows:
            if math.isinf(r["h_over_c"]) or r["h_over_c"] in shown:
                lines.append(f"  {name:<10} {r['h_over_c']:>6.3g} {r['alpha_deg']:>5.2f}{' ' if r['trimmed'] else '*'} "
                             + " ".join(f"{r[k]:>8.4f}" for k in CONTROL_KEYS))
        if name in cd["eq27"]:
            e = cd["eq27"][name]
            lines.append(f"  {name:<10} {'eq. 27':>6} {'':>6} " + " ".join(f"{e[k]:>8.4f}" for k in CONTROL_KEYS)
                         + f"  ({e['deflection']}, constant)")
    return lines


def irodov_lines(rows: list) -> list[str]:
    """Irodov's map (`pipelines.studies.vehicle.irodov_map`) as text: the least margin the check
    judges, where it is negative (in and above the judged range), the speeds that do not trim."""
    lo, hi = IRODOV_CHECK["speeds"]
    top = IRODOV_CHECK["top_h_over_c"]
    judged = irodov_judged(rows)
    trimmed = [r for r in rows if r.get("X_h_minus_X_alpha") is not None]
    head = (f"Irodov's criterion X_h - X_alpha > 0 at the level trim (the margin where it flies), {lo:g} to {hi:g} "
            f"m/s, h/c up to {top:g}: ")
    if judged:
        least = min(judged, key=lambda r: r["X_h_minus_X_alpha"])
        head += (f"least {least['X_h_minus_X_alpha']:+.4f} at {least['speed']:g} m/s, h/c {least['h_over_c']:.3g}; "
                 f"{sum(r['X_h_minus_X_alpha'] <= 0 for r in judged)} of {len(judged)} trimmed states negative")
    else:
        head += "no trimmed state"
    out = [head]
    bad = [r for r in judged if r["X_h_minus_X_alpha"] <= 0]
    if bad:
        out.append("  negative: " + ", ".join(f"{r['speed']:g} m/s h/c {r['h_over_c']:.3g} "
                                             f"({r['X_h_minus_X_alpha']:+.3f})" for r in bad))
    other = [r for r in trimmed if r not in judged]
    bad = [r for r in other if r["X_h_minus_X_alpha"] <= 0]
    if bad:  # far from the ground X_h is a ratio of two vanishing derivatives
        least = min(bad, key=lambda r: r["X_h_minus_X_alpha"])
        out.append(f"  not judged (above h/c {top:g} or below {lo:g} m/s): negative at {len(bad)} of {len(other)} "
                   f"trimmed states, least {least['X_h_minus_X_alpha']:+.3f} at {least['speed']:g} m/s, h/c "
                   f"{least['h_over_c']:.3g}")
    speeds = sorted({r["speed"] for r in rows})
    none = [v for v in speeds if not any(r["speed"] == v and "no_trim" not in r for r in rows)]
    if none:
        out.append("  no level trim at any height: " + ", ".join(f"{v:g} m/s" for v in none))
    return out
