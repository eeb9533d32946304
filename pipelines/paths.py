"""Where the shipped data lives (`data/` beside the packages, or $WIG_DATA), and how
the stages write their outputs (never a half-written file)."""

from __future__ import annotations

import os
from contextlib import contextmanager
from pathlib import Path


@contextmanager
def replacing(path):
    """Yield a temporary path beside `path` (its folder created); on success it replaces
    `path`, on an error it is removed, so a reader never sees a half-written file."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(path.name + ".tmp")
    try:
        yield tmp
        tmp.replace(path)
    finally:
        if tmp.exists():
            tmp.unlink()


def data_dir() -> Path:
    """The project's data folder (geometry files, validation references, default database)."""
    env = os.environ.get("WIG_DATA")
    path = Path(env) if env else Path(__file__).resolve().parents[1] / "data"
    if not path.is_dir():
        raise FileNotFoundError(
            f"data folder {path} not found: install the project from a checkout with "
            "'pip install -e .', or point WIG_DATA at a copy of its data/ folder"
        )
    return path
