"""The equations of motion and the level trim: on a textbook aircraft (analytic checks) and on a
coarse database of the reference vehicle."""

import dataclasses
import math
from pathlib import Path

import numpy as np
import pytest
from scipy.integrate import solve_ivp

import frames
from flightsim.dynamics import OMEGA_B, STATE_NAMES, U, V_B, Z_E, DatabaseAerodynamics, FlightModel, level_state
from flightsim.trim import TrimError, trim_level
from flightsim.vehicle import G0, load_vehicle

ROOT = Path(__file__).resolve().parents[2]
VEHICLE = load_vehicle(ROOT / "data" / "reference_vehicle.toml")


@dataclasses.dataclass
class Textbook:
    """Linear aircraft aerodynamics: CL = CL0 + CLa a + CLq q-hat, CD = CD0 + k CL^2,
    Cm = Cm0 + Cma a + Cmq q-hat (q-hat = q c / V), no lateral forces; zero = all off."""

    S: float = 16.0
    b: float = 6.8
    c_ref: float = 16.0 / 6.8
    CL0: float = 0.1
    CLa: float = 3.5
    CLq: float = 2.0
    CD0: float = 0.01
    k: float = 0.08
    Cm0: float = 0.02
    Cma: float = -0.7
    Cmq: float = -2.1
    Clp: float = -0.4
    Cnr: float = -0.1
    zero: bool = False

    def loads(self, v_b, omega_b, lambda_b, h_cg, rho):
        if self.zero:
            return np.zeros(3), np.zeros(3)
        V, a, b = frames.wind_angles(v_b)
        p, q, r = omega_b
        qh, ph, rh = q * self.c_ref / V, p * self.b / V, r * self.b / V
        cl = self.CL0 + self.CLa * a + self.CLq * qh
        cd = self.CD0 + self.k * cl * cl
        cm = self.Cm0 + self.Cma * a + self.Cmq * qh
        qs = 0.5 * rho * V * V * self.S
        ca, sa = math.cos(a), math.sin(a)
        f = qs * np.array([-cd * ca + cl * sa, 0.0, -cd * sa - cl * ca])
        m = qs * np.array([self.b * self.Clp * ph, self.c_ref * cm, self.b * self.Cnr * rh])
        return f, m


def test_level_trim_balances_to_round_off_and_lifts_the_weight():
    model = FlightModel(VEHICLE, Textbook())
    r = trim_level(model, 40.0, 1000.0)
    assert np.max(np.abs(r.fun)) < 1e-8 and r.success
    force, moment, ex = model.forces(r.state, r.controls)
    w = model.mass * G0
    assert np.max(np.abs(force)) < 1e-8 * w and np.max(np.abs(moment)) < 1e-8 * w * model.aero.c_ref
    # all but the weight (aerodynamics, elevator, thrust along x_B at alpha, viscous drag) hold it up
    # and add no horizontal force: in Earth axes (z down) they sum to (0, 0, -W)
    rest = frames.body_to_earth(r.theta, 0.0) @ (force - model.mass * G0 * frames.ground_normal(r.theta, 0.0))
    np.testing.assert_allclose(rest, [0.0, 0.0, -w], atol=1e-8 * w)
    # the elevator balances Cm0 + Cma alpha: Cm_aero + dCm/d delta_e delta_e (+ the quadratic terms: 0 here) = 0
    a = r.alpha
    assert r.coefficients["Cm_clean"] == pytest.approx(0.02 - 0.7 * a, abs=1e-9)
    assert r.coefficients["Cm_clean"] - 0.923 * r.controls[0] == pytest.approx(0.0, abs=1e-9)
    assert r.coefficients["Cm"] == pytest.approx(0.0, abs=1e-9)  # the moment that flies: none at a trim
    print(f"textbook trim at 40 m/s: alpha {math.degrees(a):.4f} deg, delta_e {math.degrees(r.controls[0]):.4f} deg, "
          f"throttle {r.controls[3]:.4f}")


def test_a_ballistic_arc_conserves_energy():
    """Aerodynamics, viscous drag and thrust off: the kinetic (translation and rotation) plus
    potential energy of a tumbling arc is constant to 1e-8 relative over 5 s."""
    veh = dataclasses.replace(VEHICLE, CD_f=0.0)
    model = FlightModel(veh, Textbook(zero=True))
    x0 = np.array([40.0, 2.0, 3.0, 0.3, -0.2, 0.1, 0.0, 0.0, -20.0, 0.1, 0.05, 0.0])
    u0 = (0.0, 0.0, 0.0, 0.0)

    def energy(x):
        return (0.5 * model.mass * x[V_B] @ x[V_B] + 0.5 * x[OMEGA_B] @ model.J @ x[OMEGA_B]
                + model.mass * G0 * (-x[Z_E]))

    sol = solve_ivp(lambda t, x: model.derivatives(x, u0), (0.0, 5.0), x0, rtol=1e-12, atol=1e-12, method="DOP853")
    e = np.array([energy(x) for x in sol.y.T])
    print(f"energy drift {np.max(np.abs(e / e[0] - 1)):.2e} over {sol.t.size} steps")
    assert np.max(np.abs(e / e[0] - 1)) < 1e-8
    assert sol.y[0].min() > 0  # u stayed positive: the thrust law never saw u = 0


def test_from_an_exact_trim_nothing_moves_for_10_s():
    model = FlightModel(VEHICLE, Textbook())
    r = trim_level(model, 40.0, 1000.0)
    sol = solve_ivp(lambda t, x: model.derivatives(x, r.controls), (0.0, 10.0), r.state, rtol=1e-11, atol=1e-11,
                    method="DOP853", dense_output=True)
    x10 = sol.y[:, -1]
    expected = r.state.copy()
    expected[6] += 10.0 * 40.0  # flying north at 40 m/s
    scale = np.array([40, 40, 40, 1, 1, 1, 400, 400, 400, 1, 1, 1], float)
    dev = np.abs(x10 - expected) / scale
    worst = int(np.argmax(dev))
    print(f"largest deviation after 10 s: {STATE_NAMES[worst]} {dev[worst]:.2e} (relative)")
    assert dev.max() < 1e-6


def test_thrust_needs_forward_speed():
    model = FlightModel(VEHICLE, Textbook())
    x = level_state(40.0, math.inf, 0.1)
    x[U] = -1.0
    with pytest.raises(ValueError, match="needs u > 0"):
        model.forces(x, (0.0, 0.0, 0.0, 0.5))


def test_the_vehicle_trims_in_level_flight_and_the_ground_lowers_alpha_and_power(vehicle_db):
    model = FlightModel(VEHICLE, DatabaseAerodynamics(vehicle_db, VEHICLE.cg))
    c = vehicle_db.c
    free = trim_level(model, 40.0, math.inf)
    near = trim_level(model, 40.0, 1.2 * c)
    for r in (free, near):
        print({k: round(v, 5) for k, v in r.as_dict().items() if k in ("alpha_deg", "delta_e_deg", "throttle", "CL")})
        assert np.max(np.abs(r.fun)) < 1e-8
        assert 0.0 < r.controls[3] < 1.0 and abs(r.controls[0]) < math.radians(25.0)
    assert near.alpha < free.alpha and near.controls[3] < free.controls[3]
    # below stall speed for the envelope: the iterate leaves the database's alpha range
    with pytest.raises(TrimError, match="alpha = .* outside the database's envelope"):
        trim_level(model, 25.0, math.inf)
    # more speed than power: 60 m/s with half Table 1's power (at full power the iterate leaves
    # the alpha range first near the top speed, 68 m/s)
    weak = FlightModel(dataclasses.replace(VEHICLE, max_power=0.5 * VEHICLE.max_power), model.aero)
    with pytest.raises(TrimError, match="more power than the engine has"):
        trim_level(weak, 60.0, math.inf)


def test_the_truly_banked_turn_balances_and_follows_the_turn_kinematics(vehicle, vehicle_db):
    """40 m/s, h/c 2, 2 deg/s (the roll envelope is +-10 deg): the eight balances to 1e-8, body rates
    zeta (-sin theta, cos theta sin phi, cos theta cos phi), a level path, the bank of a coordinated
    turn (tan phi = V zeta / g within 0.5 deg); with H = 0 (no attitude envelope) the paper's 5 deg/s
    with near-zero sideslip (below 0.5 deg; 0.32 deg on the shipped database, whose vehicle flies its
    lattice's rudder and ailerons; 0.10 deg before issue 29)."""
    from flightsim.trim import trim_turn

    c = vehicle_db.c
    zeta = math.radians(2.0)
    r = trim_turn(FlightModel(vehicle, DatabaseAerodynamics(vehicle_db, vehicle.cg)), 40.0, 2.0 * c, zeta)
    alpha, beta, phi, theta = r.x[:4]
    print({n: round(math.degrees(v) if n != "delta_T" else v, 4) for n, v in zip(r.names, r.x)})
    assert np.max(np.abs(r.fun)) < 1e-8
    np.testing.assert_allclose(r.state[OMEGA_B], zeta * np.array([-math.sin(theta), math.cos(theta) * math.sin(phi),
                                                               math.cos(theta) * math.cos(phi)]), atol=1e-15)
    assert abs(frames.ground_normal(theta, phi) @ r.state[V_B]) < 1e-8 * 40.0
    assert abs(phi - math.atan(40.0 * zeta / G0)) < math.radians(0.5)
    flat = trim_turn(FlightModel(vehicle, DatabaseAerodynamics(vehicle_db, vehicle.cg, attitude_effect=False)),
                     40.0, 2.0 * c, math.radians(5.0))
    print(f"H = 0, 5 deg/s: bank {math.degrees(flat.x[2]):.3f} deg, sideslip {math.degrees(flat.x[1]):.4f} deg")
    assert abs(flat.x[1]) < math.radians(0.5) and np.max(np.abs(flat.fun)) < 1e-8
    with pytest.raises(TrimError, match="phi = .* outside the database's envelope"):
        trim_turn(FlightModel(vehicle, DatabaseAerodynamics(vehicle_db, vehicle.cg)), 40.0, 2.0 * c, math.radians(5.0))


def test_the_flight_model_flies_the_edge_integration_of_the_shipped_vehicles_rounded_edges():
    """The reference vehicle's file gives every surface a rounded edge keeping its whole suction (no
    vortex lift), and its database keeps the edge integration only ([database] integrations: the
    file is only flown): the flight model flies it, says so, and a flight model of another
    integration is refused by name before any trim."""
    from conftest import DATA
    from flightsim.dynamics import DatabaseAerodynamics, flight_model

    fm = flight_model(DATA / "reference_vehicle.h5")
    assert fm.aero.integration == "edge" and fm.aero.model.integrations == ("edge",)
    assert {(v["edge"], v["suction_efficiency"]) for v in fm.aero.model.leading_edges.values()} == {("rounded", 1.0)}
    assert not fm.aero.model.has_vortex_lift and fm.aero.flown()["integration"] == "edge"
    assert trim_level(fm, 40.0, 2.0 * fm.aero.c_ref).success
    with pytest.raises(ValueError, match="keeps the edge integration.* not 'pressure_jump'"):
        DatabaseAerodynamics(fm.aero.model, fm.vehicle.cg, integration="pressure_jump")
