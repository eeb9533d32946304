"""Validations of the steady lattice against experiments and textbook theory.

Each function computes its case from scratch, compares with the reference,
returns a table (plain dicts, JSON-ready) and optionally writes a figure.

- `polhamus_delta(...)`: flat sharp-edged deltas AR 0.5, 1, 2 against
  Polhamus (NASA TN D-3767, 1966, Fig. 12) with the suction analogy.
- `rotary_damping(...)`: roll and pitch damping of a rectangular wing against
  lifting-line theory with Jones' edge correction (`pipelines.theory`).
- `ground_induced_drag(...)`: induced drag in ground effect against
  Wieselsberger's factor.
- `le_separation_delta(...)`: the unsteady solver's leading-edge separation
  (suction analogy; or the experimental sheets) on the AR 1 and 2 deltas
  against the same Polhamus points.
"""

from __future__ import annotations

import csv
import math
from pathlib import Path

import numpy as np

from frames.files import replacing
from .reports.figures import save_png
from vlm import FlightCondition, delta_wing, ground_from_attitude, rectangular_wing, solve_steady

from .paths import data_dir
from .theory import lifting_line_rectangular, wieselsberger_factor

POLHAMUS_FILE = "validation/polhamus1966_delta_CL_oge.csv"


def read_polhamus(path: Path | None = None) -> dict[float, np.ndarray]:
    """Measured (alpha_deg, CL) per aspect ratio, without the digitizer's origin clicks."""
    path = path or data_dir() / POLHAMUS_FILE
    rows = [r for r in csv.reader(line for line in path.open() if not line.startswith("#"))]
    out: dict[float, list] = {}
    for ar, a, cl in (map(float, r) for r in rows[1:] if r):
        if abs(a) < 1e-6 and abs(cl) < 1e-6:
            continue
        out.setdefault(ar, []).append((a, cl))
    return {k: np.array(sorted(v)) for k, v in out.items()}


def analogy_CL(alpha, Kp: float, Kv: float):
    """Polhamus' suction analogy: CL = Kp sin a cos^2 a + Kv cos a sin^2 a (alpha [rad])."""
    a = np.asarray(alpha, float)
    return Kp * np.sin(a) * np.cos(a) ** 2 + Kv * np.cos(a) * np.sin(a) ** 2


def polhamus_constants(lattice, sweep: float, alpha_small: float, speed: float = 10.0) -> tuple[float, float]:
    """Polhamus' Kp and Kv of a delta lattice (leading-edge sweep [rad]) from one steady solve at a
    small alpha [rad]: Kp = CL / (sin a cos^2 a), Kv = C_T / (cos sweep sin^2 a)."""
    res = solve_steady(lattice, FlightCondition(speed, alpha_small))
    Kp = res.coefficients["pressure_jump"]["CL"] / (math.sin(alpha_small) * math.cos(alpha_small) ** 2)
    Kv = res.CS_suction / (math.cos(sweep) * math.sin(alpha_small) ** 2)
    return Kp, Kv


def polhamus_delta(aspect_ratios=(0.5, 1.0, 2.0), n_chord=16, n_span=32, alpha_small_deg=2.0,
                   alpha_range=(8.0, 15.0), figure: str | Path | None = None, speed=10.0) -> dict:
    """Kp, Kv of the attached-flow lattice and the analogy's CL against the measured points.

    Kp = CL / (sin a cos^2 a) and Kv = C_T / (cos Lambda sin^2 a) at a small
    alpha, C_T the lattice's leading-edge thrust (full Kutta-Joukowski minus
    pressure-jump force along body x; Lamar's way of taking the suction from a
    vortex lattice, Polhamus' analogy turns it into vortex lift).
    """
    data = read_polhamus()
    a_s = math.radians(alpha_small_deg)
    out = {"reference": "Polhamus, NASA TN D-3767 (1966), Fig. 12, experiments (digitized)",
           "lattice": {"n_chord": n_chord, "n_span": n_span, "spacing": "cosine"}, "wings": []}
    for ar in aspect_ratios:
        lat = delta_wing(aspect_ratio=ar, n_chord=n_chord, n_span=n_span)
        sweep = math.atan(4.0 / ar)
        Kp, Kv = polhamus_constants(lat, sweep, a_s, speed)
        pts = data[ar]
        sel = pts[(pts[:, 0] >= alpha_range[0]) & (pts[:, 0] <= alpha_range[1])]
        rows = []
        for a_deg, cl in sel:
            cl_an = float(analogy_CL(math.radians(a_deg), Kp, Kv))
            cl_att = float(Kp * math.sin(math.radians(a_deg)) * math.cos(math.radians(a_deg)) ** 2)
            rows.append({"alpha_deg": float(a_deg), "CL_measured": float(cl), "CL_analogy": cl_an,
                         "CL_attached": cl_att, "rel_error_analogy": cl_an / cl - 1})
        out["wings"].append({"aspect_ratio": ar, "sweep_deg": math.degrees(sweep), "Kp": Kp,
                             "Kp_slender": 0.5 * math.pi * ar, "Kp_over_slender": Kp / (0.5 * math.pi * ar),
                             "Kv": Kv, "points": rows})
        a_sweep = np.arange(0.0, 25.01, 2.5)
        cl_lattice = np.array([solve_steady(lat, FlightCondition(speed, math.radians(x))).coefficients[
            "pressure_jump"]["CL"] for x in a_sweep])
        out["wings"][-1]["lattice_curve"] = {"alpha_deg": a_sweep.tolist(), "CL": cl_lattice.tolist()}
    out["alpha_range_deg"] = list(alpha_range)
    if figure is not None:
        polhamus_figure(out, figure)
    return out


def polhamus_figure(out: dict, path) -> Path:
    """The figure of `polhamus_delta`'s result: per wing the attached lattice, Kp's line, the
    analogy with +-10%, the measured points (records `out["figure"]`)."""
    data = read_polhamus()
    curves = {w["aspect_ratio"]: (w["Kp"], w["Kv"], data[w["aspect_ratio"]], np.array(w["lattice_curve"]["alpha_deg"]),
                                  np.array(w["lattice_curve"]["CL"])) for w in out["wings"]}
    _polhamus_figure(curves, path, tuple(out["alpha_range_deg"]))
    out["figure"] = str(path)
    return Path(path)


def _polhamus_figure(curves, path, alpha_range):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, len(curves), figsize=(4.2 * len(curves), 4.0), sharey=False)
    a = np.linspace(0, 25, 101)
    ar_ = np.radians(a)
    for ax, (ar, (Kp, Kv, pts, a_sweep, cl_lattice)) in zip(np.atleast_1d(axes), curves.items()):
        ax.plot(a_sweep, cl_lattice, "bs--", ms=3, label="lattice, attached flow")
        ax.plot(a, Kp * np.sin(ar_) * np.cos(ar_) ** 2, "b:", lw=1, label=f"Kp sin a cos$^2$a (Kp={Kp:.3f})")
        ax.plot(a, analogy_CL(ar_, Kp, Kv), "r-", label=f"suction analogy (Kv={Kv:.3f})")
        ax.fill_between(a, 0.9 * analogy_CL(ar_, Kp, Kv), 1.1 * analogy_CL(ar_, Kp, Kv), color="r", alpha=0.1,
                        label="analogy $\\pm$10%")
        ax.plot(pts[:, 0], pts[:, 1], "ko", ms=4, label="Polhamus 1966 (exp.)")
        ax.axvspan(*alpha_range, color="0.9", zorder=0)
        ax.set_title(f"delta AR {ar:g}")
        ax.set_xlabel("alpha [deg]")
        ax.set_ylabel("CL")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7, loc="upper left")
    fig.suptitle("Flat sharp-edged deltas, free air: lattice, Polhamus analogy, experiment "
                 "(shaded: compared range)", fontsize=9)
    fig.tight_layout()
    save_png(fig, path)
    plt.close(fig)


def rotary_damping(aspect_ratio=6.0, n_chord=8, n_span=48, steps=(0.005, 0.01, 0.02), speed=10.0) -> dict:
    """Roll damping Cl_p (about the centre line) and pitch damping CL_q, Cm_q (about the
    leading edge) of a flat rectangular wing in free air, by central differences over
    several rate steps, with the lifting-line values beside them.

    Rates dimensionless as in the paper: p-hat = p b / V, q-hat = q c / V. Pitching
    about the leading edge, the 3/4-chord point sees an extra incidence 0.75 q-hat:
    lifting line gives CL_q = 0.75 CL_alpha and Cm_q = -0.75 * 0.25 CL_alpha + Cm_q,c/4,
    with Cm_q,c/4 = -pi / (8 E) (thin-airfoil camber moment of the linear normal
    wash, with the same edge factor E).
    """
    lat = rectangular_wing(aspect_ratio=aspect_ratio, chord=1.0, n_chord=n_chord, n_span=n_span)
    ref = lat.reference
    le = lat.reference_points["apex"]
    ref_le = ref.with_moment_point(le, "leading_edge")
    rows = []
    for st in steps:
        p = st * speed / ref.b
        q = st * speed / ref.c_ref
        cp = [solve_steady(lat, FlightCondition(speed, 0.0, rates=(s * p, 0, 0), rotation_centre=ref.moment_point))
              .coefficients["pressure_jump"]["Cl"] for s in (1, -1)]
        cq = [solve_steady(lat, FlightCondition(speed, 0.0, rates=(0, s * q, 0), rotation_centre=le),
                           reference=ref_le).coefficients["pressure_jump"] for s in (1, -1)]
        rows.append({"step": st, "Cl_p": (cp[0] - cp[1]) / (2 * st),
                     "CL_q": (cq[0]["CL"] - cq[1]["CL"]) / (2 * st),
                     "Cm_q": (cq[0]["Cm"] - cq[1]["Cm"]) / (2 * st)})
    cla = lifting_line_rectangular(aspect_ratio, "lift")
    e = 1 + 1 / aspect_ratio
    theory = {"CL_alpha": cla, "Cl_p": lifting_line_rectangular(aspect_ratio, "roll"),
              "CL_q": 0.75 * cla, "Cm_q": -0.75 * 0.25 * cla - math.pi / (8 * e)}
    return {"aspect_ratio": aspect_ratio, "lattice": {"n_chord": n_chord, "n_span": n_span},
            "rows": rows, "lifting_line": theory,
            "reference": "lifting line (Glauert) with Jones' edge-velocity correction, NACA Rep. 635"}


def ground_induced_drag(aspect_ratio=8.0, h_over_b=(0.1, 0.15, 0.2, 0.3, 0.4, 0.5), n_chord=6, n_span=48,
                        alpha_deg=2.0, speed=10.0) -> dict:
    """CDi(h)/CDi(inf) at equal CL of a rectangular wing (Trefftz plane, image included),
    h at the root quarter-chord point, level flight, against Wieselsberger's 1 - sigma."""
    lat = rectangular_wing(aspect_ratio=aspect_ratio, chord=1.0, n_chord=n_chord, n_span=n_span)
    a = math.radians(alpha_deg)
    flight = FlightCondition(speed, a)
    free = solve_steady(lat, flight)
    k_inf = free.trefftz_CDi() / free.coefficients["pressure_jump"]["CL"] ** 2
    rows = []
    for hb in h_over_b:
        r = solve_steady(lat, flight, ground_from_attitude(lat, hb * lat.reference.b, a, 0.0, "quarter_chord"))
        ratio = r.trefftz_CDi() / r.coefficients["pressure_jump"]["CL"] ** 2 / k_inf
        w = float(wieselsberger_factor(hb))
        rows.append({"h_over_b": hb, "CDi_ratio": ratio, "wieselsberger": w, "rel_error": ratio / w - 1})
    return {"aspect_ratio": aspect_ratio, "alpha_deg": alpha_deg, "rows": rows,
            "reference": "Wieselsberger (1922) / Prandtl: 1 - sigma, sigma = (1 - 1.32 h/b)/(1.05 + 7.4 h/b)"}


LE_CASES = ((1.0, (5.0, 10.0, 15.0, 20.0)), (2.0, (6.0, 9.0, 12.0, 15.0)))


def le_separation_delta(cases=LE_CASES, n_chord=16, n_span=32, chords=None, steps_per_chord=16.0,
                        tolerance=0.12, figure: str | Path | None = None, csv_path: str | Path | None = None,
                        progress=None, speed=1.0, model: str = "suction_analogy", free_wake: bool = True) -> dict:
    """Leading-edge separation of the unsteady solver against Polhamus' experiments.

    Each wing (flat delta, uniform n_chord x n_span lattice, free air) starts
    from its steady attached solution at constant alpha (the march's default)
    and travels `chords` root chords (default 2 for the analogy, 10 for the
    sheets) with the leading-edge model `model` of `vlm.unsteady.UnsteadySettings`:
    "suction_analogy" (Polhamus' vortex lift at every step) or "free_sheets"
    (EXPERIMENTAL: leading-edge sheets), with a free wake (the analogy also with the
    prescribed one: free_wake=False; the sheets always need the free wake). Its CL is the
    mean of the pressure-jump CL over the last chord travelled, with that chord's
    smallest and largest values (the step-to-step noise). The measured CL at that
    alpha is interpolated linearly between the digitized points of TN D-3767
    Fig. 12; beside it, the steady solution of the same lattice, attached and with
    the suction analogy (`SteadySettings.le_separation`), and Polhamus' closed
    form Kp sin a cos^2 a + Kv cos a sin^2 a with the Kp, Kv of the 16 x 32 cosine
    lattice (as `polhamus_delta`). `within_tolerance` is |CL / CL_measured - 1| <
    tolerance (issue 3 asks 12%). The CSV and the figure are written to a
    temporary file first, then renamed.

    Raises InputError for fewer than 1 chord, a non-integral steps_per_chord or an
    unknown model.
    """
    from vlm.errors import InputError
    from vlm.steady import SteadySettings
    from vlm.unsteady import LE_MODELS, Kinematics, UnsteadySettings, march

    if model not in [m for m in LE_MODELS if m]:
        raise InputError(f"le-separation validation: model must be one of "
                         f"{', '.join(repr(m) for m in LE_MODELS if m)}, got {model!r}")
    if chords is None:
        chords = 2.0 if model == "suction_analogy" else 10.0
    if not (math.isfinite(chords) and chords >= 1.0):
        raise InputError(f"le-separation validation: chords travelled must be finite and >= 1 (the CL is the "
                         f"mean over the last chord), got {chords!r}")
    if not (math.isfinite(steps_per_chord) and steps_per_chord >= 1 and float(steps_per_chord).is_integer()):
        raise InputError(f"le-separation validation: steps_per_chord must be a whole number >= 1, "
                         f"got {steps_per_chord!r}")

    data = read_polhamus()
    rows, constants, histories = [], [], []
    sheets = model == "free_sheets"
    settings = UnsteadySettings(steps_per_chord=steps_per_chord, free_wake=free_wake or sheets, le_separation=model,
                                ground=False)
    for ar, alphas in cases:
        lat = delta_wing(aspect_ratio=ar, n_chord=n_chord, n_span=n_span, chord_spacing="uniform",
                         span_spacing="uniform")
        sweep = math.atan(4.0 / ar)
        Kp, Kv = polhamus_constants(delta_wing(aspect_ratio=ar, n_chord=16, n_span=32), sweep, math.radians(2.0))
        pts = data[ar]
        for a_deg in alphas:
            a = math.radians(a_deg)
            kin = Kinematics(speed, 0.0, a, h_start=10.0 * lat.reference.c_ref,
                             distance=chords * lat.reference.c_ref, height_point="apex")
            res = march(lat, kin, settings)
            cl = np.array([r["CL"] for r in res.series])
            last = cl[-int(steps_per_chord):]
            measured = float(np.interp(a_deg, pts[:, 0], pts[:, 1]))
            attached = solve_steady(lat, FlightCondition(speed, a)).coefficients["pressure_jump"]["CL"]
            separated = solve_steady(lat, FlightCondition(speed, a), settings=SteadySettings(
                le_separation="suction_analogy")).coefficients["pressure_jump"]["CL"]
            row = {"aspect_ratio": ar, "alpha_deg": a_deg, "CL": float(last.mean()), "CL_min": float(last.min()),
                   "CL_max": float(last.max()), "CL_measured": measured, "rel_error": float(last.mean()) / measured - 1,
                   "CL_attached": float(attached), "CL_steady_analogy": float(separated),
                   "CL_analogy_closed_form": float(analogy_CL(a, Kp, Kv))}
            row["within_tolerance"] = bool(abs(row["rel_error"]) < tolerance)
            rows.append(row)
            histories.append({"aspect_ratio": ar, "alpha_deg": a_deg,
                              "chords": [r["t"] * speed / lat.reference.c_ref for r in res.series],
                              "CL": cl.tolist()})
            if progress:
                progress(row)
        constants.append({"aspect_ratio": ar, "Kp": Kp, "Kv": Kv})
    out = {"reference": "Polhamus, NASA TN D-3767 (1966), Fig. 12, experiments (digitized)",
           "model": model,
           "method": (f"unsteady lattice, {_LE_LABEL[model]}, {'free' if settings.free_wake else 'prescribed'} wake, "
                      f"from the steady attached solution, "
                      f"{chords:g} chords, {steps_per_chord:g} steps per chord; CL: mean over the last chord"),
           "lattice": {"n_chord": n_chord, "n_span": n_span, "spacing": "uniform"},
           "settings": ({"le_sheet_start": settings.le_sheet_start, "sheet_core": settings.sheet_core,
                         "wake_core_radius_over_c": settings.wake_core_radius_over_c} if sheets else
                        {"wake": "free" if settings.free_wake else "prescribed"}),
           "tolerance": tolerance, "rows": rows, "cl_history": histories, "polhamus_constants": constants,
           "worst_rel_error": max(abs(r["rel_error"]) for r in rows)}
    if csv_path is not None:
        with replacing(csv_path) as tmp, tmp.open("w", newline="") as f:
            w = csv.DictWriter(f, fieldnames=list(rows[0]))
            w.writeheader()
            w.writerows(rows)
        out["csv"] = str(csv_path)
    if figure is not None:
        le_separation_figure(out, figure)
    return out


def le_separation_figure(out: dict, path) -> Path:
    """The figure of `le_separation_delta`'s result: CL against alpha per wing (marches, steady
    lattice, closed form, measured points) and CL during each march (records `out["figure"]`)."""
    data = read_polhamus()
    curves = {c["aspect_ratio"]: (c["Kp"], c["Kv"], data[c["aspect_ratio"]]) for c in out["polhamus_constants"]}
    _le_separation_figure(out["rows"], curves, out["cl_history"], path, out["tolerance"], out["method"], out["model"])
    out["figure"] = str(path)
    return Path(path)


_LE_LABEL = {"suction_analogy": "suction analogy at every step", "free_sheets": "leading-edge sheets (EXPERIMENTAL)"}


def _le_separation_figure(rows, curves, histories, path, tolerance, method, model):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, grid = plt.subplots(2, len(curves), figsize=(4.6 * len(curves), 8.0), squeeze=False)
    axes = grid[0]
    a = np.linspace(0, 25, 101)
    ar_ = np.radians(a)
    for ax, (ar, (Kp, Kv, pts)) in zip(axes, curves.items()):
        mine = [r for r in rows if r["aspect_ratio"] == ar]
        x = np.array([r["alpha_deg"] for r in mine])
        y = np.array([r["CL"] for r in mine])
        err = np.array([[r["CL"] - r["CL_min"] for r in mine], [r["CL_max"] - r["CL"] for r in mine]])
        meas = np.array([r["CL_measured"] for r in mine])
        ax.fill_between(x, (1 - tolerance) * meas, (1 + tolerance) * meas, color="k", alpha=0.08,
                        label=f"measured $\\pm${100 * tolerance:g}%")
        ax.plot(pts[:, 0], pts[:, 1], "ko", ms=4, label="Polhamus 1966 (exp.)")
        ax.plot(a, analogy_CL(ar_, Kp, Kv), "r-", lw=1, label="Kp sin a cos$^2$a + Kv cos a sin$^2$a")
        ax.plot(x, [r["CL_attached"] for r in mine], "bs--", ms=3, label="steady lattice, attached")
        ax.plot(x, [r["CL_steady_analogy"] for r in mine], "r^", ms=5, mfc="none",
                label="steady lattice, suction analogy")
        ax.errorbar(x, y, yerr=err, fmt="gD-", ms=5, capsize=3,
                    label=f"unsteady lattice, {_LE_LABEL[model]} (last chord)")
        ax.set_title(f"delta AR {ar:g}")
        ax.set_xlabel("alpha [deg]")
        ax.set_ylabel("CL")
        ax.set_xlim(0, 25)
        ax.grid(alpha=0.3)
    handles, labels = axes[0].get_legend_handles_labels()
    # below: how each march got there (a settled value shows as a flat line in the last chord)
    for ax, ar in zip(grid[1], curves):
        mine = [(h, r) for h, r in zip(histories, rows) if h["aspect_ratio"] == ar]
        ax.axhspan(1 - tolerance, 1 + tolerance, color="k", alpha=0.08)
        for k, (h, r) in enumerate(mine):
            ax.plot(h["chords"], np.array(h["CL"]) / r["CL_measured"], color=f"C{k}", lw=1,
                    label=f"alpha {r['alpha_deg']:g} deg")
        ax.axhline(1.0, color="k", lw=0.8)
        ax.set_xlabel("chords travelled")
        ax.set_ylabel("CL / CL measured")
        ax.set_title(f"delta AR {ar:g}: CL during the march", fontsize=9)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7, loc="lower right")
    # the upper left of the first CL(alpha) panel is empty: the data rise to the upper right
    axes[0].legend(handles, labels, loc="upper left", fontsize=6.5)
    fig.suptitle("Leading-edge separation, flat deltas in free air\n" + method, fontsize=8)
    fig.tight_layout(h_pad=2.0)
    save_png(fig, path)
    plt.close(fig)


def render_le_separation(out: dict) -> str:
    """The text table of `le_separation_delta`."""
    lines = [out["reference"], out["method"],
             f"{'AR':>4} {'alpha':>6} {'CL':>8} {'min':>8} {'max':>8} {'measured':>9} {'error':>7} "
             f"{'steady':>8} {'attached':>9}"]
    for r in out["rows"]:
        lines.append(f"{r['aspect_ratio']:4g} {r['alpha_deg']:6g} {r['CL']:8.4f} {r['CL_min']:8.4f} "
                     f"{r['CL_max']:8.4f} {r['CL_measured']:9.4f} {100 * r['rel_error']:+6.1f}% "
                     f"{r['CL_steady_analogy']:8.4f} {r['CL_attached']:9.4f}")
    lines += ["steady: the steady lattice with the suction analogy; attached: the same without it",
              f"worst |error| {100 * out['worst_rel_error']:.1f}% (tolerance {100 * out['tolerance']:g}%)",
              f"table: {out.get('csv')}"]
    return "\n".join(lines)


def render_polhamus(out: dict) -> str:
    """The text of `polhamus_delta`."""
    lines = [out["reference"]]
    for w in out["wings"]:
        lines.append(f"AR {w['aspect_ratio']}: Kp {w['Kp']:.4f} (pi AR/2 = {w['Kp_slender']:.4f}), Kv {w['Kv']:.4f}")
        for p in w["points"]:
            lines.append(f"   alpha {p['alpha_deg']:6.2f}  CL exp {p['CL_measured']:.4f}  analogy "
                         f"{p['CL_analogy']:.4f}  ({100 * p['rel_error_analogy']:+5.1f}%)  attached "
                         f"{p['CL_attached']:.4f}")
    return "\n".join(lines)


def render_rotary_damping(out: dict) -> str:
    """The text of `rotary_damping`."""
    ll = out["lifting_line"]
    lines = [f"rectangular AR {out['aspect_ratio']}, {out['reference']}"]
    for r in out["rows"]:
        lines.append(f"  step {r['step']:.3f}: Cl_p {r['Cl_p']:.4f} (LL {ll['Cl_p']:.4f})  CL_q {r['CL_q']:.4f} "
                     f"(LL {ll['CL_q']:.4f})  Cm_q {r['Cm_q']:.4f} (LL {ll['Cm_q']:.4f})")
    return "\n".join(lines)


def render_ground_induced_drag(out: dict) -> str:
    """The text of `ground_induced_drag`."""
    lines = [f"rectangular AR {out['aspect_ratio']}: CDi(h)/CDi(inf) at equal CL; {out['reference']}"]
    for r in out["rows"]:
        lines.append(f"  h/b {r['h_over_b']:.2f}: lattice {r['CDi_ratio']:.4f}  Wieselsberger "
                     f"{r['wieselsberger']:.4f}  ({100 * r['rel_error']:+.1f}%)")
    return "\n".join(lines)
