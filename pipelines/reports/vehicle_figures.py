"""Figures of the vehicle study (`pipelines.studies.vehicle`): the paper's Fig. 3 (three-view) and
Figs. 4-9 for the database's vehicle, and Irodov's criterion against height. Lines: the database
model; open symbols: the steady lattice at the same point; black crosses: a user's reference
curves (CSV files in the reference folder named after the figure: fig4.csv ... with columns x, y
and an optional label).

Contents
--------
- `write_all(result, out_dir, reference_dir)`: every figure of a `vehicle_report` result;
  `control_derivatives(data, path)`: the control derivatives against height.
- `three_view(ds, lattice, path)`, `fig4`, `fig5`, `fig6`, `fig7`, `fig8`, `fig9(data, path, reference_dir)`,
  `irodov(rows, path, reference_dir)`: one figure each.
- `reference_points(reference_dir, name)`: a user's reference curves; `check_reference_dir(dir)`:
  every one of them read before any compute.
"""

from __future__ import annotations

import csv
import json
import math
from pathlib import Path

import numpy as np

from .figures import COLOURS, finish, pyplot


def _save(fig, path, title, caption):
    return finish(fig, path, title, caption, bottom=0.06, wrap=True)


def reference_points(reference_dir, name) -> list[tuple[str, np.ndarray, np.ndarray]]:
    """(label, x, y) series of a user's reference CSV (columns x, y[, label]); [] when absent.
    A malformed file raises ValueError naming it."""
    if reference_dir is None:
        return []
    path = Path(reference_dir) / f"{name}.csv"
    if not path.is_file():
        return []
    series: dict[str, list] = {}
    try:
        with path.open(newline="") as fh:
            for row in csv.DictReader(fh):
                x, y = float(row["x"]), float(row["y"])
                if not (np.isfinite(x) and np.isfinite(y)):
                    raise ValueError(f"x = {row['x']!r}, y = {row['y']!r} is not finite")
                series.setdefault(row.get("label") or "reference", []).append((x, y))
    except (KeyError, ValueError, TypeError, UnicodeDecodeError, csv.Error) as exc:
        raise ValueError(f"{path}: reference curves need columns x, y[, label] of finite numbers ({exc})") from exc
    return [(k, np.array(v)[:, 0], np.array(v)[:, 1]) for k, v in series.items()]


def check_reference_dir(reference_dir) -> list[str]:
    """Read every reference CSV of a folder that a report overlays (fig*.csv, irodov.csv; fig2*.csv
    in the Fig. 2 format of `reports.fig2.read_reference_csv`, the others as `reference_points`)
    before any compute: a malformed one raises ValueError naming it, before the report's minutes
    of work rather than after. A user's other files are left alone. Returns the names read."""
    from .fig2 import read_reference_csv

    names = []
    for path in sorted(Path(reference_dir).glob("*.csv")):
        if not (path.stem.startswith("fig") or path.stem == "irodov"):
            continue
        if path.stem.startswith("fig2"):
            read_reference_csv(path)
        else:
            reference_points(reference_dir, path.stem)
        names.append(path.name)
    return names


def _overlay(ax, reference_dir, name):
    for label, x, y in reference_points(reference_dir, name):
        ax.plot(x, y, "kx", ms=5, label=label)


def _dress(axes, keys, xlabel, name, reference_dir, ylabel="{}", log=False):
    """Labels, grid and a user's reference overlay (name_KEY.csv) of one panel per key."""
    for ax, key in zip(axes, keys):
        if log:
            ax.set_xscale("log")
        ax.set_xlabel(xlabel)
        ax.set_ylabel(ylabel.format(key))
        ax.grid(alpha=0.3, which="both" if log else "major")
        _overlay(ax, reference_dir, f"{name}_{key}")


def _series(axes, series, x, keys, label):
    """One line per series and its steady-lattice symbols (series["solver"], rows with x and keys)."""
    for k, s in enumerate(series):
        col = COLOURS[k % len(COLOURS)]
        for ax, key in zip(axes, keys):
            ax.plot(s[x], s[key], "-", color=col, label=label(s))
            if s.get("solver"):
                ax.plot([r[x] for r in s["solver"]], [r[key] for r in s["solver"]], "o", mfc="none", color=col)


def _symbols(axes, rows, x, keys, colour, label):
    """Steady-lattice symbols of rows (dicts with x and keys) on one panel per key, one legend entry."""
    for ax, key in zip(axes, keys):
        ax.plot([r[x] for r in rows], [r[key] for r in rows], "o", mfc="none", color=colour)
    axes[0].plot([], [], "o", mfc="none", color=colour, label=label)


def _hlabel(h):
    return "free air" if h in ("inf", None) or (isinstance(h, float) and math.isinf(h)) else f"h/c {float(h):g}"


def three_view(ds, lat, path):
    """Fig. 3: top, side and front views of the lattice with the c.g., the height point and c_ref."""
    plt = pyplot()
    ref = lat.reference
    name, hp_name = ds.attrs["vehicle"], ds.attrs["height_point"]
    fig, axes = plt.subplots(1, 3, figsize=(13, 4.4), gridspec_kw={"width_ratios": [1.1, 1.1, 1.0]})
    views = ((0, 1, "x [m] (forward)", "y [m] (starboard)", "top"), (0, 2, "x [m]", "z [m] (down)", "side"),
             (1, 2, "y [m]", "z [m] (down)", "front"))
    cg = np.asarray(ref.moment_point, float)
    hp = np.array(json.loads(ds.attrs["height_point_coordinates"]), float)
    for ax, (i, j, xl, yl, name) in zip(axes, views):
        for k, grid in enumerate(lat.grids):
            col = COLOURS[k % len(COLOURS)]
            for line in list(grid) + list(np.swapaxes(grid, 0, 1)):
                ax.plot(line[:, i], line[:, j], "-", color=col, lw=0.4)
            ax.plot([], [], "-", color=col, label=lat.surface_names[k])
        ax.plot(cg[i], cg[j], "k+", ms=12, mew=2, label=f"c.g. / moment point {tuple(round(float(v), 3) for v in cg)} m")
        ax.plot(hp[i], hp[j], "o", mfc="none", mec="r", ms=9, label=f"height point ({hp_name})")
        ax.set_xlabel(xl)
        ax.set_ylabel(yl)
        ax.set_title(name, fontsize=9)
        ax.set_aspect("equal")
        ax.grid(alpha=0.3)
        if j == 2:
            ax.invert_yaxis()  # z down: the ground below
    # the reference chord as a bar beside the c.g. in the top view
    c = ref.c_ref
    axes[0].plot([cg[0] - c / 2, cg[0] + c / 2], [-0.25 * ref.b] * 2, "k-", lw=3)
    axes[0].annotate(f"c_ref = S/b = {c:.3f} m", (cg[0], -0.25 * ref.b), textcoords="offset points", xytext=(0, -12),
                     ha="center", fontsize=7)
    axes[0].legend(fontsize=6, loc="upper left")
    return _save(fig, path, f"Fig. 3: {name}, three-view of the lattice ({lat.n_rings} rings)",
                 f"S {ref.S:g} m^2, b {ref.b:g} m, c_ref {c:.4g} m ({ref.c_ref_definition}); h is measured at the "
                 f"{hp_name}; moments about the {ref.moment_point_name}.")


def fig4(data, path, reference_dir):
    plt = pyplot()
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2))
    for k, s in enumerate(data["series"]):
        col = COLOURS[k]
        lab = _hlabel(s["h_over_c"]) + ("" if s["asked"] == s["h_over_c"] else f" (lowest; {s['asked']} asked)")
        axes[0].plot(s["alpha_deg"], s["CL"], "-", color=col, label=lab)
        axes[1].plot(s["alpha_deg"], s["LD"], "-", color=col, label=lab)
        axes[1].plot(s["alpha_deg"][:len(s["LD_pressure_jump"])], s["LD_pressure_jump"], "--", color=col)
        if s["solver"]:
            a, cl, ld, ld_pj = np.array(s["solver"]).T
            axes[0].plot(a, cl, "o", mfc="none", color=col)
            axes[1].plot(a, ld, "o", mfc="none", color=col)
            axes[1].plot(a, ld_pj, "s", mfc="none", ms=4, color=col)
    axes[0].plot([], [], "ko", mfc="none", label="steady lattice")
    axes[1].plot([], [], "k-", label=f"as flown ({data['integration']} integration)")
    if any(s["LD_pressure_jump"] for s in data["series"]):  # a database that keeps the pressure jump
        axes[1].plot([], [], "k--", label="pressure jump (no suction)")
    axes[1].plot([], [], "ks", mfc="none", ms=4, label="steady lattice, pressure jump")
    axes[1].legend(fontsize=7)
    for ax, name in zip(axes, ("CL", "L/D = CL / (CD + CD_f)")):
        ax.set_xlabel("alpha [deg]")
        ax.set_ylabel(name)
        ax.grid(alpha=0.3)
    _overlay(axes[0], reference_dir, "fig4")
    _overlay(axes[1], reference_dir, "fig4_ld")
    axes[0].legend(fontsize=7)
    return _save(fig, path, "Fig. 4: lift and aerodynamic efficiency in ground effect",
                 f"Level flight (pitch = alpha, phi = beta = 0), full model; CD_f = {data['CD_f']:g} added to the "
                 "lattice's drag; CL and L/D solid: as flown (the database's leading edges: a rounded edge's suction, "
                 "a sharp edge's vortex lift), L/D dashed and squares: pressure jump (no suction; dashed where the "
                 "database keeps that integration); lines: database model, symbols: steady lattice.")


def fig5(data, path, reference_dir):
    plt = pyplot()
    fig, axes = plt.subplots(1, 3, figsize=(13, 4.0))
    for s in data["series"]:
        ls = "-" if s["attitude_effect"] else "--"
        lab = "H != 0 (attitude effect)" if s["attitude_effect"] else "H = 0 (lambda = lambda0)"
        for ax, k in zip(axes, ("CL", "CD", "Cm")):
            ax.plot(s["theta_deg"], s[k], ls, color="C0", label=lab)
    _symbols(axes, data.get("solver", []), "theta_deg", ("CL", "CD", "Cm"), "C0", "steady lattice")
    _dress(axes, ("CL", "CD", "Cm"), "pitch theta [deg]", "fig5", reference_dir)
    axes[0].legend(fontsize=7)
    return _save(fig, path, f"Fig. 5: influence of the pitch angle, h/c {data['h_over_c']:g}",
                 "gamma = beta = phi = 0 (alpha = theta); solid: attitude effect (H != 0), dashed: H = 0; "
                 "symbols: steady lattice (its attitude is the true one); Cm about the moment point.")


def fig6(data, path, reference_dir):
    plt = pyplot()
    keys = ("Cx", "Cy", "Cz", "Cl", "Cm", "Cn")
    fig, axes = plt.subplots(2, 3, figsize=(13, 6.5))
    _series(axes.flat, data["series"], "phi_deg", keys, lambda s: _hlabel(s["h_over_c"]))
    _dress(axes.flat, keys, "roll phi [deg]", "fig6", reference_dir)
    axes[0, 0].plot([], [], "ko", mfc="none", label="steady lattice")
    axes[0, 0].legend(fontsize=7)
    return _save(fig, path, f"Fig. 6: influence of the roll angle, alpha {data['alpha_deg']:g} deg",
                 "beta = gamma = 0 (level flight: the pitch of a level path at this roll); body-axis coefficients, "
                 "moments about the moment point; the curves stop where a lattice point nears the ground. The model's "
                 "free-stream-wake correction is sampled at roll 0: Cy, Cn differ from the lattice by up to 1e-3.")


def fig7(data, path, reference_dir):
    plt = pyplot()
    fig, axes = plt.subplots(1, 3, figsize=(13, 4.0))
    for k, s in enumerate(data["series"]):
        for ax, key in zip(axes, ("CL", "CD", "Cm")):
            ax.plot(s["h_over_c"], s[key], "-", color=COLOURS[k], label=f"gamma {s['gamma_deg']:+g} deg")
    _symbols(axes, data.get("solver", []), "h_over_c", ("CL", "CD", "Cm"), COLOURS[1], "steady lattice (gamma 0)")
    _dress(axes, ("CL", "CD", "Cm"), "h/c", "fig7", reference_dir, log=True)
    axes[0].legend(fontsize=7)
    return _save(fig, path, f"Fig. 7: influence of the flight-path angle, alpha {data['alpha_deg']:g} deg",
                 "beta = phi = 0, pitch = alpha + gamma, the sink rate V sin(gamma) through the model's height-rate "
                 "terms (the steady lattice has none: symbols at gamma = 0 only).")


def fig8(data, path, reference_dir):
    plt = pyplot()
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.0))
    _series(axes, data["series"], "alpha_deg", ("CL_q", "Cm_q"), lambda s: _hlabel(s["h_over_c"]))
    _dress(axes, ("CL_q", "Cm_q"), "alpha [deg]", "fig8", reference_dir, "{} [per rad, q-hat = q c/V]")
    axes[0].plot([], [], "ko", mfc="none", label="steady lattice")
    axes[0].legend(fontsize=7)
    return _save(fig, path, "Fig. 8: rotational derivatives in ground effect",
                 "Level flight, beta = phi = 0, pitch rate about the moment point; lines: database model (central "
                 "differences in q-hat), symbols: steady lattice.")


def fig9(data, path, reference_dir):
    plt = pyplot()
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.0))
    axes[0].plot(data["alpha_deg"], data["CL_q"], "-", color="C0", label="CL_q, model")
    if data["solver"]:
        axes[0].plot([r["alpha_deg"] for r in data["solver"]], [r["CL_q"] for r in data["solver"]], "o", mfc="none",
                     color="C0", label="CL_q, steady lattice")
    axes[1].plot(data["alpha_deg"], data["CL_gamma"], "-", color="C1", label="CL_gamma")
    axes[1].plot(data["alpha_deg"], data["Cm_gamma"], "-", color="C2", label="Cm_gamma")
    _overlay(axes[0], reference_dir, "fig9a")
    _overlay(axes[1], reference_dir, "fig9b")
    for ax in axes:
        ax.set_xlabel("alpha [deg]")
        ax.set_ylabel("per rad")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    h = data["h_over_c"]
    note = "" if h == data["asked"] else f" (the database's lowest height; h/c {data['asked']:g} is below it)"
    return _save(fig, path, f"Fig. 9: derivatives at h/c {h:g}{note}",
                 "CL_q (q-hat = q c/V) and the flight-path derivatives at constant alpha (pitch alpha + gamma with "
                 "the sink rate); Kornev's ELA01 data are not reproduced here: a user's CSV overlays as crosses.")


def irodov(rows, path, reference_dir, trimmed=None):
    """Irodov's margin: the map over speed and height at the level trims (`irodov_map` rows) and, beside
    it, the alpha-5-deg curve (the angle of the paper's figures, and the design point of the vehicle
    before issue 29; not judged)."""
    plt = pyplot()
    from ..studies.vehicle import IRODOV_CHECK

    fig, axes = plt.subplots(1, 2 if trimmed else 1, figsize=(12.5 if trimmed else 6.5, 4.3), squeeze=False)
    axes = axes[0]
    if trimmed:
        ax = axes[0]
        ok = [r for r in trimmed if r.get("X_h_minus_X_alpha") is not None]
        if ok:
            x = np.array([r["speed"] for r in ok])
            y = np.array([r["h_over_c"] for r in ok])
            m = np.array([r["X_h_minus_X_alpha"] for r in ok])
            lim = max(float(np.max(np.abs(m))), 1e-6)
            sc = ax.scatter(x, y, c=m, cmap="RdBu", vmin=-lim, vmax=lim, s=60, marker="s", edgecolors="k",
                            linewidths=0.3)
            bad = m <= 0
            ax.scatter(x[bad], y[bad], marker="x", color="k", s=25, label="X_h - X_alpha <= 0")
            fig.colorbar(sc, ax=ax, label="X_h - X_alpha [chords]")
        no = [r for r in trimmed if "no_trim" in r]
        if no:
            ax.scatter([r["speed"] for r in no], [r["h_over_c"] for r in no], marker=".", color="0.6", s=12,
                       label="no level trim")
        lo, hi = IRODOV_CHECK["speeds"]
        ax.plot([lo, hi, hi, lo, lo], [min(r["h_over_c"] for r in trimmed), min(r["h_over_c"] for r in trimmed),
                                       IRODOV_CHECK["top_h_over_c"], IRODOV_CHECK["top_h_over_c"],
                                       min(r["h_over_c"] for r in trimmed)], "k--", lw=0.8, label="judged")
        ax.set_yscale("log")
        ax.set_xlabel("speed [m/s]")
        ax.set_ylabel("h/c")
        ax.set_title("at the level trim", fontsize=9)
        ax.legend(fontsize=7, loc="upper right")
    ax = axes[-1]
    h = [r["h_over_c"] for r in rows]
    ax.plot(h, [r["X_h_minus_X_alpha"] for r in rows], "o-", ms=3, label="X_h - X_alpha (model)")
    ax.axhline(0.0, color="k", lw=0.8)
    _overlay(ax, reference_dir, "irodov")
    ax.set_xscale("log")
    ax.set_xlabel("h/c")
    ax.set_ylabel("X_h - X_alpha [chords]")
    ax.set_title("alpha 5 deg (not judged: the vehicle flies at its trim)", fontsize=9)
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=7)
    return _save(fig, path, "Irodov's criterion of height stability",
                 "X_alpha = Cm_alpha/CL_alpha, X_h = Cm_h/CL_h (chords forward of the moment point), level flight; "
                 "height-stable where positive. Left: at the level trim of each speed and height (the check judges "
                 "the dashed box); right: at alpha 5 deg, the angle of the paper's figures (not where it flies).")


def control_derivatives(data, path):
    """Each lattice control's derivatives against height (per rad), eq. 27's constants dashed."""
    plt = pyplot()
    keys = ("CL", "CY", "Cl", "Cm", "Cn")
    fig, axes = plt.subplots(1, len(keys), figsize=(15, 3.8))
    for k, (name, rows) in enumerate(data["controls"].items()):
        col = COLOURS[k % len(COLOURS)]
        finite = [r for r in rows if math.isfinite(r["h_over_c"])]
        free = [r for r in rows if not math.isfinite(r["h_over_c"])]
        for ax, key in zip(axes, keys):
            ax.plot([r["h_over_c"] for r in finite], [r[key] for r in finite], "o-", ms=3, color=col, label=name)
            if free:
                ax.axhline(free[0][key], color=col, lw=0.8, ls=":")
            if name in data["eq27"]:
                ax.axhline(data["eq27"][name][key], color=col, lw=1.0, ls="--")
    for ax, key in zip(axes, keys):
        ax.set_xscale("log")
        ax.set_xlabel("h/c")
        ax.set_title(f"d{key}/d(delta) [1/rad]", fontsize=9)
        ax.grid(alpha=0.3, which="both")
    axes[0].legend(fontsize=7)
    return _save(fig, path, "Control derivatives against height",
                 "The database's control families (the lattice with the control's panels deflected, linearised), "
                 "level flight at the 40-m/s trim alpha; dotted: free air; dashed: the paper's eq. 27 (constant "
                 "in any situation). Moments about the c.g., body axes; CL, CY wind axes.")


def write_all(result, out_dir, reference_dir=None) -> list[Path]:
    """Every figure of a `vehicle_report` result into out_dir (the three-view from its database)."""
    from aerodb import store

    from ..studies.vehicle import database_lattice

    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    ds = store.load(result["database"])
    paths = [three_view(ds, database_lattice(ds), out_dir / "fig3_three_view.png")]
    data = result["figures_data"]
    for key, fn, name in (("Fig. 4", fig4, "fig4_lift_efficiency"), ("Fig. 5", fig5, "fig5_pitch"),
                          ("Fig. 6", fig6, "fig6_roll"), ("Fig. 7", fig7, "fig7_flight_path"),
                          ("Fig. 8", fig8, "fig8_rotary"), ("Fig. 9", fig9, "fig9_low_height")):
        paths.append(fn(data[key], out_dir / f"{name}.png", reference_dir))
    paths.append(irodov(result["irodov"], out_dir / "irodov.png", reference_dir, result.get("irodov_map")))
    if (result.get("control_derivatives") or {}).get("controls"):
        paths.append(control_derivatives(result["control_derivatives"], out_dir / "control_derivatives.png"))
    return paths
