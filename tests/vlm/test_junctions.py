"""Broken multi-surface geometry is refused before any solve; round-off junctions are snapped."""

from pathlib import Path

import numpy as np
import pytest

from vlm import FlightCondition, GeometryError, Section, Surface, build_lattice, load_geometry, solve_steady

ROOT = Path(__file__).resolve().parents[2]
VEHICLE = (ROOT / "data" / "lippisch_wig.toml").read_text()


def _fin_moved(tmp_path, dz):
    """data/lippisch_wig.toml with its fin moved down by dz [m] (the T junction opened)."""
    text = VEHICLE.replace("leading_edge = [-4.4, 0.0, -0.3]", f"leading_edge = [-4.4, 0.0, {-0.3 + dz!r}]")
    top = "  leading_edge = [-5.0, 0.0, -1.6]\n  chord = 1.0\n\n[[surface]]"
    assert top in text
    text = text.replace(top, top.replace("-1.6]", f"{-1.6 + dz!r}]"))
    path = tmp_path / f"fin_{dz:g}.toml"
    path.write_text(text)
    return path


@pytest.mark.parametrize("dz", [1e-4, 1e-3, 1e-2])
def test_a_gapped_t_junction_is_refused_naming_both_surfaces_and_the_place(tmp_path, dz):
    # measured before this check: CL -2.87 / 0.003 / 0.290 against 0.319 joined (beta 5 deg)
    with pytest.raises(GeometryError, match=rf"'fin' and 'tailplane': edges {dz:.3g} m apart at \(-5, 0, "):
        load_geometry(_fin_moved(tmp_path, dz))


def test_a_fin_through_its_tailplane_is_a_crossing(tmp_path):
    with pytest.raises(GeometryError, match="'fin' and 'tailplane' cross each other at"):
        load_geometry(_fin_moved(tmp_path, -1e-3))


def test_crossing_plates_are_refused_even_along_grid_lines():
    # the plates cross along a grid line of each (the degenerate case for a segment-triangle test)
    a = Surface("plate_a", (Section((0, 0, 0), 1.0), Section((0, 1, 0), 1.0)), 4, 4, mirrored=False)
    b = Surface("plate_b", (Section((0.0, 0.5, -0.5), 1.0), Section((0.0, 0.5, 0.5), 1.0)), 4, 4, mirrored=False)
    with pytest.raises(GeometryError, match=r"'plate_a' and 'plate_b' cross each other at \(-?[0-9.]+, 0.5, 0\)"):
        build_lattice([a, b])


def test_shared_edges_and_separate_surfaces_are_accepted(tmp_path):
    assert load_geometry(ROOT / "data" / "lippisch_wig.toml").notes == ()
    assert load_geometry(_fin_moved(tmp_path, 0.2)).notes == ()  # 0.2 m apart: more than half a panel
    wing = Surface("wing", (Section((0, 0, 0), 1.0), Section((0, 1, 0), 1.0)), 4, 4, mirrored=True)
    fin = Surface("fin", (Section((0, 0, 0), 1.0), Section((0, 0, -0.8), 1.0)), 4, 4, mirrored=False)
    assert build_lattice([wing, fin]).notes == ()


def test_a_round_off_junction_is_snapped_said_so_and_solves_as_joined(tmp_path):
    joined = load_geometry(ROOT / "data" / "lippisch_wig.toml")
    snapped = load_geometry(_fin_moved(tmp_path, 1e-8))
    assert len(snapped.notes) == 1 and "'fin' and 'tailplane': 5 node(s)" in snapped.notes[0]
    assert "snapped onto 'tailplane' by up to 1e-08 m" in snapped.notes[0]
    flight = FlightCondition(speed=10.0, alpha=np.radians(5.0), beta=np.radians(5.0))
    cl = [solve_steady(lat, flight).coefficients["pressure_jump"]["CL"] for lat in (joined, snapped)]
    assert abs(cl[1] - cl[0]) < 1e-6 * abs(cl[0]), cl


def test_the_command_line_refuses_a_crossing_geometry_before_solving(tmp_path, wig):
    p = wig("steady", "--wing", _fin_moved(tmp_path, -1e-3), "--h-over-c", "1")
    assert p.returncode == 2
    lines = p.stderr.strip().splitlines()
    assert len(lines) == 1 and "cross each other" in lines[0] and "Traceback" not in p.stderr
