"""Cost of a free-wake step's dominant sum, direct vs FMM, as the wake grows (one run, one machine).

The free wake convects every wake node with the velocity of every wake
segment and its ground image (`vlm.unsteady`): a direct sum costs
nodes x segments, quadratic in the wake. `vlm.fmm` sums the far field by the
FMM of fmm3dpy (4 Gauss-point charges per segment) and the near field
directly. This benchmark builds wakes like the Fig. 2b descent's (32 strips
of a rolled-up sheet, rows V dt = c/16 apart, 0.3 c above the ground) with
1e3 to 1e5 panels and times the velocity at all nodes both ways, checks that
they agree (max difference / max velocity), fits the growth exponent of
each, prints the crossover, and draws the figure.

Run: python benchmarks/bench_free_wake.py [--max-panels 100000] [-o free_wake_cost.png]
"""

from __future__ import annotations

import argparse
import math
import time

import numpy as np

from vlm.fmm import segment_velocity_fmm
from vlm.kernels import reflect_points, segment_velocity

GROUND = np.array([0.0, 0.0, 1.0, 0.0])
STRIPS = 32
RC = 0.02  # the free wake's core, 0.02 c (UnsteadySettings.wake_core_radius_over_c)


def wake(panels, seed=0):
    """Nodes (M, 3) and segments (a, b, gamma) with their images of a rolled wake of about `panels` panels."""
    rows = max(2, int(round(panels / STRIPS)))
    rng = np.random.default_rng(seed)
    x = (np.arange(rows + 1) / 16.0)[:, None] * np.ones(STRIPS + 1)
    eta = np.linspace(-1.0, 1.0, STRIPS + 1)[None] * np.ones((rows + 1, 1))
    roll = np.minimum(x / 4.0, 1.0) * np.abs(eta) ** 3  # the tips roll up over the first chords
    y = 0.7 * eta * (1 - 0.2 * roll)
    z = -0.3 - 0.1 * roll * np.sign(eta) * np.sin(np.pi * eta) + 0.002 * rng.normal(size=x.shape)
    w = np.stack([x, y, z], axis=-1)
    span_g = np.sqrt(np.maximum(1 - eta[:, :-1] ** 2, 0.0)) * 0.1
    a = np.concatenate([w[:, :-1].reshape(-1, 3), w[:-1].reshape(-1, 3)])
    b = np.concatenate([w[:, 1:].reshape(-1, 3), w[1:].reshape(-1, 3)])
    g = np.concatenate([span_g.reshape(-1), 0.05 * rng.normal(size=(rows, STRIPS + 1)).reshape(-1)])
    a = np.concatenate([a, reflect_points(a, GROUND)])
    b = np.concatenate([b, reflect_points(b, GROUND)])
    return w.reshape(-1, 3), (a, b, np.concatenate([g, -g])), rows * STRIPS


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--max-panels", type=float, default=1e5)
    p.add_argument("--tol", type=float, default=1e-8, help="FMM precision (fmm3dpy eps)")
    p.add_argument("-o", "--output", default="free_wake_cost.png")
    a = p.parse_args(argv)
    import numba

    nodes, (sa, sb, sg), _ = wake(200)
    segment_velocity(nodes, sa, sb, sg, RC)
    segment_velocity_fmm(nodes, sa, sb, sg, RC, tol=a.tol)  # compile / load the caches
    print(f"numba {numba.__version__}, {numba.get_num_threads()} threads; FMM tol {a.tol:g}, core {RC} c")
    print(f"{'panels':>8} {'nodes':>8} {'segments':>9} {'direct [s]':>11} {'FMM [s]':>9} {'FMM/direct':>10} "
          f"{'max diff':>9}")
    sizes = [s for s in (1e3, 3e3, 1e4, 3e4, 1e5, 3e5) if s <= a.max_panels * 1.0001]
    rows = []
    for size in sizes:
        nodes, (sa, sb, sg), panels = wake(size)
        t = time.perf_counter()
        ref = segment_velocity(nodes, sa, sb, sg, RC)
        t_direct = time.perf_counter() - t
        t = time.perf_counter()
        got = segment_velocity_fmm(nodes, sa, sb, sg, RC, tol=a.tol)
        t_fmm = time.perf_counter() - t
        err = np.max(np.abs(got - ref)) / np.max(np.abs(ref))
        rows.append((panels, t_direct, t_fmm, err))
        print(f"{panels:8d} {len(nodes):8d} {len(sa):9d} {t_direct:11.3f} {t_fmm:9.3f} {t_fmm / t_direct:10.2f} "
              f"{err:9.1e}", flush=True)
    n, td, tf, _ = (np.array(x) for x in zip(*rows))
    big = n >= 3e3
    kd = np.polyfit(np.log(n[big]), np.log(td[big]), 1)
    kf = np.polyfit(np.log(n[big]), np.log(tf[big]), 1)
    print(f"growth: direct ~ N^{kd[0]:.2f}, FMM ~ N^{kf[0]:.2f} (fits over 3e3 panels and up)")
    if kd[0] > kf[0]:
        cross = math.exp((kf[1] - kd[1]) / (kd[0] - kf[0]))
        print(f"FMM overtakes the direct sum at about {cross:.3g} wake panels on this machine (fitted)")

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6.4, 4.4))
    ax.loglog(n, td, "o-", label=f"direct (numba, {numba.get_num_threads()} threads) ~ N^{kd[0]:.2f}")
    ax.loglog(n, tf, "s-", label=f"FMM (fmm3dpy, tol {a.tol:g}) + direct near field ~ N^{kf[0]:.2f}")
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
