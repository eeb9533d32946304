"""JSBSim as the independent check of our 6-DOF (`wig report jsbsim`): the database exported
(`flightsim.jsbsim_export`, density constant at the flight model's, like for like) and flown in
JSBSim against `flightsim`:

- loads: at random states inside the envelope, JSBSim's aerodynamic force and moment (after a
  zero-time initialisation) against `FlightModel.forces` (the Lagrange model, the control
  increments and the viscous drag), relative to q S and q S c_ref;
- trim: JSBSim's own full trim in level flight at 40 m/s, h/c 1 and 4, against `trim_level`;
- time history: from each code's trim, the pitch rate 0.8 rad/s added and 10 s integrated
  (JSBSim: Adams-Bashforth 4 at 1/240 s; ours: DOP853 at rtol 1e-9), height and alpha compared
  relative to their excursion, and a figure overlaying the two.

Contents
--------
- `TOLERANCES`: the criteria of the checks; `SPEED`, `HEIGHTS`, `PITCH_RATE`, `HISTORY_TIME`,
  `N_STATES`: the cases.
- `jsbsim_report(db_path, out_dir, progress, histories)`: export and compare, a `CaseResult`.
- `jsbsim_checks(result)`: its checks, of `loads_checks`, `trim_checks`, `history_checks`.
- `random_states(fm, n, seed)`, `aero_loads(fm, x, controls)`, `compare_loads`, `compare_trim`,
  `compare_history`: the pieces (the tests use them).

Its figure and text: `pipelines.reports.jsbsim`.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from flightsim.dynamics import Q, flight_model

from ..progress import run_steps
from ..results import CaseResult, Check
from ..studies.flight import history_row, simulate_case

SPEED = 40.0
HEIGHTS = (1.0, 4.0)
PITCH_RATE, HISTORY_TIME = 0.8, 10.0
N_STATES = 50
#: the issue's tolerances: loads 0.5% of q S (q S c_ref); trim alpha 0.05 deg, elevator 0.1 deg,
#: throttle 1% (relative); histories 1% of the height's and alpha's excursion
TOLERANCES = {"loads": 5e-3, "alpha_deg": 0.05, "delta_e_deg": 0.1, "throttle": 0.01, "history": 0.01}


def random_states(fm, n: int = N_STATES, seed: int = 1):
    """n (state, controls) inside the database's envelope and clear of the ground: speed 25-70 m/s,
    alpha, beta, pitch and roll across the envelope, h/c 0.3-60 (log-uniform), rates of 0.3 rad/s
    (normal), deflections within 20 deg, throttle 0-1. States the model refuses are redrawn."""
    import frames
    from aerodb.errors import ContactError, EnvelopeError

    env = fm.aero.model.envelope
    rng = np.random.default_rng(seed)
    out = []
    while len(out) < n:
        lo = lambda key: math.radians(env[key][0] + 0.5)  # noqa: E731 - half a degree inside
        hi = lambda key: math.radians(env[key][1] - 0.5)  # noqa: E731
        speed = rng.uniform(25.0, 70.0)
        alpha, beta = rng.uniform(lo("alpha_deg"), hi("alpha_deg")), rng.uniform(lo("beta_deg"), hi("beta_deg"))
        theta, phi = rng.uniform(lo("theta_deg"), hi("theta_deg")), rng.uniform(lo("phi_deg"), hi("phi_deg"))
        h = math.exp(rng.uniform(math.log(0.3), math.log(60.0))) * fm.aero.c_ref
        x = np.array([*frames.body_velocity(speed, alpha, beta), *rng.normal(0.0, 0.3, 3), 0.0, 0.0, -h, phi, theta,
                      rng.uniform(-math.pi, math.pi)])
        controls = np.array([*np.radians(rng.uniform(-20.0, 20.0, 3)), rng.uniform(0.0, 1.0)])
        try:
            fm.forces(x, controls)
        except (EnvelopeError, ContactError):
            continue
        out.append((x, controls))
    return out


def aero_loads(fm, x, controls):
    """Our aerodynamic force [N] and moment about the c.g. [N m] of a state: everything but the
    thrust and the weight (what JSBSim calls aerodynamic: the model, controls, viscous drag)."""
    force, moment, extra = fm.forces(x, controls)
    return force - extra["thrust"] - extra["weight"], moment


def compare_loads(fm, fdm, states) -> dict:
    """Largest differences of JSBSim's aerodynamic loads from ours over the states, relative to
    q S and q S c_ref."""
    from flightsim import jsbsim_run as jr

    df, dq = [], []
    for x, controls in states:
        f, q = aero_loads(fm, x, controls)
        jr.set_state(fdm, x, controls, fm.vehicle.controls.max_deflection)
        fj, qj = jr.aero_loads(fdm)
        qs = 0.5 * fm.rho * float(x[0:3] @ x[0:3]) * fm.aero.S
        df.append(np.max(np.abs(fj - f)) / qs)
        dq.append(np.max(np.abs(qj - q)) / (qs * fm.aero.c_ref))
    return {"states": len(states), "max_force_over_qS": float(max(df)), "max_moment_over_qSc": float(max(dq)),
            "median_force_over_qS": float(np.median(df))}


def compare_trim(fm, fdm, h_over_c) -> dict:
    """JSBSim's full trim and ours in level flight at SPEED, h/c of the c.g."""
    from flightsim import jsbsim_run as jr
    from flightsim.trim import trim_level

    ours = trim_level(fm, SPEED, h_over_c * fm.aero.c_ref)
    js = jr.trim_level(fdm, SPEED, h_over_c * fm.aero.c_ref, alpha_guess=ours.alpha)
    row = {"h_over_c": h_over_c, "speed": SPEED,
           "alpha_deg": [math.degrees(ours.alpha), math.degrees(js["alpha"])],
           "delta_e_deg": [math.degrees(ours.controls[0]), math.degrees(js["delta_e"])],
           "throttle": [float(ours.controls[3]), float(js["throttle"])]}
    row["differences"] = {"alpha_deg": row["alpha_deg"][1] - row["alpha_deg"][0],
                          "delta_e_deg": row["delta_e_deg"][1] - row["delta_e_deg"][0],
                          "throttle_relative": row["throttle"][1] / row["throttle"][0] - 1.0}
    return row, ours, js


def compare_history(fm, fdm, h_over_c) -> dict:
    """From each code's trim, PITCH_RATE added and HISTORY_TIME integrated by both."""
    from flightsim import jsbsim_run as jr

    row, _, js = compare_trim(fm, fdm, h_over_c)
    _, ds = simulate_case(fm, SPEED, h_over_c, HISTORY_TIME, (0.0, PITCH_RATE, 0.0))
    x = js["state"].copy()
    x[Q] += PITCH_RATE
    jr.set_state(fdm, x)
    js_h = jr.history(fdm, HISTORY_TIME)
    ours = history_row(f"h0/c {h_over_c:g}", ds)
    t = np.asarray(ours["time"])
    diff = {}
    for key in ("h_cg", "alpha"):
        a = np.asarray(ours[key])
        b = np.interp(t, js_h["time"], js_h[key])
        diff[key] = {"excursion": float(np.max(np.abs(a - a[0]))), "max_difference": float(np.max(np.abs(a - b)))}
        diff[key]["relative"] = diff[key]["max_difference"] / diff[key]["excursion"]
    return {"h_over_c": h_over_c, "ours": ours, "end": ds.attrs["end"],
            "jsbsim": {k: v.tolist() for k, v in js_h.items()}, "differences": diff}


def jsbsim_report(db_path, out_dir, progress=None, histories: bool = True) -> CaseResult:
    """Export, then the loads, trims and (histories=True) histories compared (see the module)."""
    from flightsim import jsbsim_run as jr
    from flightsim.jsbsim_export import export_jsbsim

    # the attitude effect on, no added-mass inertia: JSBSim's rigid body has none
    fm = flight_model(db_path)
    model = fm.aero.model
    root = Path(out_dir) / "jsbsim"
    state = {}

    def export():
        info = export_jsbsim(db_path, root, density=fm.rho)
        state["fdm"] = jr.open_aircraft(root, info["name"])
        return info

    steps = [("export", export),
             ("loads", lambda: compare_loads(fm, state["fdm"], random_states(fm))),
             ("trims", lambda: [compare_trim(fm, state["fdm"], h)[0] for h in HEIGHTS]),
             ("histories", lambda: [compare_history(fm, state["fdm"], h) for h in HEIGHTS] if histories else [])]
    parts = run_steps(steps, progress)
    result = {"database": str(db_path), "vehicle": model.name, "export": parts["export"], "loads": parts["loads"],
              "trims": parts["trims"], "histories": parts["histories"], "tolerances": TOLERANCES}
    return CaseResult(result, jsbsim_checks(result))


def jsbsim_checks(result) -> list[Check]:
    """Each comparison against its tolerance (`TOLERANCES`): the loads (force and moment), each
    trim's alpha, elevator and throttle, each history's height and alpha."""
    return (loads_checks(result["loads"]) + [c for r in result["trims"] for c in trim_checks(r)]
            + [c for r in result["histories"] for c in history_checks(r)])


_SOURCE = "JSBSim 1.3"


def loads_checks(ld: dict) -> list[Check]:
    """The aerodynamic loads of `compare_loads` within TOLERANCES["loads"] of q S (q S c_ref)."""
    return [Check.below(f"JSBSim: aerodynamic loads at {ld['states']} random states",
                        max(ld["max_force_over_qS"], ld["max_moment_over_qSc"]), TOLERANCES["loads"], unit="%",
                        source=_SOURCE,
                        shown=f"force {ld['max_force_over_qS']:.1e} qS, moment {ld['max_moment_over_qSc']:.1e} qSc",
                        why="largest difference of the force over q S and of the moment over q S c_ref")]


def trim_checks(r: dict) -> list[Check]:
    """A trim of `compare_trim`: alpha, elevator and throttle within their TOLERANCES."""
    t, d = TOLERANCES, r["differences"]
    where = f"JSBSim: its own level trim at {r['speed']:g} m/s, h/c {r['h_over_c']:g}"
    return [Check.below(f"{where}, alpha", abs(d["alpha_deg"]), t["alpha_deg"], unit="deg", source=_SOURCE,
                        reference=r["alpha_deg"][0], shown=f"{d['alpha_deg']:+.1e} deg"),
            Check.below(f"{where}, elevator", abs(d["delta_e_deg"]), t["delta_e_deg"], unit="deg", source=_SOURCE,
                        reference=r["delta_e_deg"][0], shown=f"{d['delta_e_deg']:+.1e} deg"),
            Check.below(f"{where}, throttle", abs(d["throttle_relative"]), t["throttle"], unit="%", source=_SOURCE,
                        reference=r["throttle"][0], shown=f"{100 * d['throttle_relative']:+.3f}%")]


def history_checks(r: dict) -> list[Check]:
    """A history of `compare_history`: height and alpha within TOLERANCES["history"] of their
    excursion."""
    d = r["differences"]
    return [Check.below(f"JSBSim: {HISTORY_TIME:g} s after {PITCH_RATE:g} rad/s pitch rate from h0/c "
                        f"{r['h_over_c']:g}", max(v["relative"] for v in d.values()), TOLERANCES["history"], unit="%",
                        source=_SOURCE, shown=f"height {100 * d['h_cg']['relative']:.2f}%, alpha "
                                             f"{100 * d['alpha']['relative']:.2f}% of the excursion",
                        why="largest difference over the run, relative to the excursion")]
