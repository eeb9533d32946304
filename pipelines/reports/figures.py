"""Figure finishing: every figure of the project is drawn with matplotlib (Agg, no screen) and
written through one helper, which also stores its title and caption in the PNG.

Contents
--------
- `pyplot()`: matplotlib.pyplot on the Agg backend; `COLOURS`: the line colours, in order.
- `save_figure(fig, path, dpi, title, caption)`: a figure (in its extension's format) through `frames.files.replacing`,
  its title and caption in the PNG's text chunks.
- `png_caption(path)`: (title, caption) of such a PNG.
- `finish(fig, path, title, caption, bottom, wrap)`: title, caption line, layout, saved, closed.
"""

from __future__ import annotations

from pathlib import Path

from frames.files import figure_format, replacing

#: the line colours of every figure, in order
COLOURS = ("C0", "C1", "C2", "C3", "C4", "C5", "C6")


def pyplot():
    """matplotlib.pyplot on the Agg backend (figures are files, never windows)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def save_figure(fig, path, dpi: int = 110, title: str | None = None, caption: str | None = None) -> Path:
    """A matplotlib figure to `path` through `replacing`, in the format of its extension (PNG for a
    report's; any of `frames.files.FIGURE_FORMATS`); title and caption go into the file's metadata
    where the format has it (PNG text chunks Title and Description, which `png_caption` reads back
    for a report's captions; PDF Title and Subject; SVG Title and Description)."""
    fmt = figure_format(path)
    keys = {"png": ("Title", "Description"), "pdf": ("Title", "Subject"), "svg": ("Title", "Description")}.get(fmt)
    meta = {k: v for k, v in zip(keys, (title, caption)) if v} if keys else {}
    with replacing(path) as tmp:
        fig.savefig(tmp, dpi=dpi, format=fmt, metadata=meta or None)
    return Path(path)


def png_caption(path) -> tuple[str, str]:
    """(title, caption) a PNG written by `save_figure` carries ("" where it has none)."""
    from PIL import Image

    with Image.open(path) as im:
        info = getattr(im, "text", {}) or {}
    return info.get("Title", ""), info.get("Description", "")


def finish(fig, path, title: str, caption: str, bottom: float = 0.05, wrap: bool = False) -> Path:
    """The figure's title on top, its caption in small type at the bottom left (both also in the
    PNG; `bottom`: the figure fraction kept for it, `wrap`: wrapped to the figure's width), laid
    out, written and closed."""
    plt = pyplot()
    fig.suptitle(title, fontsize=10)
    fig.text(0.01, 0.005, caption, fontsize=7, ha="left", va="bottom", wrap=wrap)
    fig.tight_layout(rect=(0, bottom, 1, 0.95))
    save_figure(fig, path, title=title, caption=caption)
    plt.close(fig)
    return Path(path)
