"""Steady vortex-lattice solver with a rigid wake and ground images.

The body moves with velocity v_b = V (cos a cos b, sin b, sin a cos b) and
angular velocity omega_b = (p, q, r) about a rotation centre r_c, in still
air; in body axes the air moves past it with V_kin(r) = -(v_b + omega_b x
(r - r_c)). Ring strengths Gamma satisfy zero normal flow at the collocation
points, (V_kin + V_induced) . n = 0, with every trailing-edge ring continued
by a rigid wake ring of the same strength (Kutta condition). The wake is a
straight ring per trailing-edge strip, of stated length, along the free
stream (default) or along body -x (the apparent-mass tensors use it); where it
meets the ground plane it ends on it, and its image closes its vortex lines.

Contents
--------
- `SteadySettings`: wake length and direction, core radius.
- `FlightCondition`: speed, alpha, beta, rates, rotation centre, rho.
- `Wake`: the rigid wake's rings and where it was truncated.
- `SteadySystem` / `assemble(lattice, ground, wake_direction, settings)`:
  the factorised influence matrix of one configuration; solves several
  right-hand sides (`rhs_flight`, `rhs_unit`) per factorisation.
- `SteadyResult` / `solve_steady(lattice, flight, ground, settings)`; `solve_flight(system, flight,
  settings)`: the same on an assembled system (flights sharing its wake share its LU);
  `loads_from_gamma(system, flight, gamma, moment_point)`: the integrations of a solution.
- `build_wake(lattice, direction, length, ground)`, `wake_direction(flight, kind)`,
  `influence_matrix(lattice, wake, ground, rc)`, `wake_normalwash(...)`: the pieces of `assemble`.
- `machine_memory()`, `solve_memory(n_rings)`, `check_memory(n_rings, budget)`: a solve's
  memory against a budget (default `MEMORY_FRACTION` of the machine's).
- `check_rates(lattice, flight)`: body rates beyond the quasi-steady model (`frames.MAX_ROTATION_SPEED`),
  refused before any solve by `solve_steady` and `solve_flight`.
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass, field
from functools import cached_property

import numpy as np
import scipy.linalg as sla

import frames
from frames import MAX_ROTATION_SPEED

from .errors import InputError
from .forces import (Loads, add_loads, checked_le_model, coefficients, integrate_edge, integrate_rings,
                     segment_midpoints, segment_strengths, suction_analogy, trefftz_drag, with_le_separation)
from .ground import Ground, check_clearance
from .kernels import lattice_normalwash_matrix, lattice_velocity, ring_normalwash_matrix, ring_velocity

EMPTY_RINGS = np.zeros((0, 4, 3))
#: the share of the machine's memory a solve may take by default (the command line's --max-memory)
MEMORY_FRACTION = 0.5


def machine_memory() -> int:
    """Physical memory of this machine [bytes] (0 where the system does not say)."""
    try:
        return int(os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES"))
    except (ValueError, OSError, AttributeError):
        return 0


def solve_memory(n_rings: int) -> int:
    """Bytes a lattice solve of n_rings rings holds at its peak: the dense influence matrix
    (float64, factorised in place) and a tenth more for the solver's work arrays."""
    return int(1.1 * 8 * n_rings * n_rings)


def check_memory(n_rings: int, budget: float | None = None) -> int:
    """Refuse (InputError with the estimate) a lattice whose solve would exceed `budget` bytes
    (default MEMORY_FRACTION of the machine's memory). Returns the estimate [bytes]."""
    need = solve_memory(n_rings)
    if budget is None:
        total = machine_memory()
        budget = MEMORY_FRACTION * total if total else math.inf
    if need > budget:
        raise InputError(f"a lattice of {n_rings} rings needs about {need / 2**30:.3g} GiB for its influence matrix, "
                         f"more than the memory budget of {budget / 2**30:.3g} GiB (--max-memory): use fewer panels")
    return need


def check_rates(lattice, flight) -> float:
    """Refuse (InputError naming the rates, the point and the speeds) body rates beyond the steady
    solver's quasi-steady model; returns the largest |omega x (r - r_c)| / V at a lattice point.

    The criterion (`frames.MAX_ROTATION_SPEED`, with its reasons): the speed the rotation adds at
    any lattice point (ring corners and grid nodes), r taken from the rotation centre, must stay
    below 0.5 of the flight speed V. The limit of `wig steady --rates-hat 0 20 0` (q c/V = 20,
    CL 55) is 0.5 / (the farthest point's distance from the rotation centre over c_ref)."""
    w = np.asarray(flight.rates, float)
    if not np.any(w):
        return 0.0
    pts = lattice.all_points()
    top, k = frames.rotation_speed(w, pts, flight.rotation_centre)
    if top >= MAX_ROTATION_SPEED * flight.speed:
        p, c = pts[k], flight.rotation_centre
        raise InputError(
            f"body rates (p, q, r) = ({w[0]:.4g}, {w[1]:.4g}, {w[2]:.4g}) rad/s about ({c[0]:.4g}, {c[1]:.4g}, "
            f"{c[2]:.4g}) m move lattice point ({p[0]:.4g}, {p[1]:.4g}, {p[2]:.4g}) m at {top:.4g} m/s, "
            f"not below {MAX_ROTATION_SPEED:g} of the speed V = {flight.speed:.4g} m/s: beyond the quasi-steady "
            "model (a rigid straight wake, loads linear in the rates); reduce the rates (--rates, --rates-hat) "
            "or move the rotation centre onto the body")
    return top / flight.speed


#: leading-edge flow models of the steady solver (None: attached)
STEADY_LE_MODELS = (None, "suction_analogy")


@dataclass(frozen=True)
class SteadySettings:
    """Settings of the steady solver.

    wake_length_over_c : rigid wake length in reference chords (default 30).
    wake_direction : "freestream" (parallel to the free stream) or "body_x"
        (along body -x).
    core_radius_over_c : Biot-Savart cutoff radius in reference chords.
    le_separation : None (attached flow) or "suction_analogy": the flow separates
        at the sharp leading edges and the loads (pressure jump and Kutta-Joukowski,
        local velocity) take Polhamus' vortex lift (`vlm.forces.suction_analogy`).
        The ring strengths and the linearised loads stay those of attached flow.
    """

    wake_length_over_c: float = 30.0
    wake_direction: str = "freestream"
    core_radius_over_c: float = 1e-6
    le_separation: str | None = None

    def __post_init__(self):
        if not (math.isfinite(self.wake_length_over_c) and self.wake_length_over_c > 0):
            raise InputError(f"wake_length_over_c must be finite and > 0, got {self.wake_length_over_c!r}")
        if self.wake_direction not in ("freestream", "body_x"):
            raise InputError(f"wake_direction must be 'freestream' or 'body_x', got {self.wake_direction!r}")
        if not (math.isfinite(self.core_radius_over_c) and self.core_radius_over_c > 0):
            raise InputError(f"core_radius_over_c must be finite and > 0, got {self.core_radius_over_c!r}")
        object.__setattr__(self, "le_separation",
                           checked_le_model(self.le_separation, STEADY_LE_MODELS, "steady settings"))


@dataclass(frozen=True)
class FlightCondition:
    """Flight condition of the body (SI units, radians).

    speed : V [m/s] > 0; alpha, beta : angles of attack and sideslip [rad];
    rates : (p, q, r) body angular velocity [rad/s]; rotation_centre : (3,)
    point the body rotates about [m]; rho : air density [kg/m^3].
    """

    speed: float
    alpha: float
    beta: float = 0.0
    rates: tuple[float, float, float] = (0.0, 0.0, 0.0)
    rotation_centre: tuple[float, float, float] = (0.0, 0.0, 0.0)
    rho: float = 1.225

    def __post_init__(self):
        vals = [self.speed, self.alpha, self.beta, self.rho, *self.rates, *self.rotation_centre]
        if not all(math.isfinite(float(v)) for v in vals):
            raise InputError(f"flight condition has non-finite values: {self!r}")
        if self.speed <= 0:
            raise InputError(f"speed must be > 0 m/s, got {self.speed!r}")
        if self.rho <= 0:
            raise InputError(f"rho must be > 0 kg/m^3, got {self.rho!r}")
        if len(self.rates) != 3 or len(self.rotation_centre) != 3:
            raise InputError("rates and rotation_centre need 3 components each")

    @property
    def velocity(self) -> np.ndarray:
        """Vehicle velocity v_b in body axes [m/s]."""
        a, b, v = self.alpha, self.beta, self.speed
        return v * np.array([math.cos(a) * math.cos(b), math.sin(b), math.sin(a) * math.cos(b)])

    @property
    def nu(self) -> np.ndarray:
        """Generalised velocity (u, v, w, p, q, r) [m/s, rad/s]."""
        return np.concatenate([self.velocity, np.asarray(self.rates, float)])

    def kinematic_velocity(self, points) -> np.ndarray:
        """Air velocity relative to the body at body points (..., 3) [m/s]."""
        rel = np.asarray(points, float) - np.asarray(self.rotation_centre, float)
        return -(self.velocity + np.cross(np.asarray(self.rates, float), rel))


@dataclass(frozen=True)
class Wake:
    """Rigid steady wake: one ring per trailing-edge strip.

    corners : (T, 4, 3) [m]; direction : unit downstream direction;
    length : nominal length [m]; port_length, starboard_length : (T,) actual
    lengths of the strip edges [m] (shorter where the wake meets the ground);
    truncated : whether any edge ends on the ground plane.
    """

    corners: np.ndarray
    direction: np.ndarray
    length: float
    port_length: np.ndarray
    starboard_length: np.ndarray
    truncated: bool

    def summary(self) -> dict:
        lengths = np.concatenate([self.port_length, self.starboard_length])
        return {
            "direction": self.direction.tolist(),
            "length": float(self.length),
            "truncated_at_ground": bool(self.truncated),
            "shortest_edge": float(lengths.min()),
            "longest_edge": float(lengths.max()),
        }


def wake_direction(flight: FlightCondition | None, kind: str) -> np.ndarray:
    """Unit downstream wake direction: along the free stream (-v_b / V) or body -x."""
    if kind == "body_x":
        return np.array([-1.0, 0.0, 0.0])
    if flight is None:
        raise InputError("a free-stream wake needs a flight condition")
    return -flight.velocity / flight.speed


def build_wake(lattice, direction, length: float, ground: Ground | None) -> Wake:
    """Straight wake rings from the trailing edges, truncated at the ground plane."""
    e = np.asarray(direction, float)
    e = e / np.linalg.norm(e)
    port, star = lattice.te_port, lattice.te_starboard
    lp = np.full(len(port), float(length))
    ls = np.full(len(star), float(length))
    truncated = False
    if ground is not None:
        lam = np.asarray(ground.lam, float)
        descent = lam @ e / np.linalg.norm(lam)  # height lost per unit wake length
        if descent > 0.0:
            lp = np.minimum(lp, ground.heights(port) / descent)
            ls = np.minimum(ls, ground.heights(star) / descent)
            truncated = bool(np.any(lp < length) or np.any(ls < length))
    corners = np.stack([port, star, star + ls[:, None] * e, port + lp[:, None] * e], axis=1)
    return Wake(np.ascontiguousarray(corners), e, float(length), lp, ls, truncated)


@dataclass
class SteadySystem:
    """Factorised influence matrix of one configuration (lattice, wake, ground).

    `solve(rhs)` takes (N,) or (N, k) normal velocities to cancel and returns
    the ring strengths; `velocity(points, gamma)` gives the induced velocity of
    lattice, wake and images.
    """

    lattice: object
    ground: Ground | None
    wake: Wake
    rc: float
    lu: tuple
    image_corners: np.ndarray
    wake_image: np.ndarray
    #: a rank-k change of the factorised matrix (`with_wake`): (base system, Y, LU of I + Y[te])
    update: tuple | None = None

    def solve(self, rhs) -> np.ndarray:
        if self.update is not None:
            base, y, cap = self.update
            x = base.solve(rhs)
            return x - y @ sla.lu_solve(cap, x[self.lattice.te_ring])
        return sla.lu_solve(self.lu, rhs)

    def with_wake(self, direction) -> "SteadySystem":
        """This configuration with its rigid wake along another unit direction (same length, truncated
        at the ground), without a new factorisation.

        The wake rings add only to the trailing-edge rings' columns, so the new matrix is
        A + U E^T with U (N, k) the change of the k wake rings' normalwash and E the k trailing-edge
        columns. Woodbury: x = x0 - Y (I + Y[te])^-1 x0[te], x0 = A^-1 rhs and Y = A^-1 U (k
        solves with this LU, about a tenth of a factorisation on the reference vehicle); exact to
        round-off (equal to a new assembly to 1e-12 on a vehicle)."""
        lat = self.lattice
        te = lat.te_ring
        if len(np.unique(te)) != len(te):
            raise ValueError("with_wake needs one wake ring per trailing-edge ring")
        wake = build_wake(lat, direction, self.wake.length, self.ground)
        wimg = self.ground.images(wake.corners) if self.ground is not None else EMPTY_RINGS
        y = self.solve(wake_normalwash(lat, wake.corners, wimg, self.rc) - self.wake_wash)
        cap = sla.lu_factor(np.eye(len(te)) + y[te], check_finite=True)
        return SteadySystem(lat, self.ground, wake, self.rc, self.lu, self.image_corners, wimg, (self, y, cap))

    def rhs_flight(self, flight: FlightCondition) -> np.ndarray:
        """Right-hand side of a flight condition: -V_kin . n at the collocation points."""
        lat = self.lattice
        return -np.einsum("ij,ij->i", flight.kinematic_velocity(lat.collocation), lat.normal)

    def rhs_unit(self, rotation_centre=(0.0, 0.0, 0.0)) -> np.ndarray:
        """(N, 6) right-hand sides of the unit problems nu = e_i, i = u, v, w, p, q, r.

        Translations: n . e_i; rotations: n . (e_i x (r - r_c)). The strengths of
        any flight condition (same wake) are the nu-weighted sum of these.
        """
        lat = self.lattice
        n = lat.normal
        rel = lat.collocation - np.asarray(rotation_centre, float)
        rot = np.stack([np.einsum("ij,ij->i", n, np.cross(e, rel)) for e in np.eye(3)], axis=1)
        return np.concatenate([n, rot], axis=1)

    def all_rings(self, gamma):
        """Corners, images and strengths of lattice + wake rings for strengths gamma (N,)."""
        lat = self.lattice
        corners = np.concatenate([lat.corners, self.wake.corners])
        g = np.concatenate([gamma, gamma[lat.te_ring]])
        images = (np.concatenate([self.image_corners, self.wake_image])
                  if self.ground is not None else EMPTY_RINGS)
        return corners, images, g

    def velocity(self, points, gamma) -> np.ndarray:
        """Velocity (M, 3) induced at points by lattice, wake and images [m/s] of ring strengths gamma
        (N,); gamma (N, K), K strength sets (the unit problems): (K, M, 3), every segment evaluated
        once for all of them. The lattice (and its image) as grids of its unique segments, each with
        the net strength of its rings: half the Biot-Savart evaluations of ring by ring; the wake
        ring by ring."""
        gamma = np.asarray(gamma, float)
        points = np.ascontiguousarray(points, dtype=float)
        lat = self.lattice
        wake = ring_velocity(points, self.wake.corners, gamma[lat.te_ring],
                             self.wake_image if self.ground is not None else EMPTY_RINGS, self.rc)
        return wake + lattice_velocity(points, self.grids, segment_strengths(lat, gamma), self.rc,
                                       plane=None if self.ground is None else self.ground.plane)

    @cached_property
    def wake_wash(self) -> np.ndarray:
        """(N, T): this system's wake rings' normalwash at the collocation points (`wake_normalwash`),
        once for every wake turned from it (`with_wake`)."""
        return wake_normalwash(self.lattice, self.wake.corners, self.wake_image, self.rc)

    @cached_property
    def grids(self):
        """The lattice as vortex grids (`Lattice.ring_grids`), built once per system."""
        return self.lattice.ring_grids()


def influence_matrix(lattice, wake: Wake, ground: Ground | None, rc: float):
    """Influence matrix (N, N) of unit ring strengths (wake rings in their TE ring's column).

    Returns (matrix, lattice image corners, wake image corners).
    """
    if ground is not None:
        img = ground.images(lattice.corners)
        wimg = ground.images(wake.corners)
    else:
        img = wimg = EMPTY_RINGS
    # rows are the matrix's columns: the transpose in C order is the matrix in LAPACK's Fortran order
    at = lattice_normalwash_matrix(lattice.collocation, lattice.normal, lattice, lattice.ring_grids(), rc,
                                   None if ground is None else ground.plane)
    wash = wake_normalwash(lattice, wake.corners, wimg, rc).T
    if len(np.unique(lattice.te_ring)) == len(lattice.te_ring):
        at[lattice.te_ring] += wash  # one wake ring per trailing-edge ring: a plain indexed add
    else:
        np.add.at(at, lattice.te_ring, wash)
    return at.T, img, wimg


def wake_normalwash(lattice, corners, image_corners, rc: float) -> np.ndarray:
    """(N, T): normal velocity at the collocation points of each unit wake ring (T, 4, 3) and its image."""
    t = len(corners)
    return ring_normalwash_matrix(np.ascontiguousarray(lattice.collocation), np.ascontiguousarray(lattice.normal),
                                  np.ascontiguousarray(corners), np.ascontiguousarray(image_corners), np.arange(t), t, rc)


def assemble(lattice, ground: Ground | None, direction, settings: SteadySettings = SteadySettings(),
             min_clearance: float = 0.0) -> SteadySystem:
    """Build and LU-factorise the influence matrix of one configuration (refused beyond the
    machine's memory: `check_memory` with the whole machine as the budget)."""
    check_memory(lattice.n_rings, machine_memory() or None)
    check_clearance(lattice, ground, min_clearance)
    c = lattice.reference.c_ref
    wake = build_wake(lattice, direction, settings.wake_length_over_c * c, ground)
    rc = settings.core_radius_over_c * c
    a, img, wimg = influence_matrix(lattice, wake, ground, rc)
    lu = sla.lu_factor(a, overwrite_a=True, check_finite=True)
    return SteadySystem(lattice, ground, wake, rc, lu, img, wimg)


@dataclass
class SteadyResult:
    """Solution of one steady flight condition.

    gamma : (N,) ring strengths [m^2/s]; pressure_jump, kutta_joukowski : `Loads`
    with the local velocity; linear_pressure_jump, linear_kutta_joukowski : the
    same with the kinematic velocity only; edge : the edge integration's (`vlm.forces`: the
    suction each surface's leading edge keeps); suction : full KJ minus pressure jump
    (the leading-edge suction force, body axes [N]; with le_separation it has
    become normal force in both: zero on a flat wing in symmetric flight, the
    chordwise segments' side forces otherwise); coefficients of each under
    `coefficients[name]`; wake : `Wake`; ground : `Ground` or None.
    """

    lattice: object
    flight: FlightCondition
    ground: Ground | None
    settings: SteadySettings
    gamma: np.ndarray
    pressure_jump: Loads
    kutta_joukowski: Loads
    linear_pressure_jump: Loads
    linear_kutta_joukowski: Loads
    wake: Wake
    coefficients: dict = field(default_factory=dict)
    edge: Loads | None = None

    @property
    def suction(self) -> np.ndarray:
        return self.kutta_joukowski.force - self.pressure_jump.force

    @property
    def CS_suction(self) -> float:
        """Leading-edge suction (thrust) coefficient (F_KJ - F_PJ) . x_b / (q S), positive forward."""
        q = 0.5 * self.flight.rho * self.flight.speed ** 2
        return float(self.suction[0] / (q * self.lattice.reference.S))

    def trefftz_CDi(self) -> float:
        """Induced-drag coefficient from the Trefftz plane (images included)."""
        q = 0.5 * self.flight.rho * self.flight.speed ** 2
        d = trefftz_drag(self.lattice, self.gamma, self.wake.direction, self.ground, self.flight.rho,
                         self.flight.speed)
        return d / (q * self.lattice.reference.S)

    def as_dict(self) -> dict:
        c = self.coefficients
        out = dict(c["pressure_jump"])
        out["kutta_joukowski"] = dict(c["kutta_joukowski"])
        out["edge"] = dict(c["edge"])  # the integration of the surfaces' own leading edges
        out["linearised"] = {"pressure_jump": dict(c["linear_pressure_jump"]),
                             "kutta_joukowski": dict(c["linear_kutta_joukowski"])}
        out["CS_suction"] = self.CS_suction
        out["wake"] = self.wake.summary()
        return out


def loads_from_gamma(system: SteadySystem, flight: FlightCondition, gamma, moment_point, le_separation=None):
    """The five loads (pressure jump and KJ, local and kinematic velocity; the edge integration
    with the local velocity) of strengths gamma; with le_separation="suction_analogy" the first
    two include the vortex lift, and the edge integration that of the sharp edges."""
    lat = system.lattice
    mids = segment_midpoints(lat)
    v_kin = flight.kinematic_velocity(mids)
    v_loc = v_kin + system.velocity(mids, gamma)
    pj, kj = with_le_separation(le_separation, lat, gamma, v_loc, flight.rho,
                                *integrate_rings(lat, gamma, v_loc, flight.rho, moment_point))
    lpj, lkj = integrate_rings(lat, gamma, v_kin, flight.rho, moment_point)
    edge = integrate_edge(lat, gamma, v_loc, flight.rho, moment_point)
    if le_separation == "suction_analogy":  # the sharp edges' suction becomes vortex lift
        edge = add_loads(edge, suction_analogy(lat, gamma, v_loc, flight.rho, moment_point)[0])
    return pj, kj, lpj, lkj, edge


def solve_steady(lattice, flight: FlightCondition, ground: Ground | None = None,
                 settings: SteadySettings = SteadySettings(), reference=None) -> SteadyResult:
    """Solve one steady flight condition and integrate the forces both ways.

    Parameters
    ----------
    lattice : `vlm.geometry.Lattice`.
    flight : `FlightCondition`.
    ground : `Ground` (lambda, h, height point) or None for free air.
    settings : `SteadySettings`.
    reference : `Reference` of the coefficients (default: the lattice's).

    Raises
    ------
    GroundContactError : a lattice point on or below the ground.
    InputError : non-finite or invalid inputs; body rates beyond the quasi-steady model
        (`check_rates`), before anything is assembled.
    """
    check_rates(lattice, flight)
    system = assemble(lattice, ground, wake_direction(flight, settings.wake_direction), settings)
    return solve_flight(system, flight, settings, reference)


def solve_flight(system: SteadySystem, flight: FlightCondition, settings: SteadySettings = SteadySettings(),
                 reference=None) -> SteadyResult:
    """`solve_steady` on an assembled system: flights that share its wake (the same speed direction,
    any rates) share one factorisation; rates beyond the quasi-steady model are refused
    (`check_rates`)."""
    lattice = system.lattice
    check_rates(lattice, flight)
    ref = reference or lattice.reference
    gamma = system.solve(system.rhs_flight(flight))
    if not np.all(np.isfinite(gamma)):
        raise InputError("the lattice system is singular for this configuration (non-finite ring strengths)")
    loads = loads_from_gamma(system, flight, gamma, np.asarray(ref.moment_point, float), settings.le_separation)
    names = ("pressure_jump", "kutta_joukowski", "linear_pressure_jump", "linear_kutta_joukowski", "edge")
    coeffs = {k: coefficients(ld, ref, flight.speed, flight.alpha, flight.beta, flight.rho)
              for k, ld in zip(names, loads)}
    return SteadyResult(lattice, flight, system.ground, settings, gamma, *loads[:4], system.wake, coeffs,
                        edge=loads[4])

