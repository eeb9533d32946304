"""The reference vehicle's design search of issue 29 (notes: docs/notes/reference-vehicle-search.md):
the vehicle before issue 29 (`reference_vehicle_before_issue29.toml` beside this script) with an
elevator, ailerons and a rudder (`CONTROLS`), rounded edges, wing incidence and NACA camber, a
tailplane mean line, span and height, the wing's dihedral and the c.g. as variables; each
candidate regenerated at NC x NS panels per segment and judged as the vehicle report judges it
(`evaluate`, `penalty`); a greedy search of two variables a step.

Run: [NC=8 NS=12 HMIN=0.165] python docs/notes/reference_vehicle_search.py START_JSON SEED ITERATIONS [STEP_SCALE]
(NC, NS: the panel counts of every segment, default 8 x 12, about 1.5 minutes a candidate on 2
cores; HMIN: the database's lowest h/c, default the start file's 0.16)
"""
import json
import math
import random
import re
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[2]
#: the vehicle file the search starts from: the reference vehicle before issue 29 (sharp edges, no
#: camber, no control surfaces), kept beside this script
START_FILE = Path(__file__).with_name("reference_vehicle_before_issue29.toml")
#: the control surfaces every candidate carries (eq. 27's signs: the wing's and tailplane's normals
#: point down, the fin's to starboard)
CONTROLS = {
    "wing": 'name = "aileron"\nhinge = 0.75\nspan = [0.5, 0.95]\ngains = [-1.0, 1.0]',
    "fin": 'name = "rudder"\nhinge = 0.7\ngains = [-1.0, -1.0]',
    "tailplane": 'name = "elevator"\nhinge = 0.7\ngains = [1.0, 1.0]',
}


def with_controls(text: str) -> str:
    """The start file with CONTROLS on its surfaces."""
    parts = text.split("[[surface]]")
    out = parts[0]
    for p in parts[1:]:
        surface = re.search(r'name = "(\w+)"', p).group(1)
        out += "[[surface]]" + p.rstrip("\n") + "\n\n[[surface.control]]\n" + CONTROLS[surface] + "\n\n"
    return out

BASE = dict(i_r=-3.5, i_t=-0.6, camber="0000", i_h=0.0, cg_x=-1.813, eta=1.0, hinge_e=0.7, tail_b=2.11, tail_z=-3.2, dihedral=-2.8)

def vehicle_text(p):
    t = with_controls(START_FILE.read_text())
    # c.g.
    t = re.sub(r"moment_point = \[-1\.813, 0\.0, -0\.1\]", f"moment_point = [{p['cg_x']}, 0.0, -0.1]", t)
    t = re.sub(r"\ncg = \[-1\.813, 0\.0, -0\.1\]", f"\ncg = [{p['cg_x']}, 0.0, -0.1]", t)
    t = re.sub(r"cg = \[-1\.813, 0\.0, -0\.1\]       #", f"cg = [{p['cg_x']}, 0.0, -0.1]       #", t)
    # wing incidences and camber
    t = t.replace("incidence_deg = -3.5", f"incidence_deg = {p['i_r']}\n  camber = \"{p['camber']}\"")
    t = t.replace("incidence_deg = -0.6", f"incidence_deg = {p['i_t']}\n  camber = \"{p['camber']}\"")
    # edges
    t = t.replace('mirrored = true\nn_chord = 18', f'mirrored = true\nedge = "rounded"\nsuction_efficiency = {p["eta"]}\nn_chord = 18')
    t = t.replace('name = "fin"\nmirrored = false', f'name = "fin"\nmirrored = false\nedge = "rounded"\nsuction_efficiency = {p["eta"]}')
    t = t.replace('name = "tailplane"\nmirrored = true', f'name = "tailplane"\nmirrored = true\nedge = "rounded"\nsuction_efficiency = {p["eta"]}')
    # the tailplane's camber (a parabola of height i_h per cent, negative: lifting down); the lattice stays
    parts = t.split('name = "tailplane"')
    m = p['i_h'] / 100.0
    tab = "[[0.0, 0.0], [0.25, %r], [0.5, %r], [0.75, %r], [1.0, 0.0]]" % (0.75 * m, m, 0.75 * m)
    tail = parts[1].replace("  chord = 0.98                  # area (3.36 m^2) set Cm_q and Irodov's margin",
                            f"  chord = 0.98\n  camber = {tab}").replace("  chord = 0.61075               # trailing edge unswept at x = -5.8",
                            f"  chord = 0.61075\n  camber = {tab}")
    t = parts[0] + 'name = "tailplane"' + tail
    t = t.replace('name = "elevator"\nhinge = 0.7', f'name = "elevator"\nhinge = {p["hinge_e"]}')
    t = t.replace("leading_edge = [-5.18925, 2.11, -3.2]", f"leading_edge = [-5.18925, {p['tail_b']}, -3.2]")
    t = t.replace("-3.2]", f"{p['tail_z']}]").replace("dihedral_deg = -2.8", f"dihedral_deg = {p['dihedral']}")
    if p.get("nodes") == "adopted":  # the adopted file's pitch nodes: every level trim to the top speed
        t = t.replace("pitch_nodes_deg = [-4.0, 0.0, 4.0, 8.0, 12.0, 16.0, 20.0]",
                      "pitch_nodes_deg = [-6.0, -3.0, 0.0, 4.0, 8.0, 12.0, 20.0]")
        t = t.replace("wake_alpha_nodes_deg = [-4.0,", "wake_alpha_nodes_deg = [-6.0,")
        t = t.replace("wake_pitch_nodes_deg = [-4.0,", "wake_pitch_nodes_deg = [-6.0,")
    return t

def evaluate(p, n_chord=8, n_span=12, h_over_c_min=None):
    """Regenerate candidate p at n_chord x n_span panels per segment (None: the file's counts) and
    judge it as the vehicle report does: the 40 m/s free-air trim, Table 2's free-air derivatives
    at its alpha (the flown edge integration), the free-air L/D maximum, the level trims at h/c 1,
    and Irodov's map (`pipelines.studies.vehicle.irodov_map`: warm-started trims at every database
    height)."""
    from flightsim.trim import TrimError, trim_level
    from pipelines.regen import regen
    from pipelines.studies.vehicle import VehicleContext, irodov_judged, irodov_map, model_derivatives

    d = Path(tempfile.mkdtemp())
    text = vehicle_text(p)
    if h_over_c_min:
        text = text.replace("h_over_c_min = 0.16 ", f"h_over_c_min = {h_over_c_min} ")
    (d / "v.toml").write_text(text)
    t0 = time.time()
    regen(d / "v.toml", d / "v.h5", d / "cache", n_chord=n_chord, n_span=n_span)
    ctx = VehicleContext(d / "v.h5", with_solver=False)
    fm, c = ctx.flight, ctx.c
    out = {"params": p, "regen_s": time.time() - t0}
    try:
        t = trim_level(fm, 40.0, math.inf)
    except (TrimError, ValueError) as exc:
        return {**out, "fail": f"no free-air trim at 40 m/s: {exc}"}
    out.update(alpha=math.degrees(t.alpha), de=math.degrees(t.controls[0]), thr=float(t.controls[3]))
    der = model_derivatives(ctx, math.inf, t.alpha)
    out.update(CL_alpha=der["CL_alpha"], Cm_alpha=der["Cm_alpha"], Cm_q=der["Cm_q"])
    out["LD_max"] = max(cc["CL"] / (cc["CD"] + fm.vehicle.CD_f) for cc in
                        (ctx.coefficients(math.inf, math.radians(a)) for a in np.arange(0.0, 16.01, 0.5)))
    out["trims_h1"] = {}
    for v in (30, 40, 50, 60, 65, 70):
        try:
            tt = trim_level(fm, float(v), c)
            out["trims_h1"][v] = (round(math.degrees(tt.alpha), 2), round(math.degrees(tt.controls[0]), 2),
                                  round(float(tt.controls[3]), 3))
        except (TrimError, ValueError) as exc:
            out["trims_h1"][v] = str(exc)[:120]
    rows = irodov_map(ctx)
    out["map"] = [(r["speed"], round(r["h_over_c"], 4), r.get("X_h_minus_X_alpha"), r.get("alpha_deg")) for r in rows]
    judged = irodov_judged(rows)
    out["irodov_bad"] = [(r["speed"], round(r["h_over_c"], 3), round(r["alpha_deg"], 2),
                          round(r["X_h_minus_X_alpha"], 4)) for r in judged if r["X_h_minus_X_alpha"] <= 0]
    least = min(judged, key=lambda r: r["X_h_minus_X_alpha"])
    out["irodov_least"] = (round(least["X_h_minus_X_alpha"], 4), least["speed"], round(least["h_over_c"], 3))
    return out


def penalty(r):
    """The squared violations of bands a little inside issue 29's bounds, and of Irodov's margin
    (+0.005 at every judged state)."""
    if "fail" in r:
        return 1e3, {}
    pen = {}

    def band(name, x, lo, hi, scale):
        if x < lo:
            pen[name] = ((lo - x) / scale) ** 2
        elif x > hi:
            pen[name] = ((x - hi) / scale) ** 2
    band("alpha", r["alpha"], 3.3, 7.7, 1.0)
    band("de", r["de"], -5.5, 5.5, 1.0)
    band("thr", r["thr"], 0.0, 0.345, 0.02)
    band("CL_alpha", r["CL_alpha"], 3.47 * 0.93, 3.47 * 1.07, 0.1)
    band("Cm_alpha", r["Cm_alpha"], -0.70 * 1.07, -0.70 * 0.93, 0.02)
    band("LD", r["LD_max"], 6.6, 7.9, 0.2)
    pen["trims"] = 3.0 * sum(isinstance(v, str) for k, v in r["trims_h1"].items() if int(k) <= 65)
    pen["irodov"] = sum((min(0.0, m[2] - 0.005) / 0.02) ** 2 for m in r["map"]
                        if m[2] is not None and 35 <= m[0] <= 70 and m[1] <= 2.0 + 1e-9)
    return sum(pen.values()), pen


STEPS = {"i_r": 0.7, "i_t": 0.7, "cam_m": 1, "i_h": 0.5, "cg_x": 0.03, "tail_b": 0.3, "tail_z": 0.5, "dihedral": 1.5}
def to_params(x):
    p = dict(BASE)
    p.update({k: round(v, 4) for k, v in x.items() if k not in ("cam_m", "nodes")})
    p["camber"] = f"{int(x['cam_m'])}412" if int(x["cam_m"]) > 0 else "0000"
    p["eta"] = min(1.0, max(0.5, x["eta"]))
    p["nodes"] = x.get("nodes", "before")
    return p


def main():
    import os

    counts = dict(n_chord=int(os.environ.get("NC", 8)), n_span=int(os.environ.get("NS", 12)),
                  h_over_c_min=float(os.environ["HMIN"]) if os.environ.get("HMIN") else None)
    x = json.loads(sys.argv[1])
    best_r = evaluate(to_params(x), **counts)
    best, bp = penalty(best_r)
    print("start", best, bp, flush=True)
    random.seed(int(sys.argv[2]) if len(sys.argv) > 2 else 0)
    scale = float(sys.argv[4]) if len(sys.argv) > 4 else 1.0
    for it in range(int(sys.argv[3]) if len(sys.argv) > 3 else 40):
        y = dict(x)
        for k in random.sample(list(STEPS), 2):
            d = STEPS[k] * scale * random.choice((-1, 1)) * random.uniform(0.5, 1.5)
            y[k] = y[k] + (round(d) if k == "cam_m" else d)
            if k == "cam_m":
                y[k] = min(6, max(0, y[k]))
        try:
            r = evaluate(to_params(y), **counts)
        except Exception as exc:
            print("error", y, exc, flush=True); continue
        pen, pp = penalty(r)
        print(it, round(pen, 4), {k: round(v, 3) for k, v in pp.items() if v > 0}, json.dumps(y), flush=True)
        if pen < best:
            best, x, best_r = pen, y, r
            print("  BEST", best, json.dumps({k: v for k, v in best_r.items() if k != "map"}, default=str), flush=True)
        if it % 10 == 9:
            scale *= 0.7
    print("FINAL", best, json.dumps(x), json.dumps({k: v for k, v in best_r.items() if k != "map"}, default=str))


if __name__ == "__main__":
    main()
