"""The lowest lattice point: the model scans the vertices of the lattice's convex hull, and finds what
a scan of every point finds (the shipped reference vehicle: wing with anhedral, fin, T-tail; and the
planar delta, whose hull lies in its plane)."""

import math
from pathlib import Path

import numpy as np
import pytest

import frames
from aerodb import store
from aerodb.errors import ContactError
from aerodb.model import Model

DATA = Path(__file__).resolve().parents[2] / "data"


@pytest.fixture(scope="module")
def vehicle_model():
    return Model.from_dataset(store.load(DATA / "reference_vehicle.h5"))


def _brute(model, h, lam):
    z = h - (model.points - model.height_point) @ lam
    return z.min(), z


@pytest.mark.parametrize("which", ["vehicle", "planar delta"])
def test_hull_clearance_is_the_lowest_of_all_points(which, vehicle_model, delta_db):
    m = vehicle_model if which == "vehicle" else delta_db[3]
    assert 3 <= m._support.size < m.points.shape[0] // 10  # the hull is a small part of the lattice
    rng = np.random.default_rng(3)
    for _ in range(300):
        theta, phi = rng.uniform(-0.6, 0.6), rng.uniform(-1.2, 1.2)
        lam = frames.ground_normal(theta, phi)
        h = rng.uniform(0.2, 6.0)
        low, z = _brute(m, h, lam)
        cl = m.clearance(h, lam)
        assert cl["clearance"] == pytest.approx(low, abs=1e-12)
        assert z[cl["index"]] == pytest.approx(low, abs=1e-12)  # the point named is a lowest one
        assert cl["point"] == m.points[cl["index"]].tolist()


def test_kernel_clearance_and_contact_agree_with_the_scan(vehicle_model):
    m = vehicle_model
    v = frames.body_velocity(40.0, math.radians(4.0))
    for theta, phi in ((0.05, 0.0), (0.02, 0.12), (-0.03, -0.08)):
        lam = frames.ground_normal(theta, phi)
        h = 1.5 * m.c
        ld = m.loads(v, np.zeros(3), lam, h)
        assert ld.clearance == pytest.approx(_brute(m, h, lam)[0], abs=1e-12)
        # below the lowest point: contact, at a point of the lowest height
        low, z = _brute(m, 0.0, lam)
        with pytest.raises(ContactError) as exc:
            m.loads(v, np.zeros(3), lam, -low - 0.01)
        assert z[exc.value.index] == pytest.approx(low, abs=1e-12)
        assert exc.value.index == m.clearance(-low - 0.01, lam)["index"]
