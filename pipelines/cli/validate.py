"""`wig validate CASE`: the validations, dispatched by the table `VALIDATIONS`.

Each validation (`pipelines.validation`) returns one case result; the command prints its text and
its checks (verdicts computed by the case, as in the report), or the result as one JSON object.

Contents
--------
- `Validation`: a row of the table (its options, how it runs, its text, its figure).
- `VALIDATIONS`: the table; `COMMANDS`: the command's row.
- `cmd_validate(a)`: the command.
"""

from __future__ import annotations

import sys
from dataclasses import dataclass, field
from pathlib import Path

from ..progress import Progress
from .options import JSON, Command, CommandError, check_output, emit, opt, png


@dataclass(frozen=True)
class Validation:
    """A validation of the table: the options it uses (the others are refused), run(a) -> result,
    render(result) -> text, figure(result, path) (None: no figure) and its default figure path."""

    options: tuple
    run: object
    render: object
    figure: object = None
    default_plot: str = ""
    prepare: object = field(default=None)  # checks of its own options before any computing


def _polhamus(a):
    from ..validation.polhamus import polhamus_delta

    return polhamus_delta()


def _damping(a):
    from ..validation.damping import rotary_damping

    return rotary_damping()


def _ground_drag(a):
    from ..validation.ground_drag import ground_induced_drag

    return ground_induced_drag()


def _sink_rate(a):
    from ..validation.sink_rate import sink_rate_evidence

    labels = {"descent": "Fig. 2b descent, time steps", "database": "database of the 16 x 32 delta, unit problems"}
    bars = {}

    def progress(stage, k, n):
        if stage not in bars:
            for b in bars.values():
                b.close()
            bars[stage] = Progress(labels[stage])
        bars[stage].update(k, n)

    try:
        return sink_rate_evidence(progress=progress)
    finally:
        for b in bars.values():
            b.close()


def _le_prepare(a):
    a.csv = str(check_output(a.csv or "validation_le_separation.csv", "--csv", kind="csv", force=a.force))
    a.model = a.model or "suction-analogy"
    if a.chords is not None and a.chords > 100:  # a mistyped length would run for hours
        raise CommandError(f"--chords must be at most 100 chords travelled, got {a.chords:g}")


def _le_separation(a):
    from ..reports.validation import write_le_separation_csv
    from ..validation.le_separation import LE_CASES, le_separation_delta

    model = a.model.replace("-", "_")
    bar = Progress(f"marches of the AR 1 and 2 deltas ({a.model}" + (", EXPERIMENTAL" if model == "free_sheets" else "")
                   + ")")
    done = []

    def progress(r):
        done.append(r)
        bar.update(len(done), sum(len(al) for _, al in LE_CASES),
                   f"AR {r['aspect_ratio']:g}, alpha {r['alpha_deg']:g} deg: CL {r['CL']:.4f} "
                   f"(measured {r['CL_measured']:.4f}, {100 * r['rel_error']:+.1f}%)")

    with bar:
        out = le_separation_delta(chords=a.chords, progress=progress, model=model)
    out["csv"] = str(write_le_separation_csv(out, a.csv))
    return out


def _fig2_prepare(a):
    from ..reports import fig2 as fig2_report

    a.outdir = str(check_output(a.outdir or "fig2", "--outdir", folder=True))
    a.reference_curves = fig2_report.read_reference_csv(a.reference) if a.reference else None  # before any solve


def _fig2(a):
    """Each case marched and written as it ends (the whole run takes minutes): the text of each
    case is printed when it is done, the JSON at the end."""
    from ..reports import fig2 as fig2_report
    from ..results import CaseResult
    from ..studies import fig2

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
        files = fig2_report.write_case(res, a.outdir, a.reference_curves,
                                       Path(a.reference).name if a.reference else "reference")
        results.append({"case": name, "sink_rate_effect": res["sink_rate_effect"], "files": [str(f) for f in files]})
        if not a.json:
            print(fig2_report.render(results[-1:]), flush=True)
    return CaseResult({"inputs": {"cases": cases, "attitude_convention": conv, "outdir": a.outdir,
                                  "reference": a.reference}, "cases": results},
                      message="no check: the paper's curves are not available here (../shared/validation/README.md); "
                              "`wig report all` judges its Lagrange model against these marches")


def _render(name):
    def render(result):
        from ..reports import validation as rv

        return getattr(rv, name)(result)
    return render


def _figure(name):
    def figure(result, path):
        from ..reports import validation as rv

        return getattr(rv, name)(result, path)
    return figure


def _fig2_text(result):
    return ""  # each case was printed as it ended


#: name -> the validation; its options are those of `wig validate` it reads
VALIDATIONS = {
    "polhamus": Validation(("plot",), _polhamus, _render("render_polhamus"), _figure("polhamus_figure"),
                           "validation_polhamus.png"),
    "damping": Validation((), _damping, _render("render_rotary_damping")),
    "ground-drag": Validation((), _ground_drag, _render("render_ground_induced_drag")),
    "fig2": Validation(("which", "reference", "attitude_convention", "outdir"), _fig2, _fig2_text,
                       prepare=_fig2_prepare),
    "sink-rate": Validation((), _sink_rate, _render("render_sink_rate")),
    "le-separation": Validation(("plot", "csv", "chords", "model"), _le_separation, _render("render_le_separation"),
                                _figure("le_separation_figure"), "validation_le_separation.png", _le_prepare),
}
#: the options of `wig validate` and their flags
_FLAGS = {"which": "--case", "reference": "--reference", "attitude_convention": "--attitude-convention",
          "outdir": "--outdir", "plot": "--plot", "csv": "--csv", "chords": "--chords", "model": "--model"}


def cmd_validate(a):
    from ..reports.validation import render_checks

    v = VALIDATIONS[a.case]
    unused = [flag for name, flag in _FLAGS.items() if getattr(a, name) is not None and name not in v.options]
    if unused:
        raise CommandError(f"wig validate {a.case} does not use {', '.join(unused)}")
    path = check_output(png(a.plot or v.default_plot), "--plot", kind="figure", force=a.force) \
        if v.figure is not None else None
    if v.prepare is not None:
        v.prepare(a)
    result = v.run(a)
    emit(a, result, lambda: "\n".join(x for x in (v.render(result), render_checks(result)) if x),
         (path, lambda p: v.figure(result, p)) if path is not None else None)


COMMANDS = (
    Command(("validate",), "validations against experiments, theory and peers", (
        opt("case", choices=tuple(VALIDATIONS)),
        opt("--case", dest="which", default=None, choices=("2a", "2b", "2e", "all"), help="Fig. 2 case [all]"),
        opt("--reference", default=None, help="user reference CSV to overlay (Fig. 2)"),
        opt("--attitude-convention", choices=("path", "pitch-to-ground"), default=None,
            help="read the quoted angle to the flight path (the paper) or as pitch (Fig. 2) [path]"),
        opt("--outdir", default=None, help="folder of the Fig. 2 CSVs and figures [fig2]"),
        opt("--plot", default=None, help="figure path (polhamus, le-separation)"),
        opt("--csv", default=None, help="table path (le-separation) [validation_le_separation.csv]"),
        opt("--chords", type=float, default=None, help="chords travelled (le-separation) [2; free-sheets 10]"),
        opt("--model", choices=("suction-analogy", "free-sheets"), default=None,
            help="leading-edge model (le-separation; free-sheets is experimental) [suction-analogy]"),
        JSON), __name__, "cmd_validate"),
)
