"""Flight mechanics on the shipped database, measured in one run against the targets of the flight
issue on this kind of machine (2 cores): one level trim (50 ms), one banked-turn trim (200 ms), a
root locus of 30 heights (5 s), a 60-s time history (2 s). Each figure is the best of `--repeat`
runs after a warm-up (numba kernels compiled or loaded from their cache first); printed with
its ratio to the target (below 1: faster than asked).

Run: python benchmarks/bench_flight.py [--db data/reference_vehicle.h5] [--repeat 3]
"""

import argparse
import math
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
TARGETS = {"level trim": 0.05, "banked turn trim": 0.2, "root locus, 30 heights": 5.0, "60-s time history": 2.0}


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--db", default=str(ROOT / "data" / "reference_vehicle.h5"))
    ap.add_argument("--repeat", type=int, default=3)
    args = ap.parse_args()

    from flightsim.dynamics import OMEGA_B, flight_model
    from flightsim.simulate import simulate
    from flightsim.stability import root_locus
    from flightsim.trim import trim_level, trim_turn

    fm = flight_model(args.db)
    vehicle, c = fm.vehicle, fm.aero.c_ref
    level = trim_level(fm, 40.0, 2.0 * c)
    x0 = level.state.copy()
    x0[OMEGA_B] += (0.0, 0.8, 0.0)
    cases = {
        "level trim": lambda: trim_level(fm, 40.0, 2.0 * c),
        "banked turn trim": lambda: trim_turn(fm, 40.0, 2.0 * c, math.radians(5.0)),
        "root locus, 30 heights": lambda: root_locus(fm, 40.0, np.geomspace(50.0, 0.6, 30)),
        "60-s time history": lambda: simulate(fm, x0, level.controls, 60.0),
    }
    print(f"{args.db}: {vehicle.name}, 40 m/s, h/c 2 (best of {args.repeat} after a warm-up)")
    print(f"{'case':<26} {'time [s]':>10} {'target [s]':>11} {'ratio':>7}")
    for name, fn in cases.items():
        fn()
        best = math.inf
        for _ in range(args.repeat):
            t = time.perf_counter()
            fn()
            best = min(best, time.perf_counter() - t)
        print(f"{name:<26} {best:10.4f} {TARGETS[name]:11.3g} {best / TARGETS[name]:7.3f}")


if __name__ == "__main__":
    main()
