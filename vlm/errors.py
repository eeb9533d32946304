"""Exceptions of the vortex-lattice package.

- `VLMError`: base of every error this package raises on purpose.
- `GeometryError`: a lattice or surface description that cannot be built.
- `GroundContactError`: a lattice point on or below the ground plane.
- `InputError`: a flight condition, attitude or setting that is not valid.

Every message names the offending key, point or value and what would be valid.
"""


class VLMError(ValueError):
    """Base class of the errors raised by `vlm`."""


class GeometryError(VLMError):
    """A surface or lattice description that cannot be built."""


class GroundContactError(VLMError):
    """A lattice point lies on or below the ground plane."""


class InputError(VLMError):
    """A non-finite or inconsistent flight condition, attitude or setting."""
