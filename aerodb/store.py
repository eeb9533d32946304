"""The database file: one xarray Dataset in one HDF5 file (netCDF4 layout, h5netcdf engine).

- `write(ds, path)`: every variable gets a SHA-256 digest of its data (attribute
  `sha256`), the Dataset and every variable a digest of each of their other attributes
  (attribute `attrs_sha256`: what the model reads besides the data, the mass, the reference
  values, the envelope, the units, the vehicle's flight data), the file is made in memory and
  checked to read back as written, then written atomically (temporary file in the same folder,
  then rename), so an interrupted write, a full disk or a file-size limit leaves the old file
  (`DatabaseWriteError`, an OSError naming the path).
- `load(path)`: opens with the h5netcdf engine and refuses a file it cannot
  trust (`DatabaseError` naming the file and what is wrong): unreadable or
  truncated, another schema version, a missing attribute, variable or
  coordinate, a wrong shape, a non-finite value, a digest that does not match
  the data or an attribute (a flipped byte: the message names the variable or the attribute),
  all against `aerodb.schema`.
- `replay_check_cases(ds)`: the stored check cases through the tensor model
  at the stored samples; returns the largest relative difference.
- `summary(ds)`: contents, envelope, fit residuals and the replayed check cases (`wig db show`).
- `digest(values)`, `attr_digests(attrs)`, `with_digests(ds)`, `check(ds, source)`: the data and
  attribute digests and the checks `load` makes; `write_bytes(path, data)`: the atomic write of a
  file's bytes that `write` makes; `DatabaseError`, `DatabaseWriteError`, `ENGINE`.
"""

from __future__ import annotations

import errno
import hashlib
import json
import math
import signal
import threading
from contextlib import contextmanager
from pathlib import Path

import numpy as np
import xarray as xr

import frames
from frames.files import replacing

from . import schema

ENGINE = "h5netcdf"


class DatabaseError(ValueError):
    """A database file that cannot be trusted; the message names the file and the problem."""


class DatabaseWriteError(DatabaseError, OSError):
    """A file that could not be written (a full disk, a file-size limit, ...): an OSError too; the
    message names the path and says that the old file is left as it was."""


def digest(values) -> str:
    """SHA-256 of an array's data as little-endian C-order bytes (strings as UTF-8)."""
    a = np.asarray(values)
    if a.dtype.kind in "UO":
        return hashlib.sha256("\x1f".join(map(str, a.reshape(-1).tolist())).encode()).hexdigest()
    return hashlib.sha256(np.ascontiguousarray(a, dtype=a.dtype.newbyteorder("<")).tobytes()).hexdigest()


def _canonical(value):
    """An attribute's value as plain Python (what it reads back as: numpy scalars and arrays as
    numbers and lists), for its digest."""
    if isinstance(value, np.ndarray):
        return [_canonical(v) for v in value.tolist()]
    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, (list, tuple)):
        return [_canonical(v) for v in value]
    if isinstance(value, bytes):
        return value.decode("utf-8", "surrogateescape")
    return value


def attr_digests(attrs) -> dict:
    """{name: SHA-256 of [name, value] as canonical JSON} of every attribute but the digests
    (`schema.DIGEST`, `schema.ATTRS_DIGEST`); an int and a float of the same value differ."""
    out = {}
    for name in sorted(attrs):
        if name in (schema.DIGEST, schema.ATTRS_DIGEST):
            continue
        text = json.dumps([name, _canonical(attrs[name])], ensure_ascii=False, separators=(",", ":"))
        out[name] = hashlib.sha256(text.encode("utf-8", "surrogateescape")).hexdigest()
    return out


def _digest_text(attrs) -> str:
    return json.dumps(attr_digests(attrs), sort_keys=True, separators=(",", ":"))


def with_digests(ds: xr.Dataset) -> xr.Dataset:
    """A copy of ds whose every data variable and coordinate carries the digest of its data and
    of each of its other attributes, and whose attributes carry the digest of each of them."""
    out = ds.copy()
    for name in list(out.data_vars) + list(out.coords):
        attrs = out[name].attrs
        attrs[schema.DIGEST] = digest(out[name].values)
        attrs[schema.ATTRS_DIGEST] = _digest_text(attrs)
    out.attrs[schema.ATTRS_DIGEST] = _digest_text(out.attrs)
    return out


@contextmanager
def _file_size_limit_as_error():
    """SIGXFSZ ignored (CPython ignores it already): a write beyond `ulimit -f` raises EFBIG
    instead of ending the process."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    old = signal.signal(signal.SIGXFSZ, signal.SIG_IGN)
    try:
        yield
    finally:
        signal.signal(signal.SIGXFSZ, old)


def write_bytes(path, data, what: str = "file") -> Path:
    """Write `data` atomically to `path` (`frames.files.replacing`); an OSError (a full disk,
    a file-size limit, a vanished folder) is a `DatabaseWriteError` naming the path, the
    temporary removed and the old file left as it was."""
    path = Path(path)
    try:
        with _file_size_limit_as_error(), replacing(path) as tmp:
            with open(tmp, "wb") as f:
                f.write(data)
    except OSError as exc:
        reason = exc.strerror or str(exc)
        full = "; a full disk or a file-size limit" if exc.errno in (errno.ENOSPC, errno.EFBIG, errno.EDQUOT) else ""
        raise DatabaseWriteError(f"cannot write the {what} {path}: {reason} ({len(data)} bytes{full}); nothing was "
                                 "written, the old file (if any) is left as it was") from exc
    return path


def write(ds: xr.Dataset, path) -> Path:
    """Write the Dataset with data and attribute digests atomically to `path` (HDF5, netCDF4
    layout). The file is made in memory first (HDF5 does not fail cleanly on a short write) and its
    attributes read back: their digests must hold (what is written is what `load` will accept), or
    nothing is written."""
    path = Path(path)
    out = with_digests(ds)
    # deflate (level 4) on every numeric variable, one chunk each: lossless, a quarter smaller; the
    # small default chunks compressed a fifth worse (the reference vehicle: 2.23 against 1.86 MB),
    # byte shuffling made it larger, and every variable is read whole
    enc = {k: {"zlib": True, "complevel": 4, "chunksizes": out[k].shape} for k in out.data_vars
           if out[k].dtype.kind in "fiu" and out[k].ndim and all(n > 0 for n in out[k].shape)}
    data = out.to_netcdf(engine=ENGINE, invalid_netcdf=False, encoding=enc)  # the file's bytes
    with xr.open_dataset(data, engine=ENGINE) as back:  # lazily: the attributes only
        _check_digests(back, f"{path} (as made, before writing)", data=False)
    return write_bytes(path, data, "database")


def _stored_digests(attrs, source: str, where: str) -> dict | None:
    """The attribute digests stored in `attrs` (None: none stored); refused if not a JSON object
    of digests."""
    text = attrs.get(schema.ATTRS_DIGEST)
    if text is None:
        return None
    try:
        stored = json.loads(text)
        if not isinstance(stored, dict) or not all(isinstance(v, str) for v in stored.values()):
            raise ValueError("not an object of digests")
    except (ValueError, TypeError) as exc:
        raise DatabaseError(f"{source}: {where}attribute {schema.ATTRS_DIGEST!r} is not a JSON object of "
                            f"digests ({exc}): the file is damaged") from exc
    return stored


def _check_attrs(attrs, source: str, where: str = "") -> None:
    """Refuse an attribute that does not match its stored digest, one missing, one not covered."""
    stored = _stored_digests(attrs, source, where)
    if stored is None:
        raise DatabaseError(f"{source}: {where}attribute {schema.ATTRS_DIGEST!r} missing: its attributes carry "
                            "no digest (the file is damaged; rebuild it with `wig regen`)")
    got = attr_digests(attrs)
    for name in sorted(set(stored) | set(got)):
        if name not in got:
            raise DatabaseError(f"{source}: {where}attribute {name!r} missing (the digests list it: the file is "
                                "damaged)")
        if name not in stored:
            raise DatabaseError(f"{source}: {where}attribute {name!r} is not covered by the attribute digests "
                                "(added after the file was written?)")
        if got[name] != stored[name]:
            raise DatabaseError(f"{source}: {where}attribute {name!r} does not match its digest (the file is "
                                "damaged)")


def _check_digests(ds: xr.Dataset, source: str, data: bool = True) -> None:
    """Refuse a Dataset whose attributes, or a variable's attributes or data (`data`), do not match
    their digests."""
    _check_attrs(ds.attrs, source)
    for name in list(ds.data_vars) + list(ds.coords):
        var = ds[name]
        _check_attrs(var.attrs, source, f"variable {name!r}: ")
        if not data:
            continue
        want = var.attrs.get(schema.DIGEST)
        if want is None:
            raise DatabaseError(f"{source}: variable {name!r} carries no data digest")
        if digest(var.values) != want:
            raise DatabaseError(f"{source}: variable {name!r} does not match its digest (the file is damaged)")


def check(ds: xr.Dataset, source: str = "database") -> xr.Dataset:
    """Refuse (DatabaseError naming `source`) a Dataset that does not follow the schema."""
    ver = ds.attrs.get("schema_version")
    if ver != schema.SCHEMA_VERSION:
        stored = _stored_digests(ds.attrs, source, "")
        if stored is not None and "schema_version" in stored and \
                attr_digests({"schema_version": ver})["schema_version"] != stored["schema_version"]:
            raise DatabaseError(f"{source}: attribute 'schema_version' does not match its digest (the file is "
                                "damaged)")
        raise DatabaseError(f"{source}: schema version {ver!r}, this program reads {schema.SCHEMA_VERSION!r}; "
                            "rebuild it with `wig regen` (or `wig tensors`)")
    _check_digests(ds, source)  # before any attribute or value is read: a damaged file is named as damaged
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
    try:
        ints = schema.stored_integrations(ds.attrs)
        if not ints or list(ints) != [i for i in schema.INTEGRATIONS if i in ints]:
            raise ValueError(ints)
    except (ValueError, TypeError) as exc:
        raise DatabaseError(f"{source}: attribute 'integrations' must list force integrations among "
                            f"{list(schema.INTEGRATIONS)} in that order ({exc})") from exc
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
