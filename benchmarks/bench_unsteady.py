"""Speed of the unsteady solver, measured in one run beside PteraSoftware 5.1.0.

Case (issue 3): AR-1.456 delta, 16 chordwise (uniform) x 32 spanwise panels,
ground image, descent at gamma = -20 deg from h/c = 3 to 0.4 at constant
attitude (pitch 10 deg), V dt = c/16 (about 120 steps); prescribed wake, then
free wake. PteraSoftware runs the same wing and step count as the first
quarter of a triangle-wave plunge with its ground plane fixed (its unsteady
solver hard-codes a 3%-chord vortex core: compare timings, not forces).

Each march runs --repeat times (default 2) and the fastest counts: the first
full-size march of a process pays one-time costs (caches, first touches) that
would otherwise fall on whichever wake runs first.
Prints the total time, the per-step cost as the wake grows, the fitted cost
per wake panel, the profile of a step (ms per step in each phase of
`vlm.unsteady.STEP_PHASES`, averaged over the march), and the ratio
PteraSoftware / ours.
Run: python benchmarks/bench_unsteady.py [--no-peer] [--repeat N]
"""

from __future__ import annotations

import argparse
import math
import sys
import time
from pathlib import Path

import numpy as np

from vlm import delta_wing
from vlm.unsteady import STEP_PHASES, Kinematics, UnsteadySettings, march


def run(free_wake: bool):
    lat = delta_wing(aspect_ratio=1.456, n_chord=16, n_span=32, chord_spacing="uniform", span_spacing="uniform")
    kin = Kinematics(10.0, math.radians(-20.0), math.radians(10.0), h_start=3.0, h_end=0.4, height_point="trailing_edge")
    t = time.perf_counter()
    res = march(lat, kin, UnsteadySettings(steps_per_chord=16, free_wake=free_wake))
    return time.perf_counter() - t, res


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--no-peer", action="store_true")
    p.add_argument("--repeat", type=int, default=2, help="marches of each wake; the fastest counts")
    a = p.parse_args(argv)
    lat = delta_wing(aspect_ratio=1.456, n_chord=4, n_span=8, chord_spacing="uniform")
    march(lat, Kinematics(10.0, -0.3, 0.2, h_start=1.0, h_end=0.9, height_point="trailing_edge"), UnsteadySettings(steps_per_chord=4,
                                                                                    free_wake=True))  # compile
    out = {}
    for fw in (False, True):
        secs, res = min((run(fw) for _ in range(max(1, a.repeat))), key=lambda x: x[0])
        name = "free wake" if fw else "prescribed wake"
        out[name] = secs
        st = np.array(res.step_seconds)
        wp = np.array(res.wake_panels)
        slope, icpt = np.polyfit(wp[5:], st[5:], 1)
        print(f"ours, {name}: {secs:.2f} s for {len(st) - 1} steps ({res.dt:.4g} s each); per-step cost "
              + ", ".join(f"{st[k] * 1e3:.1f} ms at {wp[k]} wake panels" for k in (1, len(st) // 2, len(st) - 1)))
        print(f"   per-step cost ~ {icpt * 1e3:.2f} ms + {slope * 1e6:.2f} us per wake panel (linear fit)")
        steps = len(st)
        print("   profile, ms per step: " + ", ".join(f"{k} {res.step_profile[k] * 1e3 / steps:.2f}"
                                                   for k in STEP_PHASES if res.step_profile[k] > 0)
              + f"; {res.refactorisations} LU factorisations in {steps} steps")
    print(f"free / prescribed wake: {out['free wake'] / out['prescribed wake']:.2f} (issue 16's target: <= 3)")
    if a.no_peer:
        return
    sys.path.insert(0, str(Path(__file__).parent))
    try:
        import ptera_cases
        peer = ptera_cases.time_unsteady_descent(aspect_ratio=1.456, n_chord=16, n_span=32, pitch_deg=10.0,
                                                 gamma_deg=-20.0, h_start_over_c=3.0, h_end_over_c=0.4,
                                                 n_steps=len(st) - 1, prescribed_wake=True)
    except ImportError as exc:
        print(f"PteraSoftware not installed ({exc}); pip install -e '.[bench]'")
        return
    print(f"PteraSoftware 5.1.0, prescribed wake, ground image, {peer['n_steps']} steps: {peer['seconds']:.2f} s")
    print(f"ratio PteraSoftware / ours (prescribed wake): {peer['seconds'] / out['prescribed wake']:.1f}")


if __name__ == "__main__":
    main()
