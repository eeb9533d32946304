"""Text and figures of the steady and descent cases (`pipelines.studies.steady`, `.descent`).

Contents
--------
- `plot_height_sweep(rows, path, title, free_air)`: CL, CD, Cm vs h/c, both integrations.
- `plot_descent(series, path, title)`: CL, CD, Cm along a time-marched descent.
- `render_steady(record, header, le_separation)`, `render_sweep(title, rows, free_air)`,
  `render_descent(header, series)`: the text tables; `HEADER`, `row_line(record)`: their rows.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from .figures import pyplot, save_figure


def plot_height_sweep(rows, path, title: str = "", free_air: dict | None = None) -> Path:
    """CL, CD, Cm vs h/c (log axis), both integrations, free air as a dashed line."""
    import matplotlib.ticker

    plt = pyplot()

    rows = [r for r in rows if "error" not in r]  # a height in contact has no coefficients to draw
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
    return _finish_panels(fig, axes, path, title, 9)


def plot_descent(series, path, title: str = "") -> Path:
    """CL, CD, Cm vs h/c along a time-marched descent, both integrations; the start marked."""
    plt = pyplot()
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
    return _finish_panels(fig, axes, path, title, 8)


def _finish_panels(fig, axes, path, title: str, title_size: int) -> Path:
    """Legend on the first panel, title, PNG written to `path` (.png added if no suffix), closed."""
    plt = pyplot()
    axes[0].legend(fontsize=8)
    fig.suptitle(title, fontsize=title_size)
    fig.tight_layout()
    path = Path(path)
    if not path.suffix:
        path = path.with_suffix(".png")
    save_figure(fig, path)
    plt.close(fig)
    return path


HEADER = (f"{'h/c':>8}  {'CL':>9} {'CD':>9} {'Cm':>9} {'CY':>9} {'Cl':>9} {'Cn':>9}   "
          f"{'CL_KJ':>9} {'CD_KJ':>9} {'Cm_KJ':>9}   {'CS':>8}")


def row_line(r: dict) -> str:
    """One record of `run_steady` as a line under HEADER (a row that failed: its reason)."""
    h = "free air" if math.isinf(r["h_over_c"]) else f"{r['h_over_c']:8.4g}"
    if "error" in r:
        return f"{h:>8}  no solve: {r['error']}"
    k = r["kutta_joukowski"]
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

