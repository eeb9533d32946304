"""Plain-array view of a database for evaluation inside loops (no xarray there).

`Tables.from_dataset(ds)` extracts the samples, free-air values and fits once;
`Tables.at(family, h_over_c)` evaluates a family: from its tau polynomial
where the fit holds (h/c >= the fit's lower limit and `fit_ok`), otherwise by
a monotone cubic (PCHIP) interpolation of the samples in log h/c; free air
for h/c = inf; refuses h/c outside (0, inf] and below the lowest sample.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from scipy.interpolate import PchipInterpolator

from . import fit as taufit


@dataclass
class Tables:
    h_over_c: np.ndarray
    samples: dict
    free: dict
    fits: dict = field(default_factory=dict)
    fit_ok: dict = field(default_factory=dict)
    fit_min: float = 0.25
    _splines: dict = field(default_factory=dict)

    @classmethod
    def from_dataset(cls, ds) -> "Tables":
        fams = list(ds["family"].values) if "family" in ds.coords else ["M", "Mw", "Nw"]
        samples = {f: np.ascontiguousarray(ds[f].values) for f in fams if f in ds}
        free = {f: ds[f + "_inf"].values for f in ("M", "Mw", "Nw", "Ma") if f + "_inf" in ds}
        fits, ok = {}, {}
        for f in samples:
            if f + "_fit" in ds:
                fits[f] = ds[f + "_fit"].values
                ok[f] = bool(ds["fit_ok"].sel(family=f).item()) if "fit_ok" in ds else True
        return cls(ds["h_over_c"].values.astype(float), samples, free, fits, ok,
                   float(ds.attrs.get("fit_min_h_over_c", 0.25)))

    def _spline(self, f):
        if f not in self._splines:
            self._splines[f] = PchipInterpolator(np.log(self.h_over_c), self.samples[f], axis=0, extrapolate=False)
        return self._splines[f]

    def at(self, family: str, h_over_c: float, use_fit: bool = True) -> np.ndarray:
        """Family value at one h/c [SI units of the family]; use_fit=False interpolates the samples."""
        if family not in self.samples:
            raise KeyError(f"unknown family {family!r}; stored: {', '.join(self.samples)}")
        h = float(h_over_c)
        if math.isinf(h) and h > 0:
            return self.free.get(family, np.zeros_like(self.samples[family][0]))
        if not (math.isfinite(h) and h > 0):
            raise ValueError(f"h/c must be > 0 (or inf for free air), got {h_over_c!r}")
        lo, hi = self.h_over_c[0], self.h_over_c[-1]
        if h < lo * (1 - 1e-12):
            raise ValueError(f"h/c = {h:g} is below the lowest sample {lo:g} of the database")
        if use_fit and family in self.fits and self.fit_ok.get(family, False) and h >= self.fit_min:
            return taufit.evaluate(self.fits[family], h)
        if h > hi:
            raise ValueError(f"h/c = {h:g} is above the highest sample {hi:g} and {family} has no valid fit")
        return self._spline(family)(math.log(h))
