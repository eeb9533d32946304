"""Steady cases: one flight condition of a lattice, in free air or at a height, and a sweep in height.

Contents
--------
- `SteadyCase`: a lattice, a flight condition, the attitude to the ground and the point its
  height is measured at.
- `run_steady(case, h_over_c)`: the JSON-ready record of one solve (h/c inf: free air).
- `height_sweep(case, h_over_c_list, progress)`: records over heights (a height in contact: a row with its reason).
- `reference_dict(lattice, reference, height_point)`: the reference record of an output.
"""

from __future__ import annotations

from dataclasses import dataclass
import math

from frames import Height
from vlm import FlightCondition, GroundContactError, SteadySettings, ground_at_h_over_c, solve_steady


@dataclass(frozen=True)
class SteadyCase:
    """Everything of a steady solve but the height.

    pitch, roll : attitude to the ground [rad]; height_point : name or (3,) [m];
    reference : `vlm.Reference` (moment point included).
    """

    lattice: object
    flight: FlightCondition
    pitch: float
    roll: float
    height_point: object
    settings: SteadySettings
    reference: object

    def ground(self, h_over_c: float):
        """The ground at h/c of the height point (None in free air, h/c inf)."""
        if math.isinf(h_over_c):
            return None
        return ground_at_h_over_c(self.lattice, h_over_c, self.pitch, self.roll, self.height_point)

    def reference_dict(self) -> dict:
        return reference_dict(self.lattice, self.reference, self.height_point)


def reference_dict(lattice, ref, height_point) -> dict:
    """The `reference` record of the JSON outputs: S, b, c_ref, moment point, height point."""
    name, p = lattice.point(height_point)
    return {"S": ref.S, "b": ref.b, "c_ref": ref.c_ref, "c_ref_definition": ref.c_ref_definition,
            "moment_point": list(ref.moment_point), "moment_point_name": ref.moment_point_name,
            "height_point": {"name": name, "coordinates": p.tolist()}}


def run_steady(case: SteadyCase, h_over_c: float) -> dict:
    """One steady solve as a record: h_over_c (inf: free air), h_measured_at (the height point's
    name), the pressure-jump coefficients, kutta_joukowski, linearised and CS_suction."""
    res = solve_steady(case.lattice, case.flight, case.ground(h_over_c), case.settings, case.reference)
    rec = Height(h_over_c, case.lattice.point(case.height_point)[0]).as_dict()
    rec.update(res.as_dict())
    return rec


def height_sweep(case: SteadyCase, h_over_c_list, progress=None) -> list[dict]:
    """Records of `run_steady` at each h/c; a height at which the lattice touches the ground is a
    row {"h_over_c", "error"} with the reason, the other heights kept. `progress(k, n, h)` is
    called after each."""
    rows = []
    for k, h in enumerate(h_over_c_list):
        try:
            rows.append(run_steady(case, h))
        except GroundContactError as exc:
            rows.append({"h_over_c": h, "error": str(exc)})
        if progress:
            progress(k + 1, len(h_over_c_list), h)
    return rows
