"""The vehicle's flight data beside its geometry: mass and inertia, propulsion, viscous drag,
control increments and limits (the paper's Table 1, its inertia formula and its eq. 27).

A vehicle file is a geometry file (read by `vlm.geometry`, format in `data/README.md`) with four
more tables, read here and nowhere else, each checked key by key ("did you mean ...?"):

    [mass]        weight_N, cg [m], length_m (overall length l), inertia_kg_m2 (Jxx, Jyy, Jzz
                  about the c.g., body axes), products_kg_m2 (Jxy, Jxz, Jyz; 0 in the paper)
    [propulsion]  max_power_W, efficiency: thrust Pi_max delta_T eta / u along x_B through the c.g.
    [drag]        CD_f: the viscous drag coefficient on S, independent of ground effect
    [controls]    max_deflection_deg, throttle (low, high), and [controls.Cx] ... [controls.Cn]:
                  the increments of eq. 27 per radian, keys de, da, dr (linear) and de2, da2,
                  dr2 (quadratic); body-axis coefficients on q S (b for Cl, Cn; c_ref for Cm)

Sign conventions of the controls (those of eq. 27): delta_e > 0 trailing edge down (more lift,
nose down: dCz/d delta_e < 0, dCm/d delta_e < 0); delta_a > 0 right aileron down (roll left:
dCl/d delta_a < 0); delta_r > 0 trailing edge left (side force to starboard, nose left:
dCy/d delta_r > 0, dCn/d delta_r < 0). Angles in radians inside.

The c.g. of [mass] must be the [reference] moment point of the geometry (moments are taken
about it): `pipelines.regen`, which reads both parts, checks that.

Contents
--------
- `Vehicle`: the flight data (SI); `Controls`: the control increments and limits.
- `load_vehicle(path)`, `vehicle_from_text(text, source)`: a vehicle file's flight tables.
- `has_flight_data(doc)`: whether a parsed geometry file carries flight tables.
- `vehicle_from_database(ds)`, `vehicle_json(vehicle)`: the flight data a database carries.
- `paper_inertia(mass, span, length)`: the paper's inertia formula.
- `VehicleError`: a vehicle file's table, key or value refused (an inertia no body has: not
  positive definite, or principal moments that break the triangle inequality).
- `G0`, `VEHICLE_SCHEMA`, `FLIGHT_TABLES`, `CONTROL_COEFFICIENTS`, `CONTROL_TERMS`.
"""

from __future__ import annotations

import json
import math
import tomllib
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from frames.files import check_keys

G0 = 9.80665  # m/s^2, standard gravity
#: the tables of a vehicle file that hold flight data (the rest is geometry)
FLIGHT_TABLES = ("mass", "propulsion", "drag", "controls")


class VehicleError(ValueError):
    """A vehicle file's flight data refused: the message names the file, the table and the key."""

VEHICLE_SCHEMA = {
    "mass": {"weight_N": "number", "cg": "3 numbers", "length_m": "number", "inertia_kg_m2": "3 numbers",
             "products_kg_m2": "3 numbers"},
    "propulsion": {"max_power_W": "number", "efficiency": "number"},
    "drag": {"CD_f": "number"},
    "controls": {"max_deflection_deg": "number", "throttle": "2 numbers", "Cx": "table", "Cy": "table",
                 "Cz": "table", "Cl": "table", "Cm": "table", "Cn": "table"},
    "increment": {"de": "number", "da": "number", "dr": "number", "de2": "number", "da2": "number", "dr2": "number"},
}
#: coefficient order of the control increments (body axes, as `aerodb.model` returns them)
CONTROL_COEFFICIENTS = ("Cx", "Cy", "Cz", "Cl", "Cm", "Cn")
#: term order of a row of `Controls.matrix`
CONTROL_TERMS = ("de", "da", "dr", "de2", "da2", "dr2")


def _number(v) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)


def _is(value, kind: str) -> bool:
    if kind == "number":
        return _number(value)
    if kind == "table":
        return isinstance(value, dict)
    n = {"3 numbers": 3, "2 numbers": 2}[kind]  # finite numbers, unlike a geometry's
    return isinstance(value, list) and len(value) == n and all(_number(v) for v in value)


def _check(path, where, table, schema, required=()):
    check_keys(path, where, table, VEHICLE_SCHEMA[schema], _is, VehicleError)
    missing = [k for k in required if k not in table]
    if missing:
        raise VehicleError(f"{path}: {where}: missing {', '.join(missing)}")


@dataclass(frozen=True)
class Controls:
    """Control increments (eq. 27) and limits. matrix (6, 6): rows Cx..Cn, columns de, da, dr,
    de2, da2, dr2 [per rad, per rad^2]; max_deflection [rad]; throttle (low, high)."""

    matrix: np.ndarray
    max_deflection: float
    throttle: tuple[float, float]

    def increments(self, de: float, da: float, dr: float, skip: tuple = ()) -> np.ndarray:
        """(dCx, dCy, dCz, dCl, dCm, dCn) of the deflections [rad]; skip: the indices (0 delta_e,
        1 delta_a, 2 delta_r) whose terms are left out (the database flies them)."""
        d = np.array([de, da, dr, de * de, da * da, dr * dr])
        for k in skip:
            d[k] = d[k + 3] = 0.0
        return self.matrix @ d


@dataclass(frozen=True)
class Vehicle:
    """A vehicle's flight data (SI); its geometry is the lattice of the same file (`vlm`)."""

    name: str
    weight: float            # N
    cg: np.ndarray           # (3,) m, body axes
    length: float            # m, overall
    inertia: np.ndarray      # (3, 3) kg m^2 about the c.g.
    max_power: float         # W
    efficiency: float
    CD_f: float
    controls: Controls

    @property
    def mass(self) -> float:
        """m = W / g0 [kg]."""
        return self.weight / G0

    def as_dict(self) -> dict:
        """The flight data, JSON-ready (the database attributes carry it)."""
        return {"name": self.name, "weight_N": self.weight, "mass_kg": self.mass, "cg": self.cg.tolist(),
                "length_m": self.length, "inertia_kg_m2": self.inertia.tolist(), "max_power_W": self.max_power,
                "efficiency": self.efficiency, "CD_f": self.CD_f,
                "controls": {"terms": list(CONTROL_TERMS), "coefficients": list(CONTROL_COEFFICIENTS),
                             "matrix": self.controls.matrix.tolist(),
                             "max_deflection_deg": math.degrees(self.controls.max_deflection),
                             "throttle": list(self.controls.throttle)}}


def paper_inertia(mass: float, span: float, length: float) -> np.ndarray:
    """The paper's inertia (its eq. under eq_euler): Jxx = 0.02 m b^2, Jyy = 0.02 m l^2,
    Jzz = 0.02 m (b^2 + l^2), products zero [kg m^2]."""
    return np.diag([0.02 * mass * span ** 2, 0.02 * mass * length ** 2, 0.02 * mass * (span ** 2 + length ** 2)])


def _check_inertia(path, j: np.ndarray, moments, products) -> None:
    """Refuse an inertia tensor no body has: not positive definite, or principal moments (the
    eigenvalues, products of inertia included) that break the triangle inequality J1 + J2 >= J3
    (each moment is the integral of the squared distance from its axis; the flat plate's J3 = J1 +
    J2 is the limit, the paper's inertia formula; 1e-9 relative allowed for round-off)."""
    given = f"inertia_kg_m2 {list(moments)}" + (f", products_kg_m2 {list(products)}" if products is not None else "")
    lam = np.linalg.eigvalsh(j)
    if np.any(lam <= 0):
        raise VehicleError(f"{path}: [mass] {given}: the inertia tensor must be positive definite, its principal "
                           f"moments are {', '.join(f'{x:.6g}' for x in lam)} kg m^2")
    a, b, c = np.sort(lam)
    if a + b < c * (1.0 - 1e-9):
        raise VehicleError(f"{path}: [mass] {given}: the principal moments {a:.6g}, {b:.6g}, {c:.6g} kg m^2 break "
                           f"the triangle inequality J1 + J2 >= J3 ({a:.6g} + {b:.6g} < {c:.6g}): no distribution "
                           "of mass has them (a flat plate is the limit, J3 = J1 + J2)")


def has_flight_data(doc: dict) -> bool:
    """Whether a parsed geometry file (a TOML document) carries any flight table: by its parsed
    tables (`[ mass ]` is one, a comment naming [mass] is none), never by its text."""
    return any(t in doc for t in FLIGHT_TABLES)


def load_vehicle(path) -> Vehicle:
    """The flight data of a vehicle file (`vehicle_from_text`)."""
    path = Path(path)
    try:
        text = path.read_text()
    except OSError as exc:
        raise VehicleError(f"{path}: cannot read vehicle: {exc}") from exc
    return vehicle_from_text(text, path)


def vehicle_from_text(text: str, source="vehicle") -> Vehicle:
    """The flight tables of a vehicle file's text, checked key by key (`VehicleError` naming
    `source`, the table and the key); the name is the file's `name`, else the source's stem."""
    path = Path(str(source))
    try:
        doc = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise VehicleError(f"{path}: cannot read vehicle: {exc}") from exc
    except RecursionError:
        raise VehicleError(f"{path}: cannot read vehicle: arrays or tables nested too deeply to parse") from None
    for table in FLIGHT_TABLES:
        if table not in doc:
            raise VehicleError(f"{path}: a vehicle file needs a [{table}] table (flightsim.vehicle)")
    _check(path, "[mass]", doc["mass"], "mass", ("weight_N", "cg", "length_m", "inertia_kg_m2"))
    _check(path, "[propulsion]", doc["propulsion"], "propulsion", ("max_power_W", "efficiency"))
    _check(path, "[drag]", doc["drag"], "drag", ("CD_f",))
    _check(path, "[controls]", doc["controls"], "controls", ("max_deflection_deg", "throttle"))
    m = doc["mass"]
    cg = np.array(m["cg"], float)
    for key, lo, hi in (("weight_N", 0, math.inf), ("length_m", 0, math.inf)):
        if not lo < m[key] < hi:
            raise VehicleError(f"{path}: [mass] {key} must be > 0, got {m[key]!r}")
    j = np.diag(np.array(m["inertia_kg_m2"], float))
    pxy, pxz, pyz = m.get("products_kg_m2", [0.0, 0.0, 0.0])
    j[0, 1] = j[1, 0] = -pxy
    j[0, 2] = j[2, 0] = -pxz
    j[1, 2] = j[2, 1] = -pyz
    _check_inertia(path, j, m["inertia_kg_m2"], m.get("products_kg_m2"))
    p = doc["propulsion"]
    if not (p["max_power_W"] > 0 and 0 < p["efficiency"] <= 1):
        raise VehicleError(f"{path}: [propulsion] needs max_power_W > 0 and 0 < efficiency <= 1, got {p}")
    if not doc["drag"]["CD_f"] >= 0:
        raise VehicleError(f"{path}: [drag] CD_f must be >= 0, got {doc['drag']['CD_f']!r}")
    c = doc["controls"]
    matrix = np.zeros((6, 6))
    for r, coef in enumerate(CONTROL_COEFFICIENTS):
        row = c.get(coef, {})
        _check(path, f"[controls.{coef}]", row, "increment")
        for k, term in enumerate(CONTROL_TERMS):
            matrix[r, k] = float(row.get(term, 0.0))
    lo, hi = c["throttle"]
    if not (0 <= lo < hi <= 1) or not 0 < c["max_deflection_deg"] <= 90:
        raise VehicleError(f"{path}: [controls] needs 0 <= throttle low < high <= 1 and 0 < max_deflection_deg "
                           f"<= 90, got {c['throttle']!r}, {c['max_deflection_deg']!r}")
    controls = Controls(matrix, math.radians(c["max_deflection_deg"]), (float(lo), float(hi)))
    return Vehicle(str(doc.get("name", path.stem)), float(m["weight_N"]), cg, float(m["length_m"]), j,
                   float(p["max_power_W"]), float(p["efficiency"]), float(doc["drag"]["CD_f"]), controls)


def vehicle_json(vehicle: Vehicle) -> str:
    return json.dumps(vehicle.as_dict(), sort_keys=True)


def vehicle_from_database(ds) -> Vehicle:
    """The flight data a database carries (`wig regen` of a vehicle file writes them), without a
    lattice; ValueError naming the database when it holds none."""
    text = ds.attrs.get("vehicle_data")
    if not text:
        raise ValueError(f"database {ds.attrs.get('vehicle', '?')!r} carries no vehicle flight data (mass, inertia, "
                         "propulsion, controls): build it with `wig regen VEHICLE.toml` from a vehicle file")
    d = json.loads(text)
    c = d["controls"]
    if tuple(c["terms"]) != CONTROL_TERMS or tuple(c["coefficients"]) != CONTROL_COEFFICIENTS:
        raise ValueError("the database's control increments are in another layout than this version reads")
    controls = Controls(np.array(c["matrix"], float), math.radians(c["max_deflection_deg"]), tuple(c["throttle"]))
    return Vehicle(d["name"], float(d["weight_N"]), np.array(d["cg"], float), float(d["length_m"]),
                   np.array(d["inertia_kg_m2"], float), float(d["max_power_W"]), float(d["efficiency"]),
                   float(d["CD_f"]), controls)


__all__ = ["Vehicle", "Controls", "VehicleError", "load_vehicle", "vehicle_from_text", "has_flight_data",
           "paper_inertia", "vehicle_json", "vehicle_from_database", "VEHICLE_SCHEMA", "FLIGHT_TABLES", "G0",
           "CONTROL_COEFFICIENTS", "CONTROL_TERMS"]
