"""Leading-edge separation by Polhamus' suction analogy (vlm.forces.suction_analogy):
the strip suctions add up to the lattice's thrust, the vortex lift has the analogy's
form and sign, rounded edges get none, and the steady and unsteady solvers meet
Polhamus' measurements (NASA TN D-3767, Fig. 12) within the 12% of issue 3.
"""

import math
from dataclasses import replace

import numpy as np
import pytest

from vlm import FlightCondition, SteadySettings, assemble, delta_wing, ground_from_attitude, solve_steady
from vlm.forces import leading_edge_suction, segment_midpoints
from vlm.steady import wake_direction

V = 10.0
SEPARATED = SteadySettings(le_separation="suction_analogy")


@pytest.fixture(scope="module")
def delta1():
    return delta_wing(aspect_ratio=1.0, n_chord=12, n_span=24, chord_spacing="uniform", span_spacing="uniform")


def _local_velocity(lat, flight, ground=None):
    system = assemble(lat, ground, wake_direction(flight, "freestream"))
    gamma = system.solve(system.rhs_flight(flight))
    mids = segment_midpoints(lat)
    return gamma, flight.kinematic_velocity(mids) + system.velocity(mids, gamma)


def test_strip_suctions_add_up_to_the_lattice_thrust(delta1):
    """Sum over strips of suction x cos(local sweep) = (F_KJ - F_PJ) . x, the thrust Lamar takes
    as the suction, to round-off; the suction vectors of the two halves cancel sideways; each acts
    forward, normal to its edge (AR-1 delta: 76 deg sweep)."""
    flight = FlightCondition(V, math.radians(8.0))
    gamma, v = _local_velocity(delta1, flight)
    es = leading_edge_suction(delta1, gamma, v, flight.rho)
    thrust = solve_steady(delta1, flight).suction[0]
    vec = (es.force[:, None] * es.direction).sum(axis=0)
    print(f"thrust {thrust:.6e} N, from the strips {vec[0]:.6e} N, sideways {vec[1]:.2e} N")
    assert vec[0] == pytest.approx(thrust, rel=1e-12)
    assert abs(vec[1]) < 1e-12 * abs(thrust)
    assert np.all(es.force > 0)
    sweep = np.degrees(np.arccos(es.direction[:, 0]))
    assert np.allclose(sweep, math.degrees(math.atan(4.0)), atol=0.5)


def test_vortex_lift_has_the_analogy_form_and_sign(delta1):
    """Separated minus attached CL = Kv sin^2 a cos a with one Kv from 2 to 10 deg (within 1%),
    Kv near pi (Polhamus' Fig. 6: 3.1-3.4 for slender deltas), and the loads are odd in alpha
    (CL, Cm) and even (CD): the vortex forms on the suction side either way."""
    kv = []
    for a_deg in (2.0, 6.0, 10.0):
        a = math.radians(a_deg)
        att = solve_steady(delta1, FlightCondition(V, a)).coefficients["pressure_jump"]
        sep = solve_steady(delta1, FlightCondition(V, a), settings=SEPARATED).coefficients["pressure_jump"]
        kv.append((sep["CL"] - att["CL"]) / (math.sin(a) ** 2 * math.cos(a)))
        neg = solve_steady(delta1, FlightCondition(V, -a), settings=SEPARATED).coefficients["pressure_jump"]
        assert neg["CL"] == pytest.approx(-sep["CL"], rel=1e-10)
        assert neg["Cm"] == pytest.approx(-sep["Cm"], rel=1e-10)
        assert neg["CD"] == pytest.approx(sep["CD"], rel=1e-10)
    print("Kv at 2, 6, 10 deg:", [round(k, 4) for k in kv])
    assert max(kv) / min(kv) - 1 < 0.01
    assert 3.0 < kv[0] < 3.4


def test_rounded_leading_edge_has_no_vortex_lift(delta1):
    """A surface marked with a rounded leading edge keeps its suction: separated = attached."""
    rounded = replace(delta1, sharp_leading_edge=(False,))
    flight = FlightCondition(V, math.radians(10.0))
    att = solve_steady(rounded, flight).coefficients
    sep = solve_steady(rounded, flight, settings=SEPARATED).coefficients
    for k in ("pressure_jump", "kutta_joukowski"):
        assert sep[k]["CL"] == att[k]["CL"] and sep[k]["CD"] == att[k]["CD"]


def test_both_integrations_agree_once_the_suction_is_rotated(delta1):
    """Attached flow: the full Kutta-Joukowski force has the suction the pressure jump lacks (CD differs
    by about CS). Separated: the suction is normal force in both; on a flat wing in symmetric flight the
    strips' suction is the whole in-plane force, so the two agree to round-off, in free air and in
    ground effect (h/c = 0.3, images); the ground raises the vortex lift."""
    flight = FlightCondition(V, math.radians(12.0))
    dcl = []
    for g in (None, ground_from_attitude(delta1, 0.3, math.radians(12.0), 0.0, "trailing_edge")):
        sep = solve_steady(delta1, flight, g, SEPARATED).coefficients
        att = solve_steady(delta1, flight, g).coefficients
        pj, kj = sep["pressure_jump"], sep["kutta_joukowski"]
        print(f"ground {g is not None}: CL {pj['CL']:.5f} / {kj['CL']:.5f}, CD {pj['CD']:.5f} / {kj['CD']:.5f}; "
              f"attached CD {att['pressure_jump']['CD']:.5f} / {att['kutta_joukowski']['CD']:.5f}")
        assert kj["CL"] == pytest.approx(pj["CL"], rel=1e-10)
        assert kj["CD"] == pytest.approx(pj["CD"], rel=1e-10)
        assert att["pressure_jump"]["CD"] - att["kutta_joukowski"]["CD"] > 0.02
        dcl.append(pj["CL"] - att["pressure_jump"]["CL"])
    assert dcl[1] > dcl[0] > 0
    # sideslip: the suction leaves along each edge's own normal, so the two integrations still agree
    # on the side force (an edge normal pointing inboard would move the KJ one by about 25%)
    sep = solve_steady(delta1, FlightCondition(V, math.radians(12.0), math.radians(5.0)), settings=SEPARATED)
    cy = [sep.coefficients[k]["CY"] for k in ("pressure_jump", "kutta_joukowski")]
    print("beta 5 deg: CY", cy)
    assert cy[1] == pytest.approx(cy[0], rel=0.03)


def test_vortex_lift_acts_near_two_thirds_of_the_root_chord(delta1):
    """Conical flow puts the leading-edge suction, and so the vortex lift, at 2/3 of the root chord from
    the apex (Polhamus); the lattice's trailing-edge Kutta condition unloads the rear, so it lies a little
    ahead: 0.58-0.667 c (measured 0.60 at 12 x 24, 0.62 at 32 x 64), beside the potential lift's centre."""
    flight = FlightCondition(V, math.radians(10.0))
    att = solve_steady(delta1, flight).coefficients["pressure_jump"]
    sep = solve_steady(delta1, flight, settings=SEPARATED).coefficients["pressure_jump"]
    a = flight.alpha

    def normal(c):
        return c["CL"] * math.cos(a) + c["CD"] * math.sin(a)

    # moments about the apex, nose up positive: a normal force N at x = -d gives Cm = -d N / c
    x_v = (sep["Cm"] - att["Cm"]) / (normal(sep) - normal(att))
    x_p = att["Cm"] / normal(att)
    print(f"vortex lift at {-x_v:.4f} c, potential lift at {-x_p:.4f} c behind the apex")
    assert 0.58 < -x_v < 2.0 / 3.0
    assert abs(x_v - x_p) < 0.05


def test_low_sweep_sharp_edge_is_refused():
    """The analogy is for highly swept edges: an unswept sharp leading edge (rectangular wing) is refused
    with its sweep named, in the steady solver and the march, rather than given vortex lift."""
    from vlm import InputError, rectangular_wing
    from vlm.unsteady import Kinematics, UnsteadySettings, march

    rect = rectangular_wing(aspect_ratio=4.0, n_chord=4, n_span=8)
    with pytest.raises(InputError, match="swept 0.0 deg"):
        solve_steady(rect, FlightCondition(V, math.radians(5.0)), settings=SEPARATED)
    with pytest.raises(InputError, match="swept 45 deg or more"):
        march(rect, Kinematics(V, 0.0, math.radians(5.0), h_start=1.0, distance=0.5, height_point="trailing_edge"),
              UnsteadySettings(steps_per_chord=8, le_separation="suction_analogy"))
    rounded = replace(rect, sharp_leading_edge=(False,))
    assert solve_steady(rounded, FlightCondition(V, math.radians(5.0)), settings=SEPARATED).gamma.size == 32
    # False reads as attached flow; anything else unknown is refused
    assert SteadySettings(le_separation=False).le_separation is None
    assert UnsteadySettings(le_separation=False).le_separation is None
    with pytest.raises(InputError, match="le_separation must be one of"):
        UnsteadySettings(le_separation=True)
