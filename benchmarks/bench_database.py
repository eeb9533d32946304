"""Database build and model evaluation, measured in one run (and beside an earlier commit's, with
--baseline REV: that commit is checked out in a temporary git worktree and timed by the same
snippet in a subprocess, so both figures come from this machine, now).

- build of the AR-1.456 delta (16 x 32 cosine panels) with the default grid and nodes (attitude,
  free-stream wake), and of the multi-surface vehicle data/lippisch_wig.toml (--vehicle);
- the model: scalar calls of `coefficients` (the full model, and the paper's, which interpolates
  neither attitude nor wake direction) and `loads` [us], and `loads` of 10^4 states at once
  [us per state]; the same scalar calls on the shipped flight database data/reference_vehicle.h5
  (`*_vehicle_us`; a commit that cannot read it has none).

Each figure is the best of 15 repeats, and the best of --rounds runs. With --baseline the two
trees run at the same time, one core and one thread each, so that both see the same host: on a
shared VM the speed of a core moves by up to 1.7x over seconds, which separate runs would read as
a difference between the trees. (The vectorised figure is then one thread's.)

Run: python benchmarks/bench_database.py [--vehicle] [--baseline 0125c6f] [--no-build] [--rounds 2]
"""

import argparse
import json
import os
import subprocess
import sys
import tempfile
import textwrap
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

SNIPPET = textwrap.dedent('''
    import json, math, sys, time
    import numpy as np
    from aerodb.database import build_database
    from aerodb.model import Model
    from vlm import delta_wing, load_geometry

    build = sys.argv[1] == "1"
    vehicle = sys.argv[2] if len(sys.argv) > 2 else ""
    out = {}
    small = delta_wing(aspect_ratio=1.456, n_chord=4, n_span=8)
    build_database(small, [0.5, 1.0, 2.0, 4.0, 8.0], "trailing_edge")     # compile or load the cached kernels first
    lat = delta_wing(aspect_ratio=1.456, n_chord=16, n_span=32)
    if build:
        t = time.perf_counter()
        ds = build_database(lat, None, "trailing_edge")
        out["build_delta_s"] = time.perf_counter() - t
        out["delta_heights"] = int(ds.sizes["h_over_c"])
        out["delta_attitude_nodes"] = int(ds.sizes.get("theta", 1) * ds.sizes.get("phi", 1))
    # the model is timed on the 8 x 16 database in every run, so that rounds compare like with like
    ds = build_database(delta_wing(aspect_ratio=1.456, n_chord=8, n_span=16), None, "trailing_edge")
    if vehicle:
        v = load_geometry(vehicle)
        t = time.perf_counter()
        try:
            dv = build_database(v, None, "cg")
            out["build_vehicle_s"] = time.perf_counter() - t
            out["vehicle_heights"] = int(dv.sizes["h_over_c"])
        except ValueError as exc:  # a default grid below the vehicle's clearance
            print(f"vehicle: {exc}", file=sys.stderr)
    model = Model.from_dataset(ds)

    def per_call(f, n):
        f()
        best = math.inf
        for _ in range(15):
            t = time.perf_counter()
            for _ in range(n // 10):
                f()
            best = min(best, (time.perf_counter() - t) / (n // 10))
        return 1e6 * best

    out["coefficients_us"] = per_call(lambda: model.coefficients(0.7, 0.1, 0.02, 0.08, 0.03, 0.01, 0.02, 0.01), 5000)
    # the paper's model: no attitude interpolation, no wake correction (the like-for-like figure
    # against commits that had neither)
    out["coefficients_paper_us"] = per_call(lambda: model.coefficients(0.7, 0.1, 0.02, 0.08, 0.03, 0.01, 0.02, 0.01,
                                                                       model="paper"), 5000)
    if hasattr(model, "loads"):
        v = np.array([30 * math.cos(0.1), 0.5, 30 * math.sin(0.1)])
        om = np.array([0.01, 0.02, 0.01])
        lam = np.array([-math.sin(0.08), math.sin(0.03) * math.cos(0.08), math.cos(0.03) * math.cos(0.08)])
        h = 0.7 * model.c
        out["loads_us"] = per_call(lambda: model.loads(v, om, lam, h), 5000)
        n = 10000
        rng = np.random.default_rng(0)
        hs = h * rng.uniform(0.8, 3.0, n)
        vs, oms, lams = np.tile(v, (n, 1)), np.tile(om, (n, 1)), np.tile(lam, (n, 1))
        model.loads(vs, oms, lams, hs)
        best = math.inf
        for _ in range(5):
            t = time.perf_counter()
            model.loads(vs, oms, lams, hs)
            best = min(best, time.perf_counter() - t)
        out["loads_vectorised_us_per_state"] = 1e6 * best / n
    try:  # the flight database (its schema is this tree's)
        from aerodb import store
        mv = Model.from_dataset(store.load("data/reference_vehicle.h5"))
    except Exception:
        mv = None
    if mv is not None:
        out["coefficients_vehicle_us"] = per_call(lambda: mv.coefficients(1.0, 0.1, 0.02, 0.08, 0.03, 0.01, 0.02, 0.01), 5000)
        v, om = np.array([40 * math.cos(0.1), 0.5, 40 * math.sin(0.1)]), np.array([0.01, 0.02, 0.01])
        lam = np.array([-math.sin(0.08), math.sin(0.03) * math.cos(0.08), math.cos(0.03) * math.cos(0.08)])
        out["loads_vehicle_us"] = per_call(lambda: mv.loads(v, om, lam, 1.0 * mv.c, about=mv.moment_point, rho=1.2), 5000)
    print(json.dumps(out))
''')


def start(src: Path, build: bool, vehicle: str, one_thread: bool) -> subprocess.Popen:
    env = {**os.environ, "PYTHONPATH": str(src)}
    if one_thread:
        env.update(NUMBA_NUM_THREADS="1", OMP_NUM_THREADS="1", OPENBLAS_NUM_THREADS="1", MKL_NUM_THREADS="1")
    return subprocess.Popen([sys.executable, "-c", SNIPPET, "1" if build else "0", vehicle], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True, env=env, cwd=src)


def result(src: Path, p: subprocess.Popen) -> dict:
    out, err = p.communicate()
    if p.returncode != 0:
        raise SystemExit(f"benchmark failed in {src}:\n{err[-2000:]}")
    if err.strip():
        print(f"{src}: {err.strip().splitlines()[-1]}", flush=True)
    return json.loads(out.strip().splitlines()[-1])


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--baseline", default=None, help="git revision to time beside the working tree")
    ap.add_argument("--vehicle", action="store_true", help="also build data/lippisch_wig.toml's database")
    ap.add_argument("--no-build", action="store_true", help="time the model only (8 x 16 database)")
    ap.add_argument("--rounds", type=int, default=2, help="runs of each tree, in turn (default 2)")
    a = ap.parse_args()
    if a.rounds < 1:
        ap.error("--rounds must be at least 1")
    vehicle = str(ROOT / "data" / "lippisch_wig.toml") if a.vehicle else ""
    results = {}

    def keep(name, r):
        print(f"{name}:", json.dumps(r), flush=True)
        old = results.setdefault(name, {})
        for k, x in r.items():  # times: the least; build sizes are equal
            old[k] = min(old.get(k, x), x)

    with tempfile.TemporaryDirectory() as tmp:
        wt = Path(tmp) / "baseline"
        if a.baseline:
            p = subprocess.run(["git", "-C", str(ROOT), "worktree", "add", "--detach", str(wt), a.baseline],
                               capture_output=True, text=True)
            if p.returncode != 0:
                ap.error(f"--baseline {a.baseline}: not a revision of this repository "
                         f"({p.stderr.strip().splitlines()[-1] if p.stderr.strip() else 'git failed'})")
        try:
            trees = [("this tree", ROOT)] + ([(a.baseline, wt)] if a.baseline else [])
            for k in range(a.rounds):
                build = not a.no_build and k == 0  # a build is timed once
                procs = [(name, src, start(src, build, vehicle, len(trees) > 1)) for name, src in trees]
                for name, src, p in procs:
                    keep(name, result(src, p))
        finally:
            if a.baseline:
                subprocess.run(["git", "-C", str(ROOT), "worktree", "remove", "--force", str(wt)], capture_output=True)
    keys = sorted({k for r in results.values() for k in r})
    print(f"{'':34}" + "".join(f"{name:>16}" for name in results))
    for k in keys:
        print(f"{k:34}" + "".join(f"{r[k]:16.4g}" if k in r else f"{'-':>16}" for r in results.values()))


if __name__ == "__main__":
    main()
