"""Compile the numba kernels ahead of their first use: they are cached on disk (`cache=True`), so
after this a fresh install's first solve, database or flight study loads them instead of
compiling them (a couple of minutes on one core). Each group compiles the kernels of small real
cases (so that the argument types are those the programs pass); the groups share no kernel, so
`python -m pipelines.warmup` runs them in processes of their own, side by side.

Contents
--------
- `GROUPS`: group name -> the cases that compile it ("lattice": the vortex-lattice kernels of the
  steady and marched solvers and the database's tensors; "model": the database model's kernels).
- `warm(group)`: run one group here; `main(argv)`: every group (or those named), each in a process.
"""

from __future__ import annotations

import math
import subprocess
import sys
import time


def _lattice():
    """The solvers' kernels: rings, grids and normalwash with images, strength sets, the marched
    wake (prescribed, free with its far field, free sheets), the FMM's near field."""
    from aerodb.database import build_database
    from vlm import FlightCondition, SteadySettings, delta_wing, ground_at_h_over_c, solve_steady
    from vlm.kernels import SETS_BY_PRODUCT, grid_velocity, segment_velocity
    from vlm.unsteady import Kinematics, UnsteadySettings, march

    import numpy as np

    lat = delta_wing(aspect_ratio=1.456, n_chord=4, n_span=8)
    a = math.radians(10.0)
    for g in (None, ground_at_h_over_c(lat, 0.5, a, 0.0, "trailing_edge")):
        for le in (None, "suction_analogy"):
            solve_steady(lat, FlightCondition(10.0, a), g, SteadySettings(le_separation=le))
    build_database(lat, [0.5, 1.0], "trailing_edge", pitch_nodes=None, roll_nodes=None, wake_nodes=None)
    uni = delta_wing(aspect_ratio=1.456, n_chord=4, n_span=8, chord_spacing="uniform", span_spacing="uniform")
    kin = Kinematics(10.0, math.radians(-20.0), a, h_start=1.0, h_end=0.8, height_point="trailing_edge")
    for s in (UnsteadySettings(steps_per_chord=4), UnsteadySettings(steps_per_chord=4, free_wake=True),
              UnsteadySettings(steps_per_chord=4, free_wake=True, le_separation="free_sheets")):
        march(uni, kin, s)
    pts = np.random.default_rng(0).normal(size=(8, 3))
    segment_velocity(pts, pts[:4], pts[4:], np.ones(4), 1e-6)
    # many strength sets (a database with control surfaces) go by matrix products
    n = SETS_BY_PRODUCT
    grid_velocity(pts, np.random.default_rng(1).normal(size=(3, 4, 3)), np.ones((n, 3, 3)), np.ones((n, 2, 4)),
                  np.arange(3), np.arange(1, 4), 1e-6)
    try:
        from vlm.fmm import segment_velocity_fmm

        segment_velocity_fmm(pts, pts[:4], pts[4:], np.ones(4), 1e-6)
    except ImportError:  # fmm3dpy is optional
        pass


def _model():
    """The database model's kernels: scalar and vector loads, coefficients of both models, the
    clearance, a trim (on the shipped database)."""
    import numpy as np

    import frames
    from flightsim.dynamics import flight_model
    from flightsim.trim import trim_level

    from .paths import data_dir

    fm = flight_model(data_dir() / "reference_vehicle.h5")
    m = fm.aero.model
    lam = frames.ground_normal(0.05, 0.0)
    v = frames.body_velocity(40.0, 0.05)
    m.loads(v, np.zeros(3), lam, 2.0 * m.c)
    for n in (4, 80):  # below and above the parallel evaluation's threshold
        m.loads(np.tile(v, (n, 1)), np.zeros((n, 3)), np.tile(lam, (n, 1)), np.full(n, 2.0 * m.c))
    for name in ("full", "paper"):
        m.coefficients(1.0, 0.05, model=name)
    m.clearance(2.0 * m.c, lam)
    trim_level(fm, 40.0, 2.0 * m.c)


GROUPS = {"lattice": _lattice, "model": _model}


def warm(group: str) -> float:
    """Run one group's cases here (compiling, or loading, their kernels); the seconds it took."""
    t0 = time.perf_counter()
    GROUPS[group]()
    return time.perf_counter() - t0


def main(argv=None) -> int:
    """Every group of GROUPS (or those named), each in a process of its own, side by side."""
    args = sys.argv[1:] if argv is None else argv
    if args[:1] == ["--group"]:
        print(f"numba kernels, {args[1]}: {warm(args[1]):.1f} s", flush=True)
        return 0
    names = args or list(GROUPS)
    unknown = [n for n in names if n not in GROUPS]
    if unknown:
        print(f"error: unknown group {', '.join(unknown)}; valid: {', '.join(GROUPS)}", file=sys.stderr)
        return 2
    procs = [subprocess.Popen([sys.executable, "-m", "pipelines.warmup", "--group", n]) for n in names]
    return max(p.wait() for p in procs)


if __name__ == "__main__":
    sys.exit(main())
