"""Irodov's criterion for the reference vehicle where it is decided: the steady lattice at the
file's panel counts (2352 rings) against the database's model at the level trims of the judged map
(slow: 36 steady solves)."""

import math

import pytest

pytestmark = pytest.mark.slow


def test_the_lattice_confirms_the_margins_the_map_decides_on(vehicle_derivatives, shipped_vehicle):
    """At the three trimmed states of the vehicle report's Irodov map (35 to 70 m/s, h/c up to 2)
    with the most negative X_h - X_alpha and at the least positive one, the steady lattice (edge
    integration, the same alpha and height) gives the model's sign, within 0.02 chords plus 20% of
    it (the model's attitude nodes 3 to 8 deg apart, and at the database's lowest height its height
    derivative one-sided: 65 m/s there, -0.59 against the lattice's -0.71)."""
    from pipelines.studies.vehicle import irodov_judged, irodov_map

    rows = sorted(irodov_judged(irodov_map(shipped_vehicle)), key=lambda r: r["X_h_minus_X_alpha"])
    positive = [r for r in rows if r["X_h_minus_X_alpha"] > 0]
    for r in rows[:3] + positive[:1]:
        d = vehicle_derivatives(r["h_over_c"], math.radians(r["alpha_deg"]))
        m, s = r["X_h_minus_X_alpha"], d["X_h_minus_X_alpha"]
        print(f"{r['speed']:g} m/s, h/c {r['h_over_c']:.3g}, alpha {r['alpha_deg']:.2f}: model {m:+.4f}, lattice {s:+.4f}")
        assert (m > 0) == (s > 0)
        assert abs(s - m) < 0.02 + 0.2 * abs(s)
