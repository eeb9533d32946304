"""The database commands: `wig regen`, `wig db show`, `wig model`, `wig export jsbsim`.

Heights here are h/c of the database's height point (`wig db show` names it; a vehicle file's
database measures it at the c.g.).

Contents
--------
- `COMMANDS`: their rows of the command table.
- `cmd_regen`, `cmd_db_show`, `cmd_model`, `cmd_export_jsbsim`: the commands.
"""

from __future__ import annotations

import math
from pathlib import Path

import frames

from ..progress import Progress
from .options import (ALPHA, BETA, JSON, PITCH, ROLL, Command, CommandError, check_output, emit, finite,
                      finite_h_over_c, h_over_c, opt, point, positive, positive_int)


def _load(path):
    from aerodb import store

    try:
        return store.load(path)
    except store.DatabaseError as exc:
        raise CommandError(str(exc)) from exc


def cmd_regen(a):
    from ..regen import regen

    if a.workers is not None and a.scheduler:
        raise CommandError("--workers starts a local cluster, --scheduler uses a running one: give one")
    path = Path(a.geometry)
    if not path.is_file():
        raise CommandError(f"geometry file {a.geometry} not found")
    out = check_output(a.output, "output")
    cache = check_output(a.cache, "--cache", folder=True) if a.cache else None
    opts = {"h_over_c": a.h_over_c} if a.h_over_c else {}
    with Progress("database tasks") as bar:
        rep = regen(path, out, cache, a.workers, a.scheduler, point(a.height_at), progress=bar.update,
                    n_chord=a.n_chord, n_span=a.n_span, **opts)
    result = {"database": str(rep.path), "tasks": rep.tasks, "computed": rep.computed, "cached": rep.cached,
              "written": rep.written, "regen_key": rep.key, "h_measured_at": rep.height_point}
    text = (f"{rep.path}: up to date ({rep.tasks} tasks cached, nothing computed, file left as it was)"
            if not rep.written else
            f"{rep.path}: written; {rep.tasks} tasks, {rep.computed} computed, {rep.cached} from the cache; "
            f"h at the {rep.height_point}")
    emit(a, result, lambda: text)


def cmd_db_show(a):
    from aerodb import store

    from ..reports.database import render_summary

    s = store.summary(_load(a.file))
    emit(a, s, lambda: render_summary(a.file, s))


def cmd_model(a):
    from aerodb.model import Model

    from ..reports.database import render_query
    from ..studies.database import query

    model = Model.from_dataset(_load(a.file))
    alpha, beta, roll = math.radians(a.alpha), math.radians(a.beta), math.radians(a.roll)
    pitch = math.radians(a.pitch) if a.pitch is not None else frames.level_pitch(alpha, beta, roll)
    rows = query(model, a.h_over_c, alpha, beta, pitch, roll, a.rates_hat or (0.0, 0.0, 0.0), a.model, a.wake,
                 a.quasi_steady)
    inputs = {"file": a.file, "alpha": a.alpha, "beta": a.beta, "pitch": math.degrees(pitch), "roll": a.roll,
              "rates_hat": list(a.rates_hat or (0.0, 0.0, 0.0)), "model": a.model,
              "wake": a.wake or ("freestream" if model.has_wake else "body_x"), "quasi_steady": a.quasi_steady,
              "moment_point": model.moment_point.tolist(), "vehicle": model.name,
              "h_measured_at": model.height_point_name}
    emit(a, {"inputs": inputs, "rows": rows}, lambda: render_query(a.file, inputs, rows))


def cmd_export_jsbsim(a):
    from aerodb import store
    from flightsim.jsbsim_export import export_jsbsim

    if not Path(a.db).is_file():
        raise CommandError(f"database {a.db} not found (build it with `wig regen VEHICLE.toml -o {a.db}`)")
    density = None
    if a.density != "atmosphere":
        try:
            density = positive(a.density)
        except Exception:
            raise CommandError(f"--density must be 'atmosphere' or a density > 0 in kg/m^3, got {a.density!r}") from None
    out = check_output(a.output, "--output", folder=True)
    try:
        info = export_jsbsim(a.db, out, name=a.name, density=density)
    except (store.DatabaseError, ValueError) as exc:
        raise CommandError(str(exc)) from exc
    emit(a, info, lambda: (f"{info['aircraft']}: {info['name']} for JSBSim ({info['tables']} tables, "
                           f"{info['rows']} rows, {info['properties']} properties; contacts at lattice points "
                           f"{info['contacts']})\nfly it: jsbsim.FGFDMExec('{info['root']}', None)"
                           f".load_model('{info['name']}')"))


COMMANDS = (
    Command(("regen",), "a geometry's database by cached, resumable tasks (in-process or Dask)", (
        opt("geometry", help="geometry or vehicle file (.toml)"),
        opt("-o", "--output", required=True, help="database file (.h5)"),
        opt("--cache", default=None, help="task cache folder [OUTPUT.cache beside the output]"),
        opt("--workers", type=positive_int, default=None, help="run the tasks on N local Dask worker processes"),
        opt("--scheduler", default=None,
            help="run the tasks on a running Dask scheduler (tcp://HOST:PORT) [$DASK_SCHEDULER_ADDRESS]"),
        opt("--height-at", default=None,
            help="the point whose height the database samples [the file's cg if it names one, else trailing_edge]"),
        opt("--h-over-c", type=finite_h_over_c, nargs="+", default=None,
            help="heights of that point over c_ref [the default grid]"),
        opt("--n-chord", type=positive_int, default=None, help="every surface's chordwise panels [the file's]"),
        opt("--n-span", type=positive_int, default=None, help="every surface's spanwise panels per segment [the file's]"),
        JSON), __name__, "cmd_regen"),
    Command(("db", "show"), "contents, fit quality, check cases replayed", (
        opt("file", help="database file (.h5)"), JSON), __name__, "cmd_db_show"),
    Command(("model",), "a database's coefficients at given states (no solve)", (
        opt("file", help="database file (.h5)"),
        opt("--h-over-c", type=h_over_c, nargs="+", required=True,
            help="heights of the database's height point over c_ref (inf: free air)"),
        opt("--alpha", type=ALPHA, required=True, help="angle of attack [deg]"),
        opt("--beta", type=BETA, default=0.0, help="sideslip [deg] [0]"),
        opt("--pitch", type=PITCH, default=None, help="pitch to the ground [deg] [level flight]"),
        opt("--roll", type=ROLL, default=0.0, help="roll to the ground [deg] [0]"),
        opt("--rates-hat", type=finite, nargs=3, metavar=("P", "Q", "R"), default=None,
            help="p b/V, q c/V, r b/V about the moment point"),
        opt("--model", choices=("full", "paper"), default="full", help="force model [full]"),
        opt("--wake", choices=("freestream", "body_x"), default=None,
            help="rigid wake of the full model [freestream when the database holds it]"),
        opt("--quasi-steady", action="store_true",
            help="drop the sink-rate terms (the frozen configuration, as `wig steady` solves it)"),
        JSON), __name__, "cmd_model"),
    Command(("export", "jsbsim"), "a JSBSim aircraft: DIR/aircraft/NAME/NAME.xml and DIR/engine/*", (
        opt("db", help="vehicle database (.h5, from wig regen of a vehicle file)"),
        opt("-o", "--output", required=True, help="JSBSim root folder to write"),
        opt("--name", default=None, help="aircraft name [the database's vehicle]"),
        opt("--density", default="atmosphere",
            help="air density: 'atmosphere' (JSBSim's, at its altitude) or a constant [kg/m^3] [atmosphere]"),
        JSON), __name__, "cmd_export_jsbsim"),
)
