"""One guard for every output: never onto an input, never over a user's file of another kind
(unless --force), a figure only in a format matplotlib writes; all refused before any compute."""

import os

import pytest

from conftest import DATA


def _parsed(*argv):
    from pipelines.cli import build_parser
    from pipelines.cli import _parse

    return _parse(build_parser(), [str(x) for x in argv])


@pytest.mark.parametrize("args, what", [
    (["tensors", "--wing", "delta", "--n-chord", "2", "--n-span", "4", "-o", "{notes}"], "a database of this tool"),
    (["regen", "{geo}", "-o", "{notes}"], "a database of this tool"),
    (["trim", "--speed", "40", "--plot", "{notes_png}"], "a PNG file"),
    (["sweep-height", "--n-chord", "2", "--n-span", "4", "--plot", "{notes_png}"], "a PNG file"),
    (["validate", "polhamus", "--plot", "{notes_png}"], "a PNG file"),
    (["validate", "le-separation", "--csv", "{notes}"], "a CSV table"),
])
def test_a_users_file_of_another_kind_is_never_replaced(args, what, tmp_path, wig):
    """`-o notes.txt` and `--plot notes.png` (a text file) are refused in one line before any
    compute, the file intact; --force lets the same command line through the guard."""
    from pipelines.cli import check_outputs

    notes, notes_png, geo = tmp_path / "notes.txt", tmp_path / "notes.png", tmp_path / "g.toml"
    for p in (notes, notes_png):
        p.write_text("my notes\n")
    geo.write_text((DATA / "lippisch_wig.toml").read_text())
    argv = [a.format(notes=notes, notes_png=notes_png, geo=geo) for a in args]
    r = wig(*argv)
    assert r.returncode == 2 and len(r.stderr.strip().splitlines()) == 1, r.stderr
    assert f"is not {what}" in r.stderr and "--force" in r.stderr
    assert notes.read_text() == notes_png.read_text() == "my notes\n"
    check_outputs(_parsed(*argv, "--force"))  # forced: the guard lets it pass


@pytest.mark.parametrize("name", ["trim.h5", "trim.txt"])
def test_a_figure_must_have_a_format_matplotlib_writes(name, tmp_path, wig):
    r = wig("trim", "--speed", "40", "--plot", tmp_path / name)
    assert r.returncode == 2 and "is not a figure format" in r.stderr and not (tmp_path / name).exists()


def test_an_output_linked_to_an_input_is_refused(tmp_path, wig):
    """Links are followed: `-o link.h5` where link.h5 points at the geometry, and a report folder
    that is the reference folder it reads."""
    geo = tmp_path / "g.toml"
    geo.write_text((DATA / "lippisch_wig.toml").read_text())
    link = tmp_path / "link.h5"
    os.symlink(geo, link)
    r = wig("regen", geo, "-o", link)
    assert r.returncode == 2 and "is the input" in r.stderr, r.stderr
    refs = tmp_path / "refs"
    refs.mkdir()
    r = wig("report", "vehicle", DATA / "reference_vehicle.h5", "--reference", refs, "-o", refs)
    assert r.returncode == 2 and "is the input" in r.stderr, r.stderr
    assert geo.read_text() == (DATA / "lippisch_wig.toml").read_text() and list(refs.iterdir()) == []


def test_a_figure_is_written_in_its_extensions_format_and_replaces_its_own_kind(tmp_path, wig):
    """--plot x.pdf writes a PDF (not a PNG named .pdf); a PNG replaces a PNG without --force."""
    pdf, png = tmp_path / "trim.pdf", tmp_path / "trim.png"
    assert wig("trim", "--speed", "40", "--plot", pdf).returncode == 0
    assert pdf.read_bytes().startswith(b"%PDF")
    for _ in range(2):
        r = wig("trim", "--speed", "40", "--plot", png)
        assert r.returncode == 0, r.stderr
        assert png.read_bytes().startswith(b"\x89PNG")
