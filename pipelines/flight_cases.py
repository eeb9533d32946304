"""Flight studies of a vehicle database on the command line: the figures of `wig trim` (the
paper's Figs. 10-12), `wig stability` (Fig. 13, the root locus against height) and `wig simulate`
(Figs. 14-15, time histories from a trim plus an initial rate), and the simulate case itself."""

from __future__ import annotations

import math

import numpy as np

from .reports.figures import save_png

COLOURS = ("C0", "C1", "C2", "C3", "C4", "C5", "C6")
#: the starting h/c of a time history "from free air" (the state needs a finite height)
FREE_AIR_H_OVER_C = 1000.0


def _plt():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _finish(fig, path, title, caption):
    plt = _plt()
    fig.suptitle(title, fontsize=10)
    fig.text(0.01, 0.005, caption, fontsize=7, ha="left", va="bottom")
    fig.tight_layout(rect=(0, 0.05, 1, 0.95))
    save_png(fig, path, title=title, caption=caption)
    plt.close(fig)
    return path


def database_flight_models(db_path) -> dict:
    """{attitude_effect: FlightModel} of a vehicle database (its flight data, the full model),
    with the attitude effect (True: H != 0, the paper's solid lines) and without (False)."""
    from aerodb import store
    from aerodb.model import Model
    from flightsim.dynamics import DatabaseAerodynamics, FlightModel
    from flightsim.vehicle import vehicle_from_database

    ds = store.load(db_path)
    model = Model.from_dataset(ds)
    vehicle = vehicle_from_database(ds)
    return {on: FlightModel(vehicle, DatabaseAerodynamics(model, vehicle.cg, attitude_effect=on)) for on in (True, False)}


def height_label(h) -> str:
    """"free air" or "h/c H" of a height (None or inf: free air)."""
    return "free air" if h is None or math.isinf(h) else f"h/c {h:g}"


def trim_rows(model, speeds, heights, turn_rate_deg=None) -> list[dict]:
    """The level trim (or, with turn_rate_deg, the truly banked turn) at every height (h/c of the
    c.g., inf: free air) and speed [m/s]: a row each with the unknowns in degrees, the throttle,
    CL, CD, Cm and the largest scaled residual, or the reason there is no trim ("error")."""
    from flightsim.trim import TrimError, trim_level, trim_turn

    c = model.aero.c_ref
    rows = []
    for h in heights:
        for v in speeds:
            row = {"speed": v, "h_over_c": None if math.isinf(h) else h}
            try:
                if turn_rate_deg:
                    r = trim_turn(model, v, h * c, math.radians(turn_rate_deg))
                    row.update({f"{n}_deg": math.degrees(x) for n, x in zip(r.names[:-1], r.x[:-1])})
                else:
                    r = trim_level(model, v, h * c)
                    row.update({"alpha_deg": math.degrees(r.state[10]), "delta_e_deg": math.degrees(r.controls[0])})
                row.update({"throttle": float(r.controls[3]), **r.coefficients, "residual": float(max(abs(r.fun)))})
            except TrimError as exc:
                row["error"] = exc.reason
            rows.append(row)
    return rows


def plot_trim(rows, path, turn_rate=None, title="", group=None):
    """Fig. 10 (level trim: alpha, delta_e, throttle vs V per height) or Fig. 12 (banked turn:
    alpha, beta, phi, theta, the three controls and the throttle vs V); group(row) -> the label of
    a row's line (default its height; Figs. 11 and 12 group by the attitude effect)."""
    plt = _plt()
    keys = (("alpha_deg", "alpha [deg]"), ("delta_e_deg", "delta_e [deg]"), ("throttle", "throttle")) \
        if turn_rate is None else (("alpha_deg", "alpha [deg]"), ("beta_deg", "beta [deg]"), ("phi_deg", "phi [deg]"),
                                   ("theta_deg", "theta [deg]"), ("delta_e_deg", "delta_e [deg]"),
                                   ("delta_a_deg", "delta_a [deg]"), ("delta_r_deg", "delta_r [deg]"),
                                   ("throttle", "throttle"))
    ncol = 3 if turn_rate is None else 4
    nrow = math.ceil(len(keys) / ncol)
    fig, axes = plt.subplots(nrow, ncol, figsize=(4.2 * ncol, 3.4 * nrow), squeeze=False)
    group = group or (lambda r: height_label(r["h_over_c"]))
    labels = list(dict.fromkeys(group(r) for r in rows))
    for k, lab in enumerate(labels):
        sel = [r for r in rows if group(r) == lab and "error" not in r]
        v = [r["speed"] for r in sel]
        for ax, (key, label) in zip(axes.flat, keys):
            ax.plot(v, [r[key] for r in sel], "o-", ms=3, color=COLOURS[k % len(COLOURS)], label=lab)
            ax.set_xlabel("V [m/s]")
            ax.set_ylabel(label)
            ax.grid(alpha=0.3)
    for ax in list(axes.flat)[len(keys):]:
        ax.axis("off")
    axes.flat[0].legend(fontsize=7)
    what = "level flight" if turn_rate is None else f"truly banked turn at {turn_rate:g} deg/s"
    return _finish(fig, path, title or f"Trim in {what}",
                   "Speeds without a trim (beyond the envelope, the power or the control limits) are left out: the "
                   "table says why; delta_e > 0 trailing edge down, delta_a > 0 right aileron down, delta_r > 0 "
                   "trailing edge left.")


def plot_root_locus(locus, path, title=""):
    """Fig. 13: the eigenvalues of the level trim against height, one line per tracked branch,
    its points shaded from the first height (light) to the last (dark), labelled with its name."""
    plt = _plt()
    fig, axes = plt.subplots(1, 2, figsize=(12, 4.6))
    for k, br in enumerate(locus["branches"]):
        col = COLOURS[k % len(COLOURS)]
        re = np.array([p["real"] for p in br["points"]])
        im = np.array([p["imag"] for p in br["points"]])
        names = sorted({p["name"] for p in br["points"]}, key=[p["name"] for p in br["points"]].index)
        for ax in axes:
            ax.plot(re, im, "-", color=col, lw=1, label=" -> ".join(names))
            ax.plot(re, -im, "-", color=col, lw=1)
            ax.scatter(re, im, c=np.linspace(0.3, 1.0, re.size), cmap="Greys", s=10, zorder=3)
            ax.plot(re[:1], im[:1], "o", mfc="none", color=col, ms=7)
            ax.plot(re[-1:], im[-1:], "s", color=col, ms=5)
    for ax in axes:
        ax.axvline(0.0, color="k", lw=0.8)
        ax.set_xlabel("real [1/s]")
        ax.set_ylabel("imaginary [rad/s]")
        ax.grid(alpha=0.3)
    axes[1].set_xlim(-0.5, 0.3)
    axes[1].set_ylim(-1.5, 1.5)
    axes[1].set_title("near the origin", fontsize=9)
    axes[0].legend(fontsize=7, loc="upper left")
    hs = locus["heights"]
    return _finish(fig, path, title or "Root locus against height",
                   f"Level trim at each of {len(hs)} heights, h/c {hs[0]:g} (open circle) to {hs[-1]:g} (square); "
                   "branches tracked by eigenvector correlation (names at each height from participation factors).")


def simulate_case(model, speed, h_over_c, t_end, rates=(0.0, 0.0, 0.0)):
    """A time history from the level trim at speed [m/s] and h/c of the c.g., with the body rates
    (p, q, r) [rad/s] added at t = 0 and the trim controls held (the paper's Figs. 14-15); free air
    (h/c inf) starts at h/c FREE_AIR_H_OVER_C."""
    from flightsim.simulate import simulate
    from flightsim.trim import trim_level

    # free air as a height of the state: far enough that the ground's influence is below 1e-6
    h = FREE_AIR_H_OVER_C if math.isinf(h_over_c) else h_over_c
    trim = trim_level(model, speed, h * model.aero.c_ref)
    x0 = trim.state.copy()
    x0[3:6] += np.asarray(rates, float)
    return trim, simulate(model, x0, trim.controls, t_end)


def history_row(label, ds) -> dict:
    """A time history (`flightsim.simulate` Dataset) as plain lists: the figure's and JSON's form."""
    return {"start": label, "end": ds.attrs["end"], "end_reason": ds.attrs.get("end_reason", ""),
            "time": ds["time"].values.tolist(),
            **{k: ds[k].values.tolist() for k in ("h_cg", "alpha", "beta", "phi", "theta", "p", "q", "r")}}


def plot_histories(rows, path, kind="pitch", title=""):
    """Figs. 14 (pitch: height change, alpha, theta, q) and 15 (roll: phi, beta, p, r) against
    time, one line per starting height; rows of `history_row`."""
    plt = _plt()
    keys = (("h_cg", "c.g. height change [m]"), ("alpha", "alpha [deg]"), ("theta", "theta [deg]"), ("q", "q [rad/s]")) \
        if kind == "pitch" else (("phi", "phi [deg]"), ("beta", "beta [deg]"), ("p", "p [rad/s]"), ("r", "r [rad/s]"))
    fig, axes = plt.subplots(1, 4, figsize=(15, 3.8))
    for k, row in enumerate(rows):
        for ax, (key, name) in zip(axes, keys):
            y = np.asarray(row[key], float)
            if key == "h_cg":
                y = y - y[0]
            if "deg" in name:
                y = np.degrees(y)
            ax.plot(row["time"], y, "-", color=COLOURS[k % len(COLOURS)], label=row["start"])
    for ax, (_, name) in zip(axes, keys):
        ax.set_xlabel("time [s]")
        ax.set_ylabel(name)
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=7)
    ends = "; ".join(f"{r['start']}: {r['end']}" for r in rows if r["end"] != "t_end")
    return _finish(fig, path, title or ("Pitch-rate disturbance" if kind == "pitch" else "Roll-rate disturbance"),
                   "From the level trim, controls held; " + (f"runs ended early: {ends}" if ends else "every run to t_end"))
