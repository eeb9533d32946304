"""Steady cases of the command line: one flight condition, and a sweep in height.

- `SteadyCase`: a lattice, a flight condition and the ground description.
- `run_steady(case, h_over_c)`: the JSON-ready record of one solve.
- `height_sweep(case, h_over_c_list, progress)`: records over heights.
- `plot_height_sweep(rows, path, title)`: CL, CD, Cm vs h/c.
- `render_steady(record, header)`, `render_sweep(title, rows, free_air)`: the text tables.
- `plot_descent(series, path, title)`, `render_descent(header, series)`: a descent's figure and table.
- `save_figure(fig, axes, path, title, size)`: the shared finish of those figures.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .reports.figures import save_png
from vlm import FlightCondition, GroundContactError, SteadySettings, ground_at_h_over_c, solve_steady


@dataclass(frozen=True)
class SteadyCase:
    """Everything of a steady solve but the height.

    pitch, roll : attitude to the ground [rad]; height_point : name or (3,) [m];
    reference : `vlm.Reference` (moment point included).
    """

    lattice: object
    flight: FlightCondition
    pitch: float
    roll: float
    height_point: object
    settings: SteadySettings
    reference: object

    def ground(self, h_over_c: float | None):
        if h_over_c is None:
            return None
        return ground_at_h_over_c(self.lattice, h_over_c, self.pitch, self.roll, self.height_point)

    def reference_dict(self) -> dict:
        return reference_dict(self.lattice, self.reference, self.height_point)


def reference_dict(lattice, ref, height_point) -> dict:
    """The `reference` record of the JSON outputs: S, b, c_ref, moment point, height point."""
    name, p = lattice.point(height_point)
    return {"S": ref.S, "b": ref.b, "c_ref": ref.c_ref, "c_ref_definition": ref.c_ref_definition,
            "moment_point": list(ref.moment_point), "moment_point_name": ref.moment_point_name,
            "height_point": {"name": name, "coordinates": p.tolist()}}


def run_steady(case: SteadyCase, h_over_c: float | None) -> dict:
    """One steady solve as a record: h_over_c, the pressure-jump coefficients,
    kutta_joukowski, linearised and CS_suction."""
    res = solve_steady(case.lattice, case.flight, case.ground(h_over_c), case.settings, case.reference)
    rec = {"h_over_c": h_over_c}
    rec.update(res.as_dict())
    return rec


def height_sweep(case: SteadyCase, h_over_c_list, progress=None) -> list[dict]:
    """Records of `run_steady` at each h/c; `progress(k, n, h)` is called after each."""
    rows = []
    for k, h in enumerate(h_over_c_list):
        try:
            rows.append(run_steady(case, h))
        except GroundContactError as exc:
            raise GroundContactError(f"at h/c = {h:g}: {exc}") from exc
        if progress:
            progress(k + 1, len(h_over_c_list), h)
    return rows


def plot_height_sweep(rows, path, title: str = "", free_air: dict | None = None) -> Path:
    """CL, CD, Cm vs h/c (log axis), both integrations, free air as a dashed line."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import matplotlib.ticker

    h = np.array([r["h_over_c"] for r in rows], float)
    order = np.argsort(h)
    fig, axes = plt.subplots(1, 3, figsize=(12, 3.8))
    for ax, key in zip(axes, ("CL", "CD", "Cm")):
        ax.plot(h[order], [rows[i][key] for i in order], "o-", label="pressure jump")
        ax.plot(h[order], [rows[i]["kutta_joukowski"][key] for i in order], "s--", ms=4,
                label="full Kutta-Joukowski")
        if free_air is not None:
            ax.axhline(free_air[key], color="C0", lw=0.8, ls=":", label="free air (pressure jump)")
            ax.axhline(free_air["kutta_joukowski"][key], color="C1", lw=0.8, ls=":", label="free air (KJ)")
        ax.set_xscale("log")
        ax.set_xticks(np.unique(h))
        ax.xaxis.set_major_formatter(matplotlib.ticker.FormatStrFormatter("%g"))
        ax.xaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())
        ax.set_xlabel("h / c")
        ax.set_ylabel(key)
        ax.grid(alpha=0.3, which="both")
    return save_figure(fig, axes, path, title, 9)


def plot_descent(series, path, title: str = "") -> Path:
    """CL, CD, Cm vs h/c along a time-marched descent, both integrations; the start marked."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    h = np.array([r["h_over_c"] for r in series])
    fig, axes = plt.subplots(1, 3, figsize=(12, 3.8))
    for ax, key in zip(axes, ("CL", "CD", "Cm")):
        ax.plot(h, [r[key] for r in series], "-", label="pressure jump")
        ax.plot(h, [r["kutta_joukowski"][key] for r in series], "--", label="full Kutta-Joukowski")
        ax.plot(h[:1], [series[0][key]], "ko", ms=4, label="steady start")
        ax.invert_xaxis()
        ax.set_xlabel("h / c (descending to the right)")
        ax.set_ylabel(key)
        ax.grid(alpha=0.3)
    return save_figure(fig, axes, path, title, 8)


def save_figure(fig, axes, path, title: str, title_size: int) -> Path:
    """Legend on the first panel, title, PNG written to `path` (.png added if no suffix), closed."""
    import matplotlib.pyplot as plt

    axes[0].legend(fontsize=8)
    fig.suptitle(title, fontsize=title_size)
    fig.tight_layout()
    path = Path(path)
    if not path.suffix:
        path = path.with_suffix(".png")
    save_png(fig, path)
    plt.close(fig)
    return path


HEADER = (f"{'h/c':>8}  {'CL':>9} {'CD':>9} {'Cm':>9} {'CY':>9} {'Cl':>9} {'Cn':>9}   "
          f"{'CL_KJ':>9} {'CD_KJ':>9} {'Cm_KJ':>9}   {'CS':>8}")


def row_line(r: dict) -> str:
    """One record of `run_steady` as a line under HEADER."""
    k = r["kutta_joukowski"]
    h = "free air" if r["h_over_c"] is None else f"{r['h_over_c']:8.4g}"
    return (f"{h:>8}  {r['CL']:9.5f} {r['CD']:9.5f} {r['Cm']:9.5f} {r['CY']:9.5f} {r['Cl']:9.5f} {r['Cn']:9.5f}"
            f"   {k['CL']:9.5f} {k['CD']:9.5f} {k['Cm']:9.5f}   {r['CS_suction']:8.5f}")


def render_steady(record: dict, header: str, le_separation: bool) -> str:
    """The text of one steady solve: its conditions, what the columns are, the row."""
    return "\n".join([header, "pressure-jump coefficients (plain), full Kutta-Joukowski (_KJ), leading-edge suction CS"
                      + ("; leading edges separated: the suction is vortex lift (Polhamus' analogy)"
                         if le_separation else ""), HEADER, row_line(record)])


def render_sweep(title: str, rows: list, free_air: dict) -> str:
    """The text of a height sweep: its conditions, then a row per height and free air."""
    return "\n".join([title, HEADER] + [row_line(r) for r in rows + [free_air]])


def render_descent(header: str, series: list, lines: int = 25) -> str:
    """The text of a descent: its conditions, then about `lines` rows of the series (the last included)."""
    out = [header, f"{'t [s]':>9} {'h/c':>8} {'CL':>9} {'CD':>9} {'Cm':>9}   {'CL_KJ':>9} {'CD_KJ':>9}"]
    step = max(1, len(series) // lines)
    for r in series[::step] + ([series[-1]] if (len(series) - 1) % step else []):
        k = r["kutta_joukowski"]
        out.append(f"{r['t']:9.4f} {r['h_over_c']:8.4f} {r['CL']:9.5f} {r['CD']:9.5f} {r['Cm']:9.5f}   "
                   f"{k['CL']:9.5f} {k['CD']:9.5f}")
    return "\n".join(out)

