"""The `wig` command line: strict JSON, the documented keys, one-line errors, the height's point stated."""

import argparse
import json
import math
import subprocess
import sys

import pytest


def test_steady_json(wig):
    r = wig("steady", "--wing", "delta", "--aspect-ratio", "1.456", "--alpha", "10", "--h-over-c", "0.5",
            "--height-at", "trailing_edge", "--n-chord", "8", "--n-span", "16", "--spacing", "cosine", "--json")
    assert r.returncode == 0
    out = r.json()
    assert out["inputs"]["h_over_c"] == 0.5 and out["inputs"]["speed"] == 10.0
    assert out["h_measured_at"] == out["inputs"]["h_measured_at"] == "trailing_edge"
    ref = out["reference"]
    assert ref["c_ref_definition"] == "root_chord" and ref["moment_point"] == [0.0, 0.0, 0.0]
    assert ref["height_point"]["coordinates"] == [-1.0, 0.0, 0.0]
    for k in ("CL", "CD", "CY", "Cl", "Cm", "Cn"):
        assert k in out and k in out["kutta_joukowski"]
        assert k in out["linearised"]["pressure_jump"] and k in out["linearised"]["kutta_joukowski"]
    assert out["CS_suction"] > 0
    assert 0.25 < out["CL"] < 0.4


def test_free_air_is_inf_written_one_way(wig):
    """Free air is h/c inf: the default of `wig steady`, "inf" given, and "inf" in the strict JSON."""
    runs = [wig("steady", "--n-chord", "4", "--n-span", "8", "--json", *extra).json() for extra in
            ([], ["--h-over-c", "inf"])]
    for out in runs:
        assert out["h_over_c"] == "inf" and out["inputs"]["h_over_c"] == "inf"
        assert float(out["h_over_c"]) == math.inf
    assert runs[0]["CL"] == runs[1]["CL"]


def test_rates_hat(wig):
    with_q = wig("steady", "--n-chord", "4", "--n-span", "8", "--rates-hat", "0", "0.1", "0", "--json").json()
    without = wig("steady", "--n-chord", "4", "--n-span", "8", "--json").json()
    assert with_q["CL"] > without["CL"]          # nose-up pitch rate about the apex adds lift
    assert with_q["Cm"] < without["Cm"]          # and a damping moment


def test_sweep_height_json_and_figure(wig, tmp_path):
    png = tmp_path / "s.png"
    r = wig("sweep-height", "--n-chord", "6", "--n-span", "12", "--h-over-c", "0.25", "0.5", "1", "2",
            "--plot", png, "--json")
    assert r.returncode == 0
    out = r.json()
    assert [x["h_over_c"] for x in out["rows"]] == [0.25, 0.5, 1.0, 2.0]
    assert all("kutta_joukowski" in x and x["h_measured_at"] == "trailing_edge" for x in out["rows"])
    cl = [x["CL"] for x in out["rows"]]
    assert cl == sorted(cl, reverse=True)
    assert png.stat().st_size > 10_000
    assert "[4/4]" in r.stderr                   # progress on stderr, JSON alone on stdout


@pytest.mark.parametrize("args, words", [
    (["steady", "--n-span", "15"], "odd"),
    (["steady", "--h-over-c", "0"], "> 0"),
    (["steady", "--height-at", "nose", "--h-over-c", "1"], "unknown point 'nose'"),
    (["steady", "--pitch", "-10", "--h-over-c", "0.05"], "above the ground"),
    (["steady", "--alpha", "nan"], "not a finite number"),
    (["steady", "--wing", "data/lippisch_wig.toml", "--n-chord", "4"], "--n-chord: options of the generated wings"),
    (["steady", "--sweep", "70", "--aspect-ratio", "1.4"], "--sweep and --aspect-ratio both set"),
    (["steady", "--wing", "rectangular", "--sweep", "10"], "--sweep applies to --wing delta only"),
    (["steady", "--alpha", "1e6"], "1e6 deg is outside (-90, 90) deg"),
    (["steady", "--roll", "-200"], "-200 deg is outside (-180, 180) deg"),
    (["tensors", "--speed", "30", "-o", "x.h5"], "wig tensors does not use --speed"),
    (["tensors", "--json", "-o", "x.h5"], "wig tensors does not use --json"),
    (["tensors", "--pitch", "5", "-o", "x.h5"], "wig tensors does not use --pitch"),  # not --pitch-nodes abbreviated
    (["tensors", "--degree", "0", "-o", "x.h5"], "must be >= 1"),
    # the memory budget: a 200 x 400 lattice (80000 rings, about 52 GiB) before any solve
    (["steady", "--n-chord", "200", "--n-span", "400"], "80000 rings needs about 52.5 GiB"),
    (["steady", "--max-memory", "0.001"], "more than the memory budget of 0.001 GiB"),
    (["descent", "--steps-per-chord", "1e6"], "exceed the limit of 20000"),
    (["validate", "damping", "--plot", "d.png"], "wig validate damping does not use --plot"),
    (["validate", "damping", "--case", "2a", "--csv", "x.csv"], "does not use --case, --csv"),
    (["validate", "polhamus", "--reference", "r.csv"], "does not use --reference"),
    (["validate", "fig2", "--reference", "missing.csv"], "reference CSV missing.csv: No such file"),
    (["validate", "fig2", "--reference", "/dev/null"], "reference CSV /dev/null is empty"),
    (["validate", "fig2", "--outdir", "/dev/null"], "is a file, not a folder"),
    (["validate", "le-separation", "--plot", "/dev/null/x.png"], "/dev/null is not a folder"),
    (["sweep-height", "--plot", "/"], "is a folder"),
    (["sweep-height", "--h-over-c", "inf"], "must be finite here"),
    (["stability", "--speed", "40", "--h-over-c", "inf"], "must be finite here"),
    (["trim", "--speed", "-3"], "must be > 0"),
    (["simulate", "--speed", "40", "--h-over-c", "2", "--time", "1e4"], "--time must be in (0, 600] s"),
])
def test_errors_are_one_line(wig, args, words):
    r = wig(*args)
    assert r.returncode == 2
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1, r.stderr
    assert words in lines[0] and "Traceback" not in r.stderr


def test_tensors_and_db_show(tmp_path, wig):
    out = tmp_path / "d.h5"
    r = wig("tensors", "--n-chord", "4", "--n-span", "8", "--h-over-c", "0.5", "1", "-o", out)
    assert r.returncode == 0 and "none: fewer than 4 samples" in r.stdout and "of the trailing_edge" in r.stdout
    s = wig("db", "show", out, "--json").json()
    assert s["check_cases"]["max_rel_diff"] < 1e-10 and s["h_over_c"] == [0.5, 1.0]
    bad = tmp_path / "bad.h5"
    bad.write_text("not hdf5")
    r = wig("db", "show", bad)
    lines = r.stderr.strip().splitlines()
    assert r.returncode == 2 and len(lines) == 1 and str(bad) in lines[0] and "not a readable HDF5" in lines[0]


def test_model_command_is_the_solver_at_a_node(tmp_path, wig):
    """`wig model --json` prints one object with `wig steady`'s keys; at a sampled height, an
    attitude node (pitch 4 deg), alpha on a wake node and frozen, it equals `wig steady` (free-stream wake) to 1e-9;
    a state outside the envelope is one line naming the variable, exit 2."""
    db = tmp_path / "d.h5"
    wing = ["--n-chord", "4", "--n-span", "8"]
    assert wig("tensors", *wing, "--h-over-c", "0.3", "0.5", "1", "2", "5", "-o", db).returncode == 0
    m = wig("model", db, "--h-over-c", "0.5", "inf", "--alpha", "6", "--pitch", "4", "--quasi-steady", "--json").json()
    assert set(m) == {"inputs", "rows", "failed_rows"} and m["failed_rows"] == 0
    assert [r["h_over_c"] for r in m["rows"]] == [0.5, "inf"]
    assert m["inputs"]["h_measured_at"] == "trailing_edge" and m["rows"][1]["clearance_over_c"] == "inf"
    s = wig("steady", *wing, "--alpha", "6", "--pitch", "4", "--h-over-c", "0.5", "--json").json()
    row = m["rows"][0]
    for key in ("CL", "CD", "Cm", "CY", "Cl", "Cn"):
        assert abs(row[key] - s[key]) < 1e-9, key
    assert abs(row["kutta_joukowski"]["CL"] - s["kutta_joukowski"]["CL"]) < 1e-9
    r = wig("model", db, "--h-over-c", "1", "--alpha", "30")
    lines = r.stderr.strip().splitlines()
    assert r.returncode == 2 and len(lines) == 1 and "alpha = 30 deg is outside the database's envelope" in lines[0]


def _subcommands(parser, words=()):
    """Every command's words in the parser, nested groups included."""
    sub = next((a for a in parser._actions if isinstance(a, argparse._SubParsersAction)), None)
    if sub is None:
        return [words]
    return [w for name, p in sub.choices.items() for w in _subcommands(p, words + (name,))]


def test_wig_alone_lists_every_command_and_has_a_version():
    """`wig` alone (the installed entry point, a process of its own) prints the commands, every one
    of the table, which the module docstring lists too; `wig --version` the package's version."""
    from importlib.metadata import version

    import pipelines.cli as cli

    p = subprocess.run([sys.executable, "-m", "pipelines.cli"], capture_output=True, text=True)
    assert p.returncode == 0
    words = _subcommands(cli.build_parser())
    assert sorted(words) == sorted(c.words for c in cli.COMMANDS)
    for w in words:
        assert w[0] in p.stdout, w
        assert f"wig {' '.join(w)}" in cli.__doc__, w
    v = subprocess.run([sys.executable, "-m", "pipelines.cli", "--version"], capture_output=True, text=True)
    assert v.returncode == 0 and v.stdout.strip() == f"wig-aero {version('wig-aero')}"


def test_every_command_has_help_and_refuses_a_wrong_input_in_one_line(wig, capsys):
    """Each command of the table: --help prints its options (exit 0); a wrong input (an option it
    does not take) is one line on stderr naming the command, exit 2."""
    import pipelines.cli as cli

    for cmd in cli.COMMANDS:
        with pytest.raises(SystemExit) as exc:
            cli.main([*cmd.words, "--help"])
        out = capsys.readouterr().out
        assert exc.value.code == 0 and out.startswith("usage: wig " + " ".join(cmd.words)), cmd.words
        r = wig(*cmd.words, "--no-such-option")
        lines = r.stderr.strip().splitlines()
        assert r.returncode == 2 and len(lines) == 1, (cmd.words, r.stderr)
        # a command with required arguments says what is missing first, one that has them all names the option
        assert f"wig {' '.join(cmd.words)}" in lines[0], lines[0]
        assert "--no-such-option" in lines[0] or "required" in lines[0], lines[0]


def test_every_height_option_says_whose_height_it_is():
    """`--h-over-c` (and the descent's start and end heights) names its point in the help of every
    command that has it: the --height-at point, the database's height point or the c.g."""
    import pipelines.cli as cli

    seen = 0
    for cmd in cli.COMMANDS:
        opts = [o for x in cmd.options for o in (x.options if hasattr(x, "options") else (x,))
                for o in (o.options if hasattr(o, "options") else (o,))]
        for o in opts:
            if any(f.startswith("--h") and f.endswith("over-c") for f in o.flags):
                seen += 1
                assert any(w in o.kw["help"] for w in ("--height-at point", "database's height point", "c.g.",
                                                       "of that point")), (cmd.words, o.flags)
    assert seen >= 10


def test_interrupt_and_defects_are_one_line(monkeypatch, capsys):
    """Ctrl-C ends with one line and exit 130; an unexpected exception is one line naming the
    command (exit 1), and --debug shows its traceback instead."""
    import pipelines.cli as cli
    from pipelines.cli import lattice

    def interrupted(a):
        raise KeyboardInterrupt

    def defect(a):
        raise ZeroDivisionError("boom")

    monkeypatch.setattr(lattice, "cmd_steady", interrupted)
    assert cli.main(["steady"]) == 130
    assert capsys.readouterr().err.strip() == "interrupted"
    monkeypatch.setattr(lattice, "cmd_steady", defect)
    assert cli.main(["steady"]) == 1
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "wig steady: unexpected ZeroDivisionError: boom" in err[0]
    with pytest.raises(ZeroDivisionError):
        cli.main(["--debug", "steady"])


@pytest.mark.parametrize("args", [["validate", "ground-drag", "--json"],
                                  ["steady", "--n-chord", "4", "--n-span", "8", "--h-over-c", "1", "--json"]])
def test_every_json_output_is_exactly_one_object(args):
    """The process's whole stdout is the one object (nothing printed before or after it)."""
    p = subprocess.run([sys.executable, "-m", "pipelines.cli", *args], capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    dec = json.JSONDecoder()
    obj, end = dec.raw_decode(p.stdout.strip())
    assert isinstance(obj, dict) and end == len(p.stdout.strip())  # nothing after the one object


@pytest.mark.parametrize("args", [
    ["regen", "{geo}", "-o", "{geo}"],
    ["tensors", "--wing", "{geo}", "-o", "{geo}"],
    ["trim", "--db", "{db}", "--speed", "40", "--plot", "{db}"],
    ["trim", "--speed", "40", "--plot", "{shipped}"],
    ["sweep-height", "--wing", "{geo}", "--plot", "{geo}"],
])
def test_no_command_writes_onto_its_own_input(args, tmp_path, wig):
    """An output that is one of the command's inputs (the geometry, the database, the shipped
    database a flight command reads by default) is refused in one line, and the input is intact."""
    from conftest import DATA

    geo, db = tmp_path / "g.toml", tmp_path / "d.h5"
    geo.write_text((DATA / "lippisch_wig.toml").read_text())
    db.write_bytes((DATA / "reference_vehicle.h5").read_bytes())
    shipped = DATA / "reference_vehicle.h5"
    before = {p: p.read_bytes() for p in (geo, db, shipped)}
    r = wig(*[a.format(geo=geo, db=db, shipped=shipped) for a in args])
    assert r.returncode == 2 and len(r.stderr.strip().splitlines()) == 1 and "is the input" in r.stderr, r.stderr
    assert all(p.read_bytes() == b for p, b in before.items())


def test_steady_deflects_a_control_of_the_geometry_file(tmp_path, wig):
    """--deflect flap 5: more lift and a nose-down moment, the deflection in the inputs; a control
    the file does not have, or a deflection beyond 90 deg, refused in one line."""
    geo = tmp_path / "flap.toml"
    geo.write_text("""
[[surface]]
name = "wing"
n_chord = 10
n_span = 8
chord_spacing = "uniform"
  [[surface.control]]
  name = "flap"
  hinge = 0.7
  [[surface.section]]
  leading_edge = [0.0, 0.0, 0.0]
  chord = 1.0
  [[surface.section]]
  leading_edge = [0.0, 3.0, 0.0]
  chord = 1.0
""")
    clean = wig("steady", "--wing", geo, "--alpha", "4", "--json").json()
    flap = wig("steady", "--wing", geo, "--alpha", "4", "--deflect", "flap", "5", "--json").json()
    assert flap["inputs"]["deflect_deg"] == {"flap": 5.0}
    assert flap["CL"] > clean["CL"] + 0.2 and flap["Cm"] < clean["Cm"] - 0.05
    for args, words in ((("elevator", "5"), "no control 'elevator' in this lattice (controls: flap)"),
                        (("flap", "95"), "not within +-90 deg")):
        r = wig("steady", "--wing", geo, "--deflect", *args)
        assert r.returncode == 2 and words in r.stderr and len(r.stderr.strip().splitlines()) == 1


def test_a_deflection_beyond_the_vehicles_limit_is_refused(tmp_path, wig):
    """A vehicle file's [controls] max_deflection_deg (25 deg) bounds --deflect: 30 deg of its
    elevator is refused by name before any solve; 20 deg solves."""
    from conftest import vehicle_with_controls

    geo = tmp_path / "vehicle.toml"
    geo.write_text(vehicle_with_controls())
    common = ("steady", "--wing", geo, "--alpha", "4")
    r = wig(*common, "--deflect", "elevator", "30")
    assert r.returncode == 2 and "--deflect elevator 30: beyond the vehicle's limit of 25 deg" in r.stderr
    assert wig(*common, "--deflect", "elevator", "20", "--json").returncode == 0


def test_model_command_on_a_flown_only_database_gives_its_edge_integration(wig):
    """`wig model` on the shipped vehicle database (which keeps the edge integration only) prints
    that integration's coefficients and says which it is, text and JSON; they are the model's."""
    from aerodb import store
    from aerodb.model import Model
    from conftest import DATA

    db = DATA / "reference_vehicle.h5"
    t = wig("model", db, "--h-over-c", "1", "inf", "--alpha", "4")
    assert t.returncode == 0 and "edge coefficients (plain)" in t.stdout and "CL_KJ" not in t.stdout
    rows = wig("model", db, "--h-over-c", "1", "--alpha", "4", "--json").json()["rows"]
    assert rows[0]["integration"] == "edge" and "kutta_joukowski" not in rows[0]
    m = Model.from_dataset(store.load(db)).coefficients(1.0, math.radians(4.0), integration="edge")
    assert abs(rows[0]["CL"] - m["CL"]) < 1e-12 and abs(rows[0]["Cm"] - m["Cm"]) < 1e-12
