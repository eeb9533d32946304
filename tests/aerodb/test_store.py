"""The database file: round trip, refusals with their own messages, atomic writes, fits, replay."""

import shutil

import numpy as np
import pytest
import xarray as xr

from aerodb import store
from aerodb.database import build_database
from aerodb.fit import tau
from aerodb.tables import Tables
from vlm import delta_wing

H = [0.1, 0.15, 0.25, 0.4, 0.7, 1.0, 1.6, 2.5, 4.0, 7.0, 12.0, 25.0, 50.0]


@pytest.fixture(scope="module")
def db(tmp_path_factory):
    lat = delta_wing(aspect_ratio=1.456, n_chord=8, n_span=16)
    ds = build_database(lat, H, "trailing_edge", name="delta AR 1.456 (8x16)")
    path = store.write(ds, tmp_path_factory.mktemp("db") / "delta.h5")
    return ds, path


def test_round_trip(db):
    ds, path = db
    xr.testing.assert_identical(ds, store.load(path))
    assert ds["M"].dims == ("h_over_c", "i", "j") and ds["H"].dims == ("h_over_c", "i", "j", "k")
    assert list(ds["i"].values) == ["u", "v", "w", "p", "q", "r"] and list(ds["units_i"].values)[3] == "kg m"
    for name, var in ds.data_vars.items():
        assert "units" in var.attrs and "long_name" in var.attrs, name
    for v in ds.attrs.values():
        assert isinstance(v, (str, int, float, np.integer, np.floating))
    assert ds.attrs["vehicle"] == "delta AR 1.456 (8x16)"


def test_check_cases_replay_to_round_off(db):
    ds, path = db
    r = store.replay_check_cases(store.load(path))
    assert len(r["cases"]) >= 4 and r["max_rel_diff"] < 1e-10


def test_fits_and_ground_effect_sign(db):
    """Default (cubic) residual below 0.5% of the family's largest component over h/c 0.25-50 for
    M, Mw, Nw, H; the ground-effect increment of the principal components has the right sign."""
    ds, _ = db
    for f in ("M", "Mw", "Nw", "H"):
        res = dict(zip(ds["degree"].values, ds[f + "_residual"].values))
        print(f, "residual by degree", {int(k): f"{v:.2e}" for k, v in res.items()},
              "0.1-0.25:", f"{ds[f + '_residual_low'].values[1]:.2e}")
        assert res[3] < 5e-3
        assert res[2] > res[3] > res[5]           # the quadratic is the crudest
    small = ds["h_over_c"].values <= 5
    # the ground adds to the heave apparent mass and to the lift per unit wake (Mw_ww > Mw_ww,inf)
    assert np.all(ds["M"].values[small, 2, 2] > ds["M_inf"].values[2, 2])
    assert np.all(ds["Mw"].values[small, 2, 2] > ds["Mw_inf"].values[2, 2])
    assert tau(0.0) == 1.0 and tau(1e9) < 1e-8


def test_tables_between_samples(db):
    ds, _ = db
    t = Tables.from_dataset(ds)
    m_fit = t.at("Mw", 1.3)[2, 2]
    lo, hi = ds["Mw"].sel(h_over_c=1.0).values[2, 2], ds["Mw"].sel(h_over_c=1.6).values[2, 2]
    assert hi < m_fit < lo
    assert t.at("Mw", float("inf"))[2, 2] == ds["Mw_inf"].values[2, 2]
    assert t.at("Mw", 0.12)[2, 2] > t.at("Mw", 0.15)[2, 2]     # interpolated below the fit range
    with pytest.raises(ValueError, match="below the lowest sample"):
        t.at("M", 0.05)


def _expect_refusal(path, words):
    with pytest.raises(store.DatabaseError, match=words):
        store.load(path)


def test_refusals(db, tmp_path):
    ds, path = db
    trunc = tmp_path / "trunc.h5"
    trunc.write_bytes(path.read_bytes()[: path.stat().st_size // 2])
    _expect_refusal(trunc, "not a readable HDF5 database")
    old = ds.copy()
    old.attrs["schema_version"] = "0.9"
    store.write(old, tmp_path / "old.h5")
    _expect_refusal(tmp_path / "old.h5", "schema version '0.9'")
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
