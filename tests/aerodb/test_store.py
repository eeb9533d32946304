"""The database file: round trip, refusals with their own messages (schema, digests), atomic writes,
the paper's fits judged against the ground effect they describe, the height spline, replay."""

import math
import shutil

import h5py
import numpy as np
import pytest
import xarray as xr

from aerodb import schema, store
from frames import tau
from aerodb.tables import HeightSpline, cardinal_weights


@pytest.fixture(scope="module")
def db(delta_db):
    _, ds, path, _ = delta_db
    return ds, path


def test_round_trip_and_schema(db):
    ds, path = db
    again = store.load(path)
    xr.testing.assert_identical(ds, again)
    assert ds["M"].dims == ("h_over_c", "i", "j") and ds["H"].dims == ("h_over_c", "i", "j", "k")
    assert list(ds["i"].values) == ["u", "v", "w", "p", "q", "r"] and list(ds["units_i"].values)[3] == "kg m"
    for name, var in ds.data_vars.items():
        assert "units" in var.attrs and "long_name" in var.attrs and schema.DIGEST in var.attrs, name
        assert var.attrs["long_name"] == schema.variable_attrs(name)["long_name"]
    for v in ds.attrs.values():
        assert isinstance(v, (str, int, float, np.integer, np.floating))
    assert ds.attrs["vehicle"] == "delta AR 1.456 (8x16)" and ds.attrs["geometry_name"] == "delta_wing"
    assert ds.attrs["schema_version"] == schema.SCHEMA_VERSION and ds.attrs["package_version"] != "unknown"
    assert set(schema.required_variables(ds.attrs)) <= set(ds.data_vars)


def test_default_grid_starts_where_the_lattice_clears_the_ground(db):
    """The lowest default height puts the lowest lattice point CLEARANCE_MARGIN_OVER_C above the
    ground at the worst attitude of the envelope (pitch -4 deg: the apex; roll 10 deg: the tip)."""
    import json

    from aerodb.database import CLEARANCE_MARGIN_OVER_C

    ds, _ = db
    env = json.loads(ds.attrs["envelope"])
    pts = ds["lattice_points"].values - np.array(json.loads(ds.attrs["height_point_coordinates"]))
    worst = max(float(np.max(pts @ [-math.sin(t), math.sin(p) * math.cos(t), math.cos(p) * math.cos(t)]))
                for t in np.radians(env["theta_deg"]) for p in np.radians(env["phi_deg"]))
    lo = float(ds["h_over_c"].values[0])
    print(f"lowest h/c {lo}, worst attitude drop {worst:.4f} c, margin {CLEARANCE_MARGIN_OVER_C}")
    assert lo == pytest.approx(worst + CLEARANCE_MARGIN_OVER_C, abs=1.1e-3) and lo >= worst + CLEARANCE_MARGIN_OVER_C


def test_check_cases_replay_to_round_off(db):
    ds, path = db
    r = store.replay_check_cases(store.load(path))
    assert len(r["cases"]) >= 4 and r["max_rel_diff"] < 1e-10


def test_fits_judged_against_the_ground_effect(db):
    """The paper's tau polynomials are stored with residuals scaled by each family's ground-effect
    increment (not its largest component): the quadratic is the crudest; the height-derivative
    families fail the tolerance and are interpolated. The ground adds to the heave apparent mass."""
    ds, _ = db
    for f in ("M", "Mw", "Nw", "Mh"):
        res = dict(zip(ds["degree"].values, ds[f + "_residual"].values))
        print(f, "residual by degree", {int(k): f"{v:.2e}" for k, v in res.items()}, "fit ok:",
              bool(ds["fit_ok"].sel(family=f)))
        assert res[2] > res[5]
    assert not bool(ds["fit_ok"].sel(family="Mh"))
    small = ds["h_over_c"].values <= 5
    assert np.all(ds["M"].values[small, 2, 2] > ds["M_inf"].values[2, 2])
    assert np.all(ds["Mw"].values[small, 2, 2] > ds["Mw_inf"].values[2, 2])
    assert tau(0.0) == 1.0 and tau(1e9) < 1e-8


def test_height_spline_is_exact_at_samples_and_smooth_into_free_air(db):
    ds, _ = db
    hs = ds["h_over_c"].values
    sp = HeightSpline.build(hs, ds["Mw"].values.reshape(hs.size, -1), ds["Mw_inf"].values.reshape(-1))
    for k in (0, 5, hs.size - 1):
        assert np.allclose(sp(hs[k]), ds["Mw"].values[k].reshape(-1), rtol=1e-13, atol=1e-15)
    assert np.array_equal(sp(math.inf), ds["Mw_inf"].values.reshape(-1))
    top, e = hs[-1], 1e-4 * hs[-1]
    d_below = (sp(top) - sp(top - e)) / e
    d_above = (sp(top + e) - sp(top)) / e
    assert np.allclose(d_below[14], d_above[14], rtol=2e-3)                # Mw_zz: slope continuous
    w = cardinal_weights([0.0, 1.0, 3.0, 4.0])
    assert np.allclose(w[1, 0], [0.0, 1.0, 0.0, 0.0])                         # a node takes its own value


def _expect_refusal(path, words):
    with pytest.raises(store.DatabaseError, match=words):
        store.load(path)


def test_refusals(db, tmp_path):
    ds, path = db
    trunc = tmp_path / "trunc.h5"
    trunc.write_bytes(path.read_bytes()[: path.stat().st_size // 2])
    _expect_refusal(trunc, "not a readable HDF5 database")
    old = ds.copy()
    old.attrs["schema_version"] = "1.0"
    store.write(old, tmp_path / "old.h5")
    _expect_refusal(tmp_path / "old.h5", f"schema version '1.0', this program reads '{schema.SCHEMA_VERSION}'")
    store.write(ds.drop_vars("Mw"), tmp_path / "missing.h5")
    _expect_refusal(tmp_path / "missing.h5", "variable 'Mw' missing")
    bad = ds.copy(deep=True)
    bad["Nw"].values[3, 2, 1] = np.nan
    store.write(bad, tmp_path / "nan.h5")
    _expect_refusal(tmp_path / "nan.h5", r"variable 'Nw' has a non-finite value at index \[3, 2, 1\]")
    _expect_refusal(tmp_path / "none.h5", "no such file")
    _expect_refusal(tmp_path, "is a folder")
    noattr = ds.copy()
    del noattr.attrs["tensor_origin"]
    store.write(noattr, tmp_path / "noattr.h5")
    _expect_refusal(tmp_path / "noattr.h5", "attribute 'tensor_origin' missing")


def test_a_flipped_data_byte_is_refused_by_name(db, tmp_path):
    """One bit of one stored number changed in the file (through h5py, as a damaged disk would):
    load names the variable whose digest fails."""
    _, path = db
    damaged = tmp_path / "damaged.h5"
    shutil.copy(path, damaged)
    with h5py.File(damaged, "r+") as f:
        a = f["K_F_pressure_jump"][...]
        raw = a.view(np.uint64)
        raw[4, 0, 2, 2] ^= np.uint64(1 << 20)
        f["K_F_pressure_jump"][...] = raw.view(np.float64)
    _expect_refusal(damaged, "variable 'K_F_pressure_jump' does not match its digest")


def test_interrupted_write_keeps_old_file(db, tmp_path, monkeypatch):
    ds, path = db
    target = tmp_path / "db.h5"
    shutil.copy(path, target)
    before = target.read_bytes()

    def boom(*a, **k):
        raise KeyboardInterrupt("interrupted")

    monkeypatch.setattr(xr.Dataset, "to_netcdf", boom)
    with pytest.raises(KeyboardInterrupt):
        store.write(ds, target)
    assert target.read_bytes() == before
    assert [p.name for p in tmp_path.iterdir()] == ["db.h5"]     # no temporary file left behind
