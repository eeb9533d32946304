"""Irodov's criterion for the reference vehicle where it is decided: the steady lattice at the
file's panel counts (2352 rings) against the database's model at the level trims of the judged map
(slow: 36 steady solves)."""

import math

import pytest

pytestmark = pytest.mark.slow


def test_the_lattice_confirms_the_margins_the_map_decides_on(vehicle_derivatives, shipped_vehicle):
    """At the three trimmed states of the vehicle report's Irodov map (35 to 70 m/s, h/c up to 2)
    with the most negative X_h - X_alpha and at the least positive one, the steady lattice (edge
    integration, the same alpha and height) gives the model's margin within 0.01 chords plus 30% of
    it, and its sign wherever the lattice's margin exceeds 0.01. At the database's lowest height the
    attitude nodes are filled to first order about level attitude (too near the ground to solve):
    there the model's margin runs above the lattice's, 70 m/s -0.115 against -0.158, 55 m/s +0.005
    against -0.007 (the lattice puts that state among the negative ones)."""
    from pipelines.studies.vehicle import irodov_judged, irodov_map

    rows = sorted(irodov_judged(irodov_map(shipped_vehicle)), key=lambda r: r["X_h_minus_X_alpha"])
    positive = [r for r in rows if r["X_h_minus_X_alpha"] > 0]
    for r in rows[:3] + positive[:1]:
        d = vehicle_derivatives(r["h_over_c"], math.radians(r["alpha_deg"]))
        m, s = r["X_h_minus_X_alpha"], d["X_h_minus_X_alpha"]
        print(f"{r['speed']:g} m/s, h/c {r['h_over_c']:.3g}, alpha {r['alpha_deg']:.2f}: model {m:+.4f}, lattice {s:+.4f}")
        assert abs(s) <= 0.01 or (m > 0) == (s > 0)
        assert abs(s - m) < 0.01 + 0.3 * abs(s)
