"""Steady solver: superposition, free-air limit, ground trend, symmetry, convergence, identities."""

import math

import numpy as np
import pytest

from conftest import ALPHA10
from vlm import FlightCondition, SteadySettings, assemble, delta_wing, ground_from_attitude, solve_steady
from vlm.steady import wake_direction

V = 10.0


def test_superposition_of_unit_problems(delta16):
    """Ring strengths of a flight condition = nu-weighted sum of the six unit problems (same wake)."""
    lat = delta16
    centre = np.array([-0.6, 0.0, 0.05])
    flight = FlightCondition(V, math.radians(7.0), math.radians(3.0), (0.4, -0.7, 0.25), tuple(centre))
    g = ground_from_attitude(lat, 0.4, math.radians(6.0), math.radians(4.0), "trailing_edge")
    system = assemble(lat, g, wake_direction(flight, "freestream"))
    gamma = system.solve(system.rhs_flight(flight))
    units = system.solve(system.rhs_unit(centre))
    combined = units @ flight.nu
    err = np.max(np.abs(combined - gamma)) / np.max(np.abs(gamma))
    print("superposition rel. error", err)
    assert err < 1e-12


def test_free_air_limit_and_ground_trend(delta16):
    """h/c = 100 is free air to 0.1%; CL grows monotonically as h/c falls from 4 to 0.1."""
    lat = delta16
    flight = FlightCondition(V, ALPHA10)
    free = solve_steady(lat, flight).coefficients["pressure_jump"]
    far = solve_steady(lat, flight, ground_from_attitude(lat, 100.0, ALPHA10, 0.0, "trailing_edge")).coefficients["pressure_jump"]
    for k in ("CL", "CD", "Cm"):
        print(k, "free", free[k], "h/c=100", far[k])
        assert far[k] == pytest.approx(free[k], rel=1e-3)
        assert far[k] != free[k]
    hs = [4.0, 2.0, 1.0, 0.7, 0.5, 0.35, 0.25, 0.15, 0.1]
    cl = [solve_steady(lat, flight, ground_from_attitude(lat, h, ALPHA10, 0.0, "trailing_edge")).coefficients["pressure_jump"]["CL"]
          for h in hs]
    print("h/c", hs, "\nCL ", np.round(cl, 5))
    assert np.all(np.diff(cl) > 0)
    assert cl[0] > free["CL"]


def test_lattice_convergence(capsys):
    """CL of the AR-1.456 delta at alpha 10 deg changes by less than 1% from 16x32 to 32x64."""
    flight = FlightCondition(V, ALPHA10)
    seq = {}
    for nc, ns in ((8, 16), (16, 32), (32, 64)):
        seq[(nc, ns)] = solve_steady(delta_wing(aspect_ratio=1.456, n_chord=nc, n_span=ns),
                                     flight).coefficients["pressure_jump"]["CL"]
    with capsys.disabled():
        print("\nCL vs lattice (AR 1.456 delta, alpha 10 deg, cosine):",
              ", ".join(f"{a}x{b}: {v:.5f}" for (a, b), v in seq.items()))
    change = abs(seq[(32, 64)] / seq[(16, 32)] - 1)
    assert change < 0.01
    assert abs(seq[(16, 32)] / seq[(8, 16)] - 1) > change  # the sequence converges


def _lateral(res, key="pressure_jump"):
    c = res.coefficients[key]
    return np.array([c["CY"], c["Cl"], c["Cn"]]), c["CL"]


@pytest.mark.parametrize("key", ["pressure_jump", "kutta_joukowski"])
def test_symmetry(delta16, key):
    """beta = phi = p = r = 0: no lateral force or moment; flipping beta and phi flips them."""
    lat = delta16
    sym = solve_steady(lat, FlightCondition(V, ALPHA10, 0.0, (0.0, 0.3, 0.0)),
                       ground_from_attitude(lat, 0.3, ALPHA10, 0.0, "trailing_edge"))
    lat_c, cl = _lateral(sym, key)
    print("symmetric lateral", lat_c, "CL", cl)
    assert np.all(np.abs(lat_c) < 1e-12 * abs(cl))
    res = []
    for s in (1, -1):
        r = solve_steady(lat, FlightCondition(V, ALPHA10, s * math.radians(4.0)),
                         ground_from_attitude(lat, 0.3, ALPHA10, s * math.radians(3.0), "trailing_edge"))
        res.append(_lateral(r, key))
    (plus, clp), (minus, clm) = res
    print("beta, phi = +4, +3 deg:", plus, " -4, -3 deg:", minus)
    # a flat wing's normal force has no yawing moment; the suction in the full KJ vector does
    expected = slice(0, 3) if key == "kutta_joukowski" else slice(0, 2)
    assert np.all(np.abs(plus[expected]) > 1e-4 * abs(clp))
    assert np.max(np.abs(plus + minus)) < 1e-12 * abs(clp)
    assert clp == pytest.approx(clm, rel=1e-12)


def test_linearised_force_is_normal_for_a_flat_wing(delta16):
    """Pressure-jump force of a flat wing is normal to it: CD = CL tan(alpha), no suction."""
    r = solve_steady(delta16, FlightCondition(V, ALPHA10), ground_from_attitude(delta16, 0.5, ALPHA10, 0.0, "trailing_edge"))
    c = r.coefficients["pressure_jump"]
    assert c["CD"] == pytest.approx(c["CL"] * math.tan(ALPHA10), rel=1e-12)
    assert abs(c["Cx"]) < 1e-12 * abs(c["Cz"])
    # the full Kutta-Joukowski vector carries the suction: a forward (thrust) component
    assert r.CS_suction > 0.05 * c["CL"] * math.tan(ALPHA10)


def test_free_air_induced_drag_of_full_kj_matches_trefftz(delta16):
    """Full-KJ drag and Trefftz-plane induced drag agree in free air (both include suction)."""
    r = solve_steady(delta16, FlightCondition(V, math.radians(4.0)))
    cd_kj = r.coefficients["kutta_joukowski"]["CD"]
    print("CD (full KJ)", cd_kj, "CDi Trefftz", r.trefftz_CDi())
    assert r.trefftz_CDi() == pytest.approx(cd_kj, rel=0.03)


def test_wake_meets_ground_and_is_truncated(delta16):
    """A body-x wake at positive pitch runs into the ground: it ends on the plane."""
    lat = delta16
    g = ground_from_attitude(lat, 0.2, ALPHA10, 0.0, "trailing_edge")
    r = solve_steady(lat, FlightCondition(V, ALPHA10), g, SteadySettings(wake_direction="body_x"))
    assert r.wake.truncated
    far = r.wake.corners[:, 2:]
    assert np.max(np.abs(g.heights(far))) < 1e-12
    level = solve_steady(lat, FlightCondition(V, ALPHA10), g)
    assert not level.wake.truncated


def test_bilinear_integration_is_the_loop_of_single_integrations(delta8):
    """integrate_rings_bilinear equals integrate_rings for every (strength, velocity) pair to
    round-off, both integrations, force and moment (a wrong shed mask or moment arm fails it)."""
    from vlm.forces import integrate_rings, integrate_rings_bilinear, segment_midpoints

    rng = np.random.default_rng(3)
    lat = delta8
    n_seg = segment_midpoints(lat).shape[0]
    gammas = rng.normal(size=(lat.n_rings, 3))
    vels = rng.normal(size=(2, n_seg, 3))
    point = np.array([0.3, -0.1, 0.05])
    bil = integrate_rings_bilinear(lat, gammas, vels, 1.2, point)
    for a in range(3):
        for k in range(2):
            pj, kj = integrate_rings(lat, gammas[:, a], vels[k], 1.2, point)
            for got, want in ((bil["pj_force"][a, k], pj.force), (bil["pj_moment"][a, k], pj.moment),
                              (bil["kj_force"][a, k], kj.force), (bil["kj_moment"][a, k], kj.moment)):
                assert np.allclose(got, want, rtol=1e-12, atol=1e-12 * np.abs(want).max())


def test_induced_velocity_by_grids_equals_ring_by_ring():
    """The steady system's induced velocity (the lattice and its image as grids of unique segments with
    the net strengths of their rings, the wake ring by ring) equals the ring-by-ring sum of every ring
    and image, at the segment midpoints (the force integration's points) and off them, in and out of
    ground effect, on the reference vehicle's lattice (wing with anhedral, fin, T-tail)."""
    from pathlib import Path

    from vlm.forces import segment_midpoints
    from vlm.geometry import load_geometry
    from vlm.kernels import ring_velocity

    lat = load_geometry(Path(__file__).parents[2] / "data" / "reference_vehicle.toml", n_chord=4, n_span=8)
    rng = np.random.default_rng(4)
    gamma = rng.normal(size=lat.n_rings)
    mids = segment_midpoints(lat)
    off = mids + rng.uniform(-0.05, 0.05, size=mids.shape)
    direction = np.array([math.cos(0.08), 0.02, math.sin(0.08)])
    for ground in (None, ground_from_attitude(lat, 0.8, 0.05, 0.1, "cg")):
        system = assemble(lat, ground, direction / np.linalg.norm(direction))
        corners, images, g = system.all_rings(gamma)
        for pts in (mids, off):
            rings = ring_velocity(pts, corners, g, images, system.rc)
            got = system.velocity(pts, gamma)
            assert np.max(np.abs(got - rings)) < 1e-12 * np.max(np.abs(rings))
        # the six unit problems' strengths in one pass, as the tensors take them: each as alone
        sets = np.stack([gamma, -2.0 * gamma, rng.normal(size=lat.n_rings)], axis=1)
        together = system.velocity(mids, sets)
        for k in range(3):
            alone = system.velocity(mids, sets[:, k])
            assert np.max(np.abs(together[k] - alone)) < 1e-14 * np.max(np.abs(alone))


def test_wake_change_by_woodbury_equals_a_new_assembly():
    """A system's wake turned to another direction by the rank-k update of its trailing-edge columns
    (`SteadySystem.with_wake`, the factorisation kept) solves as a new assembly with that wake does,
    in free air and near the ground with the wake truncated there; its induced velocity too. The
    update of an updated system (two turns) also holds."""
    from pathlib import Path

    from vlm.forces import segment_midpoints
    from vlm.geometry import load_geometry

    lat = load_geometry(Path(__file__).parents[2] / "data" / "reference_vehicle.toml", n_chord=4, n_span=8)
    body_x = np.array([-1.0, 0.0, 0.0])
    turns = [np.array([-math.cos(0.2), 0.03, -math.sin(0.2)]), np.array([-math.cos(0.1), -0.05, 0.1])]
    mids = segment_midpoints(lat)
    for ground in (None, ground_from_attitude(lat, 0.4 * lat.reference.c_ref, 0.05, 0.0, "cg")):
        system = assemble(lat, ground, body_x)
        for e in turns:
            e = e / np.linalg.norm(e)
            new = assemble(lat, ground, e)
            system = system.with_wake(e)
            assert np.allclose(system.wake.corners, new.wake.corners, rtol=0, atol=1e-14)
            rhs = system.rhs_unit((1.0, 0.0, 0.2))
            want = new.solve(rhs)
            got = system.solve(rhs)
            assert np.max(np.abs(got - want)) < 1e-11 * np.max(np.abs(want))
            v_want = new.velocity(mids, want)
            assert np.max(np.abs(system.velocity(mids, got) - v_want)) < 1e-11 * np.max(np.abs(v_want))
        if ground is not None:
            assert new.wake.truncated  # the 0.2 rad downward wake meets the ground at h/c 0.4
