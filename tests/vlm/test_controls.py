"""Control surfaces in the lattice: the flap's lift against thin-airfoil theory, the aileron's
symmetry, the sign conventions, and what cannot be a control refused by name."""

import math

import pytest

from vlm import FlightCondition, GeometryError, InputError, solve_steady
from vlm.geometry import geometry_from_text

WING = """
[[surface]]
name = "wing"
n_chord = {n_chord}
n_span = 8
chord_spacing = "uniform"
{controls}
[[surface.section]]
leading_edge = [0.0, 0.0, 0.0]
chord = 1.0
[[surface.section]]
leading_edge = [0.0, 10.0, 0.0]
chord = 1.0
"""


def wing(controls, n_chord=20):
    """A rectangular wing of aspect ratio 20 (chord 1 m), 20 uniform chordwise panels: hinges at
    x/c 0.6, 0.7, 0.8 fall on panel edges."""
    return geometry_from_text(WING.format(n_chord=n_chord, controls=controls), "flap.toml")


def control(name="flap", hinge=0.75, span="[0.0, 1.0]", gains="[1.0, 1.0]"):
    return f'[[surface.control]]\nname = "{name}"\nhinge = {hinge}\nspan = {span}\ngains = {gains}\n'


def coefficients(lat, alpha_deg=0.0):
    return solve_steady(lat, FlightCondition(10.0, math.radians(alpha_deg))).coefficients["pressure_jump"]


@pytest.mark.parametrize("flap_chord", [0.2, 0.3, 0.4])
def test_a_plain_flap_has_thin_airfoil_theorys_effectiveness(flap_chord):
    """dCL/d(delta) / dCL/d(alpha) = 1 - (theta_h - sin theta_h)/pi, cos theta_h = 2 E - 1, within
    5% (measured: -2.1%, -1.2%, -0.8% for E 0.2, 0.3, 0.4 at 20 panels; -0.7%, -0.3%, -0.2% at 40)."""
    th = math.acos(2 * flap_chord - 1)
    theory = 1 - (th - math.sin(th)) / math.pi
    lat = wing(control(hinge=1 - flap_chord))
    d = math.radians(1.0)
    cl_alpha = (coefficients(lat, 1.0)["CL"] - coefficients(lat, -1.0)["CL"]) / (2 * d)
    cl_delta = (coefficients(lat.deflected({"flap": d}))["CL"] - coefficients(lat.deflected({"flap": -d}))["CL"]) / (2 * d)
    assert cl_delta / cl_alpha == pytest.approx(theory, rel=0.05)


def test_trailing_edge_down_lifts_and_pitches_nose_down():
    lat = wing(control())
    up, down = coefficients(lat), coefficients(lat.deflected({"flap": math.radians(5.0)}))
    assert down["CL"] > up["CL"] + 0.1 and down["Cm"] < up["Cm"] - 0.05  # moments about the apex


def test_an_aileron_rolls_and_lifts_nothing_to_round_off():
    """Gains (-1, 1): delta > 0 puts the right aileron down (eq. 27): the right wing lifts more, a
    negative rolling moment; the deflection and its negative are mirror images: CL the same to
    round-off, Cl opposite."""
    lat = wing(control("aileron", 0.75, "[0.5, 1.0]", "[-1.0, 1.0]"))
    z, p, m = (coefficients(lat.deflected({"aileron": math.radians(x)})) for x in (0.0, 5.0, -5.0))
    assert abs(p["CL"] - z["CL"]) < 1e-14 and abs(m["CL"] - z["CL"]) < 1e-14
    assert p["Cl"] < -0.01 and abs(p["Cl"] + m["Cl"]) < 1e-14
    # 5 chordwise panels behind x/c 0.75, times 5 of each side's 8 cosine-spaced strips, half each way
    assert len(lat.controls[0].rings) == 2 * 5 * 5 and lat.controls[0].gain.sum() == 0.0


@pytest.mark.parametrize("controls, words", [
    (control(hinge=1.0), "hinge = 1.0 must be a chord fraction strictly between 0"),
    (control(hinge=0.0), "hinge = 0.0 must be a chord fraction strictly between 0"),
    (control(span="[0.5, 1.2]"), r"span = \[0.5, 1.2\] must be fractions of the half-span"),
    (control(span="[0.6, 0.4]"), r"span = \[0.6, 0.4\] must be fractions"),
    (control() + control("slat", 0.5), "control 'slat' overlaps another control of the surface"),
    (control() + control(span="[0.0, 0.1]"), "control 'flap' is given twice"),
    (control(hinge=0.999), "no panel has its collocation point behind the hinge"),
    ('[[surface.control]]\nname = "flap"\nhinge = 0.7\nchord = 0.3\n', "unknown key 'chord'"),
])
def test_what_cannot_be_a_control_is_refused_by_name(controls, words):
    with pytest.raises(GeometryError, match=words):
        wing(controls)


def test_a_deflection_of_no_control_or_beyond_90_deg_is_refused():
    lat = wing(control())
    with pytest.raises(InputError, match=r"no control 'elevator' in this lattice \(controls: flap\)"):
        lat.deflected({"elevator": 0.1})
    with pytest.raises(InputError, match="not within"):
        lat.deflected({"flap": math.radians(95.0)})


def test_a_gain_that_turns_the_panels_past_90_deg_is_refused():
    lat = wing(control(gains="[3.0, 3.0]"))
    assert lat.deflected({"flap": math.radians(20.0)}) is not None  # 60 deg: within
    with pytest.raises(InputError, match=r"turns its panels by 120 deg \(times its gains\)"):
        lat.deflected({"flap": math.radians(40.0)})
