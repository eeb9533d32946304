"""A time-marched descent toward the ground (the unsteady lattice along a straight path).

Contents
--------
- `descent_settings(lattice, c_ref, steps_per_chord, ...)`: the march's settings, the time step
  the largest one the lattice allows when not given (`vlm.unsteady.fewest_steps_per_chord`).
- `run_descent(lattice, reference, kinematics, settings, progress)`: the series of both force
  integrations as a `CaseResult` (no check: the paper's curves are not available here).
"""

from __future__ import annotations

from frames import Height
from vlm.unsteady import UnsteadySettings, fewest_steps_per_chord, march

from ..results import CaseResult

#: the coefficients a descent keeps at each step (both integrations)
KEYS = ("CL", "CD", "CY", "Cl", "Cm", "Cn")


def descent_settings(lattice, c_ref: float, steps_per_chord: float | None = None, free_wake: bool = False,
                     impulsive_start: bool = False, min_clearance_over_c: float = 0.01, le_separation=None,
                     direct_sums: bool = False) -> UnsteadySettings:
    """UnsteadySettings of a descent: steps_per_chord None takes the largest time step the lattice
    allows (V dt = its trailing-edge panel chord); direct_sums turns the free wake's far-field
    approximations off (every velocity summed directly)."""
    spc = fewest_steps_per_chord(lattice, c_ref) if steps_per_chord is None else steps_per_chord
    direct = dict(merge_after_chords=None, free_wake_far_field=False) if direct_sums else {}
    return UnsteadySettings(steps_per_chord=spc, free_wake=free_wake, impulsive_start=impulsive_start,
                            min_clearance_over_c=min_clearance_over_c, le_separation=le_separation, **direct)


def run_descent(lattice, reference, kinematics, settings: UnsteadySettings, progress=None) -> CaseResult:
    """The march (`vlm.unsteady.march`) as a result: "series" (t [s], h/c of the height point,
    h_measured_at, the pressure-jump coefficients and "kutta_joukowski"), "dt" [s],
    "steps_per_chord". progress(k, n, record) after each step."""
    res = march(lattice, kinematics, settings, reference, progress)
    name = lattice.point(kinematics.height_point)[0]
    series = [{"t": r["t"], **Height(r["h_over_c"], name).as_dict(), **{k: r[k] for k in KEYS},
               "kutta_joukowski": {k: r["kutta_joukowski"][k] for k in KEYS}} for r in res.series]
    return CaseResult({"series": series, "dt": res.dt, "steps_per_chord": settings.steps_per_chord},
                      message="no check: the paper's curves are not available here (../shared/validation/README.md)")
