"""Where the shipped data lives: `data_dir()`, `data/` beside the packages, or $WIG_DATA. Outputs
are written through `frames.files.replacing` (never a half-written file)."""

from __future__ import annotations

import os
from pathlib import Path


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
