"""Time histories of the nonlinear model (scipy's solve_ivp), from a trim plus a perturbation.

`simulate(model, state0, controls, t_end, ...)` integrates `FlightModel.derivatives` with fixed
controls (or a function of time giving them) and returns an xarray Dataset over time: the 12
states (`flightsim.dynamics.STATE_NAMES`), the controls, V, alpha, beta, the c.g. height, the
clearance of the lowest lattice point (when the aerodynamics knows its lattice) and the
aerodynamic CL, CD, Cm. The integration stops at touchdown, the terminal event of the clearance
reaching zero (a database's clearance margin, where its envelope ends: "envelope" then):
`attrs["end"]` says "touchdown" with the time and the lattice point, "envelope"
(with the database's message) when the state leaves the database (the lowest height is an event
of its own, located exactly; another variable ends the run at the last step inside), or "t_end".
"""

from __future__ import annotations

import math

import numpy as np
import xarray as xr
from scipy.integrate import solve_ivp

import frames
from aerodb.errors import ContactError, EnvelopeError

from .dynamics import CONTROL_NAMES, STATE_NAMES, Z_E, FlightRangeError, unpack_state


class _Left(Exception):
    def __init__(self, t, exc):
        self.t, self.exc = t, exc


def simulate(model, state0, controls, t_end: float, rtol: float = 1e-9, atol: float = 1e-9,
             max_step: float = 0.2, n_out: int | None = None, method: str = "DOP853") -> xr.Dataset:
    """Integrate from state0 (12,) for t_end [s]; controls: (4,) or a function t -> (4,);
    n_out output times (default 20 per second). max_step [s]: the default 0.2 s is a sixth of the
    shortest period of the reference vehicle's modes (Dutch roll, 1.26 s), so that no event is
    stepped over; within rtol it changes a 60-s history by 1e-9 against 0.05 s, at a quarter of
    the derivative evaluations. See the module docstring."""
    x0 = np.asarray(state0, float)
    if x0.shape != (12,) or not np.all(np.isfinite(x0)):
        raise ValueError(f"the initial state must be 12 finite numbers ({', '.join(STATE_NAMES)}), got {state0!r}")
    if not (math.isfinite(t_end) and t_end > 0):
        raise ValueError(f"t_end must be finite and > 0 s, got {t_end!r}")
    s0 = unpack_state(x0)
    try:  # a state the model does not hold is refused before any integration
        model.check_range(s0.v_b, s0.omega_b)
    except FlightRangeError as exc:
        raise FlightRangeError(f"the initial state: {exc}") from None
    ctrl = controls if callable(controls) else (lambda t, c=np.asarray(controls, float): c)
    aero = model.aero
    has_clearance = hasattr(aero, "clearance")
    # the database's lowest height, an event of its own: a run down to it stops there exactly
    h_min = None
    margin = 0.0  # a database's least clearance: it holds no attitude nearer the ground
    if hasattr(aero, "model") and hasattr(aero, "height_point"):
        h_min = float(aero.model.envelope["h_over_c"][0]) * aero.model.c
        margin = float(getattr(aero.model, "clearance_margin", 0.0))

    def rhs(t, x):
        try:
            return model.derivatives(x, ctrl(t))
        except ContactError:  # a trial step probing below the ground: the event stops the run before
            return np.zeros_like(x)
        except FlightRangeError as exc:  # the path left the model's range: the run ends there
            raise _Left(t, exc) from None
        except EnvelopeError as exc:
            if exc.variable.startswith("clearance") and margin > 0.0:
                return np.zeros_like(x)  # as for contact: the clearance event ends the run before
            if exc.variable == "h/c" and h_min is not None:
                # a trial step below the lowest height: continue the forces from it (the event
                # below ends the run at the crossing)
                xc = x.copy()
                s = unpack_state(x)
                xc[Z_E] -= h_min - aero.height_point(s.h_cg, s.lambda_b) + 1e-9 * aero.model.c
                return model.derivatives(xc, ctrl(t))
            raise _Left(t, exc) from None

    def touchdown(t, x):
        s = unpack_state(x)
        return aero.clearance(s.h_cg, s.lambda_b)["clearance"] - margin

    def lowest_height(t, x):
        s = unpack_state(x)
        return aero.height_point(s.h_cg, s.lambda_b) - h_min

    touchdown.terminal, touchdown.direction = True, -1
    lowest_height.terminal, lowest_height.direction = True, -1
    events = ([touchdown] if has_clearance else []) + ([lowest_height] if h_min is not None else [])
    times = np.linspace(0.0, t_end, int(n_out or max(2, round(20 * t_end) + 1)))
    end, reason = "t_end", ""
    try:
        sol = solve_ivp(rhs, (0.0, t_end), x0, method=method, t_eval=times, rtol=rtol, atol=atol, max_step=max_step,
                        events=events or None)
        t, y = sol.t, sol.y
        if h_min is not None and sol.t_events[-1].size:
            end = "envelope"
            te, xe = float(sol.t_events[-1][0]), sol.y_events[-1][0]
            reason = (f"at t = {te:.4f} s the height point reaches the database's lowest height, h/c "
                      f"{h_min / aero.model.c:.6g} (outside the database's envelope below)")
            t, y = np.append(t, te), np.column_stack([y, xe])
        elif has_clearance and sol.t_events[0].size:
            te, xe = float(sol.t_events[0][0]), sol.y_events[0][0]
            se = unpack_state(xe)
            c = aero.clearance(se.h_cg, se.lambda_b)
            where = f"lattice point {c['index']} of surface {c['surface']!r} at {tuple(round(v, 4) for v in c['point'])} m"
            if margin > 0.0:
                end = "envelope"
                reason = (f"at t = {te:.4f} s {where} comes within the database's clearance margin, {margin:.4g} m, "
                          "of the ground (no attitude node was solved nearer)")
            else:
                end = "touchdown"
                reason = f"{where} touches the ground at t = {te:.4f} s"
            t, y = np.append(t, te), np.column_stack([y, xe])
    except _Left as left:
        end, reason = "envelope", f"at t = {left.t:.4f} s: {left.exc}"
        # what was flown: integrate again up to just before the first time a trial step left the
        # database (a trial step may probe beyond the path's own exit: shorten until none does)
        t_stop = left.t
        for attempt in range(20):
            try:
                t_stop = max(t_stop - 1e-6 * 4 ** attempt, 1e-9)
                sol = solve_ivp(rhs, (0.0, t_stop), x0, method=method, rtol=rtol, atol=atol, max_step=max_step,
                                t_eval=times[times < t_stop])
                break
            except _Left as again:
                t_stop = min(t_stop, again.t)
        else:
            raise RuntimeError(f"the run left the database near t = {left.t:.4f} s and could not be replayed up to it")
        t, y = sol.t, sol.y
    return _dataset(model, t, y, ctrl, end, reason)


def _dataset(model, t, y, ctrl, end, reason) -> xr.Dataset:
    u = np.array([ctrl(ti) for ti in t]).reshape(len(t), 4)
    aero = model.aero
    extra = {k: np.full(len(t), np.nan) for k in ("V", "alpha", "beta", "CL", "CD", "Cm", "clearance")}
    for k in range(len(t)):
        x = y[:, k]
        s = unpack_state(x)
        v, a, b = s.wind
        extra["V"][k], extra["alpha"][k], extra["beta"][k] = v, a, b
        try:
            _, _, ex = model.forces(x, u[k])
        except (ContactError, EnvelopeError):
            continue
        fa, qa = ex["aero"]
        qs = ex["q_dyn"] * aero.S
        wc = frames.wind_coefficients(fa, qa, a, b, qs, aero.b, aero.c_ref)
        extra["CL"][k], extra["CD"][k], extra["Cm"][k] = wc["CL"], wc["CD"], wc["Cm"]
        if hasattr(aero, "clearance"):
            extra["clearance"][k] = aero.clearance(s.h_cg, s.lambda_b)["clearance"]
    data = {n: ("time", y[i]) for i, n in enumerate(STATE_NAMES)}
    data.update({n: ("time", u[:, i]) for i, n in enumerate(CONTROL_NAMES)})
    data.update({k: ("time", v) for k, v in extra.items()})
    data["h_cg"] = ("time", -y[Z_E])
    ds = xr.Dataset(data, coords={"time": ("time", t, {"units": "s"})},
                    attrs={"end": end, "end_reason": reason, "state_order": ",".join(STATE_NAMES)})
    for n in ("u", "v", "w", "V"):
        ds[n].attrs["units"] = "m/s"
    for n in ("p", "q", "r"):
        ds[n].attrs["units"] = "rad/s"
    for n in ("x", "y", "z", "h_cg", "clearance"):
        ds[n].attrs["units"] = "m"
    for n in ("phi", "theta", "psi", "alpha", "beta", "delta_e", "delta_a", "delta_r"):
        ds[n].attrs["units"] = "rad"
    return ds
