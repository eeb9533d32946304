"""Polynomial fits of the tensor families in the ground-effect parameter tau (paper eq. tau_e).

tau = sqrt(1 + 4 (h/c)^2) - 2 h/c: 0 in free air, 1 on the ground. A family f
(any component) is fitted as f(tau) = f_inf + sum_{p=1..d} a_p tau^p by least
squares, the free-air value f_inf fixed (tau = 0). Degree 2 is the paper's
quadratic; the default, 3, is chosen by the residual study (DESIGN.md).

- `tau(h_over_c)`: `frames.tau`, the one home of the formula;
- `fit_family(h_over_c, samples, f_inf, degree, fit_min)` -> coefficients (degree+1, ...);
- `evaluate(coeffs, h_over_c)`;
- `residual(h_over_c, samples, coeffs, lo, hi, f_inf)`: largest |fit - sample| over [lo, hi]
  relative to the family's largest ground-effect increment |sample - f_inf| there.

The fits are the paper's option; the model interpolates the samples by default
(`aerodb.tables`), since a fit judged against the increment it describes fails
for the height-derivative families at every degree.
"""

from __future__ import annotations

import numpy as np

from frames import tau

#: the definition a database's attributes state
TAU_DEFINITION = "tau = sqrt(1 + 4 (h/c)^2) - 2 h/c"


def fit_family(h_over_c, samples, f_inf, degree: int = 3, fit_min: float = 0.25) -> np.ndarray:
    """Coefficients (degree + 1, *component shape): power 0 is f_inf, then a_1 .. a_d.

    Samples (n, ...) at h_over_c (n,); only h/c >= fit_min enter the fit.
    """
    h = np.asarray(h_over_c, float)
    y = np.asarray(samples, float)
    sel = h >= fit_min
    if sel.sum() < degree:
        raise ValueError(f"a degree-{degree} fit needs at least {degree} samples with h/c >= {fit_min}, "
                         f"got {int(sel.sum())}")
    t = tau(h[sel])
    a = np.stack([t ** p for p in range(1, degree + 1)], axis=1)
    rhs = (y[sel] - np.asarray(f_inf, float)[None]).reshape(sel.sum(), -1)
    coef, *_ = np.linalg.lstsq(a, rhs, rcond=None)
    out = np.concatenate([np.asarray(f_inf, float).reshape(1, -1), coef], axis=0)
    return out.reshape((degree + 1,) + y.shape[1:])


def evaluate(coeffs, h_over_c):
    """Fitted family at h/c (scalar or (n,)): sum_p coeffs[p] tau^p."""
    t = np.atleast_1d(tau(np.asarray(h_over_c, float)))
    c = np.asarray(coeffs, float)
    powers = np.stack([t ** p for p in range(c.shape[0])], axis=1)
    out = np.tensordot(powers, c, axes=(1, 0))
    return out[0] if np.ndim(h_over_c) == 0 else out


def residual(h_over_c, samples, coeffs, lo: float, hi: float, f_inf=None) -> float:
    """Largest |fit - sample| on lo <= h/c <= hi over the family's largest ground-effect increment
    |sample - f_inf| there (f_inf None: over the largest |sample|); nan with no sample in the band,
    0 where the family has no increment."""
    h = np.asarray(h_over_c, float)
    sel = (h >= lo) & (h <= hi)
    if not np.any(sel):
        return float("nan")
    y = np.asarray(samples, float)[sel]
    base = 0.0 if f_inf is None else np.asarray(f_inf, float)[None]
    scale = np.max(np.abs(y - base))
    if scale == 0:
        return 0.0
    return float(np.max(np.abs(evaluate(coeffs, h[sel]) - y)) / scale)
