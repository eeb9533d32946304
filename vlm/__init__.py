"""vlm: vortex-lattice solvers with ground images (steady and time-marching).

Modules: `geometry` (sections -> lattices, from a file or its text), `camber` (the mean
lines of cambered sections, thin-airfoil theory's values of them), `controls` (control
surfaces: hinge, span range, gains; a deflection as the rotation of the normals), `junctions`
(surfaces that cross or nearly meet), `kernels` (numba Biot-Savart and images),
`ground` (ground plane and clearance), `steady` (rigid-wake solver), `unsteady`
(time-marching solver: descent, prescribed or free wake), `fmm` (the free wake's
optional fast multipole sums), `forces` (pressure-jump and Kutta-Joukowski
integrations, Trefftz drag), `errors`. Heights come in at a named point of the
lattice (`ground`), never implied.
"""

from .errors import GeometryError, GroundContactError, InputError, VLMError
from .geometry import (Lattice, Reference, Section, Surface, build_lattice, delta_wing, geometry_from_text,
                       load_geometry, rectangular_wing)
from .ground import Ground, check_clearance, ground_at_h_over_c, ground_from_attitude, ground_normal
from .steady import FlightCondition, SteadyResult, SteadySettings, SteadySystem, assemble, solve_steady

__all__ = [
    "VLMError", "GeometryError", "GroundContactError", "InputError",
    "Lattice", "Reference", "Section", "Surface", "build_lattice", "delta_wing", "rectangular_wing", "load_geometry",
    "geometry_from_text",
    "Ground", "ground_normal", "ground_from_attitude", "ground_at_h_over_c", "check_clearance",
    "FlightCondition", "SteadySettings", "SteadySystem", "SteadyResult", "assemble", "solve_steady",
]
