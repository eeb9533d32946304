"""The database file's integrity: a changed byte in any attribute the model reads (the Dataset's:
the vehicle's flight data, the reference values, the envelope; a variable's: its units) is
refused by name, like one in the data; an older schema is refused with the command that rebuilds
it; a full disk or a file-size limit during the write ends in one line naming the path, the old
file intact and no temporary left."""

import errno
import json
import os
import resource
import shutil
import subprocess
import sys
from pathlib import Path

import h5py
import numpy as np
import pytest

from aerodb import schema, store

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="module")
def tiny(tmp_path_factory):
    """A tiny database (3 x 4 delta, four heights, no attitude or wake nodes) carrying the
    reference vehicle's flight data as `wig regen` of a vehicle file does: (Dataset, path)."""
    from aerodb.database import build_database
    from flightsim.vehicle import load_vehicle, vehicle_json
    from vlm import delta_wing

    lat = delta_wing(aspect_ratio=1.456, n_chord=3, n_span=4)
    ds = build_database(lat, [0.5, 1.0, 2.0, 4.0], "trailing_edge", name="tiny delta", pitch_nodes=None,
                        roll_nodes=None, wake_nodes=None)
    ds.attrs["vehicle_data"] = vehicle_json(load_vehicle(ROOT / "data" / "reference_vehicle.toml"))
    path = store.write(ds, tmp_path_factory.mktemp("tiny") / "tiny.h5")
    return store.load(path), path


def _copy(path, tmp_path, name="damaged.h5"):
    out = tmp_path / name
    shutil.copy(path, out)
    return out


def _refused(path, words):
    with pytest.raises(store.DatabaseError, match=words) as info:
        store.load(path)
    assert str(path) in str(info.value)
    print(info.value)
    return str(info.value)


def test_every_attribute_and_variable_carries_attribute_digests(tiny):
    ds, path = tiny
    stored = json.loads(ds.attrs[schema.ATTRS_DIGEST])
    assert set(stored) == set(ds.attrs) - {schema.ATTRS_DIGEST}
    assert {"vehicle_data", "S", "b", "c_ref", "rho", "envelope", "schema_version"} <= set(stored)
    for name in list(ds.data_vars) + list(ds.coords):
        mine = json.loads(ds[name].attrs[schema.ATTRS_DIGEST])
        assert set(mine) == set(ds[name].attrs) - {schema.DIGEST, schema.ATTRS_DIGEST}, name
    assert "units" in json.loads(ds["M"].attrs[schema.ATTRS_DIGEST])
    # rewriting a loaded database gives the same file, byte for byte (the digests recomputed, not stacked)
    again = store.write(ds, path.with_name("again.h5"))
    assert again.read_bytes() == path.read_bytes()


def test_the_weight_flipped_in_the_vehicle_data_is_refused_by_name(tiny, tmp_path):
    """The byte of the issue: the vehicle's weight 9806 N read as 1806 N (one character of the
    `vehicle_data` JSON in the HDF5 file's bytes)."""
    _, path = tiny
    raw = bytearray(path.read_bytes())
    at = raw.find(b'"weight_N": 9806')
    assert at > 0 and raw.find(b'"weight_N": 9806', at + 1) < 0
    raw[at + len(b'"weight_N": ')] = ord("1")
    damaged = tmp_path / "weight.h5"
    damaged.write_bytes(bytes(raw))
    assert '"weight_N": 1806' in store.xr.load_dataset(damaged, engine=store.ENGINE).attrs["vehicle_data"]
    _refused(damaged, "attribute 'vehicle_data' does not match its digest")


@pytest.mark.parametrize("name, change", [
    ("S", lambda v: v * 1.01),
    ("rho", lambda v: 1.0),
    ("envelope", lambda v: v.replace('"theta_deg": [', '"theta_deg": [-1', 1)),
    ("fit_degree", lambda v: 2),
])
def test_a_changed_dataset_attribute_is_refused_by_name(tiny, tmp_path, name, change):
    """Written through h5py (as a damaged disk or a hand edit would), the digest left as it was."""
    _, path = tiny
    damaged = _copy(path, tmp_path)
    with h5py.File(damaged, "r+") as f:
        old = f.attrs[name]
        f.attrs[name] = change(old.decode() if isinstance(old, bytes) else old)
    _refused(damaged, f"attribute '{name}' does not match its digest")


def test_a_changed_variable_attribute_is_refused_by_name(tiny, tmp_path):
    _, path = tiny
    damaged = _copy(path, tmp_path)
    with h5py.File(damaged, "r+") as f:
        f["M"].attrs["units"] = "per row: units_i m-1"
    _refused(damaged, "variable 'M': attribute 'units' does not match its digest")
    again = _copy(path, tmp_path, "coord.h5")
    with h5py.File(again, "r+") as f:
        f["h_over_c"].attrs["long_name"] = "height of the apex over c"
    _refused(again, "variable 'h_over_c': attribute 'long_name' does not match its digest")


def test_an_added_or_removed_attribute_is_refused_by_name(tiny, tmp_path):
    _, path = tiny
    added = _copy(path, tmp_path, "added.h5")
    with h5py.File(added, "r+") as f:
        f.attrs["regen_key"] = "0" * 64   # would make a stale file look current
    _refused(added, "attribute 'regen_key' is not covered by the attribute digests")
    removed = _copy(path, tmp_path, "removed.h5")
    with h5py.File(removed, "r+") as f:
        del f.attrs["vehicle_data"]     # would make a vehicle's database one without flight data
    _refused(removed, "attribute 'vehicle_data' missing")
    scaled = _copy(path, tmp_path, "scaled.h5")
    with h5py.File(scaled, "r+") as f:
        f["Mw"].attrs["scale_factor"] = 2.0  # xarray would scale the data: the data digest fails too
    with pytest.raises(store.DatabaseError, match="variable 'Mw'"):
        store.load(scaled)


def test_an_older_schema_is_refused_with_the_command_that_rebuilds_it(tiny, tmp_path):
    _, path = tiny
    old = _copy(path, tmp_path, "old.h5")
    with h5py.File(old, "r+") as f:  # a 2.1 file: no attribute digests
        f.attrs["schema_version"] = "2.1"
        del f.attrs[schema.ATTRS_DIGEST]
    _refused(old, rf"schema version '2.1', this program reads '{schema.SCHEMA_VERSION}'; rebuild it with `wig regen`")
    flipped = _copy(path, tmp_path, "flipped.h5")
    with h5py.File(flipped, "r+") as f:  # the version itself damaged: said as damage, not as a version
        f.attrs["schema_version"] = "9.9"
    _refused(flipped, "attribute 'schema_version' does not match its digest")


def test_db_show_refuses_a_damaged_attribute(tiny, tmp_path, wig):
    _, path = tiny
    damaged = _copy(path, tmp_path)
    with h5py.File(damaged, "r+") as f:
        f.attrs["c_ref"] = f.attrs["c_ref"] * 2
    p = wig("db", "show", damaged)
    assert p.returncode == 2 and len(p.stderr.strip().splitlines()) == 1
    assert str(damaged) in p.stderr and "attribute 'c_ref' does not match its digest" in p.stderr


# ---------------------------------------------------------------------- a write that cannot finish
def _limit(nbytes):
    def set_limit():
        resource.setrlimit(resource.RLIMIT_FSIZE, (nbytes, nbytes))
    return set_limit


def test_a_file_size_limit_during_the_write_leaves_the_old_file(tiny, tmp_path):
    """`ulimit -f` below the database's size: HDF5 ended in a segmentation fault after dozens of
    tracebacks. Now: the file is made in memory, its one write fails with EFBIG: one line naming
    the path, exit 2, the old file as it was, no temporary left."""
    _, path = tiny
    target = _copy(path, tmp_path, "db.h5")
    before = target.read_bytes()
    p = subprocess.run([sys.executable, "-m", "pipelines.cli", "tensors", "--wing", "delta", "--aspect-ratio", "1.456",
                        "--n-chord", "2", "--n-span", "4", "--h-over-c", "0.5", "1", "2", "4", "--first-order-attitude",
                        "--body-x-wake", "-o", str(target)], cwd=ROOT, capture_output=True, text=True, timeout=300,
                       preexec_fn=_limit(len(before) // 4))
    print(p.stderr)
    assert p.returncode == 2, p.stderr
    lines = [x for x in p.stderr.strip().splitlines() if not x.startswith("[")]  # but the progress lines
    assert len(lines) == 1 and str(target) in lines[0] and "File too large" in lines[0], lines
    assert lines[0].startswith("error: cannot write the database ") and "Traceback" not in p.stderr
    assert target.read_bytes() == before
    assert sorted(x.name for x in tmp_path.iterdir()) == ["db.h5"]  # no temporary left


def test_a_full_disk_during_the_write_leaves_the_old_file(tiny, tmp_path, monkeypatch):
    """ENOSPC on the write of the bytes: a DatabaseWriteError (an OSError: the command line's one
    line, exit 2) naming the path; the old file and its folder as they were."""
    ds, path = tiny
    target = _copy(path, tmp_path, "db.h5")
    before = target.read_bytes()
    real_open = open

    class Full:
        def __init__(self, f):
            self.f = f

        def write(self, data):
            self.f.write(bytes(data)[:4096])
            raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))

        def __enter__(self):
            return self

        def __exit__(self, *exc):
            self.f.close()

    monkeypatch.setattr(store, "open", lambda p, mode="r", *a, **k: Full(real_open(p, mode, *a, **k)), raising=False)
    with pytest.raises(store.DatabaseWriteError, match="No space left on device") as info:
        store.write(ds, target)
    assert isinstance(info.value, OSError) and str(target) in str(info.value)
    assert "the old file (if any) is left as it was" in str(info.value)
    assert target.read_bytes() == before
    assert sorted(x.name for x in tmp_path.iterdir()) == ["db.h5"]
    monkeypatch.undo()
    store.write(ds, target)  # room again: written, and the same bytes as before
    assert target.read_bytes() == before
    assert np.array_equal(store.load(target)["M"].values, ds["M"].values)
