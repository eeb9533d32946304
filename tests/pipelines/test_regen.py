"""`wig regen`: cached, resumable database tasks; in-process, on local Dask workers and on a running
scheduler give the same database."""

import hashlib
import re
import math
import os
import shutil
import socket
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from aerodb import store
from conftest import delta_toml
from pipelines.regen import regen

SMALL = delta_toml("small_delta", 3, 3)
HEIGHTS = {"h_over_c": [0.5, 1.0, 2.0, 4.0]}


def _sha(path):
    return hashlib.sha256(Path(path).read_bytes()).hexdigest()


def _same(a_path, b_path):
    """Databases equal but for creation time (and the attribute digests, which cover it): data
    within rtol 1e-12 (bitwise here), attributes."""
    a, b = store.load(a_path), store.load(b_path)
    assert set(a.data_vars) == set(b.data_vars)
    for k in a.data_vars:
        np.testing.assert_allclose(a[k].values, b[k].values, rtol=1e-12, atol=0, err_msg=k)
    skip = ("created", "attrs_sha256")
    assert {k: v for k, v in a.attrs.items() if k not in skip} == {k: v for k, v in b.attrs.items() if k not in skip}


@pytest.fixture(scope="module")
def reference(tmp_path_factory):
    d = tmp_path_factory.mktemp("regen")
    geo = d / "small.toml"
    geo.write_text(SMALL)
    rep = regen(geo, d / "ref.h5", d / "cache", **HEIGHTS)
    return geo, rep


def test_a_rerun_computes_nothing_and_leaves_the_file_as_it_was(reference, tmp_path):
    geo, rep = reference
    assert rep.written and rep.computed == rep.tasks and rep.cached == 0
    before = _sha(rep.path), rep.path.stat().st_mtime_ns
    again = regen(geo, rep.path, rep.path.parent / "cache", **HEIGHTS)
    assert not again.written and again.computed == 0 and again.cached == rep.tasks
    assert (_sha(rep.path), rep.path.stat().st_mtime_ns) == before
    # a changed input (one more height) is a new plan: every task's key changes with it
    more = regen(geo, tmp_path / "more.h5", rep.path.parent / "cache", h_over_c=[0.5, 1.0, 2.0, 4.0, 8.0])
    assert more.written and more.computed == more.tasks


def test_an_interrupted_run_resumes_with_only_the_missing_tasks(reference, tmp_path):
    geo, rep = reference
    with pytest.raises(KeyboardInterrupt):
        regen(geo, tmp_path / "db.h5", tmp_path / "cache", stop_after=20, **HEIGHTS)
    assert not (tmp_path / "db.h5").exists() and len(list((tmp_path / "cache").glob("*.npz"))) == 20
    assert not [p for p in tmp_path.rglob("*") if p.name.endswith(".tmp")]
    resumed = regen(geo, tmp_path / "db.h5", tmp_path / "cache", **HEIGHTS)
    print(f"{resumed.tasks} tasks: {resumed.cached} from the interrupted run, {resumed.computed} computed")
    assert resumed.cached == 20 and resumed.computed == rep.tasks - 20
    _same(rep.path, tmp_path / "db.h5")


@pytest.mark.slow  # starts two worker processes
def test_local_dask_workers_give_the_same_database(reference, tmp_path):
    geo, rep = reference
    out = regen(geo, tmp_path / "db.h5", tmp_path / "cache", workers=2, **HEIGHTS)
    assert out.computed == rep.tasks
    _same(rep.path, out.path)


def _free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@pytest.mark.slow  # starts a scheduler and a worker process
def test_a_running_scheduler_gives_the_same_database(reference, tmp_path):
    geo, rep = reference
    dask = shutil.which("dask", path=str(Path(sys.executable).parent))
    if dask is None:
        pytest.skip("the dask command is not installed beside this Python")
    port = _free_port()
    addr = f"tcp://127.0.0.1:{port}"
    env = {**os.environ, "NUMBA_NUM_THREADS": "1", "OMP_NUM_THREADS": "1"}
    sched = subprocess.Popen([dask, "scheduler", "--host", "127.0.0.1", "--port", str(port), "--no-dashboard"],
                             stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, env=env)
    worker = subprocess.Popen([dask, "worker", addr, "--nworkers", "1", "--nthreads", "1", "--no-dashboard"],
                              stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, env=env)
    try:
        from dask.distributed import Client

        t0 = time.monotonic()
        while True:  # the worker registered
            try:
                with Client(addr, timeout=5) as c:
                    if c.scheduler_info()["workers"]:
                        break
            except OSError:
                pass
            assert time.monotonic() - t0 < 60, "the scheduler or its worker did not start"
            time.sleep(0.5)
        out = regen(geo, tmp_path / "db.h5", tmp_path / "cache", scheduler=addr, **HEIGHTS)
        assert out.computed == rep.tasks
        _same(rep.path, out.path)
    finally:
        for p in (worker, sched):
            p.terminate()
            p.wait(timeout=30)


def test_the_command_line_says_what_it_did(tmp_path, wig):
    geo = tmp_path / "small.toml"
    geo.write_text(SMALL)
    args = ["regen", geo, "-o", tmp_path / "db.h5", "--h-over-c", "0.5", "1", "2", "4"]
    p = wig(*args)
    assert p.returncode == 0, p.stderr
    assert "written;" in p.stdout and "0 from the cache" in p.stdout and "[1/" in p.stderr
    assert "h at the trailing_edge" in p.stdout
    q = wig(*args)
    assert "up to date" in q.stdout and "nothing computed" in q.stdout
    bad = wig(*args, "--workers", "2", "--scheduler", "tcp://127.0.0.1:1")
    assert bad.returncode == 2 and "give one" in bad.stderr


def test_a_vehicle_database_trims_from_the_command_line(coarse_vehicle_db, tmp_path, wig):
    """`wig regen` of the vehicle file (coarse) carries its flight data; `wig trim` flies it: level trim
    at 40 m/s in free air and at h/c 1.2, less alpha and power near the ground, 75 m/s beyond the engine;
    `wig stability` names the modes (spiral unstable out of ground effect)."""
    db = coarse_vehicle_db
    t = wig("trim", db, "--speed", "40", "75", "--h-over-c", "inf", "1.2", "--json")
    assert t.returncode == 3 and t.json()["failed_rows"] == 2, t.stderr  # 75 m/s: a row each, with its reason
    rows = t.json()["rows"]
    ok = {(r["speed"], r["h_over_c"]): r for r in rows if "error" not in r}
    assert set(ok) == {(40.0, "inf"), (40.0, 1.2)}
    assert ok[(40.0, 1.2)]["alpha_deg"] < ok[(40.0, "inf")]["alpha_deg"]
    assert ok[(40.0, 1.2)]["throttle"] < ok[(40.0, "inf")]["throttle"] < 1.0
    assert all("more power than the engine has" in r["error"] for r in rows if r["speed"] == 75.0)
    row = wig("trim", db, "--speed", "40", "--h-over-c", "2", "--turn-rate", "2", "--json").json()["rows"][0]
    assert abs(row["phi_deg"] - math.degrees(math.atan(40.0 * math.radians(2.0) / 9.80665))) < 0.5
    st = wig("stability", db, "--speed", "40", "--h-over-c", "20", "--json")
    assert st.returncode == 0, st.stderr
    modes = {m["name"]: m for m in st.json()["rows"][0]["modes"]}
    assert {"phugoid", "short period", "Dutch roll", "roll", "spiral"} <= set(modes)
    assert modes["spiral"]["real"] > 0 and modes["roll"]["real"] < 0 and modes["roll"]["time_to_double"] is None
    inf = wig("stability", db, "--speed", "40", "--h-over-c", "inf")
    assert inf.returncode == 2 and "must be finite here" in inf.stderr
    # a database without flight data is refused by name
    small = tmp_path / "small.toml"
    small.write_text(SMALL)
    regen(small, tmp_path / "small.h5", **HEIGHTS)
    q = wig("trim", tmp_path / "small.h5", "--speed", "40")
    assert q.returncode == 2 and "carries no vehicle flight data" in q.stderr


@pytest.mark.parametrize("table, words", [
    ("[database]\npitch_node_deg = [0.0, 4.0]\n", "[database]: unknown key 'pitch_node_deg'; did you mean 'pitch_nodes_deg'?"),
    ("[database]\nprecision = 32\n", "[database]"),
    ("[database]\nprecision = \"float16\"\n", "precision must be 'float64' or 'float32'"),
    ("[database]\nh_over_c_min = 0.0001\n", "the lattice touches the ground"),
])
def test_a_bad_database_table_is_refused_before_any_solve(tmp_path, table, words):
    """The [database] table of a geometry file is checked key by key, and the plan before the
    first task: a typo, a wrong type, an unknown precision, a lowest height in contact."""
    geo = tmp_path / "g.toml"
    geo.write_text(SMALL + "\n" + table)
    with pytest.raises(Exception, match=re.escape(words)):
        regen(geo, tmp_path / "g.h5", tmp_path / "cache", stop_after=0, **HEIGHTS if "h_over_c_min" not in table else {})
    assert not (tmp_path / "g.h5").exists()


def test_keys_do_not_see_the_last_bits_of_a_machine(tmp_path):
    """A lattice whose coordinates differ in the last bits (another CPU's trigonometry) keys the
    same; one moved by 1e-9 of its size keys differently."""
    import dataclasses

    from pipelines.regen import lattice_key
    from vlm import delta_wing

    lat = delta_wing(aspect_ratio=1.456, n_chord=3, n_span=4)
    ulp = dataclasses.replace(lat, corners=lat.corners * (1 + 4e-16), collocation=np.nextafter(lat.collocation, 1e9))
    moved = dataclasses.replace(lat, corners=lat.corners * (1 + 1e-9))
    assert lattice_key(ulp) == lattice_key(lat) != lattice_key(moved)


def test_keys_see_the_leading_edge_and_the_controls():
    """A cached task is the task of its lattice: the same grid with a sharp leading edge instead of a
    rounded one (another edge integration), with a control added, or with its gains changed, keys
    differently (a cache shared between them would hand back another vehicle's loads)."""
    from pipelines.regen import lattice_key
    from vlm import geometry_from_text

    plate = ('[[surface]]\nname = "wing"\nn_chord = 4\nn_span = 4\nedge = "{edge}"\n{control}'
             '[[surface.section]]\nleading_edge = [0.0, 0.0, 0.0]\nchord = 1.0\n'
             '[[surface.section]]\nleading_edge = [0.0, 2.0, 0.0]\nchord = 1.0\n')
    flap = '[[surface.control]]\nname = "flap"\nhinge = 0.7\ngains = [{g}, {g}]\n'
    keys = {lattice_key(geometry_from_text(plate.format(edge=e, control=c), "plate.toml"))
            for e, c in (("rounded", ""), ("sharp", ""), ("rounded", flap.format(g=1.0)),
                         ("rounded", flap.format(g=0.5)))}
    assert len(keys) == 4
