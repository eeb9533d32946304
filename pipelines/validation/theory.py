"""Textbook reference results the validations compare the lattice with.

- `lifting_line_rectangular(aspect_ratio, mode, edge_correction)`: Prandtl's
  lifting line by Glauert's Fourier series (Glauert, *The Elements of Aerofoil
  and Airscrew Theory*, 1926, ch. XI; Anderson, *Fundamentals of
  Aerodynamics*, sec. 5.3.2), with R. T. Jones' edge-velocity correction of the
  section lift slope, a0 = 2 pi / E, E = semi-perimeter / span = 1 + 1/AR for a
  rectangle (Jones, NACA Rep. 635 with Pearson, 1938: the correction that
  brings lifting-line rolling derivatives of low-aspect-ratio wings to
  lifting-surface accuracy).
- `wieselsberger_factor(h_over_b)`: the induced-drag factor 1 - sigma in
  ground effect, sigma = (1 - 1.32 h/b) / (1.05 + 7.4 h/b).
- `slender_wing_lift_slope(aspect_ratio)`: R. T. Jones (NACA Rep. 835), pi AR / 2.
"""

from __future__ import annotations

import math

import numpy as np


def lifting_line_rectangular(aspect_ratio: float, mode: str = "lift", edge_correction: bool = True,
                             n_terms: int = 60) -> float:
    """Lifting-line derivative of a flat rectangular wing.

    mode = "lift": CL_alpha [1/rad]; mode = "roll": Cl_p per p-hat = p b / V
    (body axes, moment about the centre line; negative = damping).
    """
    if mode not in ("lift", "roll"):
        raise ValueError(f"mode must be 'lift' or 'roll', got {mode!r}")
    a0 = 2 * math.pi / (1 + 1 / aspect_ratio) if edge_correction else 2 * math.pi
    b = 1.0
    c = b / aspect_ratio
    mu = a0 * c / (4 * b)
    th = np.arange(1, n_terms + 1) * math.pi / (n_terms + 1)
    n = np.arange(1, n_terms + 1)
    y = -0.5 * b * np.cos(th)
    # incidence per unit alpha (lift) or per unit p/V (roll: the starboard wing goes down, +p y / V)
    alpha = np.ones_like(th) if mode == "lift" else y
    mat = np.sin(np.outer(th, n)) * (mu * n[None, :] + np.sin(th)[:, None])
    coef = np.linalg.solve(mat, mu * alpha * np.sin(th))
    S = b * c
    if mode == "lift":
        return float(math.pi * aspect_ratio * coef[0])  # CL = pi AR A1
    # rolling moment L = -rho V int Gamma y dy, Gamma = 2 b V sum A_n sin n theta
    # (a lift increase on the starboard wing rolls it up: negative L)
    # int y sin(n th) dy over the span picks the n = 2 term: -(pi b^3 / 16) A_2 ... done numerically
    yy = np.linspace(-0.5 * b, 0.5 * b, 20001)
    tt = np.arccos(np.clip(-2 * yy / b, -1, 1))
    gam = 2 * b * np.sin(np.outer(tt, n)) @ coef
    moment = -np.trapezoid(gam * yy, yy)  # rho = V = 1, per unit p/V
    return float(moment / (0.5 * S * b) / b)  # per p-hat = p b / V


def wieselsberger_factor(h_over_b):
    """Ratio of induced drag in ground effect to free air at equal lift, 1 - sigma."""
    hb = np.asarray(h_over_b, float)
    return 1.0 - (1.0 - 1.32 * hb) / (1.05 + 7.4 * hb)


def slender_wing_lift_slope(aspect_ratio: float) -> float:
    """Slender-wing lift slope pi AR / 2 [1/rad] (R. T. Jones, NACA Rep. 835)."""
    return 0.5 * math.pi * aspect_ratio
