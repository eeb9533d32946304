"""Fly an exported aircraft (`flightsim.jsbsim_export`) in JSBSim: states, loads, trim, histories.

Needs the optional `jsbsim` package (pip install 'wig-aero[jsbsim]'). States and controls are
this project's (`flightsim.dynamics.STATE_NAMES`, SI, radians; controls delta_e, delta_a,
delta_r [rad] with eq. 27's signs and delta_T), converted to JSBSim's initial-condition and
command properties here, so that a caller compares like with like.

JSBSim's integration: Adams-Bashforth 4 for the rates and positions (its default mixes rectangular
Euler and AB2/AB3) at `DT` (1/240 s: a 10-s history changes by 1e-5 of its excursion against
1/480 s); the planet of the export is a non-rotating sphere of 3e8 m radius, gravity 9.80665 m/s^2 at the surface. What still differs from `flightsim.dynamics`: the
Earth's curvature over the flown distance (1e-6 rad per 300 m) and gravity's fall with height
(7e-9 per m).

Contents
--------
- `open_aircraft(root, name)`: an FGFDMExec of an exported aircraft, AB4 at `DT`.
- `set_state(fdm, state, controls, max_deflection)`, `set_controls(...)`, `state(fdm)`: our state and
  controls in JSBSim, and back.
- `aero_loads(fdm)`: JSBSim's aerodynamic force and moment; `trim_level(fdm, speed, h_cg)`: its own
  trim; `history(fdm, t_end)`: a time history with the commands held.
"""

from __future__ import annotations

import math
import os
from pathlib import Path

import numpy as np

from .dynamics import pack_state, unpack_state
from .jsbsim_export import FT, LBF

DT = 1.0 / 240.0
#: JSBSim's integrator code of Adams-Bashforth 4 (simulation/integrator/*)
_AB4 = 5


def open_aircraft(root, name: str, dt: float = DT, debug: int = 0):
    """A JSBSim FGFDMExec with the exported aircraft loaded (root: the export's folder)."""
    try:
        import jsbsim
    except ImportError as exc:  # pragma: no cover - the optional extra
        raise ImportError("flying the exported aircraft needs JSBSim: pip install 'wig-aero[jsbsim]'") from exc
    # JSBSim prints its banner in the constructor unless its environment says otherwise
    saved = os.environ.get("JSBSIM_DEBUG")
    os.environ["JSBSIM_DEBUG"] = str(debug)
    try:
        fdm = jsbsim.FGFDMExec(str(Path(root)), None)
    finally:
        if saved is None:
            os.environ.pop("JSBSIM_DEBUG")
        else:
            os.environ["JSBSIM_DEBUG"] = saved
    fdm.set_debug_level(debug)
    if not fdm.load_model(name):
        raise ValueError(f"JSBSim could not load aircraft {name!r} from {root}")
    fdm.set_dt(dt)
    for k in ("rate/rotational", "rate/translational", "position/rotational", "position/translational"):
        fdm[f"simulation/integrator/{k}"] = _AB4
    return fdm


def set_controls(fdm, controls, max_deflection: float):
    """Commands of (delta_e, delta_a, delta_r [rad], delta_T) (trims zeroed)."""
    de, da, dr, dt = (float(c) for c in controls)
    fdm["fcs/elevator-cmd-norm"] = de / max_deflection
    fdm["fcs/aileron-cmd-norm"] = -da / max_deflection
    fdm["fcs/rudder-cmd-norm"] = -dr / max_deflection
    for k in ("pitch", "roll", "yaw"):
        fdm[f"fcs/{k}-trim-cmd-norm"] = 0.0
    fdm["fcs/throttle-cmd-norm[0]"] = dt


def _place(fdm, h_cg):
    """The initial position: the c.g. h_cg [m] above the ground at latitude and longitude 0."""
    fdm["ic/lat-geod-rad"] = 0.0
    fdm["ic/long-gc-rad"] = 0.0
    fdm["ic/h-agl-ft"] = h_cg / FT


def set_state(fdm, state, controls=None, max_deflection: float = 1.0):
    """Initialise JSBSim at a 12-state (zero time: the models run once, nothing integrates), with
    the commands of controls (None: as they are, a trim's included)."""
    s = unpack_state(state)
    if controls is not None:
        set_controls(fdm, controls, max_deflection)
    _place(fdm, s.h_cg)
    # the attitude first: the body velocities are set in the body axes it defines
    fdm["ic/phi-rad"], fdm["ic/theta-rad"], fdm["ic/psi-true-rad"] = s.phi, s.theta, s.psi % (2 * math.pi)
    for k, v in zip("uvw", s.v_b):
        fdm[f"ic/{k}-fps"] = v / FT
    for k, v in zip("pqr", s.omega_b):
        fdm[f"ic/{k}-rad_sec"] = v
    fdm.run_ic()


def state(fdm) -> np.ndarray:
    """JSBSim's state as a 12-state (x, y of the c.g. from its distance travelled are not kept: 0)."""
    return pack_state([fdm[f"velocities/{k}-fps"] * FT for k in "uvw"],
                      [fdm[f"velocities/{k}-rad_sec"] for k in "pqr"], (0.0, 0.0, -fdm["position/h-agl-ft"] * FT),
                      fdm["attitude/phi-rad"], fdm["attitude/theta-rad"],
                      math.remainder(fdm["attitude/psi-rad"], 2 * math.pi))


def aero_loads(fdm) -> tuple[np.ndarray, np.ndarray]:
    """JSBSim's aerodynamic force [N] and moment about the c.g. [N m], body axes (the Lagrange
    model, the controls and the viscous drag)."""
    f = np.array([fdm[f"forces/fb{k}-aero-lbs"] for k in "xyz"]) * LBF
    q = np.array([fdm[f"moments/{k}-aero-lbsft"] for k in "lmn"]) * LBF * FT
    return f, q


def trim_level(fdm, speed: float, h_cg: float, alpha_guess: float = 0.2) -> dict:
    """JSBSim's own full trim in straight level flight at speed [m/s], c.g. height h_cg [m]:
    {"alpha", "delta_e" [rad], "throttle", "state" (12,)}; RuntimeError when it fails."""
    _place(fdm, h_cg)
    fdm["ic/psi-true-rad"] = 0.0
    fdm["ic/phi-rad"] = 0.0
    fdm["ic/vt-fps"] = speed / FT
    fdm["ic/beta-rad"] = 0.0
    fdm["ic/alpha-rad"] = alpha_guess
    fdm["ic/gamma-rad"] = 0.0  # last: it keeps alpha and sets theta (alpha keeps theta)
    for k in ("p", "q", "r"):
        fdm[f"ic/{k}-rad_sec"] = 0.0
    set_controls(fdm, (0.0, 0.0, 0.0, 0.5), 1.0)
    fdm.run_ic()
    try:
        fdm["simulation/do_simple_trim"] = 1
    except Exception as exc:  # jsbsim.TrimFailureError
        raise RuntimeError(f"JSBSim's trim failed at {speed:g} m/s, h_cg {h_cg:g} m: {exc}") from exc
    return {"alpha": fdm["aero/alpha-rad"], "delta_e": fdm["fcs/elevator-pos-rad"],
            "throttle": fdm["fcs/throttle-pos-norm[0]"], "state": state(fdm)}


def history(fdm, t_end: float, every: float = 0.05) -> dict:
    """Integrate from the current state for t_end [s] with the commands held: {"time", "h_cg",
    "alpha", "theta", "q", "phi", "beta", "p", "r"} sampled every `every` s."""
    dt = fdm.get_delta_t()
    n = int(round(t_end / dt))
    keep = max(1, int(round(every / dt)))
    rows = []
    t0 = fdm.get_sim_time()

    def sample():
        rows.append([fdm.get_sim_time() - t0, fdm["position/h-agl-ft"] * FT, fdm["aero/alpha-rad"],
                     fdm["attitude/theta-rad"], fdm["velocities/q-rad_sec"], fdm["attitude/phi-rad"],
                     fdm["aero/beta-rad"], fdm["velocities/p-rad_sec"], fdm["velocities/r-rad_sec"]])

    sample()
    for k in range(1, n + 1):
        fdm.run()
        if k % keep == 0:
            sample()
    a = np.array(rows)
    return {key: a[:, m] for m, key in enumerate(("time", "h_cg", "alpha", "theta", "q", "phi", "beta", "p", "r"))}


__all__ = ["open_aircraft", "set_state", "set_controls", "state", "aero_loads", "trim_level", "history", "DT"]
