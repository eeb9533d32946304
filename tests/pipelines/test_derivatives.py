"""Table 2 derivatives from the steady lattice: transfer of the moment point, ground-effect signs, Irodov."""

import math
from dataclasses import replace

import pytest

from pipelines.studies.derivatives import PAPER_TABLE2, irodov, longitudinal_derivatives
from vlm import delta_wing


def test_irodov_of_the_paper_table_is_its_quoted_margin():
    # the paper's Table 2 at h/c 1: Cm_h/CL_h - Cm_alpha/CL_alpha = -0.088 + 0.197
    assert irodov(PAPER_TABLE2["1.0"]) == pytest.approx(0.109, abs=5e-4)


@pytest.fixture(scope="module")
def delta():
    lat = delta_wing(aspect_ratio=1.456, n_chord=6, n_span=12)
    return lat


def test_moving_the_moment_point_forward_adds_cl_alpha_times_the_arm(delta):
    """Cm_alpha about a point dx ahead is Cm_alpha - dx/c CN_alpha: the pressure-jump force of a flat
    wing is normal to it, CN = CL / cos a, so CN_alpha = CL_alpha / cos a + CL sin a / cos^2 a (0.1%)."""
    ref = delta.reference
    d0 = longitudinal_derivatives(delta, math.inf, height_point="apex")
    dx = 0.3 * ref.c_ref
    moved = replace(delta, reference=ref.with_moment_point((ref.moment_point[0] + dx, 0.0, 0.0), "ahead"))
    d1 = longitudinal_derivatives(moved, math.inf, height_point="apex")
    shift = d1["Cm_alpha"] - d0["Cm_alpha"]
    a = math.radians(d0["alpha_deg"])
    cn_alpha = d0["CL_alpha"] / math.cos(a) + d0["CL"] * math.sin(a) / math.cos(a) ** 2
    print(f"Cm_alpha {d0['Cm_alpha']:.4f} -> {d1['Cm_alpha']:.4f}, -CN_alpha dx/c = {-cn_alpha * 0.3:.4f}")
    assert shift == pytest.approx(-cn_alpha * 0.3, rel=1e-3)
    assert d1["CL_alpha"] == pytest.approx(d0["CL_alpha"], rel=1e-9)  # lift does not see the moment point


def test_ground_effect_derivatives_have_their_signs_and_converge_in_step(delta):
    """Nearer the ground the lift rises (CL_h < 0) and CL_alpha with it; halving the height step
    changes CL_h by less than 0.5% (a central difference, second order)."""
    free = longitudinal_derivatives(delta, math.inf, height_point="trailing_edge")
    near = longitudinal_derivatives(delta, 0.5, height_point="trailing_edge")
    fine = longitudinal_derivatives(delta, 0.5, height_point="trailing_edge", d_h_over_c=0.005)
    print(f"CL_alpha {free['CL_alpha']:.4f} free, {near['CL_alpha']:.4f} at h/c 0.5; CL_h {near['CL_h']:.5f} "
          f"(step 0.01), {fine['CL_h']:.5f} (0.005)")
    assert near["CL_h"] < 0 and near["CL_alpha"] > free["CL_alpha"]
    assert fine["CL_h"] == pytest.approx(near["CL_h"], rel=5e-3)
    assert free["CL_h"] == 0.0 and free["X_h_minus_X_alpha"] is None
    assert math.isfinite(near["X_h_minus_X_alpha"])
