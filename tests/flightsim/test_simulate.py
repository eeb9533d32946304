"""Time histories: the linearisation predicts small perturbations; touchdown and envelope exits end a run."""

import math

import numpy as np
import pytest
import scipy.linalg as sla

import frames
from flightsim.dynamics import Q, STATE_NAMES, Z_E, DatabaseAerodynamics, FlightModel
from flightsim.simulate import simulate
from flightsim.stability import linearise
from flightsim.trim import trim_level


def test_the_linear_model_predicts_a_small_pitch_perturbation(vehicle, vehicle_db):
    """A pitch rate of 0.02 rad/s added to the level trim at 40 m/s, h/c 4: over 4 s (the short
    period and the start of the phugoid) the nonlinear w, q, theta and height follow expm(A t) dx0
    within 5% of their excursion."""
    fm = FlightModel(vehicle, DatabaseAerodynamics(vehicle_db, vehicle.cg))
    r = trim_level(fm, 40.0, 4.0 * vehicle_db.c)
    dx = np.zeros(12)
    dx[Q] = 0.02
    ds = simulate(fm, r.state + dx, r.controls, 4.0)
    assert ds.attrs["end"] == "t_end"
    a, _ = linearise(fm, r.state, r.controls)
    base = r.state[:, None] + np.outer(fm.derivatives(r.state, r.controls), ds.time.values)  # the trim flown on
    for name in ("w", "q", "theta", "z"):
        k = STATE_NAMES.index(name)
        lin = np.array([(sla.expm(a * t) @ dx)[k] for t in ds.time.values])
        non = ds[name].values - base[k]
        err = np.max(np.abs(non - lin)) / np.max(np.abs(lin))
        print(f"{name}: largest excursion {np.max(np.abs(lin)):.4g}, nonlinear - linear {100 * err:.2f}% of it")
        assert err < 0.05, name


class _Plank:
    """Textbook lift and moment, and a lattice of two points 1 m below the c.g. (for touchdown)."""

    S, b, c_ref = 16.0, 6.8, 16.0 / 6.8

    def loads(self, v_b, omega_b, lambda_b, h_cg, rho):
        v, a, _ = frames.wind_angles(v_b)
        qs = 0.5 * rho * v * v * self.S
        cl, cd, cm = 0.1 + 3.5 * a, 0.03, 0.02 - 0.7 * a - 2.0 * omega_b[1] * self.c_ref / v
        ca, sa = math.cos(a), math.sin(a)
        return qs * np.array([-cd * ca + cl * sa, 0.0, -cd * sa - cl * ca]), np.array([0.0, qs * self.c_ref * cm, 0.0])

    def clearance(self, h_cg, lam):
        pts = np.array([[1.0, 0.0, 1.0], [-1.0, 0.0, 1.0]])
        z = h_cg - pts @ lam
        k = int(np.argmin(z))
        return {"clearance": float(z[k]), "index": k, "point": pts[k].tolist(), "surface": "hull"}


def test_a_descent_ends_at_touchdown_naming_the_point(vehicle):
    fm = FlightModel(vehicle, _Plank())
    r = trim_level(fm, 40.0, 20.0)
    x0 = r.state.copy()
    x0[Z_E] = -3.0           # 3 m up
    x0[2] += 2.0           # sinking 2 m/s more
    ds = simulate(fm, x0, r.controls, 10.0)
    print(ds.attrs["end_reason"])
    assert ds.attrs["end"] == "touchdown" and "of surface 'hull'" in ds.attrs["end_reason"]
    assert abs(ds["clearance"].values[-1]) < 1e-6 and ds.time.values[-1] < 10.0
    assert np.all(ds["clearance"].values[:-1] > 0)


def test_leaving_the_database_ends_the_run_with_its_message(vehicle, vehicle_db):
    fm = FlightModel(vehicle, DatabaseAerodynamics(vehicle_db, vehicle.cg))
    r = trim_level(fm, 40.0, 1.3 * vehicle_db.c)
    x0 = r.state.copy()
    x0[Q] = -0.6  # a strong nose-down pitch rate: down through the lowest sampled height
    ds = simulate(fm, x0, r.controls, 10.0)
    print(ds.attrs["end_reason"])
    assert ds.attrs["end"] == "envelope" and "outside the database's envelope" in ds.attrs["end_reason"]
    assert ds.time.values[-1] < 10.0 and ds["h_cg"].values[0] == pytest.approx(1.3 * vehicle_db.c)
