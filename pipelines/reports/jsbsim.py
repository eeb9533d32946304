"""The figure and text of the JSBSim cross-check (`pipelines.validation.jsbsim`).

Contents
--------
- `plot_histories(result, path)`: the two codes' time histories overlaid.
- `write_figures(result, out_dir)`, `render(result)`.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from ..validation.jsbsim import PITCH_RATE, SPEED, TOLERANCES
from .figures import COLOURS, finish, pyplot


def plot_histories(result, path):
    """Height change, alpha, theta and q against time: ours solid, JSBSim dashed, per start height."""
    plt = pyplot()
    keys = (("h_cg", "c.g. height change [m]"), ("alpha", "alpha [deg]"), ("theta", "theta [deg]"), ("q", "q [rad/s]"))
    fig, axes = plt.subplots(1, 5, figsize=(18, 3.8))
    for k, row in enumerate(result["histories"]):
        colour = COLOURS[k % len(COLOURS)]
        t = np.asarray(row["ours"]["time"])
        diff = np.interp(t, row["jsbsim"]["time"], row["jsbsim"]["h_cg"]) - np.asarray(row["ours"]["h_cg"])
        axes[4].plot(t, 1e3 * diff, "-", color=colour, label=f"h0/c {row['h_over_c']:g}")
        for src, style, label in ((row["ours"], "-", "flightsim"), (row["jsbsim"], "--", "JSBSim")):
            for ax, (key, name) in zip(axes, keys):
                y = np.asarray(src[key], float)
                y = y - y[0] if key == "h_cg" else y
                ax.plot(src["time"], np.degrees(y) if "deg" in name else y, style, color=colour,
                        label=f"{label}, h0/c {row['h_over_c']:g}")
    for ax, (_, name) in zip(axes, keys + ((None, "height, JSBSim - flightsim [mm]"),)):
        ax.set_xlabel("time [s]")
        ax.set_ylabel(name)
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=7)
    axes[4].legend(fontsize=7)
    worst = max((v["relative"] for r in result["histories"] for v in r["differences"].values()), default=0.0)
    return finish(fig, path, f"Pitch rate {PITCH_RATE:g} rad/s added to the level trim at {SPEED:g} m/s: "
                      f"{result['vehicle']} in flightsim and in JSBSim",
                      f"Each from its own trim; JSBSim AB4 at 1/240 s, flightsim DOP853; largest difference "
                      f"{100 * worst:.2f}% of the excursion (height, alpha)")


def write_figures(result, out_dir) -> list[Path]:
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    return [plot_histories(result, out / "jsbsim_pitch_rate.png")] if result["histories"] else []


def render(result) -> str:
    ld = result["loads"]
    ex = result["export"]
    lines = [f"{result['database']}: {result['vehicle']} in JSBSim ({ex['aircraft']}: {ex['tables']} tables, "
             f"{ex['rows']} rows, {ex['properties']} properties)", "",
             f"loads at {ld['states']} random states: force within {ld['max_force_over_qS']:.2e} of q S, moment "
             f"within {ld['max_moment_over_qSc']:.2e} of q S c_ref (tolerance {TOLERANCES['loads']:g})", "",
             "level trim at 40 m/s            alpha [deg]          delta_e [deg]        throttle"]
    for r in result["trims"]:
        lines.append(f"  h/c {r['h_over_c']:<4g} ours / JSBSim   " + "   ".join(
            f"{r[k][0]:8.4f} / {r[k][1]:8.4f}" for k in ("alpha_deg", "delta_e_deg", "throttle")))
    lines.append("")
    for r in result["histories"]:
        d = r["differences"]
        lines.append(f"pitch rate {PITCH_RATE:g} rad/s from h0/c {r['h_over_c']:g}: height within "
                     f"{d['h_cg']['max_difference']:.4f} m ({100 * d['h_cg']['relative']:.2f}% of "
                     f"{d['h_cg']['excursion']:.3f} m), alpha within {math.degrees(d['alpha']['max_difference']):.4f} "
                     f"deg ({100 * d['alpha']['relative']:.2f}%); flightsim run: {r['end']}")

    return "\n".join(lines)
