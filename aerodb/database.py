"""Build the tensor database of a lattice over a grid of heights, as an xarray Dataset.

At every h/c of the grid (level attitude, lambda0 = (0, 0, 1), h at the stated
height point) the six unit problems give M, Mw, Nw, their height derivatives
and attitude derivatives H, Hw, HNw (`aerodb.tensors.tensor_families`); free
air gives M_inf, Mw_inf, Nw_inf. Every family is fitted in tau
(`aerodb.fit`), its residual study (degrees 2-5) stored; check cases (the
solver's linearised pressure-jump coefficients at sampled heights and angles)
are stored with their inputs so that the file can be replayed.

- `default_grid()`: h/c geometric 0.1..50, denser over 1..25.
- `build_database(lattice, h_over_c, ...)` -> xarray.Dataset (schema in `aerodb.store`).
"""

from __future__ import annotations

import datetime as _dt
import json
import math

import numpy as np
import xarray as xr

from vlm import ground_from_attitude
from vlm.forces import integrate_rings, segment_midpoints

from . import fit as taufit
from .tensors import (FAMILIES, LABELS_I, LABELS_J, Configuration, apparent_mass, remainder, tensor_families,
                      unit_solution)

SCHEMA_VERSION = "1.0"
FIT_BAND = (0.25, 50.0)
LOW_BAND = (0.1, 0.25)
FIT_TOLERANCE = 5e-3
DERIVED = {"M": ("Mh", "H"), "Mw": ("Mwh", "Hw"), "Nw": ("Nwh", "HNw"), "Ma": ("Mah", "Ha")}
INTEGRATIONS = ("pressure_jump", "kutta_joukowski")
UNITS_I = ["kg", "kg", "kg", "kg m", "kg m", "kg m"]
LONG_NAMES = {
    "M": "body impulse tensor (apparent mass) M_ij, P = M^T nu",
    "Mw": "impulse of a unit length of rigid body-x wake Mw_ij",
    "Nw": "moment about the tensor origin of the wake impulse Nw_ij",
    "Mh": "height derivative dM/dh", "Mwh": "height derivative dMw/dh", "Nwh": "height derivative dNw/dh",
    "H": "attitude derivative dM/dlambda_k", "Hw": "attitude derivative dMw/dlambda_k",
    "HNw": "attitude derivative dNw/dlambda_k",
    "Ma": "body angular impulse about the tensor origin Ma_ij", "Mah": "height derivative dMa/dh",
    "Ha": "attitude derivative dMa/dlambda_k",
}
UNIT_SUFFIX = {"M": "", "Mw": " m-1", "Nw": "", "Mh": " m-1", "Mwh": " m-2", "Nwh": " m-1",
               "H": "", "Hw": " m-1", "HNw": "", "Ma": " m", "Mah": "", "Ha": " m"}


def default_grid() -> np.ndarray:
    """h/c samples: geometric 0.1..1 (7), 1..25 (13, denser), 25..50 (3)."""
    return np.unique(np.round(np.concatenate([np.geomspace(0.1, 1.0, 7), np.geomspace(1.0, 25.0, 13),
                                              np.geomspace(25.0, 50.0, 3)]), 10))


def _check_heights(samples_h):
    """The sampled heights whose unit solutions become check cases."""
    return [samples_h[len(samples_h) // 4], samples_h[len(samples_h) // 2]]


def _check_cases(lattice, units, origin, rho, alphas=(2.0, 8.0)):
    """Solver-computed linearised pressure-jump coefficients at sampled heights (DAVE-ML habit)."""
    ref = lattice.reference
    rows_in, rows_out = [], []
    for h, unit in units.items():
        for a_deg in alphas:
            a = math.radians(a_deg)
            speed = 10.0
            nu = speed * np.array([math.cos(a), 0.0, math.sin(a), 0.0, 0.0, 0.0])
            mids = segment_midpoints(lattice)
            v_kin = np.broadcast_to(-nu[:3], mids.shape)
            pj, _ = integrate_rings(lattice, unit.gamma @ nu, v_kin, rho, np.asarray(origin))
            q = 0.5 * rho * speed ** 2 * ref.S
            f, m = pj.force, pj.moment
            cl = (-f[2] * math.cos(a) + f[0] * math.sin(a)) / q
            cd = (-f[0] * math.cos(a) - f[2] * math.sin(a)) / q
            cm = m[1] / (q * ref.c_ref)
            rows_in.append([h, a_deg, speed])
            rows_out.append([cl, cd, cm])
    return np.array(rows_in), np.array(rows_out)


def build_database(lattice, h_over_c=None, height_point="trailing_edge", origin=None, rho: float = 1.225,
                   degree: int = 3, fit_min: float = 0.25, name: str = "wing", progress=None,
                   package_version: str = "0.1.0", pitch_nodes=None, roll_nodes=None) -> xr.Dataset:
    """The tensor database of `lattice` at level attitude over `h_over_c` (default grid).

    pitch_nodes, roll_nodes [rad]: optional attitude nodes; at every height and
    every (theta, phi) node M, Mw, Nw, Ma and K are sampled too (`*_att`
    variables), and the full model interpolates them instead of going to first
    order in lambda - lambda0.

    With fewer usable samples than degree + 1 the fits are left out (samples only)
    and the Dataset's attribute `fits` says so.
    """
    ref = lattice.reference
    c = ref.c_ref
    hs = np.unique(np.asarray(default_grid() if h_over_c is None else h_over_c, float))
    if np.any(~np.isfinite(hs)) or np.any(hs <= 0):
        raise ValueError(f"h/c samples must be finite and > 0, got {hs.tolist()}")
    origin = tuple(np.asarray(lattice.reference_points["apex"] if origin is None else origin, float))
    hp_name, hp = lattice.point(height_point)
    samples = {k: [] for k in FAMILIES + tuple(v for d in DERIVED.values() for v in d)}
    check_h = _check_heights(hs)
    check_units = {}
    k_samples = {}
    for n, h in enumerate(hs):
        g = ground_from_attitude(lattice, h * c, 0.0, 0.0, height_point)
        cfg = Configuration(lattice, g, origin, rho)
        unit = unit_solution(cfg)
        fam = tensor_families(cfg, unit=unit)
        for k in samples:
            samples[k].append(fam[k])
        if h in check_h:
            check_units[h] = unit
        rem = remainder(unit)
        for integ in INTEGRATIONS:
            for kk in ("K_F", "K_Q"):
                k_samples.setdefault(f"{kk}_{integ}", []).append(rem[integ][kk])
        if progress:
            progress(n + 1, len(hs), h)
    att = {}
    if pitch_nodes is not None or roll_nodes is not None:
        thetas = np.array(sorted(pitch_nodes if pitch_nodes is not None else [0.0]), float)
        phis = np.array(sorted(roll_nodes if roll_nodes is not None else [0.0]), float)
        for n, h in enumerate(hs):
            for a, th in enumerate(thetas):
                for b, ph in enumerate(phis):
                    g = ground_from_attitude(lattice, h * c, th, ph, height_point)
                    unit = unit_solution(Configuration(lattice, g, origin, rho))
                    t = apparent_mass(unit)
                    rem = remainder(unit)
                    for f in FAMILIES:
                        att.setdefault(f, np.zeros((len(hs), len(thetas), len(phis), 6, 3)))[n, a, b] = t[f]
                    for integ in INTEGRATIONS:
                        for kk in ("K_F", "K_Q"):
                            att.setdefault(f"{kk}_{integ}", np.zeros((len(hs), len(thetas), len(phis), 6, 6, 3)))[
                                n, a, b] = rem[integ][kk]
            if progress:
                progress(n + 1, len(hs), h)
    free_unit = unit_solution(Configuration(lattice, None, origin, rho))
    free = apparent_mass(free_unit)
    free_rem = remainder(free_unit)

    coords = {"h_over_c": ("h_over_c", hs, {"units": "1", "long_name": "height of the height point over c_ref"}),
              "i": list(LABELS_I), "i2": list(LABELS_I), "j": list(LABELS_J),
              "k": list(LABELS_J), "units_i": ("i", UNITS_I)}
    data = {}
    for k, v in samples.items():
        arr = np.array(v)
        dims = ("h_over_c", "i", "j") if arr.ndim == 3 else ("h_over_c", "i", "j", "k")
        data[k] = xr.Variable(dims, arr, {"long_name": LONG_NAMES[k],
                                          "units": "per row: units_i" + UNIT_SUFFIX[k]})
    for k in FAMILIES:
        data[k + "_inf"] = xr.Variable(("i", "j"), free[k], {"long_name": LONG_NAMES[k] + ", free air",
                                                             "units": "per row: units_i" + UNIT_SUFFIX[k]})
    for kname, v in k_samples.items():
        kind, integ = kname[:3], kname[4:]
        what = "force [N per (m/s)^2]" if kind == "K_F" else "moment about the tensor origin [N m per (m/s)^2]"
        data[kname] = xr.Variable(("h_over_c", "i", "i2", "j"), np.array(v), {
            "long_name": f"remainder tensor of the {integ} integration: solver {what} minus the steady tensor "
                         "model, quadratic form over (i, i2), symmetric", "units": "kg m-1" if kind == "K_F" else "kg"})
        data[kname + "_inf"] = xr.Variable(("i", "i2", "j"), free_rem[integ][kind], {
            "long_name": data[kname].attrs["long_name"] + ", free air", "units": data[kname].attrs["units"]})
    if att:
        coords["theta"] = ("theta", thetas, {"units": "rad", "long_name": "pitch to the ground of the attitude nodes"})
        coords["phi"] = ("phi", phis, {"units": "rad", "long_name": "roll to the ground of the attitude nodes"})
        for aname, arr in att.items():
            base = data[aname]
            dims = ("h_over_c", "theta", "phi") + base.dims[1:]
            data[aname + "_att"] = xr.Variable(dims, arr, {"long_name": base.attrs["long_name"] + ", at the attitude "
                                                          "nodes (theta, phi)", "units": base.attrs["units"]})
    fits_done = int((hs >= fit_min).sum()) >= degree + 1
    fit_ok = []
    if fits_done:
        coords["power"] = np.arange(degree + 1)
        coords["degree"] = np.arange(2, 6)
        zero_inf = {k: np.zeros_like(np.array(samples[k][0])) for k in samples}
        for fam in samples:
            y = np.array(samples[fam])
            # free air: the tensors themselves there, their height and attitude derivatives vanish
            finf = free[fam] if fam in free else zero_inf[fam]
            dims = ("power", "i", "j") if y.ndim == 3 else ("power", "i", "j", "k")
            coef = taufit.fit_family(hs, y, finf, degree, fit_min)
            data[fam + "_fit"] = xr.Variable(dims, coef, {
                "long_name": f"tau-polynomial coefficients of {fam} ({taufit.TAU_DEFINITION}), "
                             f"fitted over h/c >= {fit_min}", "units": "per row: units_i" + UNIT_SUFFIX[fam]})
            res_hi, res_lo = [], []
            for d in range(2, 6):
                if int((hs >= fit_min).sum()) >= d + 1:
                    cd = taufit.fit_family(hs, y, finf, d, fit_min)
                    res_hi.append(taufit.residual(hs, y, cd, FIT_BAND[0], FIT_BAND[1]))
                    res_lo.append(taufit.residual(hs, y, cd, LOW_BAND[0], LOW_BAND[1]))
                else:
                    res_hi.append(np.nan)
                    res_lo.append(np.nan)
            res_hi = np.nan_to_num(np.array(res_hi), nan=-1.0)
            res_lo = np.nan_to_num(np.array(res_lo), nan=-1.0)
            data[fam + "_residual"] = xr.Variable(("degree",), res_hi, {
                "long_name": f"largest fit residual of {fam} over h/c {FIT_BAND[0]}..{FIT_BAND[1]} / largest "
                             "component (-1: not enough samples or none in the band)", "units": "1"})
            data[fam + "_residual_low"] = xr.Variable(("degree",), res_lo, {
                "long_name": f"largest fit residual of {fam} over h/c {LOW_BAND[0]}..{LOW_BAND[1]} / largest "
                             "component (-1: no samples there)", "units": "1"})
            r_d = res_hi[degree - 2] if degree <= 5 else -1.0
            fit_ok.append(int(0.0 <= r_d < FIT_TOLERANCE))
        coords["family"] = list(samples)
        data["fit_ok"] = xr.Variable(("family",), np.array(fit_ok, dtype=np.int8), {
            "long_name": f"1 where the default-degree fit holds within {FIT_TOLERANCE:g} of the largest "
                         f"component over h/c {FIT_BAND[0]}..{FIT_BAND[1]}; elsewhere and below h/c {fit_min} the "
                         "samples are interpolated (monotone spline in log h/c)", "units": "1"})
    ci, co = _check_cases(lattice, check_units, origin, rho)
    coords["check"] = np.arange(len(ci))
    coords["check_input"] = ["h_over_c", "alpha_deg", "speed"]
    coords["check_output"] = ["CL", "CD", "Cm"]
    data["check_inputs"] = xr.Variable(("check", "check_input"), ci, {
        "long_name": "check-case inputs (level attitude, beta = 0, no rates)", "units": "1, deg, m s-1"})
    data["check_expected"] = xr.Variable(("check", "check_output"), co, {
        "long_name": "solver's linearised pressure-jump coefficients (body-x wake) at the check inputs",
        "units": "1"})
    attrs = {
        "schema_version": SCHEMA_VERSION,
        "package_version": package_version,
        "vehicle": name,
        "S": ref.S, "b": ref.b, "c_ref": c, "c_ref_definition": ref.c_ref_definition,
        "rho": rho,
        "tensor_origin": json.dumps(list(origin)),
        "height_point": hp_name, "height_point_coordinates": json.dumps(hp.tolist()),
        "solver_settings": json.dumps({"wake": "body_x", "wake_length_over_c": 30.0, "core_radius_over_c": 1e-6,
                                       "n_rings": int(lattice.n_rings), "h_step": 1e-2, "lambda_step": 1e-2}),
        "source_geometry_sha256": lattice.source_hash,
        "created": _dt.datetime.now(_dt.timezone.utc).isoformat(timespec="seconds"),
        "tau_definition": taufit.TAU_DEFINITION,
        "fit_degree": degree if fits_done else 0,
        "fit_min_h_over_c": fit_min,
        "fits": "tau polynomials" if fits_done else f"samples only: fewer than {degree + 1} samples with h/c >= {fit_min}",
        "conventions": "body axes x forward, y starboard, z down; first index unit problem, last direction; "
                       "lambda0 = (0, 0, 1)",
        "attitude_nodes": int(bool(att)),
    }
    return xr.Dataset(data, coords=coords, attrs=attrs)
