"""The `wig` command line: a table of commands and their options, each option checked in one
place, each command a few lines that call its case module's run and rendering.

Commands
--------
wig steady        one steady solve (free air or ground), table or --json
wig sweep-height  steady solves over h/c, table, PNG of CL, CD, Cm, or --json
wig descent       time-marched descent toward the ground (unsteady lattice), table or --json
wig validate      polhamus | damping | ground-drag | fig2 | sink-rate | le-separation:
                  validations with tables and figures
wig tensors       the apparent-mass tensor database over heights and attitude nodes, to HDF5
wig regen         a geometry file's database by cached, resumable tasks, in-process or on Dask
wig db show       a database's contents, envelope, fit residuals and check cases
wig model         a database's coefficients at given states (no solve), table or --json
wig trim          level-flight trim of a vehicle database over speeds and heights, table or --json
wig stability     modes of the level trim at heights (named from their eigenvectors), the root
                  locus tracked by eigenvector correlation, table, PNG or --json
wig simulate      time histories from a level trim plus initial body rates, table, PNG or --json
wig report vehicle  a vehicle database's aerodynamics: Table 2, Irodov's criterion, Figs. 3-9, the
                  lattice convergence study; text or --json, PNG figures
wig report flight   its flight mechanics: trims, banked turn, root loci, time histories (Figs. 10-15)
                  with and without the attitude effect, the paper's findings checked; text or --json
wig report all      the validation and study report as one HTML page (summary of checks,
                  sections, figures, provenance), stages cached; --preset coarse | default
wig report jsbsim   the database exported to JSBSim and flown there against flightsim: loads,
                  trims, a 10-s history overlaid; text or --json, PNG
wig export jsbsim   a vehicle database as a JSBSim aircraft (exact: the model's polynomial pieces)

`wig` alone lists the commands; `wig --version` prints the package version.

The case modules own the work and its text: `steady_cases` (steady, sweep-height, descent
tables and figures), `fig2`, `validation`, `sink_rate`, `database_cases` (db show, model),
`aerodb.database` (tensors), `jsbsim_report`, `flightsim.jsbsim_export`. Every command ends in `_emit`: exactly one JSON object with
--json, or the text, and only then its figure. Angles on the command line are degrees,
lengths metres, rates rad/s. Errors print one line on stderr and exit with status 2 (an
unexpected one: 1, `--debug` for the traceback); Ctrl-C exits 130, SIGTERM 143.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import warnings
from pathlib import Path

import numpy as np

import frames
from frames.files import Terminated, check_folder, check_writable, json_default, terminate_as_exception
from vlm import SteadySettings, VLMError, delta_wing, load_geometry, rectangular_wing
from vlm.steady import MEMORY_FRACTION, FlightCondition, check_memory

from .paths import data_dir
from .progress import Progress
from .steady_cases import (SteadyCase, height_sweep, plot_descent, plot_height_sweep, reference_dict,
                           render_descent, render_steady, render_sweep, run_steady)


class CommandError(Exception):
    """A bad command-line input; printed as one line."""


class _Parser(argparse.ArgumentParser):
    def error(self, message):  # one line on stderr, no usage dump
        raise CommandError(f"{self.prog}: {message}")


def _finite(text: str) -> float:
    v = float(text)
    if not math.isfinite(v):
        raise argparse.ArgumentTypeError(f"{text!r} is not a finite number")
    return v


def _angle(limit: float):
    """An argument type: a finite angle [deg] with |angle| < limit (refused, never wrapped)."""
    def parse(text: str) -> float:
        v = _finite(text)
        if abs(v) >= limit:
            raise argparse.ArgumentTypeError(f"{text} deg is outside (-{limit:g}, {limit:g}) deg")
        return v
    return parse


#: angles of the flight condition [deg]: attack, sideslip and pitch within +-90, roll within +-180
_ALPHA, _BETA, _PITCH, _ROLL = _angle(90.0), _angle(90.0), _angle(90.0), _angle(180.0)


def _add_wing_options(p, alpha_default=10.0):
    g = p.add_argument_group("wing")
    g.add_argument("--wing", default="delta",
                   help="delta, rectangular, or a geometry TOML file (format: data/README.md) [delta]")
    g.add_argument("--aspect-ratio", type=_finite, default=None, help="aspect ratio [delta 1.456, rectangular 6]")
    g.add_argument("--sweep", type=_finite, default=None, help="delta leading-edge sweep [deg] (instead of AR)")
    g.add_argument("--root-chord", type=_finite, default=None, help="root chord (rectangular: chord) [m] [1]")
    g.add_argument("--dihedral", type=_finite, default=None, help="dihedral, tips up [deg] [0]")
    g.add_argument("--n-chord", type=int, default=None, help="chordwise panels [16]")
    g.add_argument("--n-span", type=int, default=None, help="spanwise panels across the whole span, even [32]")
    g.add_argument("--spacing", choices=("cosine", "uniform"), default=None, help="panel spacing [cosine]")
    f = p.add_argument_group("flight")
    f.add_argument("--alpha", type=_ALPHA, default=alpha_default, help="angle of attack [deg] [10]")
    f.add_argument("--beta", type=_BETA, default=0.0, help="sideslip [deg] [0]")
    f.add_argument("--speed", type=_finite, default=10.0, help="speed V [m/s] [10]")
    f.add_argument("--rho", type=_finite, default=1.225, help="air density [kg/m^3] [1.225]")
    rates = f.add_mutually_exclusive_group()
    rates.add_argument("--rates", type=_finite, nargs=3, metavar=("P", "Q", "R"), help="body rates [rad/s]")
    rates.add_argument("--rates-hat", type=_finite, nargs=3, metavar=("P", "Q", "R"),
                       help="dimensionless rates p b/V, q c/V, r b/V")
    f.add_argument("--rotation-centre", type=_finite, nargs=3, metavar=("X", "Y", "Z"),
                   help="rotation centre, body axes [m] [the moment point]")
    f.add_argument("--pitch", type=_PITCH, default=None, help="pitch to the ground [deg] [level flight: alpha]")
    f.add_argument("--roll", type=_ROLL, default=0.0, help="roll to the ground [deg] [0]")
    f.add_argument("--height-at", default=None,
                   help="point of h: trailing_edge, root_chord_midpoint, apex, quarter_chord, a named point "
                        "of the geometry file, or 'X,Y,Z' [m] [trailing_edge]")
    f.add_argument("--moment-point", default=None, help="moment point: a point name or 'X,Y,Z' [m] [wing default]")
    s = p.add_argument_group("solver")
    s.add_argument("--wake-length", type=_finite, default=30.0, help="rigid wake length [reference chords] [30]")
    s.add_argument("--wake-direction", choices=("freestream", "body_x"), default="freestream",
                   help="rigid wake along the free stream or body -x [freestream]")
    s.add_argument("--max-memory", type=_finite, default=None,
                   help=f"memory budget of a solve [GiB] [{MEMORY_FRACTION:g} of this machine's]")
    s.add_argument("--le-separation", action="store_true",
                   help="flow separated at the sharp leading edges (swept 45 deg or more): Polhamus' vortex "
                        "lift (suction analogy)")
    p.add_argument("--json", action="store_true", help="print one strict JSON object")


def _point(text):
    if text is None:
        return None
    parts = text.split(",")
    if len(parts) == 3:
        try:
            return tuple(_finite(x) for x in parts)
        except (ValueError, argparse.ArgumentTypeError) as exc:
            raise CommandError(f"bad point {text!r}: {exc}") from exc
    return text


#: the generated wings' shape and lattice options and their defaults
_WING_DEFAULTS = {"aspect_ratio": None, "sweep": None, "root_chord": 1.0, "dihedral": 0.0, "n_chord": 16,
                  "n_span": 32, "spacing": "cosine"}


def _given(a, names):
    return ["--" + n.replace("_", "-") for n in names if getattr(a, n) is not None]


def _lattice(a):
    """The lattice of the wing options, refused before any solve when its influence matrix would
    not fit the memory budget (--max-memory)."""
    if a.max_memory is not None and not a.max_memory > 0:
        raise CommandError(f"--max-memory must be > 0 GiB, got {a.max_memory:g}")
    lat = _build_lattice(a)
    for note in lat.notes:
        print(f"note: {note}", file=sys.stderr)
    budget = None if a.max_memory is None else a.max_memory * 2**30
    try:
        check_memory(lat.n_rings, budget)
    except VLMError as exc:
        raise CommandError(str(exc)) from None
    return lat


def _build_lattice(a):
    w = a.wing
    if w not in ("delta", "rectangular"):
        # a geometry file carries its own shape and counts: a generator's option would be dropped
        given = _given(a, _WING_DEFAULTS)
        if given:
            raise CommandError(f"--wing {w}: a geometry file sets its own shape and panel counts; "
                               f"{', '.join(given)}: options of the generated wings (--wing delta or rectangular) only")
    if w == "delta" and a.sweep is not None and a.aspect_ratio is not None:
        raise CommandError("--sweep and --aspect-ratio both set the delta's planform: give one")
    if w == "rectangular" and a.sweep is not None:
        raise CommandError("--sweep applies to --wing delta only (a rectangular wing has no sweep)")
    for name, value in _WING_DEFAULTS.items():
        if getattr(a, name) is None:
            setattr(a, name, value)
    if w == "delta":
        kw = {"sweep": math.radians(a.sweep)} if a.sweep is not None else {
            "aspect_ratio": a.aspect_ratio if a.aspect_ratio is not None else 1.456}
        return delta_wing(root_chord=a.root_chord, n_chord=a.n_chord, n_span=a.n_span, chord_spacing=a.spacing,
                          span_spacing=a.spacing, dihedral=math.radians(a.dihedral), **kw)
    if w == "rectangular":
        return rectangular_wing(aspect_ratio=a.aspect_ratio if a.aspect_ratio is not None else 6.0,
                                chord=a.root_chord, n_chord=a.n_chord, n_span=a.n_span, chord_spacing=a.spacing,
                                span_spacing=a.spacing, dihedral=math.radians(a.dihedral))
    path = Path(w)
    if not path.is_file():
        raise CommandError(f"--wing: {w!r} is neither 'delta', 'rectangular' nor a geometry file")
    return load_geometry(path)


def _lattice_and_reference(a):
    """The lattice of the wing options and its reference, moved to --moment-point if given."""
    lat = _lattice(a)
    ref = lat.reference
    mp = _point(a.moment_point)
    if mp is not None:
        name, p = lat.point(mp)
        ref = ref.with_moment_point(p, name)
    return lat, ref


def _le_model(a):
    """The leading-edge model of --le-separation (None: attached flow)."""
    return "suction_analogy" if a.le_separation else None


def _flow_label(a):
    return "leading edges separated (suction analogy)" if a.le_separation else "attached flow"


def _case(a) -> SteadyCase:
    lat, ref = _lattice_and_reference(a)
    alpha, beta, roll = math.radians(a.alpha), math.radians(a.beta), math.radians(a.roll)
    pitch = math.radians(a.pitch) if a.pitch is not None else frames.level_pitch(alpha, beta, roll)
    if a.rates_hat is not None:
        ph, qh, rh = a.rates_hat
        rates = (ph * a.speed / ref.b, qh * a.speed / ref.c_ref, rh * a.speed / ref.b)
    else:
        rates = tuple(a.rates) if a.rates is not None else (0.0, 0.0, 0.0)
    centre = tuple(a.rotation_centre) if a.rotation_centre is not None else tuple(ref.moment_point)
    flight = FlightCondition(a.speed, alpha, beta, rates, centre, a.rho)
    settings = SteadySettings(wake_length_over_c=a.wake_length, wake_direction=a.wake_direction,
                              le_separation=_le_model(a))
    hp = _point(a.height_at) or "trailing_edge"
    lat.point(hp)  # an unknown name fails here, before any solve
    return SteadyCase(lat, flight, pitch, roll, hp, settings, ref)


def _inputs(a) -> dict:
    d = {k: v for k, v in vars(a).items() if k not in ("func",)}
    if d.get("height_at") is None:
        d["height_at"] = "trailing_edge"
    if d.get("pitch") is None:
        d["pitch_level_flight"] = True
    return d


def _dump(obj):
    print(json.dumps(obj, allow_nan=False, indent=1, default=json_default))


def _emit(a, result: dict, render, figure=None) -> None:
    """The one way a command ends: exactly one JSON object (--json) or the text of `render()`,
    flushed, and only then the figure (`figure`: (path, write(path))), so that a failing figure
    cannot lose the results."""
    if figure is not None:
        result = {**result, "figure": str(figure[0])}
    if getattr(a, "json", False):
        _dump(result)
    else:
        print(render())
    sys.stdout.flush()
    if figure is not None:
        figure[1](figure[0])
        if not getattr(a, "json", False):
            print(f"figure: {figure[0]}")


def _png(path_text) -> Path:
    p = Path(path_text)
    return p if p.suffix else p.with_suffix(".png")


def cmd_steady(a):
    case = _case(a)
    if a.h_over_c is not None and (not math.isfinite(a.h_over_c) or a.h_over_c <= 0):
        raise CommandError(f"--h-over-c must be > 0, got {a.h_over_c}")
    rec = run_steady(case, a.h_over_c)
    header = (f"steady lattice: {case.lattice.n_rings} rings, alpha {a.alpha} deg, beta {a.beta} deg, "
              f"pitch {math.degrees(case.pitch):.3f} deg, roll {a.roll} deg, V {a.speed} m/s")
    _emit(a, {"inputs": _inputs(a), "reference": case.reference_dict(), **rec},
          lambda: render_steady(rec, header, a.le_separation))


def cmd_sweep_height(a):
    _check_output(a.plot, "--plot")
    case = _case(a)
    hs = a.h_over_c
    bad = [h for h in hs if not (math.isfinite(h) and h > 0)]
    if bad:
        raise CommandError(f"--h-over-c values must be > 0, got {bad}")

    with Progress("steady solves") as bar:
        rows = height_sweep(case, hs, lambda k, n, h: bar.update(k, n, f"h/c {h:g}"))
    free = run_steady(case, None)
    title = (f"{a.wing} AR {case.reference.b ** 2 / case.reference.S:.4g}, alpha {a.alpha} deg, "
             f"pitch {math.degrees(case.pitch):.2f} deg, h at {case.reference_dict()['height_point']['name']}, "
             f"c_ref = {case.reference.c_ref_definition}, moments about {case.reference.moment_point_name}, "
             f"{case.lattice.n_rings} rings, {_flow_label(a)}")
    _emit(a, {"inputs": _inputs(a), "reference": case.reference_dict(), "rows": rows, "free_air": free},
          lambda: render_sweep(title, rows, free), (_png(a.plot), lambda p: plot_height_sweep(rows, p, title, free)))


def cmd_descent(a):
    from vlm.unsteady import Kinematics, UnsteadySettings, march, step_count

    if a.alpha is not None and a.pitch is not None:
        raise CommandError("--alpha and --pitch are mutually exclusive")
    _refuse_unused(a, ("beta", "rates", "rates_hat", "rotation_centre", "wake_length", "wake_direction"), "descent")
    lat, ref = _lattice_and_reference(a)
    gamma = math.radians(a.gamma)
    if a.pitch is not None:
        theta = math.radians(a.pitch)
    else:
        theta = math.radians(a.alpha if a.alpha is not None else 10.0) + gamma
    c = ref.c_ref
    hp = _point(a.height_at) or "trailing_edge"
    if a.plot:
        _check_output(a.plot, "--plot")
    kin = Kinematics(a.speed, gamma, theta, a.h_start_over_c * c, None if gamma == 0 else a.h_end_over_c * c,
                     hp, math.radians(a.roll), 0.0, a.distance_over_c * c if gamma == 0 else None, a.rho)
    spc = a.steps_per_chord
    if spc is None:  # the largest time step allowed: V dt = the trailing-edge panel chord
        te = max(np.linalg.norm(g[-1] - g[-2], axis=-1).max() for g in lat.grids)
        spc = math.ceil(c / te - 1e-9)
    direct = dict(merge_after_chords=None, free_wake_far_field=False) if a.direct_sums else {}
    settings = UnsteadySettings(steps_per_chord=spc, free_wake=a.free_wake, impulsive_start=a.impulsive_start,
                                min_clearance_over_c=a.min_clearance, le_separation=_le_model(a), **direct)
    n_steps, dt = step_count(kin, settings, c)
    if n_steps > settings.max_steps:
        raise CommandError(f"--steps-per-chord {spc:g} gives {n_steps} time steps over {kin.path_length() / c:.4g} "
                           f"chords, more than {settings.max_steps}: use fewer steps per chord")

    bar = Progress(f"descent, {lat.n_rings} rings, dt {dt:.4g} s, {'free' if a.free_wake else 'prescribed'} wake")

    def progress(k, n, rec):
        bar.update(k, n, f"h/c {rec['h_over_c']:.4g}, CL {rec['CL']:.5f}")

    with bar:
        res = march(lat, kin, settings, ref, progress)
    keep = ("CL", "CD", "CY", "Cl", "Cm", "Cn")
    series = [{"t": r["t"], "h_over_c": r["h_over_c"], **{k: r[k] for k in keep},
               "kutta_joukowski": {k: r["kutta_joukowski"][k] for k in keep}} for r in res.series]
    ref_d = reference_dict(lat, ref, hp)
    inputs = _inputs(a)
    inputs.update({"theta_deg": math.degrees(theta), "alpha_to_path_deg": math.degrees(theta - gamma),
                   "steps_per_chord": spc, "dt": res.dt})
    title = (f"{a.wing} descent: theta {math.degrees(theta):.2f} deg, gamma {a.gamma} deg, alpha to the path "
             f"{math.degrees(theta - gamma):.2f} deg, h at {ref_d['height_point']['name']}, c_ref = "
             f"{ref.c_ref_definition}, moments about {ref.moment_point_name}, "
             f"{'free' if a.free_wake else 'prescribed'} wake, {_flow_label(a)}")
    header = (f"descent: {lat.n_rings} rings, theta {math.degrees(theta):.3f} deg, gamma {a.gamma} deg, "
              f"alpha to the path {math.degrees(theta - gamma):.3f} deg, dt {res.dt:.4g} s, {len(series) - 1} steps, "
              f"{'free' if a.free_wake else 'prescribed'} wake, {_flow_label(a)}")
    _emit(a, {"inputs": inputs, "reference": ref_d, "series": series}, lambda: render_descent(header, series),
          (_png(a.plot), lambda p: plot_descent(series, p, title)) if a.plot else None)


def _check_output(path_text, what, folder=False):
    """Refuse an output path (folder=True: an output folder) that cannot be written, before any computing."""
    try:
        return (check_folder if folder else check_writable)(path_text, what)
    except ValueError as exc:
        raise CommandError(str(exc)) from None


_FLIGHT_DEFAULTS = {"beta": 0.0, "rates": None, "rates_hat": None, "rotation_centre": None,
                    "wake_length": 30.0, "wake_direction": "freestream", "le_separation": False, "speed": 10.0,
                    "json": False}


def _refuse_unused(a, names, command):
    used = [n for n in names if getattr(a, n) != _FLIGHT_DEFAULTS.get(n)]
    if used:
        opts = ", ".join("--" + n.replace("_", "-") for n in used)
        raise CommandError(f"wig {command} does not use {opts}")


def cmd_tensors(a):
    from aerodb import store
    from aerodb.database import build_database

    if a.degree < 1:
        raise CommandError(f"--degree must be >= 1, got {a.degree}")
    # the apparent-mass tensors are potential-flow quantities of the attached lattice
    _refuse_unused(a, ("beta", "rates", "rates_hat", "rotation_centre", "wake_length", "wake_direction",
                       "le_separation", "speed", "json"), "tensors")
    if a.alpha != 10.0 or a.pitch is not None or a.roll != 0.0:
        raise CommandError("wig tensors samples level attitude (and --pitch-nodes/--roll-nodes): "
                           "--alpha, --pitch and --roll are not used")
    _check_output(a.output, "output")

    if a.first_order_attitude and (a.pitch_nodes or a.roll_nodes):
        raise CommandError("--first-order-attitude samples no attitude nodes: drop --pitch-nodes/--roll-nodes")
    lat, ref = _lattice_and_reference(a)
    hs = a.h_over_c
    bad = [h for h in (hs or []) if not (math.isfinite(h) and h > 0)]
    if bad:
        raise CommandError(f"--h-over-c values must be > 0, got {bad}")
    hp = _point(a.height_at) or "trailing_edge"
    lat.point(hp)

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
        ds = build_database(lat, hs, hp, origin=ref.moment_point, rho=a.rho, degree=a.degree, name=a.wing,
                            progress=bar.update, **nodes)
    path = store.write(ds, a.output)
    if int(ds.attrs["fit_degree"]) == 0:
        print(f"{path}: {ds.attrs['fits']}")
    else:
        print(f"{path}: {ds.sizes['h_over_c']} heights, tau fits of degree {a.degree}")
    return path


def cmd_db_show(a):
    from aerodb import store

    from .database_cases import render_summary

    try:
        ds = store.load(a.file)
    except store.DatabaseError as exc:
        raise CommandError(str(exc)) from exc
    s = store.summary(ds)
    _emit(a, s, lambda: render_summary(a.file, s))


def _height(text: str) -> float:
    """h/c: a finite number > 0, or inf (free air)."""
    try:
        v = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a number: {text!r}") from None
    if math.isnan(v) or v <= 0:
        raise argparse.ArgumentTypeError(f"h/c must be > 0 or inf, got {text!r}")
    return v


def cmd_model(a):
    from aerodb import store
    from aerodb.model import Model

    from .database_cases import query, render_query

    try:
        model = Model.from_dataset(store.load(a.file))
    except store.DatabaseError as exc:
        raise CommandError(str(exc)) from exc
    alpha, beta, roll = math.radians(a.alpha), math.radians(a.beta), math.radians(a.roll)
    pitch = math.radians(a.pitch) if a.pitch is not None else frames.level_pitch(alpha, beta, roll)
    rows = query(model, a.h_over_c, alpha, beta, pitch, roll, a.rates_hat or (0.0, 0.0, 0.0), a.model, a.wake,
                 a.quasi_steady)
    inputs = {"file": a.file, "alpha": a.alpha, "beta": a.beta, "pitch": math.degrees(pitch), "roll": a.roll,
              "rates_hat": list(a.rates_hat or (0.0, 0.0, 0.0)), "model": a.model,
              "wake": a.wake or ("freestream" if model.has_wake else "body_x"), "quasi_steady": a.quasi_steady,
              "moment_point": model.moment_point.tolist(), "vehicle": model.name}
    _emit(a, {"inputs": inputs, "rows": rows}, lambda: render_query(a.file, inputs, rows))


def cmd_regen(a):
    from .regen import regen

    if a.workers is not None and a.workers < 1:
        raise CommandError(f"--workers must be >= 1, got {a.workers}")
    if a.workers is not None and a.scheduler:
        raise CommandError("--workers starts a local cluster, --scheduler uses a running one: give one")
    path = Path(a.geometry)
    if not path.is_file():
        raise CommandError(f"geometry file {a.geometry} not found")
    out = _check_output(a.output, "output")
    cache = _check_output(a.cache, "--cache", folder=True) if a.cache else None
    hs = a.h_over_c
    bad = [h for h in (hs or []) if not (math.isfinite(h) and h > 0)]
    if bad:
        raise CommandError(f"--h-over-c values must be > 0, got {bad}")
    opts = {"h_over_c": hs} if hs else {}
    with Progress("database tasks") as bar:
        rep = regen(path, out, cache, a.workers, a.scheduler, _point(a.height_at), progress=bar.update,
                    n_chord=a.n_chord, n_span=a.n_span, **opts)
    result = {"database": str(rep.path), "tasks": rep.tasks, "computed": rep.computed, "cached": rep.cached,
              "written": rep.written, "regen_key": rep.key}
    text = (f"{rep.path}: up to date ({rep.tasks} tasks cached, nothing computed, file left as it was)"
            if not rep.written else
            f"{rep.path}: written; {rep.tasks} tasks, {rep.computed} computed, {rep.cached} from the cache")
    _emit(a, result, lambda: text)


def cmd_report_vehicle(a):
    from .vehicle_figures import write_all
    from .vehicle_report import render, vehicle_report

    if a.reference is not None and not Path(a.reference).is_dir():
        raise CommandError(f"--reference {a.reference}: not a folder of reference CSV files")
    _report(a, "vehicle report",
            lambda bar: vehicle_report(a.db, not a.no_lattice, not (a.no_lattice or a.no_convergence), bar.update),
            render, lambda result, out: write_all(result, out, a.reference))


def cmd_report_flight(a):
    from .flight_report import flight_report, render, write_figures

    a.db = _vehicle_db(a)
    _report(a, "flight report", lambda bar: flight_report(a.db, bar.update), render, write_figures)


def cmd_report_all(a):
    from .report_all import STAGES, build_report

    out = _check_output(a.output, "--output", folder=True)
    if a.reference and not Path(a.reference).is_dir():
        raise CommandError(f"--reference {a.reference}: not a folder")
    names = [s[0] for s in STAGES]
    bad = [s for s in (a.stage or []) if s not in names]
    if bad:
        raise CommandError(f"unknown --stage {', '.join(bad)}; valid: {', '.join(names)}")
    with Progress(f"report ({a.preset} preset)") as bar:
        rep = build_report(out, a.preset, bar.update, a.stage, a.reference)
    failed = [c["name"] for c in rep["summary"] if not c["passed"]]
    result = {"index": str(Path(out) / "index.html"), "preset": a.preset, "checks": len(rep["summary"]),
              "failed": failed, "stage_seconds": rep["provenance"]["stage_seconds"],
              "reused": rep["provenance"]["reused"]}
    _emit(a, result, lambda: "\n".join(
        [f"{result['index']}: {len(rep['sections'])} sections, {result['checks']} checks, {len(failed)} failed"]
        + [f"  {'pass' if c['passed'] else 'FAIL'}  {c['name']}: {c['measured']} (tolerance {c['tolerance']})"
           for c in rep["summary"]]
        + ["stages: " + ", ".join(f"{k} {'cached' if k in result['reused'] else f'{v:g} s'}"
                                   for k, v in result["stage_seconds"].items())]))


def cmd_report_jsbsim(a):
    from .jsbsim_report import jsbsim_report, render, write_figures

    _need_jsbsim()
    a.db = _vehicle_db(a)
    _report(a, "JSBSim cross-check", lambda bar: jsbsim_report(a.db, a.output, bar.update), render, write_figures)


def _need_jsbsim():
    try:
        import jsbsim  # noqa: F401
    except ImportError:
        raise CommandError("this needs JSBSim: pip install 'wig-aero[jsbsim]' (the export itself does not)") from None


def cmd_export_jsbsim(a):
    from aerodb import store
    from flightsim.jsbsim_export import export_jsbsim

    if not Path(a.db).is_file():
        raise CommandError(f"database {a.db} not found (build it with `wig regen VEHICLE.toml -o {a.db}`)")
    density = None
    if a.density != "atmosphere":
        try:
            density = float(a.density)
        except ValueError:
            raise CommandError(f"--density must be 'atmosphere' or a density in kg/m^3, got {a.density!r}") from None
        if not (math.isfinite(density) and density > 0):
            raise CommandError(f"--density must be > 0 kg/m^3, got {a.density}")
    out = _check_output(a.output, "--output", folder=True)
    try:
        info = export_jsbsim(a.db, out, name=a.name, density=density)
    except (store.DatabaseError, ValueError) as exc:
        raise CommandError(str(exc)) from exc
    _emit(a, info, lambda: (f"{info['aircraft']}: {info['name']} for JSBSim ({info['tables']} tables, "
                            f"{info['rows']} rows, {info['properties']} properties; contacts at lattice points "
                            f"{info['contacts']})\nfly it: jsbsim.FGFDMExec('{info['root']}', None)"
                            f".load_model('{info['name']}')"))


def _report(a, label, run, render, figures):
    """A report command: the database and the output folder checked, run(progress bar) -> result,
    its text or JSON, then figures(result, folder) -> paths, each named."""
    from aerodb import store

    if not Path(a.db).is_file():
        raise CommandError(f"database {a.db} not found (build it with `wig regen VEHICLE.toml -o {a.db}`)")
    out = _check_output(a.output, "--output", folder=True)
    try:
        with Progress(label) as bar:
            result = run(bar)
    except (store.DatabaseError, ValueError) as exc:
        raise CommandError(str(exc)) from exc
    _emit(a, result, lambda: render(result))
    for p in figures(result, out):
        if not a.json:
            print(f"figure: {p}")


def cmd_trim(a):
    from .flight_cases import trim_rows

    bad = [v for v in a.speed if not (math.isfinite(v) and v > 0)]
    if bad:
        raise CommandError(f"--speed values must be > 0 m/s, got {bad}")
    turn = a.turn_rate is not None and a.turn_rate != 0.0
    fm, model, ds = _flight_model(a)
    vehicle = fm.vehicle
    rows = trim_rows(fm, a.speed, a.h_over_c, a.turn_rate if turn else None)
    inputs = {"db": a.db, "vehicle": vehicle.name, "model": a.model, "attitude_effect": not a.no_attitude_effect,
              "weight_N": vehicle.weight, "h_measured_at": ds.attrs["height_point"], "turn_rate_deg_s": a.turn_rate}
    cols = (("alpha_deg", "alpha"), ("beta_deg", "beta"), ("phi_deg", "phi"), ("theta_deg", "theta"),
            ("delta_e_deg", "delta_e"), ("delta_a_deg", "delta_a"), ("delta_r_deg", "delta_r")) if turn else (
        ("alpha_deg", "alpha"), ("delta_e_deg", "delta_e"))

    def render():
        kind = f"banked turn at {a.turn_rate:g} deg/s" if turn else "level trim"
        lines = [f"{a.db}: {kind} of {vehicle.name} (W {vehicle.weight:g} N), {a.model} model, attitude effect "
                 f"{'on' if not a.no_attitude_effect else 'off (H = 0)'}, h at the {ds.attrs['height_point']}",
                 f"{'V [m/s]':>8} {'h/c':>8} " + " ".join(f"{t:>8}" for _, t in cols)
                 + f" {'throttle':>8} {'CL':>8} {'CD':>8} {'Cm':>8} {'residual':>9}"]
        for r in rows:
            h = "free air" if r["h_over_c"] is None else f"{r['h_over_c']:8.4g}"
            if "error" in r:
                lines.append(f"{r['speed']:8.4g} {h:>8}  no trim: {r['error']}")
            else:
                lines.append(f"{r['speed']:8.4g} {h:>8} " + " ".join(f"{r[k]:8.3f}" for k, _ in cols)
                             + f" {r['throttle']:8.4f} {r['CL']:8.4f} {r['CD']:8.4f} {r['Cm']:8.4f} "
                               f"{r['residual']:9.1e}")
        return "\n".join(lines + ["angles in degrees; delta_e > 0 trailing edge down, delta_a > 0 right aileron "
                                   "down, delta_r > 0 trailing edge left; CL, CD, Cm of the aerodynamics (controls, "
                                   "thrust and viscous drag apart), moments about the c.g."])
    figure = None
    if a.plot:
        from .flight_cases import plot_trim

        figure = (_png(a.plot), lambda p: plot_trim(rows, p, a.turn_rate if turn else None))
    _emit(a, {"inputs": inputs, "rows": rows}, render, figure)


def _add_flight_options(p):
    p.add_argument("db_file", nargs="?", default=None, metavar="DB", help="vehicle database (.h5) [--db]")
    p.add_argument("--db", default=None,
                   help="vehicle database (.h5, from wig regen of a vehicle file) [data/reference_vehicle.h5]")
    p.add_argument("--plot", default=None, help="figure file (.png)")
    p.add_argument("--added-mass-inertia", action="store_true",
                   help="the fluid's apparent mass on the left-hand side (off: the paper's form)")
    p.add_argument("--model", choices=("full", "paper"), default="full", help="force model [full]")
    p.add_argument("--no-attitude-effect", action="store_true",
                   help="lambda = lambda0 and H = 0 (the paper's dashed curves)")
    p.add_argument("--json", action="store_true", help="print one strict JSON object")


def _vehicle_db(a) -> str:
    """The vehicle database of a flight command: DB or --db (one of them), else the shipped one."""
    if a.db and a.db_file and a.db != a.db_file:
        raise CommandError(f"two databases given ({a.db_file} and --db {a.db}): give one")
    return a.db or a.db_file or str(data_dir() / "reference_vehicle.h5")


def _flight_model(a):
    """The flight model of a vehicle database (--db options): (FlightModel, Model, Dataset)."""
    from aerodb import store
    from aerodb.model import Model
    from flightsim.dynamics import DatabaseAerodynamics, FlightModel
    from flightsim.vehicle import vehicle_from_database

    a.db = _vehicle_db(a)
    try:
        ds = store.load(a.db)
        vehicle = vehicle_from_database(ds)
        model = Model.from_dataset(ds)
    except (store.DatabaseError, ValueError) as exc:
        raise CommandError(str(exc)) from exc
    aero = DatabaseAerodynamics(model, vehicle.cg, a.model, not a.no_attitude_effect)
    return FlightModel(vehicle, aero, added_mass_inertia=a.added_mass_inertia), model, ds


def cmd_stability(a):
    from flightsim.dynamics import STATE_NAMES
    from flightsim.stability import root_locus

    if not (math.isfinite(a.speed) and a.speed > 0):
        raise CommandError(f"--speed must be > 0 m/s, got {a.speed}")
    if any(math.isinf(h) for h in a.h_over_c):
        raise CommandError("--h-over-c must be finite here (the height is a state of the linear model): "
                           "use a large value such as 100 for free air")
    fm, model, ds = _flight_model(a)
    locus = root_locus(fm, a.speed, a.h_over_c)
    rows = []
    for h, trim, ms in zip(a.h_over_c, locus["trims"], locus["modes"]):
        row = {"h_over_c": h}
        if "error" in trim:
            row["error"] = trim["error"]
        else:
            row["trim"] = {"alpha_deg": trim["alpha_deg"], "delta_e_deg": trim["delta_e_deg"],
                           "throttle": trim["throttle"]}
            row["modes"] = [m.as_dict() for m in ms]
        rows.append(row)
    inputs = {"db": a.db, "speed": a.speed, "model": a.model, "attitude_effect": not a.no_attitude_effect,
              "added_mass_inertia": a.added_mass_inertia, "h_measured_at": ds.attrs["height_point"],
              "states": list(STATE_NAMES)}

    def render():
        lines = [f"{a.db}: modes of the level trim at {a.speed:g} m/s, {a.model} model, attitude effect "
                 f"{'on' if not a.no_attitude_effect else 'off (H = 0)'}; eigenvalue [1/s] (damping, period)"]
        for row in rows:
            if "error" in row:
                lines.append(f"h/c {row['h_over_c']:g}: no trim: {row['error']}")
                continue
            t = row["trim"]
            lines.append(f"h/c {row['h_over_c']:g} (alpha {t['alpha_deg']:.2f} deg, delta_e {t['delta_e_deg']:.2f} deg, "
                         f"throttle {t['throttle']:.3f}):")
            for m in row["modes"]:
                osc = f", zeta {m['damping']:.3f}, period {2 * math.pi / m['imag']:.3g} s" if m["imag"] > 0 else ""
                lines.append(f"   {m['name']:<20} {m['real']:+9.4f} {m['imag']:+9.4f}j  "
                             f"{'stable' if m['real'] < 0 else 'UNSTABLE' if m['real'] > 1e-9 else 'neutral'}{osc}")
        if len(rows) > 1:
            lines.append("branches (tracked by eigenvector correlation from the first height to the last):")
            for br in locus["branches"]:
                p0, p1 = br["points"][0], br["points"][-1]
                names = " -> ".join(dict.fromkeys(p["name"] for p in br["points"]))
                lines.append(f"   {names:<34} h/c {p0['h_over_c']:g}: {p0['real']:+.4f}{p0['imag']:+.4f}j   "
                             f"h/c {p1['h_over_c']:g}: {p1['real']:+.4f}{p1['imag']:+.4f}j")
        return "\n".join(lines)
    figure = None
    if a.plot:
        from .flight_cases import plot_root_locus

        figure = (_png(a.plot), lambda p: plot_root_locus(locus, p, f"Root locus of {fm.vehicle.name} at {a.speed:g} m/s"
                                                                     f"{'' if not a.no_attitude_effect else ', H = 0'}"))
    _emit(a, {"inputs": inputs, "rows": rows, "branches": locus["branches"]}, render, figure)


def cmd_simulate(a):
    from flightsim.trim import TrimError

    from .flight_cases import history_row, plot_histories, simulate_case

    if not (math.isfinite(a.speed) and a.speed > 0):
        raise CommandError(f"--speed must be > 0 m/s, got {a.speed}")
    if not (math.isfinite(a.time) and 0 < a.time <= 600):
        raise CommandError(f"--time must be in (0, 600] s, got {a.time}")
    fm, model, ds = _flight_model(a)
    rates = (a.roll_rate, a.pitch_rate, a.yaw_rate)
    rows = []
    for h in a.h_over_c:
        try:
            trim, hist = simulate_case(fm, a.speed, h, a.time, rates)
        except TrimError as exc:
            rows.append({"h_over_c": None if math.isinf(h) else h, "error": exc.reason})
            continue
        row = {"h_over_c": None if math.isinf(h) else h, "t_end": float(hist["time"].values[-1]),
               "trim_alpha_deg": math.degrees(trim.state[10])}
        row.update(history_row("free air" if math.isinf(h) else f"h0/c {h:g}", hist))
        rows.append(row)
    inputs = {"db": a.db, "speed": a.speed, "rates_rad_s": list(rates), "time_s": a.time, "model": a.model,
              "attitude_effect": not a.no_attitude_effect}

    def render():
        lines = [f"{a.db}: {a.time:g} s from the level trim at {a.speed:g} m/s with (p, q, r) = {rates} rad/s added, "
                 f"controls held; {a.model} model, attitude effect {'on' if not a.no_attitude_effect else 'off (H = 0)'}",
                 f"{'h0/c':>9} {'alpha0':>7} {'h_cg min':>9} {'h_cg max':>9} {'alpha min':>9} {'alpha max':>9} "
                 f"{'phi min':>8} {'phi max':>8}  end"]
        for r in rows:
            h = "free air" if r["h_over_c"] is None else f"{r['h_over_c']:g}"
            if "error" in r:
                lines.append(f"{h:>9}  no trim: {r['error']}")
                continue
            end = f"{r['end']} at {r['t_end']:.2f} s" + (f": {r['end_reason']}" if r["end"] != "t_end" else "")
            al, ph = np.degrees(r["alpha"]), np.degrees(r["phi"])
            lines.append(f"{h:>9} {r['trim_alpha_deg']:7.2f} {min(r['h_cg']):9.3f} {max(r['h_cg']):9.3f} "
                         f"{al.min():9.2f} {al.max():9.2f} {ph.min():8.2f} {ph.max():8.2f}  {end}")
        return "\n".join(lines + ["angles in degrees, heights of the c.g. in metres"])
    figure = None
    if a.plot:
        kind = "roll" if abs(a.roll_rate) > abs(a.pitch_rate) else "pitch"
        figure = (_png(a.plot), lambda p: plot_histories([r for r in rows if "error" not in r], p, kind))
    _emit(a, {"inputs": inputs, "rows": rows}, render, figure)


#: the options each validation uses (the others are refused, not ignored)
_VALIDATE_OPTIONS = {"polhamus": ("plot",), "damping": (), "ground-drag": (), "sink-rate": (),
                     "fig2": ("which", "reference", "attitude_convention", "outdir"),
                     "le-separation": ("plot", "csv", "chords", "model")}
_VALIDATE_FLAGS = {"which": "--case", "reference": "--reference", "attitude_convention": "--attitude-convention",
                   "outdir": "--outdir", "plot": "--plot", "csv": "--csv", "chords": "--chords", "model": "--model"}


def cmd_validate(a):
    from . import validation

    unused = [flag for name, flag in _VALIDATE_FLAGS.items()
              if getattr(a, name) is not None and name not in _VALIDATE_OPTIONS[a.case]]
    if unused:
        raise CommandError(f"wig validate {a.case} does not use {', '.join(unused)}")
    if a.case in ("polhamus", "le-separation"):
        a.plot = str(_check_output(a.plot or f"validation_{a.case.replace('-', '_')}.png", "--plot"))
    if a.case == "le-separation":
        a.csv = str(_check_output(a.csv or "validation_le_separation.csv", "--csv"))
        a.model = a.model or "suction-analogy"
        if a.chords is not None and a.chords > 100:  # a mistyped length would run for hours
            raise CommandError(f"--chords must be at most 100 chords travelled, got {a.chords:g}")
    if a.case == "fig2":
        from . import fig2

        outdir = _check_output(a.outdir or "fig2", "--outdir", folder=True)
        ref = fig2.read_reference_csv(a.reference) if a.reference else None  # before any solve
        cases = list(fig2.PRESETS) if a.which in (None, "all") else [a.which]
        conv = "pitch-to-ground" if a.attitude_convention == "pitch-to-ground" else "path"
        results = []
        for k, name in enumerate(cases, start=1):
            print(f"Fig. {name} ({k} of {len(cases)}): static and quasi-steady solves, then the descents, attached "
                  "and leading-edge separated", file=sys.stderr, flush=True)
            bar = Progress(f"Fig. {name} descent")
            with bar:
                res = fig2.run_case(name, convention=conv, progress=lambda i, n, rec: bar.update(
                    i, n, f"h/c {rec['h_over_c']:.3g}"))
            files = fig2.write_case(res, outdir, ref, Path(a.reference).name if a.reference else "reference")
            results.append({"case": name, "sink_rate_effect": res["sink_rate_effect"],
                            "files": [str(f) for f in files]})
            if not a.json:  # each case as it ends: the whole run takes minutes
                print(fig2.render(results[-1:]), flush=True)
        if a.json:
            _dump({"inputs": {"cases": cases, "attitude_convention": conv, "outdir": str(outdir),
                              "reference": a.reference}, "cases": results})
        return
    if a.case == "sink-rate":
        from .sink_rate import render, sink_rate_evidence

        bars = {}

        def progress(stage, k, n):
            if stage not in bars:
                for b in bars.values():
                    b.close()
                bars[stage] = Progress({"descent": "Fig. 2b descent, time steps",
                                        "database": "database of the 16 x 32 delta, unit problems"}[stage])
            bars[stage].update(k, n)

        out = sink_rate_evidence(progress=progress)
        for b in bars.values():
            b.close()
        return _emit(a, out, lambda: render(out))
    if a.case == "le-separation":
        model = a.model.replace("-", "_")

        bar = Progress(f"marches of the AR 1 and 2 deltas ({a.model}"
                       + (", EXPERIMENTAL" if model == "free_sheets" else "") + ")")
        done = []

        def progress(r):
            done.append(r)
            bar.update(len(done), sum(len(al) for _, al in validation.LE_CASES), f"AR {r['aspect_ratio']:g}, alpha {r['alpha_deg']:g} deg: CL {r['CL']:.4f} "
                       f"(measured {r['CL_measured']:.4f}, {100 * r['rel_error']:+.1f}%)")

        with bar:
            out = validation.le_separation_delta(chords=a.chords, csv_path=a.csv, progress=progress, model=model)
        return _emit(a, out, lambda: validation.render_le_separation(out),
                     (_png(a.plot), lambda p: validation.le_separation_figure(out, p)))
    if a.case == "polhamus":
        out = validation.polhamus_delta()
        return _emit(a, out, lambda: validation.render_polhamus(out),
                     (_png(a.plot), lambda p: validation.polhamus_figure(out, p)))
    if a.case == "damping":
        out = validation.rotary_damping()
        return _emit(a, out, lambda: validation.render_rotary_damping(out))
    out = validation.ground_induced_drag()
    return _emit(a, out, lambda: validation.render_ground_induced_drag(out))


def _add_db_report(rps, name, help_text, default_out, out_help, func):
    """A report on a vehicle database: DB or --db (default the shipped one), -o, --json."""
    r = rps.add_parser(name, help=help_text)
    r.add_argument("db_file", nargs="?", default=None, metavar="DB", help="vehicle database (.h5) [--db]")
    r.add_argument("--db", default=None, help="vehicle database [data/reference_vehicle.h5]")
    r.add_argument("-o", "--output", default=default_out, help=f"{out_help} [{default_out}]")
    r.add_argument("--json", action="store_true", help="print one strict JSON object")
    r.set_defaults(func=func)


def build_parser() -> argparse.ArgumentParser:
    from importlib.metadata import PackageNotFoundError, version

    try:
        ver = version("wig-aero")
    except PackageNotFoundError:
        ver = "unknown"
    p = _Parser(prog="wig", description="Wing-in-ground-effect aerodynamics: ground-image vortex lattice.")
    p.add_argument("--version", action="version", version=f"wig-aero {ver}")
    p.add_argument("--debug", action="store_true", help="show the traceback of an unexpected error")
    sub = p.add_subparsers(dest="command", required=True, parser_class=_Parser)
    s = sub.add_parser("steady", help="one steady solve")
    _add_wing_options(s)
    s.add_argument("--h-over-c", type=_finite, default=None, help="height over c_ref; omit for free air")
    s.set_defaults(func=cmd_steady)
    w = sub.add_parser("sweep-height", help="steady solves over h/c, table and figure")
    _add_wing_options(w)
    w.add_argument("--h-over-c", type=_finite, nargs="+", default=[0.25, 0.5, 1.0, 2.0],
                   help="heights over c_ref [0.25 0.5 1 2]")
    w.add_argument("--plot", default="sweep_height.png", help="PNG of CL, CD, Cm vs h/c [sweep_height.png]")
    w.set_defaults(func=cmd_sweep_height)
    d = sub.add_parser("descent", help="time-marched descent toward the ground")
    _add_wing_options(d, alpha_default=None)
    d.add_argument("--gamma", type=_finite, default=-20.0, help="flight-path angle [deg] [-20]")
    d.add_argument("--h-start-over-c", type=_finite, default=3.0, help="start height over c_ref [3]")
    d.add_argument("--h-end-over-c", type=_finite, default=0.4, help="end height over c_ref [0.4]")
    d.add_argument("--distance-over-c", type=_finite, default=10.0,
                   help="path length over c_ref when --gamma 0 [10]")
    d.add_argument("--steps-per-chord", type=_finite, default=None,
                   help="time steps per reference chord travelled [largest allowed step]")
    d.add_argument("--free-wake", action="store_true", help="convect the wake with the local velocity")
    d.add_argument("--impulsive-start", action="store_true", help="start from rest, not from the steady solution")
    d.add_argument("--direct-sums", action="store_true",
                   help="sum every wake velocity directly: no far rows merged, no far-field interpolation "
                        "(slower; the reference the approximations are checked against)")
    d.add_argument("--min-clearance", type=_finite, default=0.01, help="minimum clearance over c_ref [0.01]")
    d.add_argument("--plot", default=None, help="PNG of CL, CD, Cm vs h/c along the descent")
    d.set_defaults(func=cmd_descent)
    t = sub.add_parser("tensors", help="apparent-mass tensor database over heights, written to HDF5")
    _add_wing_options(t)
    t.add_argument("--h-over-c", type=_finite, nargs="+", default=None, help="heights over c_ref [default grid]")
    t.add_argument("--degree", type=int, default=3, help="tau-polynomial degree (2: the paper's) [3]")
    t.add_argument("--pitch-nodes", type=_finite, nargs="+", default=None,
                   help="attitude nodes in pitch to the ground [deg] (the full model interpolates them)")
    t.add_argument("--roll-nodes", type=_finite, nargs="+", default=None,
                   help="attitude nodes in roll [deg] (>= 0 are mirrored for a symmetric vehicle)")
    t.add_argument("--first-order-attitude", action="store_true",
                   help="no attitude nodes: attitude to first order through H (the paper's)")
    t.add_argument("--body-x-wake", action="store_true",
                   help="no free-stream-wake correction: the model keeps the tensors' body-x wake")
    t.add_argument("-o", "--output", required=True, help="database file (.h5)")
    t.set_defaults(func=cmd_tensors)
    rg = sub.add_parser("regen", help="a geometry's database by cached, resumable tasks (in-process or Dask)")
    rg.add_argument("geometry", help="geometry or vehicle file (.toml)")
    rg.add_argument("-o", "--output", required=True, help="database file (.h5)")
    rg.add_argument("--cache", default=None, help="task cache folder [OUTPUT.cache beside the output]")
    rg.add_argument("--workers", type=int, default=None, help="run the tasks on N local Dask worker processes")
    rg.add_argument("--scheduler", default=None,
                    help="run the tasks on a running Dask scheduler (tcp://HOST:PORT) [$DASK_SCHEDULER_ADDRESS]")
    rg.add_argument("--height-at", default=None, help="point of h [the file's cg if it names one, else trailing_edge]")
    rg.add_argument("--h-over-c", type=_finite, nargs="+", default=None, help="heights over c_ref [default grid]")
    rg.add_argument("--n-chord", type=int, default=None, help="every surface's chordwise panels [the file's]")
    rg.add_argument("--n-span", type=int, default=None, help="every surface's spanwise panels per segment [the file's]")
    rg.add_argument("--json", action="store_true", help="print one strict JSON object")
    rg.set_defaults(func=cmd_regen)
    tr = sub.add_parser("trim", help="level-flight trim of a vehicle database over speeds and heights")
    _add_flight_options(tr)
    tr.add_argument("--speed", type=_finite, nargs="+", required=True, help="speeds [m/s]")
    tr.add_argument("--h-over-c", type=_height, nargs="+", default=[math.inf],
                    help="heights of the c.g. over c_ref (inf: free air) [inf]")
    tr.add_argument("--turn-rate", type=_finite, default=None,
                    help="a truly banked turn at this rate [deg/s] (about the vertical) instead of level flight")
    tr.set_defaults(func=cmd_trim)
    st = sub.add_parser("stability", help="modes of the level trim of a vehicle database at heights (root locus)")
    _add_flight_options(st)
    st.add_argument("--speed", type=_finite, required=True, help="speed [m/s]")
    st.add_argument("--h-over-c", type=_height, nargs="+", required=True, help="heights of the c.g. over c_ref")
    st.set_defaults(func=cmd_stability)
    rp = sub.add_parser("report", help="reports: the vehicle's aerodynamics, flight mechanics, JSBSim cross-check")
    rps = rp.add_subparsers(dest="report_command", required=True, parser_class=_Parser)
    rv = rps.add_parser("vehicle", help="a vehicle database's aerodynamics: Table 2, Irodov, Figs. 3-9, convergence")
    rv.add_argument("db", help="vehicle database (.h5, from wig regen of a vehicle file)")
    rv.add_argument("-o", "--output", default="vehicle_report", help="folder of the figures [vehicle_report]")
    rv.add_argument("--reference", default=None,
                    help="folder of reference curves (fig4.csv ... fig9.csv, irodov.csv: columns x, y[, label])")
    rv.add_argument("--no-lattice", action="store_true",
                    help="the database model alone: no steady-lattice symbols, no convergence study")
    rv.add_argument("--no-convergence", action="store_true", help="skip the lattice convergence study")
    rv.add_argument("--json", action="store_true", help="print one strict JSON object")
    rv.set_defaults(func=cmd_report_vehicle)
    _add_db_report(rps, "flight", "a vehicle database's flight mechanics: the paper's Figs. 10-15, both cases",
                   "flight_report", "folder of the figures", cmd_report_flight)
    ra = rps.add_parser("all", help="the validation and study report: one HTML page (DIR/index.html)")
    ra.add_argument("-o", "--output", default="report", help="folder of the page [report]")
    ra.add_argument("--preset", choices=("coarse", "default"), default="default",
                    help="lattices and time steps: coarse (minutes) or default [default]")
    ra.add_argument("--stage", nargs="+", default=None,
                    help="only these stages: fig2 convergence polhamus damping ground-drag vehicle flight jsbsim [all]")
    ra.add_argument("--reference", default=None, help="folder of a user's reference curves (fig2a.csv, fig4.csv ...)")
    ra.add_argument("--json", action="store_true", help="print one strict JSON object")
    ra.set_defaults(func=cmd_report_all)
    _add_db_report(rps, "jsbsim", "the database exported to JSBSim and flown there against flightsim",
                   "jsbsim_report", "folder of the aircraft and figure", cmd_report_jsbsim)
    ex = sub.add_parser("export", help="a vehicle database in another tool's format")
    exs = ex.add_subparsers(dest="export_command", required=True, parser_class=_Parser)
    ej = exs.add_parser("jsbsim", help="a JSBSim aircraft: DIR/aircraft/NAME/NAME.xml and DIR/engine/*")
    ej.add_argument("db", help="vehicle database (.h5, from wig regen of a vehicle file)")
    ej.add_argument("-o", "--output", required=True, help="JSBSim root folder to write")
    ej.add_argument("--name", default=None, help="aircraft name [the database's vehicle]")
    ej.add_argument("--density", default="atmosphere",
                    help="air density: 'atmosphere' (JSBSim's, at its altitude) or a constant [kg/m^3] [atmosphere]")
    ej.add_argument("--json", action="store_true", help="print one strict JSON object")
    ej.set_defaults(func=cmd_export_jsbsim)
    sm = sub.add_parser("simulate", help="time histories of a vehicle database from a level trim plus initial rates")
    _add_flight_options(sm)
    sm.add_argument("--speed", type=_finite, required=True, help="speed [m/s]")
    sm.add_argument("--h-over-c", type=_height, nargs="+", required=True,
                    help="starting heights of the c.g. over c_ref (inf: free air)")
    sm.add_argument("--pitch-rate", type=_finite, default=0.0, help="pitch rate added at t = 0 [rad/s] [0]")
    sm.add_argument("--roll-rate", type=_finite, default=0.0, help="roll rate added at t = 0 [rad/s] [0]")
    sm.add_argument("--yaw-rate", type=_finite, default=0.0, help="yaw rate added at t = 0 [rad/s] [0]")
    sm.add_argument("--time", type=_finite, default=10.0, help="duration [s] [10]")
    sm.set_defaults(func=cmd_simulate)
    db = sub.add_parser("db", help="database files")
    dbs = db.add_subparsers(dest="db_command", required=True, parser_class=_Parser)
    show = dbs.add_parser("show", help="contents, fit quality, check cases replayed")
    show.add_argument("file")
    show.add_argument("--json", action="store_true")
    show.set_defaults(func=cmd_db_show)
    md = sub.add_parser("model", help="a database's coefficients at given states (no solve)")
    md.add_argument("file", help="database file (.h5)")
    md.add_argument("--h-over-c", type=_height, nargs="+", required=True, help="heights over c_ref (inf: free air)")
    md.add_argument("--alpha", type=_ALPHA, required=True, help="angle of attack [deg]")
    md.add_argument("--beta", type=_BETA, default=0.0, help="sideslip [deg] [0]")
    md.add_argument("--pitch", type=_PITCH, default=None, help="pitch to the ground [deg] [level flight]")
    md.add_argument("--roll", type=_ROLL, default=0.0, help="roll to the ground [deg] [0]")
    md.add_argument("--rates-hat", type=_finite, nargs=3, metavar=("P", "Q", "R"), default=None,
                    help="p b/V, q c/V, r b/V about the moment point")
    md.add_argument("--model", choices=("full", "paper"), default="full", help="force model [full]")
    md.add_argument("--wake", choices=("freestream", "body_x"), default=None,
                    help="rigid wake of the full model [freestream when the database holds it]")
    md.add_argument("--quasi-steady", action="store_true",
                    help="drop the sink-rate terms (the frozen configuration, as `wig steady` solves it)")
    md.add_argument("--json", action="store_true", help="print one strict JSON object")
    md.set_defaults(func=cmd_model)
    v = sub.add_parser("validate", help="validations against experiments and theory")
    v.add_argument("case", choices=("polhamus", "damping", "ground-drag", "fig2", "sink-rate", "le-separation"))
    v.add_argument("--case", dest="which", default=None, choices=("2a", "2b", "2e", "all"),
                   help="Fig. 2 case [all]")
    v.add_argument("--reference", default=None, help="user reference CSV to overlay (Fig. 2)")
    v.add_argument("--attitude-convention", choices=("path", "pitch-to-ground"), default=None,
                   help="read the quoted angle to the flight path (the paper) or as pitch (Fig. 2) [path]")
    v.add_argument("--outdir", default=None, help="folder of the Fig. 2 CSVs and figures [fig2]")
    v.add_argument("--plot", default=None, help="figure path (polhamus, le-separation)")
    v.add_argument("--csv", default=None, help="table path (le-separation) [validation_le_separation.csv]")
    v.add_argument("--chords", type=float, default=None,
                   help="chords travelled (le-separation) [2; free-sheets 10]")
    v.add_argument("--model", choices=("suction-analogy", "free-sheets"), default=None,
                   help="leading-edge model (le-separation; free-sheets is experimental) [suction-analogy]")
    v.add_argument("--json", action="store_true")
    v.set_defaults(func=cmd_validate)
    return p


def main(argv=None) -> int:
    parser = build_parser()
    if not (sys.argv[1:] if argv is None else argv):
        parser.print_help()  # `wig` alone: the list of commands
        return 0
    args = None
    terminate_as_exception()  # SIGTERM unwinds like Ctrl-C: no temporary file is left behind
    try:
        args = parser.parse_args(argv)
        with warnings.catch_warnings():
            if not args.debug:  # library warnings a user cannot act on (numba, xarray, matplotlib)
                warnings.simplefilter("ignore")
            args.func(args)
    except Terminated:
        print("terminated", file=sys.stderr)
        return 143
    except KeyboardInterrupt:
        print("interrupted", file=sys.stderr)
        return 130
    except CommandError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    except (VLMError, OSError, ValueError) as exc:
        msg = str(exc).replace("\n", " ")
        print(f"error: {msg}", file=sys.stderr)
        return 2
    except Exception as exc:  # a defect: one line naming the command, the traceback with --debug
        if getattr(args, "debug", False):
            raise
        cmd = getattr(args, "command", None) or "wig"
        msg = str(exc).replace("\n", " ")
        print(f"error: wig {cmd}: unexpected {type(exc).__name__}: {msg} (rerun with --debug for the traceback)",
              file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
