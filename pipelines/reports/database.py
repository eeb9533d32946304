"""The text of the database commands: `wig model`'s rows and `wig db show`'s summary.

Contents
--------
- `render_query(file, inputs, rows)`: the model's coefficients at the states asked.
- `render_summary(file, summary)`: a database's provenance, envelope, fits and check cases.
"""

from __future__ import annotations

import json
import math


def render_query(file, inputs: dict, rows: list) -> str:
    """The rows of `pipelines.studies.database.query`: the model's default integration (the pressure
    jump, or a flown-only database's edge) and, where the database keeps it, the full
    Kutta-Joukowski beside it."""
    first = rows[0].get("integration", "pressure_jump") if rows else "pressure_jump"
    kj = bool(rows) and "kutta_joukowski" in rows[0]
    lines = [f"{file}: {inputs['vehicle']}, {inputs['model']} model, wake {inputs['wake']}, alpha {inputs['alpha']} deg, "
             f"beta {inputs['beta']} deg, pitch {inputs['pitch']:.3f} deg, roll {inputs['roll']} deg; h/c of the "
             f"{inputs['h_measured_at']}; moments about {inputs['moment_point']}",
             f"{first.replace('_', '-')} coefficients (plain)" + (", full Kutta-Joukowski (_KJ)" if kj else
                                                                 " (the integration the database keeps)")
             + "; gamma the flight-path angle",
             f"{'h/c':>8}  {'CL':>9} {'CD':>9} {'Cm':>9} {'CY':>9} {'Cl':>9} {'Cn':>9}   "
             + (f"{'CL_KJ':>9} {'CD_KJ':>9} {'Cm_KJ':>9}  " if kj else "") + f"{'gamma':>7}"]
    for r in rows:
        h = "free air" if math.isinf(r["h_over_c"]) else f"{r['h_over_c']:8.4g}"
        k = r.get("kutta_joukowski")
        lines.append(f"{h:>8}  {r['CL']:9.5f} {r['CD']:9.5f} {r['Cm']:9.5f} {r['CY']:9.5f} {r['Cl']:9.5f} "
                     f"{r['Cn']:9.5f}   " + (f"{k['CL']:9.5f} {k['CD']:9.5f} {k['Cm']:9.5f}  " if k else "")
                     + f"{r['gamma_deg']:7.3f}")
    return "\n".join(lines)


def render_summary(file, s: dict) -> str:
    """The text of `aerodb.store.summary`: provenance, envelope, models, fit residuals, check cases."""
    lines = []
    at = s["attrs"]
    lines.append(f"{file}: schema {at['schema_version']}, vehicle {at['vehicle']}, S {at['S']:.4g} m^2, b {at['b']:.4g} m, "
                 f"c_ref {at['c_ref']:.4g} m ({at['c_ref_definition']}), rho {at['rho']} kg/m^3")
    lines.append(f"  height point {at['height_point']} {at['height_point_coordinates']}, tensor origin {s['tensor_origin']}, "
                 f"{len(s['h_over_c'])} heights h/c {min(s['h_over_c']):g}..{max(s['h_over_c']):g}; fits: {at['fits']}")
    env = s["envelope"]
    lines.append(f"  envelope: h/c >= {env['h_over_c'][0]:g} (free air above the top sample), pitch "
                 f"{env['theta_deg'][0]:g}..{env['theta_deg'][1]:g} deg, roll {env['phi_deg'][0]:g}..{env['phi_deg'][1]:g} deg, "
                 f"alpha {env['alpha_deg'][0]:g}..{env['alpha_deg'][1]:g} deg, beta {env['beta_deg'][0]:g}.."
                 f"{env['beta_deg'][1]:g} deg")
    lines.append(f"  attitude: {at['attitude_model']}; wake: {at['wake_model']}")
    if "integrations" in at:
        lines.append(f"  force integrations kept: {', '.join(json.loads(at['integrations']))}")
    for f, e in s["families"].items():
        line = f"  {f:4s} largest |component| {e['largest_component']:.4g}"
        if "residual_by_degree" in e:
            line += ("  fit residual by degree " + ", ".join(f"{d}: {r:.2e}" for d, r in e["residual_by_degree"].items())
                     + f"  (below h/c {at['fit_min_h_over_c']:g}: {e['residual_low_by_degree'].get(int(at['fit_degree']), float('nan')):.2e})"
                     + ("" if e.get("fit_ok", True) else "  -> interpolated"))
        lines.append(line)
    cc = s["check_cases"]
    lines.append(f"  check cases replayed: {len(cc['cases'])}, largest relative difference {cc['max_rel_diff']:.2e} "
                 "(the tensors M, Mw, Nw without K against the solver's linearised pressure jump: round-off on a "
                 "planar wing; on a non-planar vehicle K carries the rest)")
    return "\n".join(lines)
