"""The leading edge per surface: the edge integration keeps a rounded edge's suction (times its
efficiency) and none of a sharp one's; the model flies it as the solver gives it."""

import math

import numpy as np
import pytest

from vlm import FlightCondition, GeometryError, ground_at_h_over_c, solve_steady
from vlm.geometry import geometry_from_text

PLATE = """
[[surface]]
name = "wing"
n_chord = 6
n_span = 8
{edge}
[[surface.section]]
leading_edge = [0.0, 0.0, 0.0]
chord = 1.0
[[surface.section]]
leading_edge = [-0.3, 3.0, 0.0]
chord = 0.7
"""

TAIL = """
[[surface]]
name = "tail"
n_chord = 3
n_span = 3
[[surface.section]]
leading_edge = [-3.0, 0.0, -0.3]
chord = 0.5
[[surface.section]]
leading_edge = [-3.2, 1.0, -0.3]
chord = 0.4
"""


def plate(edge="", extra=""):
    return geometry_from_text(PLATE.format(edge=edge) + extra, "plate.toml")


def solve(lat, alpha_deg=6.0, h_over_c=None):
    ground = None if h_over_c is None else ground_at_h_over_c(lat, h_over_c, math.radians(alpha_deg), 0.0,
                                                              "trailing_edge")
    return solve_steady(lat, FlightCondition(10.0, math.radians(alpha_deg)), ground)


def test_a_rounded_edge_flies_the_full_kutta_joukowski_force_a_sharp_one_the_pressure_jump():
    rounded, sharp = solve(plate('edge = "rounded"')), solve(plate('edge = "sharp"'))
    assert np.array_equal(rounded.edge.force, rounded.kutta_joukowski.force)
    assert np.array_equal(sharp.edge.force, sharp.pressure_jump.force)
    assert np.array_equal(sharp.edge.moment, sharp.pressure_jump.moment)
    assert rounded.coefficients["edge"]["CD"] < 0.8 * sharp.coefficients["edge"]["CD"]  # the suction


def test_the_suction_efficiency_keeps_that_share_of_the_suction_and_each_surface_its_own():
    """eta 0.4: PJ + 0.4 (KJ - PJ) of the plate; a sharp tail beside a rounded wing: the wing's
    suction only (the tail's in-plane ring forces are dropped, the wing's kept)."""
    r = solve(plate('edge = "rounded"\nsuction_efficiency = 0.4'))
    want = r.pressure_jump.force + 0.4 * (r.kutta_joukowski.force - r.pressure_jump.force)
    assert np.allclose(r.edge.force, want, rtol=0, atol=1e-12 * np.abs(want).max())
    both_rounded = solve(plate('edge = "rounded"', TAIL.replace('name = "tail"', 'name = "tail"\nedge = "rounded"')))
    mixed = solve(plate('edge = "rounded"', TAIL))
    assert np.array_equal(mixed.gamma, both_rounded.gamma)  # the edge changes the loads, not the solution
    kj, pj, edge = mixed.kutta_joukowski.force, mixed.pressure_jump.force, mixed.edge.force
    assert abs(edge[0] - pj[0]) > 0.01 * abs(pj[2]) and np.abs(edge - kj).max() > 1e-6 * np.abs(kj).max()
    assert np.allclose(both_rounded.edge.force, kj, rtol=0, atol=1e-12 * np.abs(kj).max())


@pytest.mark.parametrize("h_over_c", [None, 1.0, 0.4])
def test_a_rounded_edge_has_the_trefftz_planes_induced_drag(h_over_c):
    """In level flight (pitch = alpha, the wake along the ground) the edge integration's drag of a
    rounded plate is the Trefftz plane's induced drag, images included, within 2% (measured: 0.3%
    in free air, 1.0% at h/c 1, 1.7% at 0.4; the pressure jump's, without the suction, is
    CL tan(alpha): 5 to 10 times it here)."""
    lat = geometry_from_text(PLATE.format(edge='edge = "rounded"').replace("n_chord = 6", "n_chord = 12")
                             .replace("n_span = 8", "n_span = 16"), "plate.toml")
    r = solve(lat, 5.0, h_over_c)
    cdi = r.trefftz_CDi()
    assert r.coefficients["edge"]["CD"] == pytest.approx(cdi, rel=0.02)
    assert r.coefficients["pressure_jump"]["CD"] > 1.3 * cdi


@pytest.mark.parametrize("edge, words", [
    ('edge = "blunt"', "edge = 'blunt' is not one of 'rounded', 'sharp'"),
    ('edge = "rounded"\nsuction_efficiency = 1.5', r"suction_efficiency = 1.5 is not within \[0, 1\]"),
    ('edge = "sharp"\nsuction_efficiency = 0.5', "suction_efficiency is the share of a rounded edge's suction"),
    ("sharp_leading_edge = true", 'sharp_leading_edge is now edge = "sharp" or "rounded"'),
])
def test_an_edge_that_is_not_one_is_refused_by_name(edge, words):
    with pytest.raises(GeometryError, match=rf"plate.toml: surface 'wing': {words}"):
        plate(edge)


def test_the_database_model_flies_the_edge_integration_of_its_surfaces():
    """A rounded plate (eta 0.7) with a sharp tail: at nodes the model's edge integration is the
    solver's to 1e-12, and the database says what it flies."""
    import json
    import sys
    from pathlib import Path

    sys.path.append(str(Path(__file__).parents[1] / "aerodb"))
    from test_model import _solver

    from aerodb.database import build_database
    from aerodb.model import Model

    lat = plate('edge = "rounded"\nsuction_efficiency = 0.7', TAIL)
    rad = math.radians
    ds = build_database(lat, [0.5, 1.0, 2.0, 4.0], "trailing_edge", pitch_nodes=[0.0, rad(4.0), rad(8.0)],
                        roll_nodes=[0.0, rad(5.0)])
    assert json.loads(ds.attrs["leading_edges"]) == {"wing": {"edge": "rounded", "suction_efficiency": 0.7},
                                                     "tail": {"edge": "sharp", "suction_efficiency": 0.0,
                                                              "vortex_lift_strips": [0, 6]}}
    model = Model.from_dataset(ds)
    worst = 0.0
    for alpha, beta, rates in ((3.0, 0.0, (0, 0, 0)), (6.0, 4.0, (0.02, -0.03, 0.02))):
        m = model.coefficients(1.0, rad(alpha), rad(beta), theta=rad(4.0), phi=rad(5.0), p_hat=rates[0],
                               q_hat=rates[1], r_hat=rates[2], quasi_steady=True, integration="edge", wake="body_x")
        s = _solver(lat, 1.0, rad(alpha), rad(4.0), rad(5.0), rad(beta), rates, "edge", "body_x")
        worst = max(worst, max(abs(m[k] - s[k]) for k in ("CL", "CD", "CY", "Cl", "Cm", "Cn")))
    assert worst < 1e-12
