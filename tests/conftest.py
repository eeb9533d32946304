"""Shared fixtures: small lattices, the validation data folder, databases (delta, vehicle)."""

import math
from dataclasses import dataclass
from pathlib import Path

import pytest

from vlm import delta_wing

DATA = Path(__file__).resolve().parents[1] / "data"


def delta_toml(name: str, n_chord: int, n_span: int, tables: str = "") -> str:
    """A geometry file's text: a mirrored delta, root chord 1 m, span 1.4 m, n_chord x n_span
    panels per half, then `tables` (a [database] table, say)."""
    return f"""name = "{name}"
[[surface]]
name = "wing"
mirrored = true
n_chord = {n_chord}
n_span = {n_span}
  [[surface.section]]
  leading_edge = [0.0, 0.0, 0.0]
  chord = 1.0
  [[surface.section]]
  leading_edge = [-1.0, 0.7, 0.0]
  chord = 0.0
""" + tables
ALPHA10 = math.radians(10.0)


@dataclass
class Run:
    """A command's exit status and what it printed."""

    returncode: int
    stdout: str
    stderr: str

    def json(self):
        """The one strict JSON object of stdout (NaN and Infinity refused, as a strict reader would)."""
        import json

        def bad(c):
            raise ValueError(f"non-strict JSON constant {c}")
        return json.loads(self.stdout, parse_constant=bad)


@pytest.fixture
def wig(capsys):
    """The `wig` command line called in-process (the tests of the process itself run it as one):
    wig("steady", "--json") -> Run(returncode, stdout, stderr)."""
    from pipelines.cli import main

    def run(*args) -> Run:
        capsys.readouterr()
        rc = main([str(a) for a in args])
        cap = capsys.readouterr()
        return Run(rc, cap.out, cap.err)
    return run


@pytest.fixture(scope="session")
def delta16():
    """AR-1.456 delta (70 deg sweep), 16 x 32 cosine lattice, root chord 1 m."""
    return delta_wing(aspect_ratio=1.456, n_chord=16, n_span=32)


@pytest.fixture(scope="session")
def delta8():
    """AR-1.456 delta, coarse 8 x 16 lattice for the cheap identities."""
    return delta_wing(aspect_ratio=1.456, n_chord=8, n_span=16)


@pytest.fixture(scope="session")
def delta_db(tmp_path_factory):
    """The default database of the coarse AR-1.456 delta (8 x 16 cosine, h at the trailing edge,
    default height grid, attitude and free-stream-wake nodes), written and read back once:
    (lattice, Dataset, path, Model)."""
    from aerodb import store
    from aerodb.database import build_database
    from aerodb.model import Model

    lat = delta_wing(aspect_ratio=1.456, n_chord=8, n_span=16)
    ds = build_database(lat, None, "trailing_edge", name="delta AR 1.456 (8x16)")
    path = store.write(ds, tmp_path_factory.mktemp("db") / "delta.h5")
    ds = store.load(path)
    return lat, ds, path, Model.from_dataset(ds)


@pytest.fixture(scope="session")
def vehicle():
    """The reference vehicle's flight data (data/reference_vehicle.toml)."""
    from flightsim.vehicle import load_vehicle

    return load_vehicle(DATA / "reference_vehicle.toml")


@pytest.fixture(scope="session")
def vehicle_lattice():
    """The reference vehicle's lattice at the file's panel counts (2352 rings)."""
    from vlm import load_geometry

    return load_geometry(DATA / "reference_vehicle.toml")


@pytest.fixture(scope="session")
def vehicle_derivatives(vehicle_lattice):
    """Table 2's derivatives of the vehicle's lattice (`longitudinal_derivatives`, the edge
    integration the vehicle flies, level flight, h/c of the c.g.) at a height and alpha [rad], each
    solved once per test run: at(h_over_c, alpha) -> dict."""
    from functools import lru_cache

    from pipelines.studies.derivatives import longitudinal_derivatives

    @lru_cache(maxsize=None)
    def at(h_over_c: float, alpha: float) -> dict:
        return longitudinal_derivatives(vehicle_lattice, float(h_over_c), float(alpha), height_point="cg",
                                        integration="edge")
    return at


@pytest.fixture(scope="session")
def shipped_vehicle():
    """The shipped database's vehicle study context (`pipelines.studies.vehicle.VehicleContext`,
    no solver): its flight model, trims and model derivatives."""
    from pipelines.studies.vehicle import VehicleContext

    return VehicleContext(DATA / "reference_vehicle.h5", with_solver=False)


#: the heights of the coarse vehicle database (h/c of the c.g.)
VEHICLE_HEIGHTS = [0.25, 0.32, 0.4, 0.5, 0.63, 0.8, 1.0, 1.5, 2.2, 3.5, 6.0]


#: the reference vehicle's control surfaces (its file's [[surface.control]] tables; eq. 27's signs:
#: the wing's and tailplane's normals point down, the fin's to starboard)
VEHICLE_CONTROLS = {
    "wing": 'name = "aileron"\nhinge = 0.75\nspan = [0.5, 0.95]\ngains = [-1.0, 1.0]',
    "fin": 'name = "rudder"\nhinge = 0.7\ngains = [-1.0, -1.0]',
    "tailplane": 'name = "elevator"\nhinge = 0.7\ngains = [1.0, 1.0]',
}


def vehicle_with_controls(name: str = "reference_vehicle_controls") -> str:
    """The reference vehicle's file (an elevator on the tailplane, ailerons on the wing and a rudder
    on the fin: VEHICLE_CONTROLS), renamed, its database keeping every force integration (the
    shipped file keeps the flown one only) for the tests that compare them."""
    import re

    text = (DATA / "reference_vehicle.toml").read_text()
    for surface, table in VEHICLE_CONTROLS.items():  # the file's own, as the tests here know them
        block = re.search(r'\[\[surface\.control\]\]\n((?:  .*\n?)+)', text.split(f'name = "{surface}"', 1)[1]).group(1)
        found = {k: v for k, v in re.findall(r'^\s*(\w+) = (.*?)(?:\s+#.*)?$', block, re.M)}
        want = dict(line.split(" = ", 1) for line in table.split("\n"))
        assert found == want, (surface, found, want)
    text = re.sub(r"\nintegrations = .*\n(?:\s+#.*\n)*", "\n", text, count=1)
    return text.replace('name = "reference_vehicle"', f'name = "{name}"', 1)


@pytest.fixture(scope="session")
def coarse_controls_db(tmp_path_factory):
    """`vehicle_with_controls` as `wig regen` makes its database, coarse (4 x 6 panels per segment,
    h/c 0.4 to 6): its path."""
    from pipelines.regen import regen

    d = tmp_path_factory.mktemp("coarse_controls")
    (d / "vehicle.toml").write_text(vehicle_with_controls())
    return regen(d / "vehicle.toml", d / "coarse.h5", d / "cache", n_chord=4, n_span=6,
                 h_over_c=[0.4, 0.5, 0.63, 0.8, 1.0, 1.5, 2.2, 3.5, 6.0]).path


@pytest.fixture(scope="session")
def coarse_vehicle_db(tmp_path_factory):
    """The reference vehicle's database as `wig regen` makes it (the vehicle file's nodes and flight
    data), coarse: 4 x 6 panels per segment, VEHICLE_HEIGHTS; built once per test run, its path."""
    from pipelines.regen import regen

    d = tmp_path_factory.mktemp("coarse_vehicle")
    return regen(DATA / "reference_vehicle.toml", d / "coarse.h5", d / "cache", n_chord=4, n_span=6,
                 h_over_c=VEHICLE_HEIGHTS).path


@pytest.fixture(scope="session")
def vehicle_db(vehicle):
    """A small model of the reference vehicle (4 x 6 panels per segment, heights 1-8, the default
    attitude nodes: a roll envelope of +-10 deg and nothing below h/c 1, which the envelope tests
    of trim and simulation reach), built once per test run."""
    from aerodb.database import build_database
    from aerodb.model import Model
    from vlm import load_geometry

    lat = load_geometry(DATA / "reference_vehicle.toml", n_chord=4, n_span=6)
    ds = build_database(lat, [1.0, 1.5, 2.0, 4.0, 8.0], "cg", origin=tuple(vehicle.cg), name=vehicle.name)
    return Model.from_dataset(ds)


