"""Irodov's criterion of height stability for the reference vehicle at every height of its
database (slow: 23 heights of the steady lattice at the file's panel counts, 2352 rings)."""

import pytest

from aerodb import store
from conftest import DATA

pytestmark = pytest.mark.slow


def test_irodov_holds_at_every_height_of_the_database(vehicle_derivatives):
    """X_h - X_alpha > 0 at alpha 5 deg, level flight, at every h/c of the shipped database (0.16
    to 50; least +0.0090 near h/c 5): the file's choice, data/reference_vehicle.toml."""
    hs = store.load(DATA / "reference_vehicle.h5")["h_over_c"].values
    margin = {float(h): vehicle_derivatives(float(h))["X_h_minus_X_alpha"] for h in hs}
    print({f"{h:.3g}": round(v, 4) for h, v in margin.items()})
    assert len(margin) >= 20 and min(margin.values()) > 0.0
