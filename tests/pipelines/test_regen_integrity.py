"""`wig regen` and the report when something is damaged or does not answer: a database whose
attributes changed is not up to date; a full disk or a file-size limit is one line naming the
path, the old file kept; a damaged cache entry (a task's `.npz`, a report stage's `.json`) is
computed again with one line naming it; a Dask scheduler that accepts and never answers is an
error naming its address and where it came from, after a stated timeout."""

import json
import os
import resource
import shutil
import socket
import subprocess
import sys
import threading
import time
import zipfile
from pathlib import Path

import h5py
import numpy as np
import pytest

from aerodb import store
from pipelines import regen as regen_module
from conftest import delta_toml
from pipelines.regen import SchedulerError, regen

ROOT = Path(__file__).resolve().parents[2]

#: a 2 x 4 delta with single attitude and wake nodes: five tasks (four heights and free air)
TINY = delta_toml("tiny_delta", 2, 4, """[database]
pitch_nodes_deg = [0.0]
roll_nodes_deg = [0.0]
wake_alpha_nodes_deg = [0.0]
wake_beta_nodes_deg = [0.0]
""")
HEIGHTS = [0.5, 1.0, 2.0, 4.0]


@pytest.fixture(scope="module")
def reference(tmp_path_factory):
    """(geometry file, RegenReport, cache folder) of the tiny delta's database."""
    d = tmp_path_factory.mktemp("regen_integrity")
    geo = d / "tiny.toml"
    geo.write_text(TINY)
    rep = regen(geo, d / "ref.h5", d / "cache", h_over_c=HEIGHTS)
    assert rep.written and rep.computed == rep.tasks == 5
    return geo, rep, d / "cache"


def _same_data(a_path, b_path):
    a, b = store.load(a_path), store.load(b_path)
    assert set(a.variables) == set(b.variables)
    for k in a.variables:
        assert np.array_equal(a[k].values, b[k].values), k
        assert a[k].attrs == b[k].attrs, k
    assert {k: v for k, v in a.attrs.items() if k not in ("created", store.schema.ATTRS_DIGEST)} == \
        {k: v for k, v in b.attrs.items() if k not in ("created", store.schema.ATTRS_DIGEST)}


# ---------------------------------------------------------------------- A: currency sees the attributes
def test_a_database_whose_attributes_changed_is_not_up_to_date(reference, tmp_path):
    """Its regen_key still matches, but it fails `store.load`: regenerated from the cache (nothing
    computed), the damage gone; the untouched copy stays up to date, byte for byte."""
    geo, rep, cache = reference
    for name, edit in (("S", lambda f: f.attrs.__setitem__("S", f.attrs["S"] * 0.5)),
                       ("units", lambda f: f["Mw"].attrs.__setitem__("units", "per row: units_i"))):
        out = tmp_path / f"{name}.h5"
        shutil.copy(rep.path, out)
        with h5py.File(out, "r+") as f:
            edit(f)
        with pytest.raises(store.DatabaseError, match=f"attribute '{name}' does not match its digest"):
            store.load(out)
        again = regen(geo, out, cache, h_over_c=HEIGHTS)
        assert again.written and again.computed == 0 and again.cached == rep.tasks, name
        _same_data(rep.path, out)
    clean = tmp_path / "clean.h5"
    shutil.copy(rep.path, clean)
    before = clean.read_bytes()
    assert not regen(geo, clean, cache, h_over_c=HEIGHTS).written and clean.read_bytes() == before


def test_a_database_of_the_older_schema_is_regenerated(reference, tmp_path):
    """A schema-2.1 file (no attribute digests) under the current regen_key is not current either."""
    geo, rep, cache = reference
    old = tmp_path / "old.h5"
    shutil.copy(rep.path, old)
    with h5py.File(old, "r+") as f:
        f.attrs["schema_version"] = "2.1"
        del f.attrs[store.schema.ATTRS_DIGEST]
        assert f.attrs["regen_key"] == rep.key
    again = regen(geo, old, cache, h_over_c=HEIGHTS)
    assert again.written and again.computed == 0
    assert store.load(old).attrs["schema_version"] == store.schema.SCHEMA_VERSION


# ---------------------------------------------------------------------- B: a write that cannot finish
def _wig_limited(args, nbytes, cwd):
    def limit():
        resource.setrlimit(resource.RLIMIT_FSIZE, (nbytes, nbytes))
    return subprocess.run([sys.executable, "-m", "pipelines.cli", *map(str, args)], cwd=cwd, capture_output=True,
                          text=True, timeout=300, preexec_fn=limit)


def _error_lines(p):
    return [x for x in p.stderr.strip().splitlines() if not x.startswith("[")]  # but the progress lines


def test_a_file_size_limit_on_the_database_write_keeps_the_old_file(reference, tmp_path):
    """Every task cached, the database's write beyond `ulimit -f`: exit 2, one line naming the
    database, the old file (a damaged one here, so that it is not current) as it was, no
    temporary; the next run without the limit writes it from the cache."""
    geo, rep, cache = reference
    mine = tmp_path / "cache"
    shutil.copytree(cache, mine)
    out = tmp_path / "db.h5"
    shutil.copy(rep.path, out)
    with h5py.File(out, "r+") as f:
        f.attrs["rho"] = 1.0
    before = out.read_bytes()
    largest = max(p.stat().st_size for p in mine.iterdir())
    assert largest < rep.path.stat().st_size // 4
    p = _wig_limited(["regen", geo, "-o", out, "--cache", mine, "--h-over-c", *HEIGHTS],
                     rep.path.stat().st_size // 4, tmp_path)
    print(p.stderr)
    lines = _error_lines(p)
    assert p.returncode == 2 and len(lines) == 1 and "Traceback" not in p.stderr, p.stderr
    assert lines[0].startswith(f"error: cannot write the database {out}: File too large")
    assert out.read_bytes() == before
    assert sorted(x.name for x in tmp_path.iterdir()) == ["cache", "db.h5"]  # no temporary left
    again = regen(geo, out, mine, h_over_c=HEIGHTS)
    assert again.written and again.computed == 0
    _same_data(rep.path, out)


def test_a_file_size_limit_on_a_cache_entry_is_one_line_naming_it(reference, tmp_path):
    """Nothing cached, the first task's entry beyond the limit: exit 2, one line naming the entry,
    no temporary in the cache, the database not written."""
    geo, rep, _ = reference
    out, mine = tmp_path / "db.h5", tmp_path / "cache"
    p = _wig_limited(["regen", geo, "-o", out, "--cache", mine, "--h-over-c", *HEIGHTS], 4096, tmp_path)
    print(p.stderr)
    lines = _error_lines(p)
    assert p.returncode == 2 and len(lines) == 1 and "Traceback" not in p.stderr, p.stderr
    assert lines[0].startswith(f"error: cannot write the cache entry {mine}{os.sep}") and ".npz: File too large" in lines[0]
    assert not out.exists() and list(mine.iterdir()) == []


# ---------------------------------------------------------------------- C: damaged cache entries
def test_a_damaged_task_entry_is_computed_again_with_a_line_naming_it(reference, tmp_path, capsys):
    geo, rep, cache = reference
    mine = tmp_path / "cache"
    shutil.copytree(cache, mine)
    entries = sorted(mine.glob("*.npz"))
    truncated, garbage, empty = entries[0], entries[1], entries[2]
    truncated.write_bytes(truncated.read_bytes()[: truncated.stat().st_size // 2])
    garbage.write_bytes(b"not a cache entry\n" * 40)
    raw = bytearray(empty.read_bytes())  # one byte of a stored array flipped: the zip's CRC fails
    with zipfile.ZipFile(empty) as z:  # in the middle of the largest array's data (not a header's padding)
        info = max(z.infolist(), key=lambda i: i.compress_size)
    off = info.header_offset
    start = off + 30 + int.from_bytes(raw[off + 26:off + 28], "little") + int.from_bytes(raw[off + 28:off + 30], "little")
    raw[start + info.compress_size // 2] ^= 0x40
    empty.write_bytes(bytes(raw))
    capsys.readouterr()
    out = regen(geo, tmp_path / "db.h5", mine, h_over_c=HEIGHTS)
    err = capsys.readouterr().err
    print(err)
    assert out.written and out.computed == 3 and out.cached == rep.tasks - 3
    for path in (truncated, garbage, empty):
        line = [x for x in err.splitlines() if str(path) in x]
        assert len(line) == 1 and line[0].startswith(f"regen: cache entry {path} is damaged (")
        assert line[0].endswith("): recomputed")
    _same_data(rep.path, out.path)
    # the entries were written again: a rerun elsewhere takes them all from the cache, silently
    again = regen(geo, tmp_path / "db2.h5", mine, h_over_c=HEIGHTS)
    assert again.computed == 0 and "damaged" not in capsys.readouterr().err


def test_a_damaged_entry_on_the_command_line_is_not_a_failure(reference, tmp_path, wig):
    geo, rep, cache = reference
    mine = tmp_path / "cache"
    shutil.copytree(cache, mine)
    entry = sorted(mine.glob("*.npz"))[0]
    entry.write_bytes(entry.read_bytes()[:100])
    p = wig("regen", geo, "-o", tmp_path / "db.h5", "--cache", mine, "--h-over-c", *HEIGHTS)
    assert p.returncode == 0, p.stderr
    assert f"regen: cache entry {entry} is damaged (BadZipFile" in p.stderr
    assert "1 computed, 4 from the cache" in p.stdout


def _fake_stage(calls):
    from pipelines.reports import html
    from pipelines.results import Check

    def stage(p, folder, reference_dir=None):
        calls.append(folder)
        png = folder / "fake.png"
        png.write_bytes(b"\x89PNG\r\n\x1a\n")
        return html.section("a fake stage", [html.table("numbers", ["a", "b"], [[1.5, 2.0]])],
                            [html.figure(png, "a figure")], {"checks": [Check.below("difference", 0.01, 0.05)]})
    return stage


@pytest.mark.parametrize("damage, kind", [
    (lambda t: b"\x00\xff garbage", "UnicodeDecodeError"),
    (lambda t: t[: len(t) // 2], "JSONDecodeError"),
    (lambda t: json.dumps({"key": json.loads(t)["key"], "section": {"text": "x"}}).encode(), "ValueError"),
    (lambda t: b"[1, 2]", "ValueError"),
])
def test_a_damaged_report_stage_entry_is_computed_again(tmp_path, monkeypatch, capsys, damage, kind):
    """The report's stage cache (DIR/.cache/STAGE.json): not UTF-8, truncated, a section without its
    parts, not an entry at all: the stage runs again, one line names the entry, the section is the
    clean run's."""
    from pipelines.reports import html

    calls = []
    monkeypatch.setattr(html, "STAGES", (("fake", "A fake stage", _fake_stage(calls)),))
    db = tmp_path / "db.h5"
    db.write_bytes(b"a database")
    monkeypatch.setattr(html, "_vehicle_db", lambda: db)
    out = tmp_path / "report"
    clean = html.build_report(out)["sections"][0]
    assert html.build_report(out)["sections"][0]["reused"] and len(calls) == 1
    entry = out / ".cache" / "fake.json"
    entry.write_bytes(damage(entry.read_bytes()))
    capsys.readouterr()
    again = html.build_report(out)["sections"][0]
    err = capsys.readouterr().err
    assert len(calls) == 2 and not again["reused"]
    assert err.strip() == err.strip().splitlines()[0]  # one line
    assert err.startswith(f"report: cache entry {entry} is damaged ({kind}") and err.strip().endswith("): recomputed")
    drop = ("seconds", "reused")
    assert {k: v for k, v in again.items() if k not in drop} == {k: v for k, v in clean.items() if k not in drop}
    assert html.build_report(out)["sections"][0]["reused"] and capsys.readouterr().err == ""


# ---------------------------------------------------------------------- D: a scheduler that never answers
@pytest.fixture
def silent_scheduler():
    """tcp://127.0.0.1:PORT where a socket accepts connections and never answers."""
    srv = socket.socket()
    srv.bind(("127.0.0.1", 0))
    srv.listen(8)
    held = []

    def accept():
        while True:
            try:
                held.append(srv.accept()[0])
            except OSError:
                return

    threading.Thread(target=accept, daemon=True).start()
    yield f"tcp://127.0.0.1:{srv.getsockname()[1]}"
    srv.close()
    for c in held:
        c.close()


def test_a_silent_scheduler_is_an_error_naming_it_after_the_timeout(reference, tmp_path, silent_scheduler):
    geo, _, _ = reference
    t0 = time.monotonic()
    with pytest.raises(SchedulerError) as info:
        regen(geo, tmp_path / "db.h5", tmp_path / "cache", scheduler=silent_scheduler, scheduler_timeout=1.0,
              h_over_c=HEIGHTS)
    took = time.monotonic() - t0
    print(info.value, f"({took:.1f} s)")
    assert str(info.value) == (f"cannot use the Dask scheduler {silent_scheduler} (from the --scheduler option): "
                               "it did not answer within 1 s: is a Dask scheduler running there?")
    assert took < 15 and isinstance(info.value, OSError) and not (tmp_path / "db.h5").exists()


def test_a_silent_scheduler_from_the_environment_is_named_with_the_variable(reference, tmp_path, silent_scheduler,
                                                                              monkeypatch, wig):
    geo, _, _ = reference
    monkeypatch.setenv("DASK_SCHEDULER_ADDRESS", silent_scheduler)
    monkeypatch.setattr(regen_module, "SCHEDULER_TIMEOUT", 1.0)
    p = wig("regen", geo, "-o", tmp_path / "db.h5", "--cache", tmp_path / "cache", "--h-over-c", *HEIGHTS)
    assert p.returncode == 2
    assert p.stderr.strip() == (f"error: cannot use the Dask scheduler {silent_scheduler} (from the "
                                "DASK_SCHEDULER_ADDRESS variable): it did not answer within 1 s: is a Dask "
                                "scheduler running there?")
    assert regen_module.SCHEDULER_TIMEOUT == 1.0 and not (tmp_path / "db.h5").exists()


def test_a_refused_connection_names_the_scheduler_too(tmp_path):
    with socket.socket() as s:  # a port nobody listens on
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    # the reason is distributed's refusal, or the probe's time-out on a loaded machine: either way
    # the address and where it came from
    with pytest.raises(SchedulerError, match=rf"cannot use the Dask scheduler tcp://127.0.0.1:{port} \(from the "
                                             r"--scheduler option\): "):
        regen_module.connect_scheduler(f"tcp://127.0.0.1:{port}", timeout=1.0)
