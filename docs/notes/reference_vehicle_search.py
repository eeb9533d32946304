"""The reference vehicle's design search of issue 29, as run on 2026-12-24 (notes:
docs/notes/reference-vehicle-search.md): the shipped file with an elevator, ailerons and a rudder
(`tests/conftest.py`'s `vehicle_with_controls`), rounded edges, wing incidence and NACA camber,
a tailplane mean line, span and height, the wing's dihedral and the c.g. as variables; each candidate regenerated at 4 x 6 panels
per segment (about 5 s) and judged by issue 29's criteria (`evaluate`, `penalty`); a greedy search
of two variables a step.

Run: [NC=8 NS=12] python docs/notes/reference_vehicle_search.py START_JSON SEED ITERATIONS [STEP_SCALE]
(NC, NS: the panel counts of every segment; default 4 x 6)
"""
import importlib.util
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
spec = importlib.util.spec_from_file_location("cft", ROOT / "tests" / "conftest.py")
cft = importlib.util.module_from_spec(spec)
spec.loader.exec_module(cft)

BASE = dict(i_r=-3.5, i_t=-0.6, camber="0000", i_h=0.0, cg_x=-1.813, eta=1.0, hinge_e=0.7, tail_b=2.11, tail_z=-3.2, dihedral=-2.8)

def vehicle_text(p):
    t = cft.vehicle_with_controls("reference_vehicle")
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
    return t

def evaluate(p, n_chord=4, n_span=6, full=True, quiet=True):
    from pipelines.regen import regen
    from pipelines.studies.vehicle import VehicleContext, model_derivatives
    from flightsim.trim import trim_level, TrimError
    d = Path(tempfile.mkdtemp())
    (d / "v.toml").write_text(vehicle_text(p))
    t0 = time.time()
    regen(d / "v.toml", d / "v.h5", d / "cache", n_chord=n_chord, n_span=n_span)
    ctx = VehicleContext(d / "v.h5", with_solver=False)
    fm = ctx.flight
    c = ctx.c
    out = {"params": p, "regen_s": time.time() - t0}
    def trim(v, h):
        try:
            t = trim_level(fm, v, h * c if math.isfinite(h) else math.inf)
            return t if t.success else None
        except (TrimError, ValueError):
            return None
    t = trim(40.0, math.inf)
    if t is None:
        out["fail"] = "no free-air trim at 40"
        return out
    a = float(t.x[0])
    out.update(alpha=math.degrees(a), de=math.degrees(t.x[1]), thr=float(t.x[2]))
    der = model_derivatives(ctx, math.inf, a)
    out.update(CL_alpha=der["CL_alpha"], Cm_alpha=der["Cm_alpha"], Cm_q=der["Cm_q"])
    # L/D max free air, edge integration, level
    best = 0.0
    for ad in np.arange(0.0, 16.01, 0.5):
        cc = fm.aero.model.coefficients(math.inf, math.radians(ad), integration="edge")
        ld = cc["CL"] / (cc["CD"] + fm.vehicle.CD_f)
        best = max(best, ld)
    out["LD_max"] = best
    out["trims_h1"] = {v: (None if (tt := trim(v, 1.0)) is None else (round(math.degrees(tt.x[0]), 2), round(math.degrees(tt.x[1]), 2))) for v in (30, 40, 50, 60, 70)}
    try:
        trim_level(fm, 70.0, c)
    except Exception as exc:
        out["why70"] = str(exc)[:200]
    if full:
        hs = [h for h in ctx.ds["h_over_c"].values.astype(float) if h <= 2.0 + 1e-9]
        worst = (math.inf, None)
        out["irodov_map"] = {}
        for v in range(35, 71, 5):
            for h in hs:
                tt = trim(float(v), h)
                if tt is None:
                    continue
                dd = model_derivatives(ctx, h, float(tt.x[0]))
                if dd is None or dd.get("X_h_minus_X_alpha") is None:
                    continue
                x = dd["X_h_minus_X_alpha"]
                out["irodov_map"][f"{v} {h:.3g}"] = round(x, 4)
                if x < worst[0]:
                    worst = (x, (v, h))
        out["irodov_least"] = worst
    return out


def penalty(r):
    if "fail" in r:
        return 1e3, {}
    pen = {}
    def band(name, x, lo, hi, scale):
        if x < lo: pen[name] = ((lo - x) / scale) ** 2
        elif x > hi: pen[name] = ((x - hi) / scale) ** 2
    band("alpha", r["alpha"], 3.5, 7.5, 1.0)
    band("de", r["de"], -5.0, 5.0, 1.0)
    band("thr", r["thr"], 0.0, 0.34, 0.02)
    band("CL_alpha", r["CL_alpha"], 3.47 * 0.93, 3.47 * 1.07, 0.1)
    band("Cm_alpha", r["Cm_alpha"], -0.70 * 1.07, -0.70 * 0.93, 0.02)
    band("LD", r["LD_max"], 6.6, 7.9, 0.2)
    pen["trims"] = 3.0 * sum(v is None for v in r["trims_h1"].values())
    band("irodov", r["irodov_least"][0], 0.01, 10.0, 0.02)
    return sum(pen.values()), pen

STEPS = {"i_r": 0.7, "i_t": 0.7, "cam_m": 1, "i_h": 0.5, "cg_x": 0.03, "tail_b": 0.3, "tail_z": 0.4, "dihedral": 1.5}
def to_params(x):
    p = dict(BASE)
    p.update({k: round(v, 4) for k, v in x.items() if k not in ("cam_m",)})
    p["camber"] = f"{int(x['cam_m'])}412" if int(x["cam_m"]) > 0 else "0000"
    p["eta"] = min(1.0, max(0.5, x["eta"]))
    return p


def main():
    import os

    counts = dict(n_chord=int(os.environ.get("NC", 4)), n_span=int(os.environ.get("NS", 6)))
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
            print("  BEST", best, json.dumps({k: v for k, v in best_r.items() if k != "irodov_map"}, default=str), flush=True)
        if it % 10 == 9:
            scale *= 0.7
    print("FINAL", best, json.dumps(x), json.dumps({k: v for k, v in best_r.items() if k != "irodov_map"}, default=str))


if __name__ == "__main__":
    main()
