"""Shared fixtures: small lattices and the validation data folder."""

import math
from pathlib import Path

import pytest

from vlm import delta_wing

DATA = Path(__file__).resolve().parents[1] / "data"
ALPHA10 = math.radians(10.0)


@pytest.fixture(scope="session")
def delta16():
    """AR-1.456 delta (70 deg sweep), 16 x 32 cosine lattice, root chord 1 m."""
    return delta_wing(aspect_ratio=1.456, n_chord=16, n_span=32)


@pytest.fixture(scope="session")
def delta8():
    """AR-1.456 delta, coarse 8 x 16 lattice for the cheap identities."""
    return delta_wing(aspect_ratio=1.456, n_chord=8, n_span=16)
