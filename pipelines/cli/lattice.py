"""The lattice commands: `wig steady`, `wig sweep-height`, `wig descent`, `wig tensors`.

Their wing is a generated delta or rectangle (`--wing delta|rectangular` with its shape and
lattice options) or a geometry file (which sets its own shape and counts). Heights are h/c of the
`--height-at` point over the lattice's c_ref; the JSON states the point (`h_measured_at`).

Contents
--------
- `COMMANDS`: their rows of the command table.
- `lattice_of(a)`, `flight_case(a)`: the lattice and the steady case of the options;
  `deflections(a)`: the --deflect options as {control: delta [rad]}.
- `cmd_steady`, `cmd_sweep_height`, `cmd_descent`, `cmd_tensors`: the commands.
"""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path

import frames

from ..progress import Progress
from .options import (ALPHA, FLIGHT, HEIGHT_AT, JSON, LE_SEPARATION, MOMENT_POINT, PITCH, RHO, ROLL_OPT, SOLVER,
                      SPEED, WING, Command, CommandError, Group, check_output, emit, finite, finite_h_over_c, h_over_c,
                      opt, png, point, positive, positive_int)

#: the generated wings' shape and lattice options and their defaults
WING_DEFAULTS = {"aspect_ratio": None, "sweep": None, "root_chord": 1.0, "dihedral": 0.0, "n_chord": 16,
                 "n_span": 32, "spacing": "cosine"}


def lattice_of(a):
    """The lattice of the wing options, refused before it is built when its influence matrix would
    not fit the memory budget (--max-memory: on the counts of the options or of the file), and a
    --dihedral or --sweep outside (-90, 90) deg (at 90 deg the wing folds onto itself)."""
    from vlm import VLMError, delta_wing, load_geometry, rectangular_wing
    from vlm.steady import MEMORY_FRACTION, check_memory, machine_memory

    w = a.wing
    budget = a.max_memory * 2**30 if a.max_memory is not None else (MEMORY_FRACTION * machine_memory() or None)
    if w not in ("delta", "rectangular"):
        # a geometry file carries its own shape and counts: a generator's option would be dropped
        given = ["--" + n.replace("_", "-") for n in WING_DEFAULTS if getattr(a, n) is not None]
        if given:
            raise CommandError(f"--wing {w}: a geometry file sets its own shape and panel counts; "
                               f"{', '.join(given)}: options of the generated wings (--wing delta or rectangular) only")
        if not Path(w).is_file():
            raise CommandError(f"--wing: {w!r} is neither 'delta', 'rectangular' nor a geometry file")
        lat = load_geometry(w, memory_budget=budget)
    else:
        if w == "delta" and a.sweep is not None and a.aspect_ratio is not None:
            raise CommandError("--sweep and --aspect-ratio both set the delta's planform: give one")
        if w == "rectangular" and a.sweep is not None:
            raise CommandError("--sweep applies to --wing delta only (a rectangular wing has no sweep)")
        for name, value in WING_DEFAULTS.items():
            if getattr(a, name) is None:
                setattr(a, name, value)
        for flag, value in (("--dihedral", a.dihedral), ("--sweep", a.sweep)):
            if value is not None and not abs(value) < 90.0:
                raise CommandError(f"{flag} {value:g} deg is outside (-90, 90) deg: at 90 deg or more the wing "
                                   "folds onto itself")
        try:  # the counts before the lattice: its grids alone would not fit beyond the budget
            check_memory(a.n_chord * a.n_span, budget)
        except VLMError as exc:
            raise CommandError(f"--n-chord {a.n_chord} x --n-span {a.n_span}: {exc}") from None
        common = dict(n_chord=a.n_chord, n_span=a.n_span, chord_spacing=a.spacing, span_spacing=a.spacing,
                      dihedral=math.radians(a.dihedral))
        if w == "delta":
            shape = {"sweep": math.radians(a.sweep)} if a.sweep is not None else {
                "aspect_ratio": a.aspect_ratio if a.aspect_ratio is not None else 1.456}
            lat = delta_wing(root_chord=a.root_chord, **shape, **common)
        else:
            lat = rectangular_wing(aspect_ratio=a.aspect_ratio if a.aspect_ratio is not None else 6.0,
                                   chord=a.root_chord, **common)
    for note in lat.notes:
        print(f"note: {note}", file=sys.stderr)
    return lat


def _lattice_and_reference(a):
    """The lattice of the wing options, its reference moved to --moment-point if given, and the
    --height-at point (an unknown name refused here, before any solve)."""
    lat = lattice_of(a)
    if getattr(a, "deflect", None):
        d = deflections(a)
        src = lat.build_args.get("source") or {}
        limit = ((src.get("doc") or {}).get("controls") or {}).get("max_deflection_deg") if isinstance(src, dict) else None
        known = {c.name for c in lat.controls}
        for name, delta in d.items():  # an unknown control is refused by Lattice.deflected, by name
            if name in known and limit is not None and abs(math.degrees(delta)) > float(limit):
                raise CommandError(f"--deflect {name} {math.degrees(delta):g}: beyond the vehicle's limit of {limit:g} deg "
                                   f"([controls] max_deflection_deg of {src.get('file', 'its file')})")
        lat = lat.deflected(d)
    ref = lat.reference
    mp = point(a.moment_point)
    if mp is not None:
        name, p = lat.point(mp)
        ref = ref.with_moment_point(p, name)
    hp = point(a.height_at)
    lat.point(hp)
    return lat, ref, hp


def deflections(a) -> dict:
    """{control: delta [rad]} of the --deflect options (a name given twice refused)."""
    out = {}
    for name, deg in a.deflect or ():
        if name in out:
            raise CommandError(f"--deflect {name} given twice")
        try:
            out[name] = math.radians(finite(deg))
        except argparse.ArgumentTypeError as exc:
            raise CommandError(f"--deflect {name} {deg}: {exc}") from None
    return out


def _le_model(a):
    """The leading-edge model of --le-separation (None: attached flow)."""
    return "suction_analogy" if a.le_separation else None


def _flow_label(a):
    return "leading edges separated (suction analogy)" if a.le_separation else "attached flow"


def flight_case(a):
    """The steady case (`pipelines.studies.steady.SteadyCase`) of the wing and flight options."""
    from vlm import FlightCondition, SteadySettings

    from ..studies.steady import SteadyCase

    lat, ref, hp = _lattice_and_reference(a)
    alpha, beta, roll = math.radians(a.alpha), math.radians(a.beta), math.radians(a.roll)
    pitch = math.radians(a.pitch) if a.pitch is not None else frames.level_pitch(alpha, beta, roll)
    if a.rates_hat is not None:
        rates = tuple(frames.dimensional_rates(a.rates_hat, a.speed, ref.b, ref.c_ref))
    else:
        rates = tuple(a.rates) if a.rates is not None else (0.0, 0.0, 0.0)
    centre = tuple(a.rotation_centre) if a.rotation_centre is not None else tuple(ref.moment_point)
    flight = FlightCondition(a.speed, alpha, beta, rates, centre, a.rho)
    settings = SteadySettings(wake_length_over_c=a.wake_length, wake_direction=a.wake_direction,
                              le_separation=_le_model(a))
    return SteadyCase(lat, flight, pitch, roll, hp, settings, ref)


def _inputs(a, lat, **more) -> dict:
    """The options as used: a geometry file's own panel counts and spacings (per surface, n_span
    per segment on one side of a mirrored surface, as the file gives them), not the generated
    wings' defaults; the lattice's ring count."""
    d = {k: v for k, v in vars(a).items() if k not in ("command_spec", "debug")}
    d["h_measured_at"] = d.pop("height_at", None)
    if "deflect" in d:
        d["deflect_deg"] = {k: math.degrees(v) for k, v in deflections(a).items()}
        del d["deflect"]
    if d.get("pitch") is None and "pitch" in d:
        d["pitch_level_flight"] = True
    if a.wing not in ("delta", "rectangular"):
        d["n_chord"] = {s.name: s.n_chord for s in lat.surfaces}
        d["n_span"] = {s.name: list(s.n_span) if isinstance(s.n_span, tuple) else s.n_span for s in lat.surfaces}
        d["spacing"] = {s.name: {"chord": s.chord_spacing, "span": s.span_spacing} for s in lat.surfaces}
        d["panel_counts_from"] = "geometry file"
    else:
        d["panel_counts_from"] = "options"
    d["n_rings"] = lat.n_rings
    return {**d, **more}


def cmd_steady(a):
    from ..reports.steady import render_steady
    from ..studies.steady import run_steady

    case = flight_case(a)
    rec = run_steady(case, a.h_over_c)
    header = (f"steady lattice: {case.lattice.n_rings} rings, alpha {a.alpha} deg, beta {a.beta} deg, "
              f"pitch {math.degrees(case.pitch):.3f} deg, roll {a.roll} deg, V {a.speed} m/s, "
              f"{frames.Height(a.h_over_c, rec['h_measured_at'])}")
    emit(a, {"inputs": _inputs(a, case.lattice), "reference": case.reference_dict(), **rec},
         lambda: render_steady(rec, header, a.le_separation))


def cmd_sweep_height(a):
    from ..reports.steady import plot_height_sweep, render_sweep
    from ..studies.steady import height_sweep, run_steady

    check_output(a.plot, "--plot")
    case = flight_case(a)
    with Progress("steady solves") as bar:
        rows = height_sweep(case, a.h_over_c, lambda k, n, h: bar.update(k, n, f"h/c {h:g}"))
    free = run_steady(case, math.inf)
    title = (f"{a.wing} AR {case.reference.b ** 2 / case.reference.S:.4g}, alpha {a.alpha} deg, "
             f"pitch {math.degrees(case.pitch):.2f} deg, h at {case.reference_dict()['height_point']['name']}, "
             f"c_ref = {case.reference.c_ref_definition}, moments about {case.reference.moment_point_name}, "
             f"{case.lattice.n_rings} rings, {_flow_label(a)}")
    solved = any("error" not in r for r in rows)  # no figure of heights that all touched the ground
    return emit(a, {"inputs": _inputs(a, case.lattice), "reference": case.reference_dict(), "rows": rows,
                    "free_air": free}, lambda: render_sweep(title, rows, free),
                (png(a.plot), lambda p: plot_height_sweep(rows, p, title, free)) if solved else None)


def cmd_descent(a):
    from vlm.unsteady import Kinematics, step_count

    from ..reports.steady import plot_descent, render_descent
    from ..studies.descent import descent_settings, run_descent
    from ..studies.steady import reference_dict

    if a.alpha is not None and a.pitch is not None:
        raise CommandError("--alpha and --pitch are mutually exclusive")
    if a.plot:
        check_output(a.plot, "--plot")
    lat, ref, hp = _lattice_and_reference(a)
    gamma = math.radians(a.gamma)
    theta = math.radians(a.pitch) if a.pitch is not None else math.radians(a.alpha if a.alpha is not None else 10.0) + gamma
    c = ref.c_ref
    kin = Kinematics(a.speed, gamma, theta, a.h_start_over_c * c, None if gamma == 0 else a.h_end_over_c * c,
                     height_point=hp, roll=math.radians(a.roll), distance=a.distance_over_c * c if gamma == 0 else None,
                     rho=a.rho)
    settings = descent_settings(lat, c, a.steps_per_chord, a.free_wake, a.impulsive_start, a.min_clearance,
                                _le_model(a), a.direct_sums)
    _, dt = step_count(kin, settings, c)
    bar = Progress(f"descent, {lat.n_rings} rings, dt {dt:.4g} s, {'free' if a.free_wake else 'prescribed'} wake")
    with bar:
        res = run_descent(lat, ref, kin, settings, lambda k, n, rec: bar.update(
            k, n, f"h/c {rec['h_over_c']:.4g}, CL {rec['CL']:.5f}"))
    series = res["series"]
    ref_d = reference_dict(lat, ref, hp)
    inputs = _inputs(a, lat, theta_deg=math.degrees(theta), alpha_to_path_deg=math.degrees(theta - gamma),
                     steps_per_chord=settings.steps_per_chord, dt=res["dt"])
    wake = "free" if a.free_wake else "prescribed"
    title = (f"{a.wing} descent: theta {math.degrees(theta):.2f} deg, gamma {a.gamma} deg, alpha to the path "
             f"{math.degrees(theta - gamma):.2f} deg, h at {ref_d['height_point']['name']}, c_ref = "
             f"{ref.c_ref_definition}, moments about {ref.moment_point_name}, {wake} wake, {_flow_label(a)}")
    header = (f"descent: {lat.n_rings} rings, theta {math.degrees(theta):.3f} deg, gamma {a.gamma} deg, "
              f"alpha to the path {math.degrees(theta - gamma):.3f} deg, dt {res['dt']:.4g} s, {len(series) - 1} steps, "
              f"{wake} wake, {_flow_label(a)}, h at the {ref_d['height_point']['name']}")
    emit(a, {"inputs": inputs, "reference": ref_d, "series": series}, lambda: render_descent(header, series),
         (png(a.plot), lambda p: plot_descent(series, p, title)) if a.plot else None)


def cmd_tensors(a):
    from aerodb import store
    from aerodb.database import build_database

    check_output(a.output, "output")
    if a.first_order_attitude and (a.pitch_nodes or a.roll_nodes):
        raise CommandError("--first-order-attitude samples no attitude nodes: drop --pitch-nodes/--roll-nodes")
    lat, ref, hp = _lattice_and_reference(a)
    nodes = {}
    if a.first_order_attitude:
        nodes["pitch_nodes"] = nodes["roll_nodes"] = None
    if a.pitch_nodes:
        nodes["pitch_nodes"] = [math.radians(x) for x in a.pitch_nodes]
        nodes.setdefault("roll_nodes", [0.0] if not a.roll_nodes else None)
    if a.roll_nodes:
        nodes["roll_nodes"] = [math.radians(x) for x in a.roll_nodes]
        nodes.setdefault("pitch_nodes", [0.0])
    if a.body_x_wake:
        nodes["wake_nodes"] = None
    with Progress(f"unit problems, {lat.n_rings} rings") as bar:
        ds = build_database(lat, a.h_over_c, hp, origin=ref.moment_point, rho=a.rho, degree=a.degree, name=a.wing,
                            progress=bar.update, **nodes)
    path = store.write(ds, a.output)
    fits = ds.attrs["fits"] if int(ds.attrs["fit_degree"]) == 0 else f"tau fits of degree {a.degree}"
    print(f"{path}: {ds.sizes['h_over_c']} heights of the {ds.attrs['height_point']}, {fits}")


COMMANDS = (
    Command(("steady",), "one steady solve (free air or ground), table or --json",
            (WING, FLIGHT, SOLVER, LE_SEPARATION,
             opt("--h-over-c", type=h_over_c, default=math.inf,
                 help="height of the --height-at point over c_ref; inf or omitted: free air [inf]"), JSON),
            __name__, "cmd_steady"),
    Command(("sweep-height",), "steady solves over h/c, table and figure",
            (WING, FLIGHT, SOLVER, LE_SEPARATION,
             opt("--h-over-c", type=finite_h_over_c, nargs="+", default=[0.25, 0.5, 1.0, 2.0],
                 help="heights of the --height-at point over c_ref [0.25 0.5 1 2]"),
             opt("--plot", default="sweep_height.png", help="PNG of CL, CD, Cm vs h/c [sweep_height.png]"), JSON),
            __name__, "cmd_sweep_height"),
    Command(("descent",), "time-marched descent toward the ground",
            (WING, Group("flight", (
                opt("--alpha", type=ALPHA, default=None, help="angle of attack to the flight path [deg] [10]"),
                SPEED, RHO, opt("--pitch", type=PITCH, default=None, help="pitch to the ground [deg] [alpha + gamma]"),
                ROLL_OPT, HEIGHT_AT, MOMENT_POINT)),
             opt("--gamma", type=finite, default=-20.0, help="flight-path angle [deg] [-20]"),
             opt("--h-start-over-c", type=positive, default=3.0,
                 help="start height of the --height-at point over c_ref [3]"),
             opt("--h-end-over-c", type=positive, default=0.4, help="end height of the --height-at point over c_ref [0.4]"),
             opt("--distance-over-c", type=positive, default=10.0, help="path length over c_ref when --gamma 0 [10]"),
             opt("--steps-per-chord", type=positive, default=None,
                 help="time steps per reference chord travelled [the largest step the lattice allows]"),
             opt("--free-wake", action="store_true", help="convect the wake with the local velocity"),
             opt("--impulsive-start", action="store_true", help="start from rest, not from the steady solution"),
             opt("--direct-sums", action="store_true",
                 help="sum every wake velocity directly: no far rows merged, no far-field interpolation "
                      "(slower; the reference the approximations are checked against)"),
             opt("--min-clearance", type=finite, default=0.01, help="minimum clearance over c_ref [0.01]"),
             LE_SEPARATION,
             opt("--plot", default=None, help="PNG of CL, CD, Cm vs h/c along the descent"), JSON),
            __name__, "cmd_descent"),
    Command(("tensors",), "apparent-mass tensor database over heights, written to HDF5",
            (WING, Group("sampling", (
                RHO, HEIGHT_AT, MOMENT_POINT,
                opt("--h-over-c", type=finite_h_over_c, nargs="+", default=None,
                    help="heights of the --height-at point over c_ref [the default grid]"),
                opt("--degree", type=positive_int, default=3,
                    help="tau-polynomial degree (2: the paper's) [3]"),
                opt("--pitch-nodes", type=finite, nargs="+", default=None,
                    help="attitude nodes in pitch to the ground [deg] (the full model interpolates them)"),
                opt("--roll-nodes", type=finite, nargs="+", default=None,
                    help="attitude nodes in roll [deg] (>= 0 are mirrored for a symmetric vehicle)"),
                opt("--first-order-attitude", action="store_true",
                    help="no attitude nodes: attitude to first order through H (the paper's)"),
                opt("--body-x-wake", action="store_true",
                    help="no free-stream-wake correction: the model keeps the tensors' body-x wake"))),
             opt("-o", "--output", required=True, help="database file (.h5)")),
            __name__, "cmd_tensors"),
)
