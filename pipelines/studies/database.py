"""A database's model queried at states (no solve): the case of `wig model`.

Contents
--------
- `query(model, h_over_c, alpha, beta, pitch, roll, rates_hat, ...)`: coefficients of the model
  at heights over c_ref of the database's height point (inf: free air), every integration the
  database keeps, the keys of `wig steady`.
"""

from __future__ import annotations

import math

import frames
from aerodb.errors import ContactError, EnvelopeError


def query(model, h_over_c, alpha: float, beta: float = 0.0, pitch: float | None = None, roll: float = 0.0,
          rates_hat=(0.0, 0.0, 0.0), model_name: str = "full", wake: str | None = None,
          quasi_steady: bool = False) -> list[dict]:
    """Rows {"h_over_c" (inf: free air), "h_measured_at", "integration", CL, CD, ..., gamma_deg,
    clearance_over_c, and each other integration the database keeps as {name: {...}}} of
    `aerodb.model.Model.loads` at unit speed: the top level is the model's default integration (the
    pressure jump, or a flown-only database's edge); angles [rad], pitch None: level flight. An
    envelope or contact error is re-raised with its h/c in front."""
    pitch = frames.level_pitch(alpha, beta, roll) if pitch is None else pitch
    lam = frames.ground_normal(pitch, roll)
    v = frames.body_velocity(1.0, alpha, beta)
    om = frames.dimensional_rates(rates_hat, 1.0, model.b, model.c)
    rows = []
    for h in h_over_c:
        row = frames.Height(h, model.height_point_name).as_dict()
        try:
            first = model.default_integration
            for integ in (first,) + tuple(i for i in model.integrations if i != first):
                ld = model.loads(v, om, lam, h * model.c, model=model_name, integration=integ, wake=wake,
                                 quasi_steady=quasi_steady)
                if integ == first:
                    row["integration"] = integ
                    row.update(ld.coefficients)
                    row["gamma_deg"] = math.degrees(ld.gamma)
                    row["clearance_over_c"] = ld.clearance / model.c
                else:
                    row[integ] = ld.coefficients
        except EnvelopeError as exc:
            raise EnvelopeError(exc.variable, exc.value, *exc.range, exc.unit, prefix=f"h/c {h:g}: ") from None
        except ContactError as exc:
            raise ContactError(exc.index, exc.point, exc.surface, exc.clearance, prefix=f"h/c {h:g}: ") from None
        rows.append(row)
    return rows
