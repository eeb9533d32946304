"""The CSVs, figure and text of the paper's Fig. 2 cases (`pipelines.studies.fig2`).

Contents
--------
- `read_reference_csv(path)`: a user's reference curve (h_over_c, CL[, CD, Cm]), checked.
- `write_case(result, outdir, reference, reference_name)`: a CSV per variant and flow, and the
  figure in the layout of the paper's panels.
- `render(cases)`: the text of Fig. 2 runs.
"""

from __future__ import annotations

import csv
import math
import textwrap
from pathlib import Path

import numpy as np

from frames.files import replacing

from ..studies.fig2 import FLOWS, MODELS, PRESETS
from .figures import pyplot, save_figure


def read_reference_csv(path) -> dict:
    """User reference curve (format of ../shared/validation/README.md): h_over_c, CL[, CD, Cm]."""
    try:
        text = Path(path).read_text()
    except OSError as exc:
        raise ValueError(f"reference CSV {path}: {exc.strerror or exc}") from None
    lines = [ln for ln in text.splitlines() if ln.strip() and not ln.startswith("#")]
    if not lines:
        raise ValueError(f"reference CSV {path} is empty (it needs a header h_over_c,CL[,CD,Cm] and rows)")
    rd = csv.DictReader(lines)
    fields = [k.strip() for k in rd.fieldnames]
    if "h_over_c" not in fields:
        raise ValueError(f"reference CSV {path}: no h_over_c column (header {','.join(fields)})")
    unknown = [k for k in fields if k not in ("h_over_c", "CL", "CD", "Cm")]
    if unknown:
        raise ValueError(f"reference CSV {path}: unknown column(s) {', '.join(unknown)} (h_over_c, CL, CD, Cm)")
    cols = {k: [] for k in fields}
    for n, row in enumerate(rd, start=2):
        for raw, k in zip(rd.fieldnames, fields):
            try:
                v = float(row[raw])
            except (TypeError, ValueError):
                raise ValueError(f"reference CSV {path}, data row {n - 1}: {k} = {row[raw]!r} is not a number") from None
            if not math.isfinite(v):
                raise ValueError(f"reference CSV {path}, data row {n - 1}: {k} = {v} is not finite")
            cols[k].append(v)
    if not cols["h_over_c"]:
        raise ValueError(f"reference CSV {path} has a header but no rows")
    return {k: np.array(v) for k, v in cols.items()}


def _height_axis(ax):
    import matplotlib.ticker

    ax.set_xscale("log")
    ax.set_xticks([0.4, 0.5, 0.7, 1.0, 1.5, 2.0, 3.0])
    ax.xaxis.set_major_formatter(matplotlib.ticker.FormatStrFormatter("%g"))
    ax.xaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())
    ax.set_xlabel("h / c_root")
    ax.grid(alpha=0.3, which="both")


def _sink_rate_panel(ax, rows, preset, flow):
    """Dynamic minus quasi-steady CL along each descent, at the quasi-steady heights (the finely
    stepped dynamic curve interpolated there: the coarse quasi-steady one would add its own
    interpolation error to a small difference)."""
    for k_ar, ar in enumerate(preset["aspect_ratios"]):
        for gd in preset["gammas_deg"]:
            if gd == 0.0:
                continue
            curve = {}
            for v in ("dynamic", "quasi_steady"):
                curve[v] = np.array(sorted((r["h_over_c"], r["CL"]) for r in rows if r["variant"] == v
                                           and r["flow"] == flow and r["aspect_ratio"] == ar
                                           and r["gamma_deg"] == gd)).T
            hd, cd = curve["dynamic"]
            hq, cq = curve["quasi_steady"]
            inside = (hq >= hd.min()) & (hq <= hd.max())
            ax.plot(hq[inside], np.interp(hq[inside], hd, cd) - cq[inside], "o-", ms=2.5, color=f"C{k_ar}",
                    lw=1.5, label=f"AR {ar:g}, gamma {gd:g}")
    ax.axhline(0.0, color="k", lw=0.8)
    _height_axis(ax)
    ax.set_ylabel("CL dynamic - CL quasi-steady")
    ax.set_title("sink-rate effect alone (this row's flow)", fontsize=8)
    ax.legend(fontsize=6)


def write_case(result: dict, outdir, reference=None, reference_name: str = "reference") -> list[Path]:
    """CSV per variant (h/c, CL, CD, Cm) and one figure in the layout of the paper's panels;
    reference: a user's curves (`read_reference_csv`, read before the compute) overlaid."""
    plt = pyplot()
    outdir = Path(outdir)
    outdir.mkdir(parents=True, exist_ok=True)
    name = result["case"]
    rows = result["rows"]
    written = []
    variants = ("static", "quasi_steady", "dynamic") + tuple(f"model_{m}_{w}" for m in MODELS for w in ("static", "dynamic"))
    for flow, v in ((f, v) for f in FLOWS for v in variants):
        sel = [r for r in rows if r["variant"] == v and r["flow"] == flow]
        if not sel:
            continue
        path = outdir / (f"fig{name}_{v}.csv" if flow == "attached" else f"fig{name}_{v}_{flow}.csv")
        with replacing(path) as tmp, tmp.open("w", newline="") as f:
            f.write(f"# Fig. {name} {v}, {FLOWS[flow][1]}; alpha read "
                    f"{'to the flight path' if result['convention'] == 'path' else 'as pitch to the ground'}; "
                    f"c_ref root chord; moments about the apex; h at {result['reference']['height_point']}\n")
            w = csv.DictWriter(f, fieldnames=["aspect_ratio", "gamma_deg", "theta_deg", "alpha_deg", "h_over_c",
                                              "CL", "CD", "Cm"], extrasaction="ignore")
            w.writeheader()
            w.writerows(sel)
        written.append(path)
    ref = reference
    p = result["preset"]
    # the paper's panels, then the headline: dynamic minus quasi-steady CL (the sink-rate effect alone)
    keys = (["delta_CL"] if p["quantity"] == "delta_CL" else ["CL", "CD", "Cm"]) + ["sink_rate"]
    flows = [f for f in FLOWS if any(r["flow"] == f for r in rows)]
    fig, axes = plt.subplots(len(flows), len(keys), figsize=(max(7.0, 4.3 * len(keys)), 3.9 * len(flows)),
                             squeeze=False)
    styles = {"static": "-", "quasi_steady": "--", "dynamic": "-", "model_paper_static": ":",
              "model_paper_dynamic": ":", "model_full_static": "-.", "model_full_dynamic": "-."}
    for ax, (flow, key) in zip(axes.flat, ((f, k) for f in flows for k in keys)):
        if key == "sink_rate":
            _sink_rate_panel(ax, rows, p, flow)
            continue
        for k_ar, ar in enumerate(p["aspect_ratios"]):
            for gd in p["gammas_deg"]:
                for v in ("static", "quasi_steady", "dynamic") + tuple(f"model_{m}_{w}" for m in MODELS
                                                                        for w in ("static", "dynamic")):
                    if v.endswith("static") and gd != p["gammas_deg"][0] and len(p["gammas_deg"]) > 1:
                        continue
                    sel = sorted((r["h_over_c"], r) for r in rows if r["variant"] == v and r["flow"] == flow
                                 and r["aspect_ratio"] == ar and r["gamma_deg"] == gd)
                    if not sel:
                        continue
                    h = np.array([s[0] for s in sel])
                    val = np.array([s[1]["CL"] - s[1]["CL_inf"] if key == "delta_CL" else s[1][key] for s in sel])
                    lw = 2.0 if v.endswith("dynamic") else 1.0
                    label = v.replace("model_", "").replace("_", " ") + (" model" if v.startswith("model_") else "")
                    ax.plot(h, val, styles[v], lw=lw, color="0.4" if v.endswith("static") else f"C{k_ar}",
                            label=f"AR {ar:g}, gamma {gd:g}: {label.replace('quasi steady', 'quasi-steady')}")
        if ref is not None:
            col = "CL" if key == "delta_CL" else key
            if col in ref:
                ax.plot(ref["h_over_c"], ref[col], "ko", ms=4, label=f"reference ({reference_name})")
        _height_axis(ax)
        ax.set_ylabel("CL(h) - CL(inf)" if key == "delta_CL" else key)
        ax.set_title(FLOWS[flow][1], fontsize=8)
    axes[0][0].legend(fontsize=6)
    conv = "alpha to the flight path (theta = alpha + gamma)" if result["convention"] == "path" else \
        "quoted angle = pitch to the ground"
    # a one-panel figure is narrow: wrap the conventions line to its width (about 15 characters an inch)
    models = any(r["variant"].startswith("model_") for r in rows)
    notes = textwrap.fill(f"{conv}; c_ref = root chord; moments about the apex; h at {p['height_at']}; "
                          "prescribed wake" + ("; the Lagrange models (paper's: dotted, full: dash-dot) from each "
                                               "wing's database, attached flow" if models else ""),
                          width=int(15 * fig.get_figwidth()))
    fig.suptitle(f"{p['title']}\n{notes}", fontsize=8)
    fig.tight_layout()
    png = outdir / f"fig{name}.png"
    save_figure(fig, png)
    plt.close(fig)
    written.append(png)
    return written


def render(cases: list) -> str:
    """The text of Fig. 2 runs: per case its title, the sink-rate effect of each descent, its files.
    cases: dicts with "case", "sink_rate_effect" and "files"."""
    lines = []
    for c in cases:
        lines.append(PRESETS[c["case"]]["title"])
        for srow in c["sink_rate_effect"]:
            d = srow["dynamic_minus_quasi_steady"]
            lines.append(f"  AR {srow['aspect_ratio']:g}, gamma {srow['gamma_deg']:g}, "
                         f"{srow['flow'].replace('_', ' ')}: dynamic minus quasi-steady CL "
                         + ", ".join(f"{v:+.5f} at h/c {k}" for k, v in d.items()))
        lines.append("  files: " + ", ".join(str(f) for f in c["files"]))
    return "\n".join(lines)
