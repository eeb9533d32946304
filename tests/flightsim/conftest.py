"""Shared fixtures of the flight tests: a coarse database of the reference vehicle."""

from pathlib import Path

import pytest

from flightsim.vehicle import load_vehicle

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="session")
def vehicle():
    return load_vehicle(ROOT / "data" / "reference_vehicle.toml")


@pytest.fixture(scope="session")
def vehicle_db(vehicle):
    """A coarse database of the reference vehicle (4 x 6 panels per segment, heights 1-8)."""
    from aerodb.database import build_database
    from aerodb.model import Model
    from vlm import load_geometry

    lat = load_geometry(ROOT / "data" / "reference_vehicle.toml", n_chord=4, n_span=6)
    ds = build_database(lat, [1.0, 1.5, 2.0, 4.0, 8.0], "cg", origin=tuple(vehicle.cg), name=vehicle.name)
    return Model.from_dataset(ds)


