"""The `wig` command line: strict JSON, the documented keys, one-line errors."""

import json
import subprocess
import sys

import pytest

from pipelines.cli import main


def _strict(text):
    def bad(c):
        raise ValueError(f"non-strict JSON constant {c}")
    return json.loads(text, parse_constant=bad)


def test_steady_json(capsys):
    rc = main(["steady", "--wing", "delta", "--aspect-ratio", "1.456", "--alpha", "10", "--h-over-c", "0.5",
               "--height-at", "trailing_edge", "--n-chord", "8", "--n-span", "16", "--spacing", "cosine", "--json"])
    assert rc == 0
    out = _strict(capsys.readouterr().out)
    assert out["inputs"]["h_over_c"] == 0.5 and out["inputs"]["speed"] == 10.0
    ref = out["reference"]
    assert ref["c_ref_definition"] == "root_chord" and ref["moment_point"] == [0.0, 0.0, 0.0]
    assert ref["height_point"]["coordinates"] == [-1.0, 0.0, 0.0]
    for k in ("CL", "CD", "CY", "Cl", "Cm", "Cn"):
        assert k in out and k in out["kutta_joukowski"]
        assert k in out["linearised"]["pressure_jump"] and k in out["linearised"]["kutta_joukowski"]
    assert out["CS_suction"] > 0
    assert 0.25 < out["CL"] < 0.4


def test_steady_free_air_is_null(capsys):
    assert main(["steady", "--n-chord", "4", "--n-span", "8", "--json"]) == 0
    out = _strict(capsys.readouterr().out)
    assert out["h_over_c"] is None and out["inputs"]["h_over_c"] is None


def test_rates_hat(capsys):
    assert main(["steady", "--n-chord", "4", "--n-span", "8", "--rates-hat", "0", "0.1", "0", "--json"]) == 0
    with_q = _strict(capsys.readouterr().out)
    assert main(["steady", "--n-chord", "4", "--n-span", "8", "--json"]) == 0
    without = _strict(capsys.readouterr().out)
    assert with_q["CL"] > without["CL"]          # nose-up pitch rate about the apex adds lift
    assert with_q["Cm"] < without["Cm"]          # and a damping moment


def test_sweep_height_json_and_figure(capsys, tmp_path):
    png = tmp_path / "s.png"
    rc = main(["sweep-height", "--n-chord", "6", "--n-span", "12", "--h-over-c", "0.25", "0.5", "1", "2",
               "--plot", str(png), "--json"])
    assert rc == 0
    cap = capsys.readouterr()
    out = _strict(cap.out)
    assert [r["h_over_c"] for r in out["rows"]] == [0.25, 0.5, 1.0, 2.0]
    assert all("kutta_joukowski" in r for r in out["rows"])
    cl = [r["CL"] for r in out["rows"]]
    assert cl == sorted(cl, reverse=True)
    assert png.stat().st_size > 10_000
    assert "[4/4]" in cap.err                   # progress on stderr, JSON alone on stdout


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
    # the memory budget: a 200 x 400 lattice (80000 rings, about 52 GiB) before any solve
    (["steady", "--n-chord", "200", "--n-span", "400"], "80000 rings needs about 52.5 GiB"),
    (["steady", "--max-memory", "0.001"], "more than the memory budget of 0.001 GiB"),
    (["descent", "--steps-per-chord", "1e6"], "more than 20000: use fewer steps per chord"),
    (["validate", "damping", "--plot", "d.png"], "wig validate damping does not use --plot"),
    (["validate", "damping", "--case", "2a", "--csv", "x.csv"], "does not use --case, --csv"),
    (["validate", "polhamus", "--reference", "r.csv"], "does not use --reference"),
    (["validate", "fig2", "--reference", "missing.csv"], "reference CSV missing.csv: No such file"),
    (["validate", "fig2", "--reference", "/dev/null"], "reference CSV /dev/null is empty"),
    (["validate", "fig2", "--outdir", "/dev/null"], "is a file, not a folder"),
    (["validate", "le-separation", "--plot", "/dev/null/x.png"], "/dev/null is not a folder"),
    (["sweep-height", "--plot", "/"], "is a folder"),
])
def test_errors_are_one_line(args, words):
    p = subprocess.run([sys.executable, "-m", "pipelines.cli", *args], capture_output=True, text=True)
    assert p.returncode != 0
    lines = p.stderr.strip().splitlines()
    assert len(lines) == 1, p.stderr
    assert words in lines[0] and "Traceback" not in p.stderr


def test_tensors_and_db_show(tmp_path, capsys):
    out = tmp_path / "d.h5"
    assert main(["tensors", "--n-chord", "4", "--n-span", "8", "--h-over-c", "0.5", "1", "-o", str(out)]) == 0
    assert "none: fewer than 4 samples" in capsys.readouterr().out
    assert main(["db", "show", str(out), "--json"]) == 0
    s = _strict(capsys.readouterr().out)
    assert s["check_cases"]["max_rel_diff"] < 1e-10 and s["h_over_c"] == [0.5, 1.0]
    bad = tmp_path / "bad.h5"
    bad.write_text("not hdf5")
    p = subprocess.run([sys.executable, "-m", "pipelines.cli", "db", "show", str(bad)], capture_output=True, text=True)
    lines = p.stderr.strip().splitlines()
    assert p.returncode != 0 and len(lines) == 1 and str(bad) in lines[0] and "not a readable HDF5" in lines[0]


def test_model_command_is_the_solver_at_a_node(tmp_path, capsys):
    """`wig model --json` prints one object with `wig steady`'s keys; at a sampled height, an
    attitude node (pitch 4 deg), alpha on a wake node and frozen, it equals `wig steady` (free-stream wake) to 1e-9;
    a state outside the envelope is one line naming the variable, exit 2."""
    db = tmp_path / "d.h5"
    wing = ["--n-chord", "4", "--n-span", "8"]
    assert main(["tensors", *wing, "--h-over-c", "0.3", "0.5", "1", "2", "5", "-o", str(db)]) == 0
    capsys.readouterr()
    assert main(["model", str(db), "--h-over-c", "0.5", "inf", "--alpha", "6", "--pitch", "4", "--quasi-steady",
                 "--json"]) == 0
    m = _strict(capsys.readouterr().out)
    assert set(m) == {"inputs", "rows"} and [r["h_over_c"] for r in m["rows"]] == [0.5, None]
    assert main(["steady", *wing, "--alpha", "6", "--pitch", "4", "--h-over-c", "0.5", "--json"]) == 0
    s = _strict(capsys.readouterr().out)
    row = m["rows"][0]
    for key in ("CL", "CD", "Cm", "CY", "Cl", "Cn"):
        assert abs(row[key] - s[key]) < 1e-9, key
    assert abs(row["kutta_joukowski"]["CL"] - s["kutta_joukowski"]["CL"]) < 1e-9
    p = subprocess.run([sys.executable, "-m", "pipelines.cli", "model", str(db), "--h-over-c", "1", "--alpha", "30"],
                       capture_output=True, text=True)
    lines = p.stderr.strip().splitlines()
    assert p.returncode == 2 and len(lines) == 1 and "alpha = 30 deg is outside the database's envelope" in lines[0]


def test_wig_alone_lists_every_command_and_has_a_version():
    """`wig` alone prints the commands (every one the parser knows, which the module docstring's
    table lists too); `wig --version` the package's version from its metadata."""
    import argparse
    from importlib.metadata import version

    import pipelines.cli as cli

    sub = next(a for a in cli.build_parser()._actions if isinstance(a, argparse._SubParsersAction))
    p = subprocess.run([sys.executable, "-m", "pipelines.cli"], capture_output=True, text=True)
    assert p.returncode == 0
    for name in sub.choices:
        assert name in p.stdout, name
        assert f"wig {name}" in cli.__doc__, name
    v = subprocess.run([sys.executable, "-m", "pipelines.cli", "--version"], capture_output=True, text=True)
    assert v.returncode == 0 and v.stdout.strip() == f"wig-aero {version('wig-aero')}"


def test_interrupt_and_defects_are_one_line(monkeypatch, capsys):
    """Ctrl-C ends with one line and exit 130; an unexpected exception is one line naming the
    command (exit 1), and --debug shows its traceback instead."""
    import pipelines.cli as cli

    def interrupted(a):
        raise KeyboardInterrupt

    def defect(a):
        raise ZeroDivisionError("boom")

    monkeypatch.setattr(cli, "cmd_steady", interrupted)
    assert cli.main(["steady"]) == 130
    assert capsys.readouterr().err.strip() == "interrupted"
    monkeypatch.setattr(cli, "cmd_steady", defect)
    assert cli.main(["steady"]) == 1
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "wig steady: unexpected ZeroDivisionError: boom" in err[0]
    with pytest.raises(ZeroDivisionError):
        cli.main(["--debug", "steady"])


@pytest.mark.parametrize("args", [["validate", "ground-drag", "--json"], ["validate", "damping", "--json"],
                                  ["steady", "--n-chord", "4", "--n-span", "8", "--h-over-c", "1", "--json"]])
def test_every_json_output_is_exactly_one_object(args):
    p = subprocess.run([sys.executable, "-m", "pipelines.cli", *args], capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    dec = json.JSONDecoder()
    obj, end = dec.raw_decode(p.stdout.strip())
    assert isinstance(obj, dict) and end == len(p.stdout.strip())  # nothing after the one object
