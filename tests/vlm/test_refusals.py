"""Inputs that cannot be right are refused by name, never turned into a plausible number: a surface
folded onto itself, counts that are not whole numbers >= 1, angles beyond 90 deg, a reference in
other units, a file nested too deeply, a lattice too large for memory (before it is built), rates
beyond the quasi-steady model, signed clearances in words, and --json inputs that record what was
used. The valid shipped geometries still build, unchanged."""

import math
import time

import numpy as np
import pytest

from conftest import DATA
from vlm import (FlightCondition, GeometryError, GroundContactError, InputError, Reference, Section, Surface,
                 assemble, build_lattice, check_clearance, delta_wing, geometry_from_text, ground_from_attitude,
                 load_geometry, rectangular_wing, solve_steady)
from vlm.geometry import FOLD, check_folds, lattice_rings
from vlm.ground import clearance_text
from vlm.steady import MAX_ROTATION_SPEED, check_rates, solve_flight, wake_direction

WING = """
name = "plate"
[[surface]]
name = "wing"
mirrored = true
n_chord = 4
n_span = 8
[[surface.section]]
leading_edge = [0.0, 0.0, 0.0]
chord = 1.0
[[surface.section]]
leading_edge = [0.0, 2.0, 0.0]
chord = 1.0
"""

#: the plate's starboard half continued 1 cm above itself, back toward the root: a fold
FOLDED = """
[[surface]]
name = "wing"
mirrored = true
n_chord = 4
n_span = [8, 1, 8]
[[surface.section]]
leading_edge = [0.0, 0.0, 0.0]
chord = 1.0
[[surface.section]]
leading_edge = [0.0, 2.0, 0.0]
chord = 1.0
[[surface.section]]
leading_edge = [0.0, 2.0, -0.01]
chord = 1.0
[[surface.section]]
leading_edge = [0.0, 0.2, -0.01]
chord = 1.0
"""


def _loop(y_back: float) -> str:
    """An unmirrored surface whose section chain comes back down through its first segment at y_back."""
    secs = [(0.0, 0.0), (2.0, 0.0), (2.0, -1.0), (y_back, -1.0), (y_back, 1.0)]
    body = "".join(f"[[surface.section]]\nleading_edge = [0.0, {y}, {z}]\nchord = 1.0\n" for y, z in secs)
    return f'[[surface]]\nname = "loop"\nmirrored = false\nn_chord = 4\nn_span = 4\n{body}'


# ---------------------------------------------------------------------- 1. folds
def test_the_shipped_and_generated_geometries_build_unchanged(vehicle_lattice):
    vehicle = vehicle_lattice  # load_geometry(data/reference_vehicle.toml)
    assert vehicle.n_rings == 2352 and vehicle.surface_names == ("wing", "fin", "tailplane")
    assert load_geometry(DATA / "lippisch_wig.toml").n_rings == 240
    assert delta_wing(aspect_ratio=1.456).n_rings == 512
    assert rectangular_wing().n_rings == 256
    assert delta_wing(aspect_ratio=1.456, n_chord=64, n_span=32, dihedral=math.radians(60.0)).n_rings == 2048
    assert geometry_from_text(WING, "plate.toml").n_rings == 64


def test_the_fold_check_is_fast_on_the_refined_vehicle(vehicle_lattice):
    """The vehicle with every count doubled (the convergence study's lattice): its grids, without the
    rest of a build, checked well under a second."""
    from dataclasses import replace

    from vlm.geometry import _surface_grid

    surfaces = [replace(s, n_chord=2 * s.n_chord, n_span=2 * s.n_span) for s in vehicle_lattice.surfaces]
    grids = [_surface_grid(s) for s in surfaces]
    t0 = time.perf_counter()
    for s, g in zip(surfaces, grids):
        check_folds(s.name, g, s.mirrored)
    took = time.perf_counter() - t0
    print(f"fold check of {lattice_rings(surfaces)} rings: {took:.3f} s")
    assert lattice_rings(surfaces) == 9408 and took < 1.0


@pytest.mark.parametrize("dihedral", [89.99, -89.9])
def test_a_wing_folded_onto_its_mirror_half_is_refused(dihedral):
    with pytest.raises(GeometryError, match=r"surface 'delta': panel .* its two mirrored halves meet"):
        delta_wing(aspect_ratio=1.456, n_chord=8, n_span=16, dihedral=math.radians(dihedral))


def test_a_surface_folded_back_over_itself_is_refused():
    with pytest.raises(GeometryError, match=r"^folded\.toml: surface 'wing': .* is 0\.01 m from panel .* "
                                            r"less than 0\.25 of its panel height .* folds back onto itself"):
        geometry_from_text(FOLDED, "folded.toml")
    # the same fold by the API: the surface's own name
    secs = (Section((0, 0, 0), 1.0), Section((0, 2, 0), 1.0), Section((0, 2, -0.05), 1.0), Section((0, 0.5, -0.05), 1.0))
    with pytest.raises(GeometryError, match=f"surface 'fold'.* less than {FOLD:g} of its panel height"):
        build_lattice([Surface("fold", secs, 4, (8, 1, 8))])


@pytest.mark.parametrize("y_back", [1.0, 1.1])  # through a grid line of the first segment, and between two
def test_a_surface_through_itself_is_refused(y_back):
    with pytest.raises(GeometryError, match=r"^loop\.toml: surface 'loop': panel .* passes through panel .* "
                                            r"it passes through itself"):
        geometry_from_text(_loop(y_back), "loop.toml")


def test_the_cli_refuses_a_folded_wing_in_one_line(wig, tmp_path):
    r = wig("steady", "--wing", "delta", "--dihedral", "89.99")
    assert r.returncode == 2 and "two mirrored halves meet" in r.stderr and len(r.stderr.splitlines()) == 1
    path = tmp_path / "folded.toml"
    path.write_text(FOLDED)
    r = wig("steady", "--wing", path)
    assert r.returncode == 2 and "folded.toml: surface 'wing'" in r.stderr and "folds back onto itself" in r.stderr


# ---------------------------------------------------------------------- 2. counts
@pytest.mark.parametrize("edit, words", [
    (("n_chord = 4", "n_chord = 0"), "surface 'wing': n_chord must be a whole number >= 1 .* found 0"),
    (("n_chord = 4", "n_chord = -3"), "surface 'wing': n_chord must be a whole number >= 1 .* found -3"),
    (("n_chord = 4", "n_chord = 2.5"), "surface 'wing': n_chord must be integer, found 2.5"),
    (("n_chord = 4", "n_chord = true"), "surface 'wing': n_chord must be integer, found True"),
    (("n_span = 8", "n_span = 0"), "surface 'wing': n_span must be a whole number >= 1 .* found 0"),
    (("n_span = 8", "n_span = [-2]"), r"surface 'wing': n_span must be a whole number >= 1 .* found \[-2\]"),
])
def test_a_count_in_a_file_that_is_not_a_whole_number_is_refused(edit, words):
    with pytest.raises(GeometryError, match=rf"^plate\.toml: {words}"):
        geometry_from_text(WING.replace(*edit), "plate.toml")


def test_a_count_given_that_is_not_a_whole_number_is_refused():
    with pytest.raises(GeometryError, match=r"plate\.toml: surface 'wing': the n_chord override must be a whole"):
        geometry_from_text(WING, "plate.toml", n_chord=0)
    with pytest.raises(GeometryError, match=r"the n_span override must be a whole number >= 1, got 2\.5"):
        geometry_from_text(WING, "plate.toml", n_span=2.5)
    secs = (Section((0, 0, 0), 1.0), Section((0, 1, 0), 1.0))
    for n_chord, n_span, key in ((0, 4, "n_chord"), (True, 4, "n_chord"), (4, -1, "n_span"), (4, (2.5,), "n_span")):
        with pytest.raises(GeometryError, match=f"surface 'w': {key} must be .*whole number >= 1"):
            build_lattice([Surface("w", secs, n_chord, n_span)])
    with pytest.raises(GeometryError, match="n_chord must be a positive integer, got True"):
        delta_wing(aspect_ratio=1.0, n_chord=True, n_span=8)


@pytest.mark.parametrize("args, words", [
    (["--n-chord", "0"], "--n-chord: must be >= 1, got 0"),
    (["--n-span", "2.5"], "--n-span: not a whole number: '2.5'"),
])
def test_the_cli_refuses_counts_that_are_not_whole(wig, args, words):
    r = wig("steady", *args)
    assert r.returncode == 2 and words in r.stderr


# ---------------------------------------------------------------------- 3. angles
@pytest.mark.parametrize("edit, words", [
    (("chord = 1.0\n", "chord = 1.0\nincidence_deg = 1e6\n"), r"surface 'wing' section 1: incidence_deg = 1000000\.0 "
                                                              r"is beyond \+-90 deg"),
    (("chord = 1.0\n", "chord = 1.0\nincidence_deg = -91\n"), r"surface 'wing' section 1: incidence_deg = -91 is"),
    (("n_chord = 4", "n_chord = 4\ndihedral_deg = 90"), r"surface 'wing': dihedral_deg = 90 is not within \(-90, 90\)"),
    (("n_chord = 4", "n_chord = 4\ndihedral_deg = -135.0"), r"surface 'wing': dihedral_deg = -135\.0 is not within"),
])
def test_angles_beyond_90_deg_in_a_file_are_refused(edit, words):
    with pytest.raises(GeometryError, match=rf"^plate\.toml: {words}"):
        geometry_from_text(WING.replace(*edit, 1), "plate.toml")


def test_angles_beyond_90_deg_by_the_api_are_refused():
    secs = (Section((0, 0, 0), 1.0), Section((0, 1, 0), 1.0, math.radians(120.0)))
    with pytest.raises(GeometryError, match=r"surface 'w' section 2: incidence 120 deg is beyond \+-90 deg"):
        build_lattice([Surface("w", secs, 2, 2)])
    with pytest.raises(GeometryError, match=r"surface 'delta': dihedral 90 deg is not within \(-90, 90\) deg"):
        delta_wing(aspect_ratio=1.0, n_chord=2, n_span=4, dihedral=math.radians(90.0))


@pytest.mark.parametrize("args, words", [
    (["--dihedral", "90"], "--dihedral 90 deg is outside (-90, 90) deg"),
    (["--wing", "rectangular", "--dihedral=-1e6"], "--dihedral -1e+06 deg is outside (-90, 90) deg"),
    (["--sweep", "95"], "--sweep 95 deg is outside (-90, 90) deg"),
])
def test_the_cli_refuses_angles_beyond_90_deg(wig, args, words):
    r = wig("steady", *args)
    assert r.returncode == 2 and words in r.stderr


# ---------------------------------------------------------------------- 4. units of the reference
MM_REFERENCE = "[reference]\nS = {S}\nb = {b}\nc_ref = {c}\nmoment_point = [0.0, 0.0, 0.0]\n"


@pytest.mark.parametrize("S, b, c, words", [
    (4.0, 4.0, 1.0, r"reference S = 4 m\^2 is more than 10 times smaller than the lattice's panel area, 4e\+06 m\^2"),
    (4e6, 4.0, 1.0, r"reference b = 4 m is more than 10 times smaller than the lattice's span \(y, or z\), 4000 m"),
    (4e6, 4000.0, 1.0, r"reference c_ref = 1 m is more than 10 times smaller than the lattice's mean chord"),
])
def test_a_wing_in_millimetres_with_a_reference_in_metres_is_refused(S, b, c, words):
    mm = WING.replace("2.0, 0.0]", "2000.0, 0.0]").replace("chord = 1.0", "chord = 1000.0")
    with pytest.raises(GeometryError, match=rf"^wing_mm\.toml: {words}"):
        geometry_from_text(mm + MM_REFERENCE.format(S=S, b=b, c=c), "wing_mm.toml")
    # consistent millimetres (a 4 km wing) are not this check's to refuse
    assert geometry_from_text(mm + MM_REFERENCE.format(S=4e6, b=4000.0, c=1000.0), "wing_mm.toml").n_rings == 64


def test_a_reference_of_another_body_is_refused_by_the_api():
    lat = rectangular_wing(n_chord=2, n_span=4)
    with pytest.raises(GeometryError, match=r"reference S = 1000 m\^2 is more than 10 times larger than the lattice's"):
        build_lattice(lat.surfaces, Reference(1000.0, 6.0, 1.0, "given", (0.0, 0.0, 0.0)))
    build_lattice(lat.surfaces, Reference(16.0, 6.8, 2.35, "given", (0.0, 0.0, 0.0)))  # within 10: a hull's share


# ---------------------------------------------------------------------- 6. nesting
def test_a_file_nested_too_deeply_is_refused_by_name(wig, tmp_path):
    deep = "a = " + "[" * 2000 + "]" * 2000 + "\n"
    with pytest.raises(GeometryError, match=r"^deep\.toml: cannot read geometry: arrays or tables nested too deeply"):
        geometry_from_text(deep, "deep.toml")
    path = tmp_path / "deep.toml"
    path.write_text(deep)
    r = wig("steady", "--wing", path)
    assert r.returncode == 2 and "deep.toml: cannot read geometry: arrays or tables nested too deeply" in r.stderr
    assert "RecursionError" not in r.stderr


# ---------------------------------------------------------------------- 7. memory, before building
def test_a_lattice_too_large_is_refused_on_its_counts_before_it_is_built(wig):
    t0 = time.perf_counter()
    with pytest.raises(GeometryError, match=r"^big\.toml: panel counts \(chordwise x spanwise\) 'wing' 100000000 x "
                                            r"16: 1600000000 rings, whose solve needs about .* GiB"):
        geometry_from_text(WING.replace("n_chord = 4", "n_chord = 100000000"), "big.toml")
    with pytest.raises(GeometryError, match=r"'wing' 4 x 16: 64 rings, .* more than the memory budget of 1e-06 GiB"):
        geometry_from_text(WING, "plate.toml", memory_budget=2**30 * 1e-6)
    r = wig("steady", "--n-chord", "100000", "--n-span", "100000")
    assert time.perf_counter() - t0 < 5.0
    assert r.returncode == 2 and "--n-chord 100000 x --n-span 100000: a lattice of 10000000000 rings needs" in r.stderr
    assert "MemoryError" not in r.stderr
    secs = (Section((0, 0, 0), 1.0), Section((0, 1, 0), 1.0))
    assert lattice_rings([Surface("w", secs, 3, (5,)), Surface("f", secs, 2, 4, mirrored=False)]) == 3 * 10 + 8


# ---------------------------------------------------------------------- 8. rates
def test_rates_beyond_the_quasi_steady_model_are_refused_before_solving(delta8):
    ref = delta8.reference
    flight = FlightCondition(10.0, 0.1, 0.0, (0.0, 20 * 10.0 / ref.c_ref, 0.0), (0.0, 0.0, 0.0))  # q c/V = 20
    with pytest.raises(InputError, match=r"body rates \(p, q, r\) = \(0, 200, 0\) rad/s .* not below 0\.5 of the "
                                         r"speed V = 10 m/s: beyond the quasi-steady model"):
        solve_steady(delta8, flight)
    roll = FlightCondition(10.0, 0.1, 0.0, (2 * 10.0 / ref.b, 0.0, 0.0), (0.0, 0.0, 0.0))  # p b/V = 2: tips at V
    system = assemble(delta8, None, wake_direction(roll, "freestream"))
    with pytest.raises(InputError, match=r"lattice point .* at 10 m/s, not below 0\.5"):
        solve_flight(system, roll)
    # a rotation centre far off the body moves every point: refused alike
    far = FlightCondition(10.0, 0.1, 0.0, (0.0, 0.0, 0.1), (0.0, 100.0, 0.0))
    with pytest.raises(InputError, match="beyond the quasi-steady model"):
        solve_steady(delta8, far)
    # flight rates are far inside the limit
    fine = FlightCondition(10.0, 0.1, 0.0, (0.2 * 10.0 / ref.b, 0.05 * 10 / ref.c_ref, 0.0), (0.0, 0.0, 0.0))
    assert check_rates(delta8, fine) == pytest.approx(0.15) and 0.15 < 0.5 * MAX_ROTATION_SPEED
    solve_flight(system, fine)


def test_the_cli_refuses_rates_beyond_the_model(wig):
    r = wig("steady", "--rates-hat", "0", "20", "0")
    assert r.returncode == 2 and "beyond the quasi-steady model" in r.stderr and len(r.stderr.splitlines()) == 1
    r = wig("steady", "--rates", "0", "0", "40", "--n-chord", "4", "--n-span", "8")
    assert r.returncode == 2 and "body rates (p, q, r) = (0, 0, 40) rad/s" in r.stderr


# ---------------------------------------------------------------------- 9. clearances in words
def test_a_point_below_the_ground_is_said_to_be_below_it(delta8):
    assert clearance_text(-0.26) == "0.26 m below the ground"
    assert clearance_text(0.26) == "0.26 m above the ground" and clearance_text(0.0) == "on the ground"
    g = ground_from_attitude(delta8, 0.05, math.radians(-10.0), 0.0, "trailing_edge")
    with pytest.raises(GroundContactError, match=r"lattice point \(0, 0, 0\) m is 0\.1\d* m below the ground") as exc:
        check_clearance(delta8, g)
    assert "-0." not in str(exc.value)
    g = ground_from_attitude(delta8, 0.05, 0.0, 0.0, "trailing_edge")
    with pytest.raises(GroundContactError, match=r"m is 0\.05 m above the ground \(the minimum clearance is 0\.1 m"):
        check_clearance(delta8, g, 0.1)


def test_the_models_contact_says_below_when_it_is():
    from aerodb.errors import ContactError

    assert "is 0.26 m below the ground" in str(ContactError(3, (0.0, 1.0, 0.2), "wing", -0.26))
    assert "is 0.01 m above the ground" in str(ContactError(3, (0.0, 1.0, 0.2), "wing", 0.01))
    assert "is on the ground" in str(ContactError(3, (0.0, 1.0, 0.2), "wing", 0.0))


def test_the_cli_says_below_the_ground(wig):
    r = wig("steady", "--pitch", "-10", "--h-over-c", "0.05", "--n-chord", "4", "--n-span", "8")
    assert r.returncode == 2 and "m is 0.1236 m below the ground" in r.stderr and "-0." not in r.stderr


# ---------------------------------------------------------------------- 10. --json records what was used
def test_json_inputs_record_the_counts_used(wig, tmp_path):
    path = tmp_path / "plate.toml"
    path.write_text(WING.replace("n_span = 8", "n_span = 6"))
    inputs = wig("steady", "--wing", path, "--json").json()["inputs"]
    assert inputs["n_chord"] == {"wing": 4} and inputs["n_span"] == {"wing": 6} and inputs["n_rings"] == 48
    assert inputs["panel_counts_from"] == "geometry file" and inputs["spacing"] == {"wing": {"chord": "cosine",
                                                                                             "span": "cosine"}}
    lip = wig("steady", "--wing", DATA / "lippisch_wig.toml", "--json").json()["inputs"]
    assert lip["n_chord"] == {"wing": 8, "fin": 4, "tailplane": 4} and lip["n_rings"] == 240
    assert lip["n_span"] == {"wing": 12, "fin": 4, "tailplane": 4}
    gen = wig("steady", "--n-chord", "4", "--n-span", "8", "--json").json()["inputs"]
    assert (gen["n_chord"], gen["n_span"], gen["n_rings"], gen["panel_counts_from"]) == (4, 8, 32, "options")
    default = wig("steady", "--json").json()["inputs"]
    assert (default["n_chord"], default["n_span"], default["n_rings"]) == (16, 32, 512)


def test_the_ground_check_still_names_the_point_in_a_solve(delta8):
    g = ground_from_attitude(delta8, 0.05, 0.0, math.radians(20.0), "apex")
    with pytest.raises(GroundContactError, match=r"below the ground"):
        solve_steady(delta8, FlightCondition(10.0, 0.1), g)
    assert np.isfinite(solve_steady(delta8, FlightCondition(10.0, 0.1),
                                    ground_from_attitude(delta8, 0.5, 0.1, 0.0, "apex")).gamma).all()


def test_a_mirrored_surface_in_the_plane_of_symmetry_is_refused():
    """A fin left mirrored (the default) would coincide with its own mirror half: a singular system
    and NaN loads, refused by name before any solve."""
    fin = WING.replace('name = "wing"', 'name = "fin"').replace("[0.0, 2.0, 0.0]", "[-0.2, 0.0, -1.0]")
    with pytest.raises(GeometryError, match="surface 'fin' lies in the plane of symmetry y = 0: mirrored"):
        geometry_from_text(fin, "fin.toml")
    assert geometry_from_text(fin.replace("mirrored = true", "mirrored = false"), "fin.toml").n_rings == 32
