"""The database file: one xarray Dataset in one HDF5 file (netCDF4 layout, h5netcdf engine).

- `write(ds, path)`: atomic (temporary file in the same folder, then rename), so
  an interrupted write leaves the old file.
- `load(path)`: opens with the h5netcdf engine and refuses a file it cannot
  trust (`DatabaseError` naming the file and what is wrong): unreadable or
  truncated, wrong schema version, a missing variable or coordinate, a wrong
  shape, a non-finite value.
- `replay_check_cases(ds)`: the stored check cases through the tensor model
  at the stored samples; returns the largest relative difference.
"""

from __future__ import annotations

import json
import math
import os
import tempfile
from pathlib import Path

import numpy as np
import xarray as xr

from .database import DERIVED, SCHEMA_VERSION
from .tensors import FAMILIES, tensor_force

ENGINE = "h5netcdf"
REQUIRED_ATTRS = ("schema_version", "vehicle", "S", "b", "c_ref", "rho", "tensor_origin", "height_point",
                  "height_point_coordinates", "fit_degree", "fit_min_h_over_c", "tau_definition")


class DatabaseError(ValueError):
    """A database file that cannot be trusted; the message names the file and the problem."""


def required_variables(ds_attrs) -> dict:
    """Variable name -> dims that every database holds."""
    req = {}
    for f in FAMILIES:
        req[f] = ("h_over_c", "i", "j")
        req[f + "_inf"] = ("i", "j")
        h, att = DERIVED[f]
        req[h] = ("h_over_c", "i", "j")
        req[att] = ("h_over_c", "i", "j", "k")
        if int(ds_attrs.get("fit_degree", 0)) > 0:
            req[f + "_fit"] = ("power", "i", "j")
            req[f + "_residual"] = ("degree",)
            req[f + "_residual_low"] = ("degree",)
            req[h + "_fit"] = ("power", "i", "j")
            req[att + "_fit"] = ("power", "i", "j", "k")
    for integ in ("pressure_jump", "kutta_joukowski"):
        for kk in ("K_F", "K_Q"):
            req[f"{kk}_{integ}"] = ("h_over_c", "i", "i2", "j")
            req[f"{kk}_{integ}_inf"] = ("i", "i2", "j")
    req["check_inputs"] = ("check", "check_input")
    req["check_expected"] = ("check", "check_output")
    if ds_attrs.get("attitude_nodes"):
        for f in FAMILIES:
            req[f + "_att"] = ("h_over_c", "theta", "phi", "i", "j")
        for integ in ("pressure_jump", "kutta_joukowski"):
            for kk in ("K_F", "K_Q"):
                req[f"{kk}_{integ}_att"] = ("h_over_c", "theta", "phi", "i", "i2", "j")
    return req


def write(ds: xr.Dataset, path) -> Path:
    """Write the Dataset atomically to `path` (HDF5, netCDF4 layout)."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=path.name + ".", suffix=".tmp", dir=path.parent)
    os.close(fd)
    try:
        ds.to_netcdf(tmp, engine=ENGINE, invalid_netcdf=False)
        with open(tmp, "rb+") as f:
            os.fsync(f.fileno())
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.remove(tmp)
        raise
    return path


def load(path) -> xr.Dataset:
    """Load and check a database file; raises `DatabaseError` with the reason."""
    path = Path(path)
    if path.is_dir():
        raise DatabaseError(f"{path}: is a folder, not a database file")
    if not path.is_file():
        raise DatabaseError(f"{path}: no such file")
    try:
        ds = xr.load_dataset(path, engine=ENGINE)
    except Exception as exc:  # h5py/h5netcdf raise many types for a damaged file
        raise DatabaseError(f"{path}: not a readable HDF5 database ({type(exc).__name__}: {exc})") from exc
    ver = ds.attrs.get("schema_version")
    if ver != SCHEMA_VERSION:
        raise DatabaseError(f"{path}: schema version {ver!r}, this program reads {SCHEMA_VERSION!r}")
    for c, n in (("i", 6), ("i2", 6), ("j", 3), ("k", 3)):
        if c not in ds.coords or ds.sizes.get(c) != n:
            raise DatabaseError(f"{path}: coordinate {c!r} missing or not of length {n}")
    if "h_over_c" not in ds.coords:
        raise DatabaseError(f"{path}: coordinate 'h_over_c' missing")
    h = ds["h_over_c"].values
    if h.size == 0 or not np.all(np.isfinite(h)) or np.any(h <= 0) or np.any(np.diff(h) <= 0):
        raise DatabaseError(f"{path}: coordinate 'h_over_c' must be finite, > 0 and strictly increasing")
    for att in REQUIRED_ATTRS:
        if att not in ds.attrs:
            raise DatabaseError(f"{path}: attribute {att!r} missing")
    for name, dims in required_variables(ds.attrs).items():
        if name not in ds:
            raise DatabaseError(f"{path}: variable {name!r} missing")
        if ds[name].dims != dims:
            raise DatabaseError(f"{path}: variable {name!r} has dims {ds[name].dims}, expected {dims}")
    for name, var in ds.data_vars.items():
        vals = var.values
        if np.issubdtype(vals.dtype, np.complexfloating):
            raise DatabaseError(f"{path}: variable {name!r} is complex")
        if np.issubdtype(vals.dtype, np.number) and not np.all(np.isfinite(vals)):
            bad = np.argwhere(~np.isfinite(vals))[0].tolist()
            raise DatabaseError(f"{path}: variable {name!r} has a non-finite value at index {bad}")
    return ds


def replay_check_cases(ds: xr.Dataset) -> dict:
    """Replay the check cases through the tensor model at the stored samples.

    Returns {"cases": [...], "max_rel_diff": float}: the model's linearised
    pressure-jump CL, CD, Cm against the stored solver values.
    """
    S, c, rho = float(ds.attrs["S"]), float(ds.attrs["c_ref"]), float(ds.attrs["rho"])
    out = []
    worst = 0.0
    for k in range(ds.sizes["check"]):
        h, a_deg, speed = ds["check_inputs"].values[k]
        t = {f: ds[f].sel(h_over_c=h, method="nearest").values for f in ("M", "Mw", "Nw")}
        a = math.radians(a_deg)
        nu = speed * np.array([math.cos(a), 0.0, math.sin(a), 0.0, 0.0, 0.0])
        f, m = tensor_force(t, nu)
        q = 0.5 * rho * speed ** 2 * S
        got = np.array([(-f[2] * math.cos(a) + f[0] * math.sin(a)) / q,
                        (-f[0] * math.cos(a) - f[2] * math.sin(a)) / q, m[1] / (q * c)])
        exp = ds["check_expected"].values[k]
        rel = float(np.max(np.abs(got - exp)) / np.max(np.abs(exp)))
        worst = max(worst, rel)
        out.append({"h_over_c": float(h), "alpha_deg": float(a_deg), "expected": exp.tolist(),
                    "model": got.tolist(), "rel_diff": rel})
    return {"cases": out, "max_rel_diff": worst}


def summary(ds: xr.Dataset) -> dict:
    """Contents, fit quality and check cases of a database, JSON-ready."""
    fams = {}
    for f in (list(ds["family"].values) if "family" in ds.coords else FAMILIES):
        entry = {"largest_component": float(np.max(np.abs(ds[f].values)))}
        if f + "_residual" in ds:
            entry["residual_by_degree"] = {int(d): float(r) for d, r in zip(ds["degree"].values, ds[f + "_residual"].values)}
            entry["residual_low_by_degree"] = {int(d): float(r) for d, r in
                                               zip(ds["degree"].values, ds[f + "_residual_low"].values)}
        if "fit_ok" in ds:
            entry["fit_ok"] = bool(ds["fit_ok"].sel(family=f).item())
        fams[f] = entry
    return {"attrs": {k: (v.item() if hasattr(v, "item") else v) for k, v in ds.attrs.items()},
            "h_over_c": ds["h_over_c"].values.tolist(), "variables": sorted(ds.data_vars),
            "families": fams, "check_cases": replay_check_cases(ds),
            "tensor_origin": json.loads(ds.attrs["tensor_origin"])}
