"""A vehicle's flight data that cannot be right are refused by name: an inertia no body has, a c.g.
off the vehicle's lattice, a file nested too deeply; and a vehicle is known by its parsed tables,
never by its text."""

import pytest

from conftest import DATA
from flightsim.vehicle import VehicleError, has_flight_data, vehicle_from_text
from vlm import GeometryError

TEXT = (DATA / "reference_vehicle.toml").read_text()
INERTIA = "inertia_kg_m2 = [924.7387028190054, 719.9522772812327, 1644.690980100238]"
PRODUCTS = "products_kg_m2 = [0.0, 0.0, 0.0]"


def _read(tmp_path, text, name="vehicle.toml"):
    from pipelines.regen import read_vehicle_file

    path = tmp_path / name
    path.write_text(text)
    return read_vehicle_file(path, n_chord=4, n_span=6)


def test_the_reference_vehicle_is_read_unchanged(vehicle_lattice):
    from pipelines.regen import read_vehicle_file

    text, doc, lattice, vehicle = read_vehicle_file(DATA / "reference_vehicle.toml")
    assert lattice.n_rings == vehicle_lattice.n_rings == 2352 and vehicle.name == "reference_vehicle"
    # the paper's inertia is a flat plate's, Jzz = Jxx + Jyy: the limit of the triangle inequality, accepted
    j = vehicle.inertia
    assert j[2, 2] == pytest.approx(j[0, 0] + j[1, 1], rel=1e-12)
    assert read_vehicle_file(DATA / "lippisch_wig.toml")[3] is None


@pytest.mark.parametrize("inertia, products, words", [
    ("[100.0, 100.0, 300.0]", None, r"inertia_kg_m2 \[100\.0, 100\.0, 300\.0\], products_kg_m2 .*: the principal "
                                    r"moments 100, 100, 300 kg m\^2 break the triangle inequality J1 \+ J2 >= J3 "
                                    r"\(100 \+ 100 < 300\)"),
    ("[900.0, 100.0, 700.0]", None, r"inertia_kg_m2 \[900\.0, 100\.0, 700\.0\].*: the principal moments 100, 700, "
                                    r"900 kg m\^2 break the triangle inequality"),
    # diagonal moments that satisfy it, a product that moves the principal moments out of it
    ("[500.0, 500.0, 900.0]", "[460.0, 0.0, 0.0]", r"inertia_kg_m2 \[500\.0, 500\.0, 900\.0\], products_kg_m2 "
                                                   r"\[460\.0, 0\.0, 0\.0\]: the principal moments 40, 900, 960"),
    ("[500.0, -10.0, 600.0]", None, r"inertia_kg_m2 \[500\.0, -10\.0, 600\.0\].*: the inertia tensor must be "
                                    r"positive definite"),
    ("[100.0, 100.0, 100.0]", "[0.0, 0.0, 150.0]", r"inertia_kg_m2 .*: the inertia tensor must be positive definite, "
                                                   r"its principal moments are -50"),
])
def test_an_inertia_no_body_has_is_refused(inertia, products, words):
    text = TEXT.replace(INERTIA, f"inertia_kg_m2 = {inertia}")
    if products is not None:
        text = text.replace(PRODUCTS, f"products_kg_m2 = {products}")
    with pytest.raises(VehicleError, match=rf"^bad\.toml: \[mass\] {words}"):
        vehicle_from_text(text, "bad.toml")
    # a product that keeps the principal moments inside is taken; on the paper's inertia (a flat plate's, at
    # the limit) none is: a product of inertia Jxz needs mass off the plate, which raises Jxx and Jyy
    ok = TEXT.replace(INERTIA, "inertia_kg_m2 = [1000.0, 800.0, 1500.0]")
    assert vehicle_from_text(ok.replace(PRODUCTS, "products_kg_m2 = [0.0, 50.0, 0.0]"), "ok.toml").inertia[0, 2] == -50
    with pytest.raises(VehicleError, match="break the triangle inequality"):
        vehicle_from_text(TEXT.replace(PRODUCTS, "products_kg_m2 = [0.0, 50.0, 0.0]"), "bad.toml")


@pytest.mark.parametrize("cg, words", [
    ("[-1813.0, 0.0, -100.0]", r"cg \[-1813\.0, 0\.0, -100\.0\] is 1810 m outside the lattice's bounding box"),
    ("[-1.813, 0.0, 9.0]", r"cg \[-1\.813, 0\.0, 9\.0\] is 8\.737 m outside the lattice's bounding box"),
])
def test_a_cg_off_the_vehicle_is_refused(tmp_path, cg, words):
    text = TEXT.replace("[-2.0517, 0.0, -0.1]", cg)  # [mass] cg, [reference] moment_point and the point alike
    with pytest.raises(VehicleError, match=rf"vehicle\.toml: \[mass\] {words} \(x -5\.917 to 0, y -3\.399 to 3\.399, z -4\.604 to 0\.2632 m\), more than the "
                                           r"reference chord c_ref = 2\.353 m"):
        _read(tmp_path, text)


def test_a_cg_within_a_chord_of_the_lattice_is_taken(tmp_path):
    text = TEXT.replace("[-2.0517, 0.0, -0.1]", "[-1.813, 0.0, -2.0]")  # above the wing, below the tail: inside
    assert _read(tmp_path, text)[3].cg.tolist() == [-1.813, 0.0, -2.0]


def test_a_vehicle_is_known_by_its_tables_not_its_text(tmp_path):
    spaced = TEXT.replace("[mass]\n", "[ mass ]\n").replace("[drag]\n", "[  drag  ]\n")
    assert spaced != TEXT
    text, doc, lattice, vehicle = _read(tmp_path, spaced)
    assert has_flight_data(doc) and vehicle is not None and vehicle.weight == 9806.0
    plain = (DATA / "lippisch_wig.toml").read_text()
    commented = "# a vehicle file would add [mass], [propulsion], [drag] and [controls]\n" + plain.replace(
        "[[surface]]", "# [mass] is not here\n[[surface]]", 1)
    text, doc, lattice, vehicle = _read(tmp_path, commented, "plain.toml")
    assert not has_flight_data(doc) and vehicle is None and "[mass]" in text
    assert has_flight_data({"mass": {}}) and not has_flight_data({"name": "[mass]"})


def test_a_vehicle_file_nested_too_deeply_is_refused_by_name(tmp_path):
    deep = TEXT + "\nextra = " + "[" * 2000 + "]" * 2000 + "\n"
    with pytest.raises(VehicleError, match=r"^deep\.toml: cannot read vehicle: arrays or tables nested too deeply"):
        vehicle_from_text(deep, "deep.toml")
    with pytest.raises(GeometryError, match=r"deep\.toml: cannot read geometry: arrays or tables nested too deeply"):
        _read(tmp_path, deep, "deep.toml")
