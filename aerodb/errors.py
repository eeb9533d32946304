"""Errors of the database model: a state it does not cover, and a state in ground contact.

Both are ValueErrors whose message names the variable (or the lattice point) and
the range; the attributes let a simulation turn them into events.

Contents
--------
- `EnvelopeError(variable, value, low, high, unit)`: a state outside the database's envelope.
- `ContactError(index, point, surface, clearance)`: a lattice point at or below the ground.
"""

from __future__ import annotations


class EnvelopeError(ValueError):
    """A state outside the database's envelope: `variable`, `value`, `range` (low, high), `unit`;
    `prefix` goes in front of the message (the caller's context, such as the h/c of a query)."""

    def __init__(self, variable: str, value: float, low: float, high: float, unit: str = "", prefix: str = ""):
        self.variable, self.value, self.range, self.unit = variable, value, (low, high), unit
        u = f" {unit}" if unit else ""
        super().__init__(f"{prefix}{variable} = {value:.6g}{u} is outside the database's envelope "
                         f"[{low:.6g}, {high:.6g}]{u}")


class ContactError(ValueError):
    """A lattice point on or below the ground: `index`, `point` (body axes [m]), `surface`, `clearance` [m]."""

    def __init__(self, index: int, point, surface: str, clearance: float, prefix: str = ""):
        self.index, self.point, self.surface, self.clearance = index, tuple(point), surface, clearance
        p = ", ".join(f"{x:.4g}" for x in point)
        where = (f"{clearance:.4g} m above" if clearance > 0 else f"{-clearance:.4g} m below" if clearance < 0
                 else "on")  # the words of vlm.ground.clearance_text (aerodb's flight side imports no vlm)
        super().__init__(f"{prefix}ground contact: lattice point {index} of surface {surface!r} at ({p}) m "
                         f"is {where} the ground")
