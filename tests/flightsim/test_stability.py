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
