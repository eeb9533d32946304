"""Leading-edge separation of the unsteady lattice against Polhamus' measured deltas (NASA TN
D-3767, Fig. 12): the suction analogy at every step, or the experimental free sheets.

Contents
--------
- `TOLERANCE`, `STEADY_TOLERANCE`, `SETTLED`: the criteria of the checks.
- `LE_CASES`: the wings and angles; `le_separation_delta(...)`: the case, a `CaseResult`.
- `le_separation_checks(out)`: its checks.
"""

from __future__ import annotations

import math

import numpy as np

from vlm import FlightCondition, delta_wing, solve_steady

from ..results import CaseResult, Check
from .polhamus import analogy_CL, polhamus_constants, read_polhamus

#: the march's CL against the measured points
TOLERANCE = 0.12
#: with the suction analogy, the march against the steady lattice's analogy
STEADY_TOLERANCE = 5e-3
#: the spread of CL over the last chord travelled, over its mean
SETTLED = 1e-3
_LE_LABEL = {"suction_analogy": "suction analogy at every step", "free_sheets": "leading-edge sheets (EXPERIMENTAL)"}


LE_CASES = ((1.0, (5.0, 10.0, 15.0, 20.0)), (2.0, (6.0, 9.0, 12.0, 15.0)))


def le_separation_delta(cases=LE_CASES, n_chord=16, n_span=32, chords=None, steps_per_chord=16.0,
                        progress=None, speed=1.0, model: str = "suction_analogy", free_wake: bool = True) -> CaseResult:
    """Leading-edge separation of the unsteady solver against Polhamus' experiments.

    Each wing (flat delta, uniform n_chord x n_span lattice, free air) starts
    from its steady attached solution at constant alpha (the march's default)
    and travels `chords` root chords (default 2 for the analogy, 10 for the
    sheets) with the leading-edge model `model` of `vlm.unsteady.UnsteadySettings`:
    "suction_analogy" (Polhamus' vortex lift at every step) or "free_sheets"
    (EXPERIMENTAL: leading-edge sheets), with a free wake (the analogy also with the
    prescribed one: free_wake=False; the sheets always need the free wake). Its CL is the
    mean of the pressure-jump CL over the last chord travelled, with that chord's
    smallest and largest values (the step-to-step noise). The measured CL at that
    alpha is interpolated linearly between the digitized points of TN D-3767
    Fig. 12; beside it, the steady solution of the same lattice, attached and with
    the suction analogy (`SteadySettings.le_separation`), and Polhamus' closed
    form Kp sin a cos^2 a + Kv cos a sin^2 a with the Kp, Kv of the 16 x 32 cosine
    lattice (as `polhamus_delta`). `within_tolerance` is |CL / CL_measured - 1| <
    `TOLERANCE`. Checks: `le_separation_checks`. Its CSV and figure:
    `pipelines.reports.validation`.

    Raises InputError for fewer than 1 chord, a non-integral steps_per_chord or an
    unknown model.
    """
    from vlm.errors import InputError
    from vlm.steady import SteadySettings
    from vlm.unsteady import LE_MODELS, Kinematics, UnsteadySettings, march

    if model not in [m for m in LE_MODELS if m]:
        raise InputError(f"le-separation validation: model must be one of "
                         f"{', '.join(repr(m) for m in LE_MODELS if m)}, got {model!r}")
    if chords is None:
        chords = 2.0 if model == "suction_analogy" else 10.0
    if not (math.isfinite(chords) and chords >= 1.0):
        raise InputError(f"le-separation validation: chords travelled must be finite and >= 1 (the CL is the "
                         f"mean over the last chord), got {chords!r}")
    if not (math.isfinite(steps_per_chord) and steps_per_chord >= 1 and float(steps_per_chord).is_integer()):
        raise InputError(f"le-separation validation: steps_per_chord must be a whole number >= 1, "
                         f"got {steps_per_chord!r}")

    data = read_polhamus()
    rows, constants, histories = [], [], []
    sheets = model == "free_sheets"
    settings = UnsteadySettings(steps_per_chord=steps_per_chord, free_wake=free_wake or sheets, le_separation=model,
                                ground=False)
    for ar, alphas in cases:
        lat = delta_wing(aspect_ratio=ar, n_chord=n_chord, n_span=n_span, chord_spacing="uniform",
                         span_spacing="uniform")
        sweep = math.atan(4.0 / ar)
        Kp, Kv = polhamus_constants(delta_wing(aspect_ratio=ar, n_chord=16, n_span=32), sweep, math.radians(2.0))
        pts = data[ar]
        for a_deg in alphas:
            a = math.radians(a_deg)
            kin = Kinematics(speed, 0.0, a, h_start=10.0 * lat.reference.c_ref,
                             distance=chords * lat.reference.c_ref, height_point="apex")
            res = march(lat, kin, settings)
            cl = np.array([r["CL"] for r in res.series])
            last = cl[-int(steps_per_chord):]
            measured = float(np.interp(a_deg, pts[:, 0], pts[:, 1]))
            attached = solve_steady(lat, FlightCondition(speed, a)).coefficients["pressure_jump"]["CL"]
            separated = solve_steady(lat, FlightCondition(speed, a), settings=SteadySettings(
                le_separation="suction_analogy")).coefficients["pressure_jump"]["CL"]
            row = {"aspect_ratio": ar, "alpha_deg": a_deg, "CL": float(last.mean()), "CL_min": float(last.min()),
                   "CL_max": float(last.max()), "CL_measured": measured, "rel_error": float(last.mean()) / measured - 1,
                   "CL_attached": float(attached), "CL_steady_analogy": float(separated),
                   "CL_analogy_closed_form": float(analogy_CL(a, Kp, Kv))}
            row["within_tolerance"] = bool(abs(row["rel_error"]) < TOLERANCE)
            rows.append(row)
            histories.append({"aspect_ratio": ar, "alpha_deg": a_deg,
                              "chords": [r["t"] * speed / lat.reference.c_ref for r in res.series],
                              "CL": cl.tolist()})
            if progress:
                progress(row)
        constants.append({"aspect_ratio": ar, "Kp": Kp, "Kv": Kv})
    out = {"reference": "Polhamus, NASA TN D-3767 (1966), Fig. 12, experiments (digitized)",
           "model": model,
           "method": (f"unsteady lattice, {_LE_LABEL[model]}, {'free' if settings.free_wake else 'prescribed'} wake, "
                      f"from the steady attached solution, "
                      f"{chords:g} chords, {steps_per_chord:g} steps per chord; CL: mean over the last chord"),
           "lattice": {"n_chord": n_chord, "n_span": n_span, "spacing": "uniform"},
           "settings": ({"le_sheet_start": settings.le_sheet_start, "sheet_core": settings.sheet_core,
                         "wake_core_radius_over_c": settings.wake_core_radius_over_c} if sheets else
                        {"wake": "free" if settings.free_wake else "prescribed"}),
           "tolerance": TOLERANCE, "rows": rows, "cl_history": histories, "polhamus_constants": constants,
           "worst_rel_error": max(abs(r["rel_error"]) for r in rows)}
    return CaseResult(out, le_separation_checks(out))


def le_separation_checks(out: dict) -> list[Check]:
    """The marches' CL within `TOLERANCE` of Polhamus' points; with the suction analogy also
    settled (the last chord's spread below `SETTLED`) on the steady lattice's analogy (within
    `STEADY_TOLERANCE`: the free wake settles close to the rigid one); the attached lattice below
    every point. The experimental sheets are judged against the measurements alone."""
    rows = out["rows"]
    where = ", ".join(f"AR {ar:g} {min(r['alpha_deg'] for r in rows if r['aspect_ratio'] == ar):g}-"
                      f"{max(r['alpha_deg'] for r in rows if r['aspect_ratio'] == ar):g} deg"
                      for ar in dict.fromkeys(r["aspect_ratio"] for r in rows))
    label = _LE_LABEL[out["model"]]
    checks = [Check.below(f"Leading-edge separation ({label}), deltas {where}: CL of the march",
                          max(abs(r["rel_error"]) for r in rows), TOLERANCE, unit="%", source=out["reference"],
                          why="largest |CL / CL measured - 1|, CL the mean over the last chord")]
    if out["model"] == "suction_analogy":
        checks += [
            Check.below(f"Leading-edge separation, deltas {where}: the march on the steady lattice's analogy",
                        max(abs(r["CL"] / r["CL_steady_analogy"] - 1) for r in rows), STEADY_TOLERANCE, unit="%",
                        why="the free wake settles close to the rigid one"),
            Check.below(f"Leading-edge separation, deltas {where}: CL settled over the last chord",
                        max((r["CL_max"] - r["CL_min"]) / r["CL"] for r in rows), SETTLED, unit="%",
                        why="the largest spread of the last chord's CL over its mean")]
    checks.append(Check.below(f"Leading-edge separation, deltas {where}: attached flow below the measurements",
                              max(r["CL_attached"] / r["CL_measured"] for r in rows), 1.0, source=out["reference"],
                              why="the largest CL attached / CL measured"))
    return checks
