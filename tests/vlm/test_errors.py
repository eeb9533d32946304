"""Bad input gets a clear error naming the problem, never a NaN result."""

import math

import numpy as np
import pytest

from vlm import (FlightCondition, GeometryError, Ground, GroundContactError, InputError, Section, Surface,
                 build_lattice, delta_wing, ground_from_attitude, solve_steady)


def test_height_must_be_positive(delta8):
    for h in (0.0, -0.1, math.nan, math.inf):
        with pytest.raises(InputError, match=r"\bh must be finite"):
            ground_from_attitude(delta8, h, 0.1, 0.0, "trailing_edge")


def test_lattice_point_below_ground_is_named(delta8):
    # nose-down pitch with h at the trailing edge puts the apex below the ground
    g = ground_from_attitude(delta8, 0.05, math.radians(-10.0), 0.0, "trailing_edge")
    with pytest.raises(GroundContactError, match=r"lattice point \(.*\) m is 0\.1\d* m below the ground"):
        solve_steady(delta8, FlightCondition(10.0, 0.1), g)


def test_roll_puts_tip_into_ground(delta8):
    g = ground_from_attitude(delta8, 0.05, 0.0, math.radians(20.0), "apex")
    with pytest.raises(GroundContactError, match="above the ground"):
        solve_steady(delta8, FlightCondition(10.0, 0.1), g)


def test_odd_span_count():
    with pytest.raises(GeometryError, match="odd"):
        delta_wing(aspect_ratio=1.0, n_span=15)


def test_zero_area_panel():
    s = Surface("flat", (Section((0, 0, 0), 1.0), Section((0, 1, 0), 0.0), Section((0, 2, 0), 0.0)), 4, 2)
    with pytest.raises(GeometryError, match="zero-area panel"):
        build_lattice([s])


def test_non_finite_inputs(delta8):
    with pytest.raises(InputError, match="non-finite"):
        FlightCondition(10.0, math.nan)
    with pytest.raises(InputError, match="speed"):
        FlightCondition(0.0, 0.1)
    with pytest.raises(InputError):
        Ground((0.0, 0.0, math.nan), 1.0, (0, 0, 0))
    with pytest.raises(GeometryError):
        delta_wing(aspect_ratio=math.inf)


def test_unknown_height_point(delta8):
    with pytest.raises(GeometryError, match="unknown point 'tail'.*valid names: apex"):
        ground_from_attitude(delta8, 0.5, 0.1, 0.0, "tail")


def test_results_are_finite(delta8):
    r = solve_steady(delta8, FlightCondition(10.0, 0.2), ground_from_attitude(delta8, 0.02, 0.2, 0.0, "trailing_edge"))
    assert np.all(np.isfinite(r.gamma))
    assert all(math.isfinite(v) for v in r.coefficients["pressure_jump"].values())
