"""Mode naming from eigenvectors on published linear models (../shared/validation/flight_modes.md),
invariant to the order and the units of the states; linearisation of the nonlinear model."""

import math

import numpy as np
import pytest

from flightsim.stability import modes

F16 = (np.array([[-0.32200, 0.064032, 0.038904, -0.99156],
                 [0.0, 0.0, 1.0, 0.039385],
                 [-30.919, 0.0, -3.6730, 0.67425],
                 [9.4724, 0.0, -0.026358, -0.49849]]), ("beta", "phi", "p", "r"),
       {"Dutch roll": complex(-0.4399, 3.220), "roll": -3.601, "spiral": -0.0128}, 1e-4)


def _navion():
    g, u0 = 32.2, 176.0
    xu, xw, zu, zw, mu, mw, mwd, mq = -0.0451, 0.0361, -0.3697, -2.024, 0.0, -0.0500, -0.00517, -2.077
    a = np.array([[xu, xw, 0.0, -g], [zu, zw, u0, 0.0], [mu + mwd * zu, mw + mwd * zw, mq + mwd * u0, 0.0],
                  [0.0, 0.0, 1.0, 0.0]])
    # published to two or three digits: agreement to half a unit of the last one
    return (a, ("u", "w", "q", "theta"), {"short period": complex(-2.51, 2.59), "phugoid": complex(-0.017, 0.213)},
            {"short period": 5e-3, "phugoid": 5e-4})


NAVION = _navion()


@pytest.mark.parametrize("case", [F16, NAVION], ids=["F-16 lateral", "Navion longitudinal"])
@pytest.mark.parametrize("seed", [None, 1, 2, 3])
def test_published_modes_are_named_right_whatever_the_order_and_units(case, seed):
    a, states, published, tols = case
    if seed is not None:  # a random order of the states and random units (a diagonal similarity)
        rng = np.random.default_rng(seed)
        perm = rng.permutation(len(states))
        d = np.diag(10.0 ** rng.uniform(-3, 3, len(states)))
        a = (d @ a @ np.linalg.inv(d))[np.ix_(perm, perm)]
        states = tuple(states[k] for k in perm)
    found = {m.name: m for m in modes(a, states)}
    assert set(found) == set(published), [(m.name, m.eigenvalue) for m in found.values()]
    for name, lam in published.items():
        got = found[name].eigenvalue
        tol = tols if isinstance(tols, float) else tols[name]
        assert abs(got.real - complex(lam).real) <= tol and abs(got.imag - complex(lam).imag) <= tol, (name, got)
        if seed is None:
            print(f"{name}: {got.real:+.5f} {got.imag:+.5f}j (published {complex(lam)}), damping {found[name].damping:.3f}")


def test_mode_quantities():
    a, states, _, _ = NAVION
    sp = next(m for m in modes(a, states) if m.name == "short period")
    assert sp.frequency == pytest.approx(3.61, abs=0.01) and sp.damping == pytest.approx(0.70, abs=0.01)
    assert sp.time_to_half == pytest.approx(math.log(2) / 2.51, rel=0.01) and math.isinf(sp.time_to_double)
    j = int(np.argmax(np.abs(sp.vector)))
    assert abs(sp.vector[j].imag) < 1e-12 and sp.vector[j].real > 0
    assert np.linalg.norm(sp.vector) == pytest.approx(1.0)
    assert sum(sp.participation.values()) == pytest.approx(1.0)


def test_the_vehicle_out_of_ground_effect_has_the_classical_modes(vehicle, vehicle_db):
    """Level trim at 40 m/s, c.g. at h/c 100 (free air in all but name): phugoid, short period and
    Dutch roll oscillatory and stable, roll stable, spiral unstable (as the paper finds), and the
    neutral along-track, cross-track, heading and height roots. The eigenvalues converge with the
    linearisation step: halving and doubling every step moves none by more than 1e-5 of its size."""
    from flightsim.dynamics import STATE_NAMES, DatabaseAerodynamics, FlightModel
    from flightsim.stability import DEFAULT_CONTROL_STEPS, DEFAULT_STEPS, linearise
    from flightsim.trim import trim_level

    fm = FlightModel(vehicle, DatabaseAerodynamics(vehicle_db, vehicle.cg))
    r = trim_level(fm, 40.0, 100.0 * vehicle_db.c)
    found = {}
    for f in (0.5, 1.0, 2.0):
        a, _ = linearise(fm, r.state, r.controls, DEFAULT_STEPS * f, DEFAULT_CONTROL_STEPS * f)
        found[f] = {m.name: m for m in modes(a, STATE_NAMES)}
    ms = found[1.0]
    print("; ".join(f"{m.name} {m.eigenvalue.real:+.4f}{m.eigenvalue.imag:+.4f}j" for m in ms.values()))
    assert set(ms) == {"phugoid", "short period", "Dutch roll", "roll", "spiral", "height", "neutral (x)",
                       "neutral (y)", "neutral (psi)"}
    for name in ("phugoid", "short period", "Dutch roll"):
        assert ms[name].stable and ms[name].eigenvalue.imag > 0, name
    assert ms["roll"].stable and not ms["spiral"].stable
    for name in ("phugoid", "short period", "Dutch roll", "roll", "spiral"):
        for f in (0.5, 2.0):
            assert abs(found[f][name].eigenvalue - ms[name].eigenvalue) < 1e-5 * abs(ms[name].eigenvalue), (name, f)


def test_tracking_follows_eigenvectors_not_the_order_of_the_eigenvalues():
    """The F-16's lateral model with its roll damping L_p swept from -3.673 to -0.3: the roll root
    falls from above the Dutch roll's frequency to below it (sorting by size would swap them);
    tracked by eigenvector correlation each branch keeps one name over all 25 steps, whatever the
    order in which each step lists its modes. Swept on to L_p = 0, roll and spiral merge into the
    oscillating rolling pair (the paper's name), which carries on one of their branches."""
    from flightsim.stability import track

    a0, states, _, _ = F16
    rng = np.random.default_rng(5)

    def sets(lps):
        out = []
        for lp in lps:
            a = a0.copy()
            a[2, 2] = lp
            ms = modes(a, states)
            out.append([ms[k] for k in rng.permutation(len(ms))])
        return out
    branches = track(sets(np.linspace(-3.673, -0.3, 25)))
    assert len(branches) == 3
    for br in branches:
        assert len(br) == 25 and len({m.name for _, m in br}) == 1, [m.name for _, m in br]
    roll = next(br for br in branches if br[0][1].name == "roll")
    dutch = next(br for br in branches if br[0][1].name == "Dutch roll")
    assert abs(roll[0][1].eigenvalue) > abs(dutch[0][1].eigenvalue)
    assert abs(roll[-1][1].eigenvalue) < abs(dutch[-1][1].eigenvalue)
    merged = track(sets(np.linspace(-3.673, 0.0, 40)))
    names = [[m.name for _, m in br] for br in merged]
    assert any(n[0] in ("roll", "spiral") and n[-1] == "oscillating rolling" for n in names), names
    assert any(n == ["Dutch roll"] * 40 for n in names)


def test_root_locus_of_the_vehicle_against_height(vehicle, vehicle_db):
    """40 m/s, h/c 8 down to 1.2 (the coarse database): every height trims; the phugoid, short
    period and Dutch roll branches run through every height, ordered by height (the time printed)."""
    import time

    from flightsim.dynamics import DatabaseAerodynamics, FlightModel
    from flightsim.stability import root_locus

    fm = FlightModel(vehicle, DatabaseAerodynamics(vehicle_db, vehicle.cg))
    hs = np.geomspace(8.0, 1.2, 8)  # the linearisation steps stay above the database's h/c 1
    t0 = time.perf_counter()
    rl = root_locus(fm, 40.0, hs)
    print(f"root locus of {hs.size} heights: {time.perf_counter() - t0:.2f} s")
    assert all("error" not in t for t in rl["trims"])
    full = {br["name"] for br in rl["branches"] if len(br["points"]) == hs.size}
    assert {"phugoid", "short period", "Dutch roll"} <= full
    for br in rl["branches"]:
        assert [p["h_over_c"] for p in br["points"]] == sorted((p["h_over_c"] for p in br["points"]), reverse=True)


def test_added_mass_inertia_is_a_generalised_eigenproblem(vehicle, vehicle_db):
    """With the fluid's apparent mass on the left-hand side (E x_dot = f): the trim is the same
    (E multiplies x_dot = 0); the generalised eigenproblem (A, E) gives the eigenvalues, names and
    participation factors of the linearised E^-1 f to 1e-8; the apparent mass (heave, pitch) is
    positive and grows toward the ground, and it lowers the short period's frequency."""
    from flightsim.dynamics import STATE_NAMES, DatabaseAerodynamics, FlightModel
    from flightsim.stability import linearise, linearise_generalised
    from flightsim.trim import trim_level

    aero = DatabaseAerodynamics(vehicle_db, vehicle.cg)
    off, on = FlightModel(vehicle, aero), FlightModel(vehicle, aero, added_mass_inertia=True)
    heave = {}
    for h in (8.0, 1.2):
        r, r_on = trim_level(off, 40.0, h * vehicle_db.c), trim_level(on, 40.0, h * vehicle_db.c)
        np.testing.assert_allclose(r_on.state, r.state, rtol=0, atol=1e-12)
        e = on.mass_matrix(r.state)
        added = e[:6, :6] - off.mass_matrix(r.state)[:6, :6]
        heave[h] = added[2, 2]
        assert added[2, 2] > 0 and added[4, 4] > 0
        a, _, e = linearise_generalised(on, r.state, r.controls)
        gen = {m.name: m for m in modes(a, STATE_NAMES, e)}
        std = {m.name: m for m in modes(linearise(on, r.state, r.controls)[0], STATE_NAMES)}
        assert set(gen) == set(std)
        for name, m in std.items():
            assert abs(gen[name].eigenvalue - m.eigenvalue) < 1e-8 * max(1.0, abs(m.eigenvalue)), name
            assert max(abs(gen[name].participation[s] - m.participation[s]) for s in STATE_NAMES) < 1e-8
        plain = {m.name: m for m in modes(linearise(off, r.state, r.controls)[0], STATE_NAMES)}
        print(f"h/c {h}: heave apparent mass {added[2, 2]:.1f} kg, pitch {added[4, 4]:.1f} kg m^2; short period "
              f"{plain['short period'].eigenvalue:.4f} -> {std['short period'].eigenvalue:.4f}")
        assert std["short period"].frequency < plain["short period"].frequency
    assert heave[1.2] > heave[8.0]
