"""The database file: one xarray Dataset in one HDF5 file (netCDF4 layout, h5netcdf engine).

- `write(ds, path)`: every variable gets a SHA-256 digest of its data (attribute
  `sha256`), then the file is written atomically (temporary file in the same
  folder, then rename), so an interrupted write leaves the old file.
- `load(path)`: opens with the h5netcdf engine and refuses a file it cannot
  trust (`DatabaseError` naming the file and what is wrong): unreadable or
  truncated, another schema version, a missing attribute, variable or
  coordinate, a wrong shape, a non-finite value, a digest that does not match
  the data (a flipped byte), all against `aerodb.schema`.
- `replay_check_cases(ds)`: the stored check cases through the tensor model
  at the stored samples; returns the largest relative difference.
- `summary(ds)`: contents, envelope, fit residuals and the replayed check cases (`wig db show`).
- `digest(values)`, `with_digests(ds)`, `check(ds, source)`: the data digests and the checks
  `load` makes; `DatabaseError`, `ENGINE`.
"""

from __future__ import annotations

import hashlib
import json
import math
from pathlib import Path

import numpy as np
import xarray as xr

import frames
from frames.files import replacing

from . import schema

ENGINE = "h5netcdf"


class DatabaseError(ValueError):
    """A database file that cannot be trusted; the message names the file and the problem."""


def digest(values) -> str:
    """SHA-256 of an array's data as little-endian C-order bytes (strings as UTF-8)."""
    a = np.asarray(values)
    if a.dtype.kind in "UO":
        return hashlib.sha256("\x1f".join(map(str, a.reshape(-1).tolist())).encode()).hexdigest()
    return hashlib.sha256(np.ascontiguousarray(a, dtype=a.dtype.newbyteorder("<")).tobytes()).hexdigest()


def with_digests(ds: xr.Dataset) -> xr.Dataset:
    """A copy of ds whose every data variable and coordinate carries the digest of its data."""
    out = ds.copy()
    for name in list(out.data_vars) + list(out.coords):
        out[name].attrs[schema.DIGEST] = digest(out[name].values)
    return out


def write(ds: xr.Dataset, path) -> Path:
    """Write the Dataset with data digests atomically to `path` (HDF5, netCDF4 layout)."""
    path = Path(path)
    with replacing(path) as tmp:
        out = with_digests(ds)
        # deflate (level 4) on every numeric variable: lossless, a quarter smaller (byte shuffling made it larger)
        enc = {k: {"zlib": True, "complevel": 4} for k in out.data_vars if out[k].dtype.kind in "fiu" and out[k].ndim}
        out.to_netcdf(tmp, engine=ENGINE, invalid_netcdf=False, encoding=enc)
    return path


def check(ds: xr.Dataset, source: str = "database") -> xr.Dataset:
    """Refuse (DatabaseError naming `source`) a Dataset that does not follow the schema."""
    ver = ds.attrs.get("schema_version")
    if ver != schema.SCHEMA_VERSION:
        raise DatabaseError(f"{source}: schema version {ver!r}, this program reads {schema.SCHEMA_VERSION!r}; "
                            "rebuild it with `wig tensors`")
    for att in schema.REQUIRED_ATTRS:
        if att not in ds.attrs:
            raise DatabaseError(f"{source}: attribute {att!r} missing")
    for c, n in (("i", 6), ("i2", 6), ("j", 3), ("k", 3)):
        if c not in ds.coords or ds.sizes.get(c) != n:
            raise DatabaseError(f"{source}: coordinate {c!r} missing or not of length {n}")
    if "h_over_c" not in ds.coords:
        raise DatabaseError(f"{source}: coordinate 'h_over_c' missing")
    h = ds["h_over_c"].values
    if h.size < 2 or not np.all(np.isfinite(h)) or np.any(h <= 0) or np.any(np.diff(h) <= 0):
        raise DatabaseError(f"{source}: coordinate 'h_over_c' must hold 2 or more finite values > 0, increasing")
    try:
        env = json.loads(ds.attrs["envelope"])
        for key in ("h_over_c", "theta_deg", "phi_deg", "alpha_deg", "beta_deg"):
            if len(env[key]) != 2:
                raise ValueError(key)
    except (ValueError, KeyError, TypeError) as exc:
        raise DatabaseError(f"{source}: attribute 'envelope' is not a valid envelope ({exc})") from exc
    for name, dims in schema.required_variables(ds.attrs).items():
        if name not in ds:
            raise DatabaseError(f"{source}: variable {name!r} missing")
        if ds[name].dims != dims:
            raise DatabaseError(f"{source}: variable {name!r} has dims {ds[name].dims}, expected {dims}")
    for name in list(ds.data_vars) + list(ds.coords):
        var = ds[name]
        vals = var.values
        if np.issubdtype(vals.dtype, np.complexfloating):
            raise DatabaseError(f"{source}: variable {name!r} is complex")
        if np.issubdtype(vals.dtype, np.number) and not np.all(np.isfinite(vals)):
            bad = np.argwhere(~np.isfinite(vals))[0].tolist()
            raise DatabaseError(f"{source}: variable {name!r} has a non-finite value at index {bad}")
        want = var.attrs.get(schema.DIGEST)
        if want is None:
            raise DatabaseError(f"{source}: variable {name!r} carries no data digest")
        if digest(vals) != want:
            raise DatabaseError(f"{source}: variable {name!r} does not match its digest (the file is damaged)")
    return ds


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
    return check(ds, str(path))


def replay_check_cases(ds: xr.Dataset) -> dict:
    """Replay the check cases through the tensor model at the stored samples.

    Returns {"cases": [...], "max_rel_diff": float}: the model's linearised
    pressure-jump CL, CD, Cm against the stored solver values, differences relative to the
    largest stored coefficient.
    """
    from .tensors import tensor_force  # here: loading a database needs no solver module

    S, b, c, rho = float(ds.attrs["S"]), float(ds.attrs["b"]), float(ds.attrs["c_ref"]), float(ds.attrs["rho"])
    out = []
    worst = 0.0
    scale = float(np.max(np.abs(ds["check_expected"].values)))  # a case at zero lift has no scale of its own
    for k in range(ds.sizes["check"]):
        h, a_deg, speed = ds["check_inputs"].values[k]
        t = {f: ds[f].sel(h_over_c=h, method="nearest").values for f in ("M", "Mw", "Nw")}
        a = math.radians(a_deg)
        nu = np.concatenate([frames.body_velocity(speed, a), np.zeros(3)])
        f, m = tensor_force(t, nu)
        co = frames.wind_coefficients(f, m, a, 0.0, 0.5 * rho * speed ** 2 * S, b, c)
        got = np.array([co["CL"], co["CD"], co["Cm"]])
        exp = ds["check_expected"].values[k]
        rel = float(np.max(np.abs(got - exp)) / scale)
        worst = max(worst, rel)
        out.append({"h_over_c": float(h), "alpha_deg": float(a_deg), "expected": exp.tolist(),
                    "model": got.tolist(), "rel_diff": rel})
    return {"cases": out, "max_rel_diff": worst}


def summary(ds: xr.Dataset) -> dict:
    """Contents, fit quality, envelope and check cases of a database, JSON-ready."""
    fams = {}
    for f in schema.FAMILIES:
        entry = {"largest_component": float(np.max(np.abs(ds[f].values)))}
        if f + "_residual" in ds:
            entry["residual_by_degree"] = {int(d): float(r) for d, r in zip(ds["degree"].values, ds[f + "_residual"].values)}
            entry["residual_low_by_degree"] = {int(d): float(r) for d, r in
                                               zip(ds["degree"].values, ds[f + "_residual_low"].values)}
        if "fit_ok" in ds:
            entry["fit_ok"] = bool(ds["fit_ok"].sel(family=f).item())
        fams[f] = entry
    attrs = {k: (v.item() if hasattr(v, "item") else v) for k, v in ds.attrs.items()}
    return {"attrs": attrs, "h_over_c": ds["h_over_c"].values.tolist(), "variables": sorted(ds.data_vars),
            "envelope": json.loads(ds.attrs["envelope"]),
            "attitude_nodes_deg": ({"theta": np.degrees(ds["theta"].values).tolist(),
                                    "phi": np.degrees(ds["phi"].values).tolist()} if "theta" in ds.coords else None),
            "families": fams, "check_cases": replay_check_cases(ds),
            "tensor_origin": json.loads(ds.attrs["tensor_origin"])}
