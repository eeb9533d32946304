"""frames: the foundation every package stands on (../shared/DESIGN.md).

Modules
-------
- `frames.axes` (its names also here, `frames.ground_normal` ...): body, Earth and wind axes,
  the ground normal lambda, Euler rates, dimensionless rates, point heights.
- `frames.height` (its names also here): h/c at a named point (`Height`), free air as inf
  (`FREE_AIR`), the paper's tau (`tau`, `tau_slope`).
- `frames.files`: the file plumbing of every package: atomic writes, signals, output checks,
  digests, strict JSON, the key check of input tables.

Nothing here imports another package of the project.
"""

from .axes import *  # noqa: F401,F403
from .axes import __all__ as _axes
from .height import *  # noqa: F401,F403
from .height import __all__ as _height

__all__ = [*_axes, *_height]
