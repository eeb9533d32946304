"""Speed of the steady solver, measured in one run (ratios, not absolute claims).

Prints:
1. influence-matrix assembly with the ground image for about 500, 2000 and 8000
   panels: numba kernel vs the numpy reference (the reference is timed on a
   subset of rows and scaled by rows where the full matrix would not fit in
   memory; said so in the table), and the Biot-Savart segment evaluations per
   second reached (rows x rings x 4 segments x 2 for the image), and the steady
   solver's own assembly (the lattice by its unique segments) with its ratio to
   the ring kernel; then the
   production ring kernel against a plain numba ring kernel
   (`reference_kernel.py`) on the same matrix, interleaved best-of timings,
   and their ratio;
2. the LU factorisation time;
3. the steady solve of the AR-1.456 delta at 32 x 64 panels with its image
   (assembly, LU, solve, both force integrations), and PteraSoftware 5.1.0's
   steady ring solver on the same wing, lattice and height when it is
   installed (`pip install -e '.[bench]'`).

Run: python benchmarks/bench_steady.py [--repeat N] [--no-peer]
"""

from __future__ import annotations

import argparse
import math
import sys
import time
from pathlib import Path

import numpy as np
import scipy.linalg as sla

from vlm import FlightCondition, delta_wing, ground_from_attitude, solve_steady
from vlm.kernels import _normalwash_rows, _ring_table, _soa_points, ring_normalwash_matrix, ring_normalwash_matrix_numpy
from vlm.steady import SteadySettings, build_wake, influence_matrix, wake_direction

ALPHA = math.radians(10.0)
H_OVER_C = 0.5


def best_of(fn, repeat):
    best = math.inf
    out = None
    for _ in range(repeat):
        t = time.perf_counter()
        out = fn()
        best = min(best, time.perf_counter() - t)
    return best, out


def best_interleaved(fns, repeat):
    """Best time of each function, the functions run in turn (so that machine noise hits each alike)."""
    best = {k: math.inf for k in fns}
    out = {k: f() for k, f in fns.items()}  # compile or load the cache
    for _ in range(repeat):
        for k, f in fns.items():
            t = time.perf_counter()
            f()
            best[k] = min(best[k], time.perf_counter() - t)
    return best, out


def bench_reference_kernel(repeat):
    """Production ring kernel vs the plain reference kernels, the same matrix, one run."""
    sys.path.insert(0, str(Path(__file__).parent))
    import reference_kernel as ref

    print("\n1b. ring kernel vs a plain numba ring kernel (reference_kernel.py), matrix with image, "
          "interleaved best of", max(repeat, 5))
    print(f"   {'panels':>7} {'production':>11} {'plain':>11} {'naive':>11} {'ratio':>6}  (segment evaluations/s; "
          "ratio = production / faster reference)")
    rc = 1e-6
    ratios = []
    for nc, ns in ((16, 32), (32, 64)):
        lat, corners, images, column, _, _ = assembly_inputs(nc, ns)
        p, nrm = _soa_points(lat.collocation), _soa_points(lat.normal)
        t, ti = _ring_table(corners), _ring_table(images)
        c, ci = ref.corner_rows(corners), ref.corner_rows(images)
        fns = {"production": lambda: _normalwash_rows(p, nrm, t, ti, True, rc),
               "plain": lambda: ref.plain_matrix(p, nrm, c, ci, rc)}
        if nc <= 16:
            fns["naive"] = lambda: ref.naive_matrix(p, nrm, c, ci, rc)
        best, out = best_interleaved(fns, max(repeat, 5))
        for k in out:
            # the textbook core is a cylinder around each segment's whole line, production's a capsule
            # around the segment: they differ only at the cosine lattice's tip rings, smaller than the core
            err = np.max(np.abs(out[k] - out["production"])) / np.max(np.abs(out["production"]))
            assert err < 1e-4, f"{k} kernel differs from production by {err:.1e}"
        evals = lat.n_rings * len(corners) * 8
        rate = {k: evals / v for k, v in best.items()}
        ratio = rate["production"] / max(rate["plain"], rate.get("naive", 0.0))
        ratios.append(ratio)
        naive = f"{rate['naive']:11.3e}" if "naive" in rate else f"{'-':>11}"
        print(f"   {lat.n_rings:7d} {rate['production']:11.3e} {rate['plain']:11.3e} {naive} {ratio:6.2f}")
    return ratios


def assembly_inputs(n_chord, n_span):
    lat = delta_wing(aspect_ratio=1.456, n_chord=n_chord, n_span=n_span)
    flight = FlightCondition(10.0, ALPHA)
    g = ground_from_attitude(lat, H_OVER_C, ALPHA, 0.0, "trailing_edge")
    wake = build_wake(lat, wake_direction(flight, "freestream"), 30.0, g)
    corners = np.ascontiguousarray(np.concatenate([lat.corners, wake.corners]))
    images = np.ascontiguousarray(g.images(corners))
    column = np.concatenate([np.arange(lat.n_rings), lat.te_ring]).astype(np.int64)
    return lat, corners, images, column, wake, g


def bench_assembly(repeat):
    print("1. influence matrix with ground image (AR-1.456 delta, cosine)")
    print(f"   {'panels':>7} {'rings+wake':>10} {'numba [s]':>10} {'numpy [s]':>10} {'ratio':>7} "
          f"{'segments/s':>11} {'by segments [s]':>15} {'ratio':>6}  note")
    rc = 1e-6
    for nc, ns in ((16, 32), (32, 64), (64, 128)):
        lat, corners, images, column, wake, g = assembly_inputs(nc, ns)
        pts, nrm = np.ascontiguousarray(lat.collocation), np.ascontiguousarray(lat.normal)
        n = lat.n_rings
        t_nb, a = best_of(lambda: ring_normalwash_matrix(pts, nrm, corners, images, column, n, rc), repeat)
        rows = n if n <= 600 else 48
        t_np, a_np = best_of(lambda: ring_normalwash_matrix_numpy(pts[:rows], nrm[:rows], corners, images,
                                                                   column, n, rc), 1)
        err = np.max(np.abs(a[:rows] - a_np)) / np.max(np.abs(a_np))
        t_np *= n / rows
        evals = n * len(corners) * 4 * 2
        # the steady solver's own assembly: the lattice by its unique segments, the wake ring by ring
        t_seg, a_seg = best_of(lambda: influence_matrix(lat, wake, g, rc)[0], repeat)
        err_seg = np.max(np.abs(a_seg - a)) / np.max(np.abs(a))
        del a_seg
        note = "numpy timed on all rows" if rows == n else f"numpy timed on {rows} rows, scaled x{n / rows:.0f}"
        print(f"   {n:7d} {len(corners):10d} {t_nb:10.4f} {t_np:10.3f} {t_np / t_nb:7.0f} {evals / t_nb:11.3e}"
              f" {t_seg:15.4f} {t_nb / t_seg:6.2f}  {note}; max rel diff {err:.1e} (by segments {err_seg:.1e})")
        if n > 6000:
            t_lu, _ = best_of(lambda: sla.lu_factor(a), 1)
            print(f"\n2. LU factorisation of the {n}-panel matrix: {t_lu:.3f} s "
                  f"({t_lu / t_nb:.2f} x its assembly)")
        elif n > 1500:
            t_lu2k, _ = best_of(lambda: sla.lu_factor(a), repeat)
    return t_lu2k


def bench_solve(repeat):
    lat = delta_wing(aspect_ratio=1.456, n_chord=32, n_span=64)
    flight = FlightCondition(10.0, ALPHA)
    g = ground_from_attitude(lat, H_OVER_C, ALPHA, 0.0, "trailing_edge")
    t, res = best_of(lambda: solve_steady(lat, flight, g, SteadySettings()), repeat)
    c = res.coefficients["pressure_jump"]
    print(f"\n3. steady solve, AR-1.456 delta 32 x 64 = {lat.n_rings} panels, alpha 10 deg, h/c {H_OVER_C} at the "
          f"trailing edge, image: {t:.3f} s (assembly, LU, solve, both integrations)")
    print(f"   CL {c['CL']:.5f}  CD {c['CD']:.5f}  Cm {c['Cm']:.5f}  (full KJ CL "
          f"{res.coefficients['kutta_joukowski']['CL']:.5f})")
    return t, c


def bench_peer(t_ours):
    sys.path.insert(0, str(Path(__file__).parent))
    try:
        import ptera_cases
        out = ptera_cases.time_steady_ring(aspect_ratio=1.456, n_chord=32, n_span=64, alpha_deg=10.0,
                                           h_over_c=H_OVER_C)
    except ImportError as exc:
        print(f"\n   PteraSoftware not installed ({exc}); pip install -e '.[bench]' to time the peer")
        return
    print(f"   PteraSoftware 5.1.0 steady ring solver, same wing and lattice, ground at h/c {H_OVER_C}: "
          f"{out['seconds']:.3f} s, CL {out['CL']:.5f} ({out.get('notes', '')})")
    print(f"   ratio PteraSoftware / ours: {out['seconds'] / t_ours:.1f}")


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--repeat", type=int, default=3)
    p.add_argument("--no-peer", action="store_true")
    a = p.parse_args(argv)
    import numba

    t0 = time.perf_counter()
    assembly_inputs(4, 8)  # compile (or load the cache) before timing
    lat, corners, images, column, _, _ = assembly_inputs(4, 8)
    ring_normalwash_matrix(lat.collocation, lat.normal, corners, images, column, lat.n_rings, 1e-6)
    solve_steady(lat, FlightCondition(10.0, ALPHA), ground_from_attitude(lat, 0.5, ALPHA, 0.0, "trailing_edge"))
    print(f"numba {numba.__version__}, {numba.get_num_threads()} threads; compile/cache load "
          f"{time.perf_counter() - t0:.1f} s (excluded below)\n")
    t_lu2k = bench_assembly(a.repeat)
    bench_reference_kernel(a.repeat)
    print(f"   LU of the 2048-panel matrix: {t_lu2k:.4f} s")
    t, _ = bench_solve(a.repeat)
    if not a.no_peer:
        bench_peer(t)


if __name__ == "__main__":
    main()
