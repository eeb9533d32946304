"""Cost of a free-wake step's dominant sum, direct vs far field, as the wake grows (one run, one machine).

The free wake convects every wake node with the velocity of every wake
segment and its ground image (`vlm.unsteady`): a direct sum costs
nodes x segments, quadratic in the wake. Two ways around it, timed beside the
direct grid kernel (the march's direct sum):

- the march's own far field (`UnsteadySettings.free_wake_far_field`): each band
  of 128 nodes sees the rows beyond one chord (16 rows) from it merged in
  blocks that double every two blocks (`vlm.unsteady._wake_on_own_nodes`), so a
  node sees O(near + log rows) rows: N log N;
- `vlm.fmm`: the far field by the FMM of fmm3dpy (4 Gauss-point charges per
  segment), the near field directly (up to --fmm-max panels: at 1e5 it needs
  more than 24 GiB).

The wakes are like the Fig. 2b descent's (32 strips of a rolled-up sheet,
rows V dt = c/16 apart, 0.3 c above the ground) with 1e3 to 1e5 panels. The
benchmark prints each time and each method's difference from the direct sum
(median and max / max velocity), fits the growth exponents, and draws the
figure.

Run: python benchmarks/bench_free_wake.py [--max-panels 100000] [--fmm-max 30000] [-o free_wake_cost.png]
"""

from __future__ import annotations

import argparse
import math
import time

import numpy as np

from vlm.fmm import segment_velocity_fmm
from vlm.unsteady import _Wake, _wake_on_own_nodes

STRIPS = 32
RC = 0.02  # the free wake's core, 0.02 c (UnsteadySettings.wake_core_radius_over_c)


def wake(panels, seed=0):
    """A `_Wake` of about `panels` panels (rows of STRIPS rings, ring strengths) rolled up at the tips."""
    rows = max(2, int(round(panels / STRIPS)))
    rng = np.random.default_rng(seed)
    x = (np.arange(rows + 1) / 16.0)[:, None] * np.ones(STRIPS + 1)
    eta = np.linspace(-1.0, 1.0, STRIPS + 1)[None] * np.ones((rows + 1, 1))
    roll = np.minimum(x / 4.0, 1.0) * np.abs(eta) ** 3  # the tips roll up over the first chords
    y = 0.7 * eta * (1 - 0.2 * roll)
    z = -0.3 - 0.1 * roll * np.sign(eta) * np.sin(np.pi * eta) + 0.002 * rng.normal(size=x.shape)
    w = np.stack([x, y, z], axis=-1)
    mid = 0.5 * (eta[1:, 1:] + eta[1:, :-1])
    ring_g = 0.1 * np.sqrt(np.maximum(1 - mid ** 2, 0.0)) * (1.0 + 0.05 * rng.normal(size=mid.shape))
    wk = _Wake(w[0, :-1], w[0, 1:], np.arange(STRIPS))
    wk.nodes, wk.strength = w, ring_g
    return wk


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--max-panels", type=float, default=1e5)
    p.add_argument("--fmm-max", type=float, default=3e4, help="largest wake the FMM is timed on")
    p.add_argument("--near-rows", type=int, default=16, help="rows summed exactly on each side of a band")
    p.add_argument("--tol", type=float, default=1e-8, help="FMM precision (fmm3dpy eps)")
    p.add_argument("-o", "--output", default="free_wake_cost.png")
    a = p.parse_args(argv)
    import numba

    wk = wake(200)
    nodes = wk.nodes.reshape(-1, 3)
    wk.velocity(nodes, RC, True)
    _wake_on_own_nodes(wk, wk.nodes, RC, True, a.near_rows, 1.0 / 16.0)
    segment_velocity_fmm(nodes, *wk.segments(ground=True), RC, tol=a.tol)  # compile / load the caches
    print(f"numba {numba.__version__}, {numba.get_num_threads()} threads; core {RC} c; merged beyond "
          f"{a.near_rows} rows; FMM tol {a.tol:g}")
    print(f"{'panels':>8} {'nodes':>8} {'direct [s]':>11} {'merged [s]':>11} {'ratio':>6} {'median diff':>11} "
          f"{'max diff':>9} {'FMM [s]':>9} {'ratio':>6} {'max diff':>9}")
    sizes = [s for s in (1e3, 3e3, 1e4, 3e4, 1e5, 3e5) if s <= a.max_panels * 1.0001]
    rows = []
    for size in sizes:
        wk = wake(size)
        nodes = wk.nodes.reshape(-1, 3)
        t = time.perf_counter()
        ref = wk.velocity(nodes, RC, True)
        t_direct = time.perf_counter() - t
        t = time.perf_counter()
        got = _wake_on_own_nodes(wk, wk.nodes, RC, True, a.near_rows, 1.0 / 16.0).reshape(-1, 3)
        t_band = time.perf_counter() - t
        err = np.linalg.norm(got - ref, axis=1) / np.max(np.abs(ref))
        t_fmm = err_fmm = math.nan
        if size <= a.fmm_max * 1.0001:
            t = time.perf_counter()
            got = segment_velocity_fmm(nodes, *wk.segments(ground=True), RC, tol=a.tol)
            t_fmm = time.perf_counter() - t
            err_fmm = np.max(np.abs(got - ref)) / np.max(np.abs(ref))
        panels = wk.strength.size
        rows.append((panels, t_direct, t_band, t_fmm))
        print(f"{panels:8d} {len(nodes):8d} {t_direct:11.3f} {t_band:11.3f} {t_band / t_direct:6.2f} "
              f"{np.median(err):11.1e} {err.max():9.1e} {t_fmm:9.3f} {t_fmm / t_direct:6.2f} {err_fmm:9.1e}",
              flush=True)
    n, td, tb, tf = (np.array(x) for x in zip(*rows))
    big = n >= 3e3
    kd = np.polyfit(np.log(n[big]), np.log(td[big]), 1)
    kb = np.polyfit(np.log(n[big]), np.log(tb[big]), 1)
    has = big & np.isfinite(tf)
    kf = np.polyfit(np.log(n[has]), np.log(tf[has]), 1) if has.sum() >= 2 else (math.nan, math.nan)
    print(f"growth (fits over 3e3 panels and up): direct ~ N^{kd[0]:.2f}, merged far field ~ N^{kb[0]:.2f}, "
          f"FMM ~ N^{kf[0]:.2f}")
    if kd[0] > kf[0]:
        cross = math.exp((kf[1] - kd[1]) / (kd[0] - kf[0]))
        print(f"FMM overtakes the direct sum at about {cross:.3g} wake panels on this machine (fitted)")

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6.4, 4.4))
    ax.loglog(n, td, "o-", label=f"direct (numba, {numba.get_num_threads()} threads) ~ N^{kd[0]:.2f}")
    ax.loglog(n, tb, "^-", label=f"rows beyond {a.near_rows} merged (the march's) ~ N^{kb[0]:.2f}")
    ax.loglog(n[np.isfinite(tf)], tf[np.isfinite(tf)], "s-",
              label=f"FMM (fmm3dpy, tol {a.tol:g}) + direct near field ~ N^{kf[0]:.2f}")
    ax.set_xlabel("wake panels")
    ax.set_ylabel("velocity at every wake node [s]")
    ax.set_title("Free-wake convection sum: wake on its nodes, with ground image")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(loc="lower right")
    fig.tight_layout()
    fig.savefig(a.output, dpi=120)
    print(f"figure: {a.output}")


if __name__ == "__main__":
    main()
