"""`wig descent` and the Fig. 2 presets (coarse lattices: the full ones run from the command line)."""

import json

import numpy as np
import pytest

from pipelines.studies import fig2
from pipelines.cli import main


def test_descent_json(capsys, tmp_path):
    png = tmp_path / "descent.png"
    rc = main(["descent", "--wing", "delta", "--aspect-ratio", "1.456", "--pitch", "10", "--gamma", "-20",
               "--n-chord", "8", "--n-span", "16", "--spacing", "uniform", "--h-start-over-c", "1.5", "--json",
               "--plot", str(png)])
    assert rc == 0
    out = json.loads(capsys.readouterr().out)
    s = out["series"]
    assert s[0]["t"] == 0.0 and s[0]["h_over_c"] == pytest.approx(1.5)
    assert s[-1]["h_over_c"] == pytest.approx(0.4, abs=0.02)
    assert out["inputs"]["alpha_to_path_deg"] == pytest.approx(30.0)
    for r in s:
        assert set(r["kutta_joukowski"]) >= {"CL", "CD", "Cm"}
    assert s[-1]["CL"] > s[0]["CL"]  # ground effect builds up during the descent
    assert out["figure"] == str(png) and png.stat().st_size > 20_000


def test_descent_direct_sums_agree_with_the_far_field(capsys):
    """`--direct-sums` turns the wake's far-field approximations off: the coarse free-wake descent's
    CL stays within 1e-5 of the default's, and the inputs record the switch."""
    args = ["descent", "--wing", "delta", "--aspect-ratio", "1.456", "--pitch", "10", "--gamma", "-20", "--n-chord",
            "8", "--n-span", "16", "--spacing", "uniform", "--h-start-over-c", "1.2", "--h-end-over-c", "0.5",
            "--free-wake", "--json"]
    runs = []
    for extra in ([], ["--direct-sums"]):
        assert main(args + extra) == 0
        runs.append(json.loads(capsys.readouterr().out))
    assert runs[1]["inputs"]["direct_sums"] is True and runs[0]["inputs"]["direct_sums"] is False
    worst = max(abs(a["CL"] - b["CL"]) for a, b in zip(runs[0]["series"], runs[1]["series"]))
    assert 0.0 < worst < 1e-5


def test_descent_with_leading_edge_separation(capsys):
    """--le-separation (suction analogy): the same descent with vortex lift on top at every step,
    starting at the steady solver's separated solution (`wig steady --le-separation`, same pose and
    height), and the increment grows toward the ground, as the suction it comes from does."""
    base = ["descent", "--aspect-ratio", "1.456", "--alpha", "10", "--gamma", "-20", "--n-chord", "8",
            "--n-span", "16", "--spacing", "uniform", "--h-start-over-c", "1.5", "--json"]
    runs = []
    for extra in ([], ["--le-separation"]):
        assert main(base + extra) == 0
        runs.append(json.loads(capsys.readouterr().out)["series"])
    att, sep = (np.array([r["CL"] for r in s]) for s in runs)
    dcl = sep - att
    assert main(["steady", "--aspect-ratio", "1.456", "--alpha", "10", "--pitch", "-10", "--n-chord", "8",
                 "--n-span", "16", "--spacing", "uniform", "--h-over-c", "1.5", "--json"] + ["--le-separation"]) == 0
    steady = json.loads(capsys.readouterr().out)
    print(f"vortex lift {dcl[0]:.4f} at h/c 1.5 -> {dcl[-1]:.4f} at 0.4; start {sep[0]:.5f}, steady {steady['CL']:.5f}")
    assert sep[0] == pytest.approx(steady["CL"], rel=5e-3)
    assert dcl.min() > 0.02
    assert dcl[-1] > dcl[0]


def test_le_separation_on_the_steady_commands(capsys, tmp_path, wig):
    """--le-separation reaches the steady commands (vortex lift at every height of the sweep) and is
    refused, on one line, where it has no meaning (the potential-flow tensor database)."""
    common = ["--aspect-ratio", "1.456", "--n-chord", "8", "--n-span", "16", "--h-over-c", "0.5", "1", "--json"]
    out = []
    for extra in ([], ["--le-separation"]):
        assert main(["sweep-height", *common, "--plot", str(tmp_path / "s.png"), *extra]) == 0
        out.append([r["CL"] for r in json.loads(capsys.readouterr().out)["rows"]])
    assert all(s - a > 0.05 for a, s in zip(*out))
    p = wig("tensors", "--le-separation", "-o", tmp_path / "x.h5")
    assert p.returncode != 0 and len(p.stderr.strip().splitlines()) == 1 and "--le-separation" in p.stderr


@pytest.mark.parametrize("args, words", [
    (["--alpha", "10", "--pitch", "0"], "mutually exclusive"),
    (["--steps-per-chord", "4"], "time step too large"),
    (["--pitch", "-10", "--h-end-over-c", "0.15"], "descent stopped"),
])
def test_descent_errors_are_one_line(args, words, wig):
    p = wig("descent", "--n-chord", "8", "--n-span", "16", "--spacing", "uniform", "--h-start-over-c", "1", *args)
    assert p.returncode != 0
    lines = p.stderr.strip().splitlines()
    assert len(lines) == 1 and words in lines[0], p.stderr


def test_fig2_reference_csv_overlay(tmp_path):
    ref = tmp_path / "ref.csv"
    ref.write_text("# source: test\n# case: 2b\nh_over_c,CL,CD,Cm\n0.5,0.31,0.054,-0.19\n1.0,0.305,0.053,-0.187\n")
    from pipelines.reports.fig2 import read_reference_csv

    data = read_reference_csv(ref)
    assert list(data["h_over_c"]) == [0.5, 1.0]
    with pytest.raises(ValueError, match="unknown Fig. 2 case"):
        fig2.run_case("2z")
    # a headline height outside the descent would be an extrapolation: refused before any solve
    with pytest.raises(ValueError, match="outside the descent"):
        fig2.run_case("2b", h_start=1.5, summary_heights=(2.0,))
    with pytest.raises(ValueError, match="flows"):
        fig2.run_case("2b", flows=("bubbly",))
