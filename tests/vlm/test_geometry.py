"""Lattice geometry: delta and rectangular generators, spacing, symmetry, TOML vehicles."""

import math

import numpy as np
import pytest

from conftest import DATA
from vlm import FlightCondition, GeometryError, delta_wing, ground_from_attitude, load_geometry, rectangular_wing
from vlm import solve_steady
from vlm.geometry import spacing


def test_delta_wing_dimensions():
    lat = delta_wing(aspect_ratio=1.456, root_chord=2.0, n_chord=6, n_span=12)
    ref = lat.reference
    assert ref.b == pytest.approx(1.456)          # b = AR c_r / 2
    assert ref.S == pytest.approx(1.456)          # S = b c_r / 2
    assert ref.b ** 2 / ref.S == pytest.approx(1.456)
    assert lat.panel_area.sum() == pytest.approx(ref.S, rel=1e-12)
    assert ref.c_ref == 2.0 and ref.moment_point_name == "apex"
    by_sweep = delta_wing(sweep=math.radians(70.0), n_chord=6, n_span=12)
    assert by_sweep.reference.b ** 2 / by_sweep.reference.S == pytest.approx(4 / math.tan(math.radians(70)))
    assert lat.reference_points["trailing_edge"] == (-2.0, 0.0, 0.0)
    assert lat.reference_points["root_chord_midpoint"] == (-1.0, 0.0, 0.0)


def test_ring_layout_katz_plotkin():
    """Rings start at the panel quarter chord, collocation at three quarters, n points down (+z)."""
    lat = rectangular_wing(aspect_ratio=4.0, chord=1.0, n_chord=4, n_span=8, chord_spacing="uniform")
    assert np.allclose(lat.ring_normal, [0, 0, 1]) and np.allclose(lat.normal, [0, 0, 1])
    first = lat.chord_index == 0
    assert np.allclose(lat.corners[first, 0, 0], -0.0625)    # quarter of a 0.25 m panel
    assert np.allclose(lat.collocation[first, 0], -0.1875)
    te = lat.corners[lat.te_ring]
    assert np.allclose(te[:, 2, 0], -1.0625)                   # a quarter panel behind the TE
    assert lat.shed.sum() == len(lat.te_ring)
    assert lat.ring_area.sum() == pytest.approx(lat.panel_area.sum())


def test_cosine_spacing_and_symmetry():
    f = spacing(8, "cosine")
    assert f[0] == 0 and f[-1] == 1 and np.allclose(f + f[::-1], 1)
    lat = delta_wing(aspect_ratio=1.0, n_chord=5, n_span=10)
    grid = lat.grids[0]
    assert np.allclose(grid[:, 5, 1], 0.0)                    # symmetry plane is a panel edge
    assert np.allclose(grid[:, ::-1, 1], -grid[:, :, 1])
    assert np.allclose(grid[:, ::-1, 0], grid[:, :, 0])
    dy = np.diff(grid[0, 5:, 1])
    assert dy[-1] < dy[0]                                      # clustered at the tips


def test_bad_spacing_name():
    with pytest.raises(GeometryError, match="unknown spacing 'sine'"):
        delta_wing(aspect_ratio=1.0, n_span=8, chord_spacing="sine")


@pytest.fixture(scope="module")
def vehicle():
    return load_geometry(DATA / "lippisch_wig.toml")


def test_toml_vehicle_and_t_junction(vehicle):
    lat = vehicle
    assert lat.surface_names == ("wing", "fin", "tailplane")
    fin, tail = lat.grids[1], lat.grids[2]
    # the fin's tip section is the tailplane's centre-line chord: a shared edge
    assert np.allclose(fin[:, -1], tail[:, tail.shape[1] // 2])
    assert lat.reference.S == 16.0 and lat.reference_points["cg"] == (-1.55, 0.0, -0.25)
    wing = lat.grids[0]
    assert wing[0, -1, 2] > 0.0                                # anhedral: tips down


def test_vehicle_in_ground_effect_lateral_response(vehicle):
    lat = vehicle
    g = ground_from_attitude(lat, 0.8, math.radians(4.0), 0.0, "cg")
    sym = solve_steady(lat, FlightCondition(20.0, math.radians(4.0)), g).coefficients["kutta_joukowski"]
    assert abs(sym["CY"]) < 1e-12 * sym["CL"] and abs(sym["Cn"]) < 1e-12 * sym["CL"]
    side = solve_steady(lat, FlightCondition(20.0, math.radians(4.0), math.radians(5.0)), g)
    c = side.coefficients["kutta_joukowski"]
    print("beta = 5 deg:", {k: round(v, 5) for k, v in c.items()})
    assert c["Cy"] < 0          # the fin pushes back against the sideslip (body y force to port)
    assert c["Cn"] > 0          # weathercock stability: nose turns into the wind


@pytest.mark.parametrize("edit, words", [
    (("n_chord = 8", "n_chrod = 8"), "surface 'wing': unknown key 'n_chrod'; did you mean 'n_chord'?"),
    (("mirrored = true", 'mirrored = "false"'), "surface 'wing': mirrored must be boolean, found 'false'"),
    (("n_span = 12 ", "n_span = 6.7 "), "surface 'wing': n_span must be integer or list of integers, found 6.7"),
    (("[[surface", "[[surfaces"), "top level: unknown key 'surfaces'; did you mean 'surface'?"),
    (("chord = 1.4", "chrod = 1.4"), "section 1: unknown key 'chrod'; did you mean 'chord'?"),
    (("\nb = 6.8", '\nb = "6.8"'), "[reference]: b must be number, found '6.8'"),
])
def test_geometry_file_is_strict(tmp_path, edit, words, wig):
    """A typo key, a string for a boolean, a float for a count or a wrong table name is refused
    naming the file, the table and the key (the loader once used the default or read "false" as
    true), and the command line says it in one line with exit 2."""
    text = (DATA / "lippisch_wig.toml").read_text()
    assert edit[0] in text
    bad = tmp_path / "bad.toml"
    bad.write_text(text.replace(edit[0], edit[1], -1 if edit[0] == "[[surface" else 1))
    with pytest.raises(GeometryError) as exc:
        load_geometry(bad)
    assert str(bad) in str(exc.value) and words in str(exc.value)
    p = wig("steady", "--wing", bad)
    lines = p.stderr.strip().splitlines()
    assert p.returncode == 2 and len(lines) == 1 and words in lines[0] and "Traceback" not in p.stderr


def test_root_incidence_of_a_mirrored_wing_with_dihedral_stays_in_the_mirror_plane(tmp_path):
    """A mirrored surface's root section turns about y: with anhedral and root incidence both
    halves share the root chord (it turned about the segment's y-z axis before, 1 cm out of y = 0
    on the reference vehicle, a gap between the halves)."""
    from aerodb.database import is_mirror_symmetric

    path = tmp_path / "w.toml"
    path.write_text("""[[surface]]
name = "w"
n_chord = 4
n_span = 4
dihedral_deg = -3.0
  [[surface.section]]
  leading_edge = [0.0, 0.0, 0.0]
  chord = 3.0
  incidence_deg = -4.0
  [[surface.section]]
  leading_edge = [-2.0, 3.0, 0.0]
  chord = 0.5
""")
    lat = load_geometry(path)
    root = lat.grids[0][:, lat.grids[0].shape[1] // 2]
    assert np.max(np.abs(root[:, 1])) < 1e-12
    assert root[-1, 2] == pytest.approx(-3.0 * math.sin(math.radians(4.0)), rel=1e-12)  # nose down: TE up
    assert is_mirror_symmetric(lat)
