"""Cambered sections: the mean line's normals in the boundary condition (the thin-surface
approximation), against thin-airfoil theory, and against the lattice moved onto the mean line."""

import math

import numpy as np
import pytest

from vlm import FlightCondition, GeometryError, ground_at_h_over_c, solve_steady
from vlm.camber import mean_line, thin_airfoil
from vlm.geometry import geometry_from_text


def wing(camber, n_chord=16, n_span=8, on_mean_line=False, chord_spacing="cosine"):
    """A rectangular wing of aspect ratio 20 (chord 1 m, span 20 m), one mean line at both sections."""
    cam = "" if camber is None else f'camber = "{camber}"'
    return geometry_from_text(f"""
[[surface]]
name = "wing"
n_chord = {n_chord}
n_span = {n_span}
chord_spacing = "{chord_spacing}"
camber_geometry = {"true" if on_mean_line else "false"}
[[surface.section]]
leading_edge = [0.0, 0.0, 0.0]
chord = 1.0
{cam}
[[surface.section]]
leading_edge = [0.0, 10.0, 0.0]
chord = 1.0
{cam}
""", "ar20.toml")


def lift(lat, alpha_deg, h_over_c=None):
    ground = None if h_over_c is None else ground_at_h_over_c(lat, h_over_c, math.radians(alpha_deg), 0.0,
                                                              "trailing_edge")
    r = solve_steady(lat, FlightCondition(10.0, math.radians(alpha_deg)), ground)
    return r.coefficients["pressure_jump"]["CL"], r


def test_the_naca_mean_line_and_thin_airfoil_theory():
    """NACA 2412: z = m/p^2 (2 p x - x^2) ahead of p, its slope; thin-airfoil alpha_L0 -2.077 deg
    and Cm_c/4 -0.0531 (Abbott and von Doenhoff's thin-airfoil values); a 4412 twice both."""
    ml = mean_line("NACA 2412")
    assert ml.z(0.4) == pytest.approx(0.02) and ml.z(0.2) == pytest.approx(0.02 / 0.16 * (0.16 - 0.04))
    assert ml.slope(0.4) == pytest.approx(0.0) and ml.slope(0.0) == pytest.approx(0.1) and ml.z(1.0) == 0.0
    x = np.linspace(0.01, 0.99, 99)
    assert np.allclose((ml.z(x + 1e-6) - ml.z(x - 1e-6)) / 2e-6, ml.slope(x), atol=1e-7)  # C1 across p
    t2, t4 = thin_airfoil(ml), thin_airfoil(mean_line("4412"))
    assert math.degrees(t2["alpha_zero_lift"]) == pytest.approx(-2.077, abs=2e-3)
    assert t2["cm_quarter_chord"] == pytest.approx(-0.0531, abs=2e-4)
    assert t4["alpha_zero_lift"] == pytest.approx(2 * t2["alpha_zero_lift"], rel=1e-9)
    assert thin_airfoil(mean_line("0012"))["alpha_zero_lift"] == 0.0


def test_a_table_mean_line_follows_its_points():
    ml = mean_line([[0.0, 0.0], [0.25, 0.03], [0.5, 0.04], [0.75, 0.03], [1.0, 0.0]])
    assert ml.z(0.5) == pytest.approx(0.04) and ml.z(0.25) == pytest.approx(0.03)
    assert ml.slope(0.5) == pytest.approx(0.0, abs=1e-12) and ml.slope(0.1) > 0 > ml.slope(0.9)


@pytest.mark.parametrize("spec, words", [
    ("24x8", "not a NACA four-digit string"), ("2008", "needs its position"), ("0408", "no camber"),
    ([[0.0, 0.0], [0.5, 0.1], [0.9, 0.0]], "must increase from 0 to 1"),
    ([[0.0, 0.0], [0.5, 0.3], [1.0, 0.0]], "not a thin section"),
    ([[0.0, 0.0], [0.5, 0.1], [1.0, 0.05]], "must be 0 at both ends"),
])
def test_a_mean_line_that_is_not_one_is_refused(spec, words):
    with pytest.raises(ValueError, match=words):
        mean_line(spec)


def test_a_bad_camber_in_a_file_is_refused_naming_the_section():
    text = """
[[surface]]
name = "wing"
[[surface.section]]
leading_edge = [0.0, 0.0, 0.0]
chord = 1.0
camber = "2x12"
[[surface.section]]
leading_edge = [0.0, 1.0, 0.0]
chord = 1.0
"""
    with pytest.raises(GeometryError, match=r"^w.toml: surface 'wing' section 1: camber '2x12' is not a NACA"):
        geometry_from_text(text, "w.toml")
    with pytest.raises(GeometryError, match="camber must be a NACA four-digit string or a table"):
        geometry_from_text(text.replace('"2x12"', "12"), "w.toml")


def test_a_symmetric_section_changes_nothing_and_camber_keeps_the_mirror_symmetry():
    flat, sym, cam = wing(None, 4, 4), wing("0012", 4, 4), wing("4412", 4, 4)
    assert np.array_equal(flat.normal, sym.normal) and np.array_equal(flat.corners, cam.corners)
    assert np.max(np.abs(cam.normal - flat.normal)) > 0.05
    _, r = lift(cam, 3.0)
    c = r.coefficients["pressure_jump"]
    assert abs(c["CY"]) < 1e-12 and abs(c["Cl"]) < 1e-12 and abs(c["Cn"]) < 1e-12


@pytest.mark.parametrize("camber", ["2408", "4412"])
def test_zero_lift_angle_and_moment_of_an_aspect_ratio_20_wing_are_thin_airfoil_theorys(camber):
    """alpha_L0 within 0.15 deg (measured: 0.019 deg for 2408, 0.033 for 4412 at 16 chordwise
    panels), the mid-span Cm about the quarter chord within 5% (0.8%): sections of uniform camber
    on an untwisted wing have the two-dimensional zero-lift angle."""
    theory = thin_airfoil(mean_line(camber))
    lat = wing(camber)
    a, b = -1.0, -5.0
    ca, cb = lift(lat, a)[0], lift(lat, b)[0]
    for _ in range(4):  # secant on CL(alpha) = 0
        a, b, ca = b, b - cb * (b - a) / (cb - ca), cb
        cb = lift(lat, b)[0]
    assert abs(cb) < 1e-6
    assert b == pytest.approx(math.degrees(theory["alpha_zero_lift"]), abs=0.15)
    # the mid-span strip's load: a bound vortex of gamma_i - gamma_(i-1) at each panel's quarter chord
    _, r = lift(lat, 0.0)
    nc, ns = 16, 16
    j = ns // 2
    dg = np.diff(np.concatenate([[0.0], r.gamma.reshape(nc, ns)[:, j]]))
    x = lat.corners.reshape(nc, ns, 4, 3)[:, j, 0, 0]
    cm = 2 * np.sum(dg * (x + 0.25)) / 10.0  # about x = -c/4, per q c^2 (V = 10 m/s, c = 1 m)
    assert cm == pytest.approx(theory["cm_quarter_chord"], rel=0.05)


def test_the_lattice_on_the_mean_line_agrees_in_free_air_and_shows_the_gap_near_the_ground():
    """The thin-surface approximation against the rings moved onto the mean line (NACA 2408, alpha
    2 deg): in free air within 1% (measured 0.4%, at 8 to 64 chordwise panels alike); near the
    ground the approximation, whose surface is the chord's, lower than the mean line by up to 2% of
    the chord, lifts more, by a difference that falls with height (measured +4.1% at h/c 0.1,
    +1.5% at 0.25, +0.7% at 0.5, +0.4% at 1): where the gap is a few cambers, move the lattice."""
    flat, on = wing("2408"), wing("2408", on_mean_line=True)
    assert np.max(np.abs(on.corners[:, :, 2] - flat.corners[:, :, 2])) == pytest.approx(0.02, rel=0.05)
    free = lift(flat, 2.0)[0] / lift(on, 2.0)[0] - 1
    assert abs(free) < 0.01
    diffs = [lift(flat, 2.0, h)[0] / lift(on, 2.0, h)[0] - 1 for h in (0.1, 0.25, 0.5, 1.0)]
    assert all(d > 0 for d in diffs) and all(a > b for a, b in zip(diffs, diffs[1:]))
    assert diffs[2] < 0.01 and diffs[0] > 2 * diffs[2]


def test_a_table_mean_line_cambered_only_between_round_fractions_counts():
    """A bump at x/c 0 to 0.1 whose points miss 0, 0.1, 0.2 ... is camber all the same."""
    ml = mean_line([[0.0, 0.0], [0.05, 0.02], [0.1, 0.0], [1.0, 0.0]])
    assert ml.cambered and not mean_line("0012").cambered
    text = f"""
[[surface]]
name = "wing"
n_chord = 20
n_span = 4
chord_spacing = "uniform"
[[surface.section]]
leading_edge = [0.0, 0.0, 0.0]
chord = 1.0
camber = {[[0.0, 0.0], [0.05, 0.02], [0.1, 0.0], [1.0, 0.0]]}
[[surface.section]]
leading_edge = [0.0, 3.0, 0.0]
chord = 1.0
"""
    flat = wing(None, 20, 4, chord_spacing="uniform")
    assert not np.array_equal(geometry_from_text(text, "bump.toml").normal[:, 0], flat.normal[:, 0])
