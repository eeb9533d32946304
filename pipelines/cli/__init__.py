"""The `wig` command line: a table of commands (`COMMANDS`), each a few lines that parse, call a
study, validation or report, and emit its result.

Commands
--------
wig steady        one steady solve (free air or ground), table or --json
wig sweep-height  steady solves over h/c, table, PNG of CL, CD, Cm, or --json
wig descent       time-marched descent toward the ground (unsteady lattice), table or --json
wig tensors       the apparent-mass tensor database over heights and attitude nodes, to HDF5
wig regen         a geometry file's database by cached, resumable tasks, in-process or on Dask
wig db show       a database's contents, envelope, fit residuals and check cases
wig model         a database's coefficients at given states (no solve), table or --json
wig export jsbsim a vehicle database as a JSBSim aircraft (exact: the model's polynomial pieces)
wig trim          level-flight trim of a vehicle database over speeds and heights, table or --json
wig stability     modes of the level trim at heights (named from their eigenvectors), the root
                  locus tracked by eigenvector correlation, table, PNG or --json
wig simulate      time histories from a level trim plus initial body rates, table, PNG or --json
wig validate      polhamus | damping | ground-drag | fig2 | sink-rate | le-separation: the
                  validations with their checks, tables and figures
wig report vehicle  a vehicle database's aerodynamics: Table 2, Irodov's criterion, Figs. 3-9, the
                  lattice convergence study; text or --json, PNG figures
wig report flight   its flight mechanics: trims, banked turn, root loci, time histories (Figs. 10-15)
                  with and without the attitude effect; text or --json
wig report all      the validation and study report as one HTML page (summary of checks,
                  sections, figures, provenance), stages cached; --preset coarse | default
wig report jsbsim   the database exported to JSBSim and flown there against flightsim: loads,
                  trims, a 10-s history overlaid; text or --json, PNG

`wig` alone lists the commands; `wig --version` prints the package version.

The command modules: `lattice` (steady, sweep-height, descent, tensors), `database` (regen, db
show, model, export jsbsim), `flight` (trim, stability, simulate), `validate`, `report`; their
shared option types and groups, and `emit`, the one way a command ends: `options`. Every command
ends in exactly one JSON object with --json, or the text, and only then its figure. Errors print
one line on stderr and exit with status 2 (an unexpected one: 1, `--debug` for the traceback);
Ctrl-C exits 130, SIGTERM 143, a closed stdout (`| head`) 141 quietly.

Contents
--------
- `COMMANDS`: the table; `build_parser()`: argparse's parser of it; `main(argv)`: the command line;
  `OUTPUTS`: the options a command writes (never onto one of its inputs).
"""

from __future__ import annotations

import os
import sys
import warnings

from frames.files import Terminated, terminate_as_exception

from . import database, flight, lattice, report, validate
from .options import CommandError, Parser, add_options

COMMANDS = lattice.COMMANDS + database.COMMANDS + flight.COMMANDS + validate.COMMANDS + report.COMMANDS


def build_parser() -> Parser:
    """The parser of every command of `COMMANDS` (nested words: `wig report vehicle`)."""
    from importlib.metadata import PackageNotFoundError, version

    try:
        ver = version("wig-aero")
    except PackageNotFoundError:
        ver = "unknown"
    p = Parser(prog="wig", description="Wing-in-ground-effect aerodynamics: ground-image vortex lattice.")
    p.add_argument("--version", action="version", version=f"wig-aero {ver}")
    p.add_argument("--debug", action="store_true", help="show the traceback of an unexpected error")
    groups = {(): p.add_subparsers(dest="command", required=True, parser_class=Parser)}
    helps = {("report",): "reports: the vehicle's aerodynamics, flight mechanics, JSBSim cross-check",
             ("db",): "database files", ("export",): "a vehicle database in another tool's format"}
    parsers = {}
    for cmd in COMMANDS:
        for depth in range(1, len(cmd.words)):
            head = cmd.words[:depth]
            if head not in groups:
                sp = groups[head[:-1]].add_parser(head[-1], help=helps.get(head, ""))
                groups[head] = sp.add_subparsers(dest="_".join(head) + "_command", required=True, parser_class=Parser)
        sub = groups[cmd.words[:-1]].add_parser(cmd.words[-1], help=cmd.help, description=cmd.help)
        add_options(sub, cmd.options)
        sub.set_defaults(command_spec=cmd)
        parsers[cmd.words] = sub
    return p


#: the options that name what a command writes
OUTPUTS = ("output", "plot", "csv", "outdir", "cache")


def _refuse_writing_an_input(a) -> None:
    """No command writes onto one of its own inputs: an output that is the same file as a file
    another argument names (or as the shipped database a flight command reads by default) is
    refused before anything runs."""
    from pathlib import Path

    from ..paths import data_dir

    inputs = [v for k, v in vars(a).items() if k not in OUTPUTS and isinstance(v, str) and Path(v).is_file()]
    if hasattr(a, "db_file") and not (a.db or a.db_file):
        inputs.append(str(data_dir() / "reference_vehicle.h5"))
    for key in OUTPUTS:
        out = getattr(a, key, None)
        if not isinstance(out, str) or not Path(out).exists():
            continue
        for path in inputs:
            if os.path.samefile(out, path):
                raise CommandError(f"--{key} {out} is the input {path}: give another path (nothing was written)")


def _parse(parser, argv):
    """The arguments; an option the command does not take is named with the command."""
    args, extra = parser.parse_known_args(argv)
    if extra:
        flags = [x for x in extra if x.startswith("-")]
        words = " ".join(args.command_spec.words)
        if flags:
            raise CommandError(f"wig {words} does not use {', '.join(flags)} (see wig {words} --help)")
        raise CommandError(f"wig {words}: unrecognized arguments: {' '.join(extra)}")
    return args


def main(argv=None) -> int:
    parser = build_parser()
    if not (sys.argv[1:] if argv is None else argv):
        parser.print_help()  # `wig` alone: the list of commands
        return 0
    args = None
    terminate_as_exception()  # SIGTERM unwinds like Ctrl-C: no temporary file is left behind
    try:
        args = _parse(parser, argv)
        _refuse_writing_an_input(args)
        with warnings.catch_warnings():
            if not args.debug:  # library warnings a user cannot act on (numba, xarray, matplotlib)
                warnings.simplefilter("ignore")
            args.command_spec.run(args)
    except Terminated:
        print("terminated", file=sys.stderr)
        return 143
    except KeyboardInterrupt:
        print("interrupted", file=sys.stderr)
        return 130
    except CommandError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    except BrokenPipeError:  # stdout closed early (`wig ... | head`): nothing left to say
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 141
    except (OSError, ValueError) as exc:  # the packages' input errors (VLMError, DatabaseError ...) are ValueErrors
        msg = str(exc).replace("\n", " ")
        print(f"error: {msg}", file=sys.stderr)
        return 2
    except Exception as exc:  # a defect: one line naming the command, the traceback with --debug
        if getattr(args, "debug", False):
            raise
        spec = getattr(args, "command_spec", None)
        cmd = " ".join(spec.words) if spec else "wig"
        msg = str(exc).replace("\n", " ")
        print(f"error: wig {cmd}: unexpected {type(exc).__name__}: {msg} (rerun with --debug for the traceback)",
              file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
