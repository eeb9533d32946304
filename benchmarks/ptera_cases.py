"""Reference cases and timings run with PteraSoftware 5.1.0.

The cases build a flat, sharp-tipped delta wing in PteraSoftware and time its
ring vortex lattice solvers, with and without PteraSoftware's method-of-images
ground plane, so that the project's own ground-image lattice can be compared
against an independent code. PteraSoftware is an optional dependency (the
``bench`` extra); every function imports it lazily and raises ``ImportError``
with an explanation when it is missing. SI units throughout (m, s, m/s, deg for
angles given as arguments).

Functions
---------
delta_airplane
    Build the PteraSoftware ``Airplane`` holding a flat delta wing.
time_steady_ring
    Time PteraSoftware's steady ring vortex lattice solver at one attitude and
    height (or out of ground effect) and return CL, CD, Cm and the wall time.
time_unsteady_descent
    Time PteraSoftware's unsteady ring vortex lattice solver on a constant
    velocity descent towards the ground, modelled as the first quarter period of
    a triangle-wave ("uniform" spacing) wing translation.

Conventions of PteraSoftware 5.1.0 used here
--------------------------------------------
* Geometry axes: x aft, y right, z up, origin at the airplane's CG. The apex of
  the wing is put at the origin, so the CG, and hence the moment reference for
  ``Cm``, is the apex. ``Cm`` is normalised by ``c_ref``, which PteraSoftware
  takes as the wing's mean aerodynamic chord (2/3 of the root chord here), and
  ``CL``/``CD`` by ``s_ref`` = projected area = b c_r / 2.
* Earth axes: x forward along the flight path, z DOWN. With the default
  attitude the wind axes coincide with the Earth axes, so the freestream is
  parallel to the ground and the body is pitched nose-up by ``alpha``.
* Ground: ``OperatingPoint(surfaceNormal_E=..., surfacePoint_E_Eo=...)`` defines
  a plane (in Earth axes, relative to the Earth origin) across which every bound
  and wake vortex is reflected (method of images). PteraSoftware has no
  "height" parameter; the height is whatever distance separates that plane from
  the geometry. Here the plane is horizontal (normal (0, 0, 1)) and placed
  ``h`` below a reference point on the root chord, at ``h_ref_xc`` times the
  root chord aft of the apex (default 1.0: the root trailing edge, the lowest
  point of the wing at positive pitch).
* Lift and drag are PteraSoftware's wind-axes coefficients:
  ``CL = -cFZ_W``, ``CD = -cFX_W``, ``Cm = cMY_W_CgP1``.
"""

from __future__ import annotations

import contextlib
import json
import math
import time
import warnings

__all__ = ["delta_airplane", "time_steady_ring", "time_unsteady_descent"]

#: Tip chord used in place of zero, as a fraction of the root chord. PteraSoftware
#: 5.1.0 requires every WingCrossSection chord to be strictly positive.
TIP_CHORD_FRACTION = 1.0e-6

#: Set once the Numba kernels have been compiled in this process (see _warm_up).
_WARMED_UP = {"steady": False, "unsteady": False}


def _import_pterasoftware():
    """Import PteraSoftware and quieten its logging.

    Returns
    -------
    module
        The ``pterasoftware`` package.

    Raises
    ------
    ImportError
        If PteraSoftware is not installed in the running environment.
    """
    try:
        import pterasoftware as ps
    except ImportError as exc:  # pragma: no cover - depends on the environment
        raise ImportError(
            "benchmarks.ptera_cases needs PteraSoftware 5.1.0, which is not "
            "installed in this environment; install the 'bench' extra "
            "(pip install 'pterasoftware==5.1.0') or run these cases with an "
            "interpreter that has it."
        ) from exc
    import logging

    # PteraSoftware logs through the "pterasoftware" logger with only a
    # NullHandler attached unless set_up_logging() is called; raise the level
    # as well so debug records are not even formatted.
    logging.getLogger("pterasoftware").setLevel(logging.WARNING)
    return ps


def _version():
    """Installed PteraSoftware version.

    Returns
    -------
    str
        The distribution version, or "unknown".
    """
    from importlib import metadata

    try:
        return metadata.version("pterasoftware")
    except metadata.PackageNotFoundError:  # pragma: no cover
        return "unknown"


@contextlib.contextmanager
def _scaled_core_radius(ps, scale):
    """Temporarily scale the unsteady solver's initial vortex core radius.

    PteraSoftware 5.1.0 hard-codes r_c0 = 0.03 * ``Wing.standard_mean_chord``
    in ``UnsteadyRingVortexLatticeMethodSolver`` and reads that property
    nowhere else during ``run()``; scaling the property while the solver runs
    scales r_c0 and nothing else. ``scale == 1.0`` leaves PteraSoftware as
    shipped. This is a diagnostic patch, not a PteraSoftware option.

    Parameters
    ----------
    ps : module
        The ``pterasoftware`` package.
    scale : float
        Factor applied to r_c0.

    Yields
    ------
    None
    """
    if scale == 1.0:
        yield
        return
    wing_class = ps.geometry.wing.Wing
    original = wing_class.__dict__["standard_mean_chord"]
    wing_class.standard_mean_chord = property(lambda wing: original.fget(wing) * scale)
    try:
        yield
    finally:
        wing_class.standard_mean_chord = original


def _geometry_to_earth(op, point_g):
    """Map a point from geometry axes to Earth axes (both relative to the CG).

    Parameters
    ----------
    op : pterasoftware.operating_point.OperatingPoint
        Operating point that defines the attitude.
    point_g : sequence of float
        Point in the first airplane's geometry axes, relative to its CG, m.

    Returns
    -------
    numpy.ndarray
        The point in Earth axes relative to the CG (z down), m.
    """
    import numpy as np

    homogeneous = np.array([point_g[0], point_g[1], point_g[2], 1.0])
    return (op.T_pas_GP1_CgP1_to_E_CgP1 @ homogeneous)[:3]


def _lowest_clearance(h, h_ref_xc, pitch_deg, root_chord):
    """Height above ground of the lowest point of the flat wing.

    Parameters
    ----------
    h : float
        Height of the reference point above the ground, m.
    h_ref_xc : float
        Chordwise position of the reference point on the root chord, as a
        fraction of the root chord from the apex.
    pitch_deg : float
        Nose-up pitch of the chord relative to the ground, deg.
    root_chord : float
        Root chord, m.

    Returns
    -------
    float
        Smallest height above ground of the apex or the (straight) trailing
        edge, m.
    """
    s = math.sin(math.radians(pitch_deg))
    apex = h + h_ref_xc * root_chord * s
    trailing_edge = h - (1.0 - h_ref_xc) * root_chord * s
    return min(apex, trailing_edge)


def delta_airplane(
    aspect_ratio=1.456,
    root_chord=1.0,
    n_chord=32,
    n_span=64,
    chord_spacing="cosine",
    span_spacing="cosine",
):
    """Build a flat, sharp-tipped delta wing as a PteraSoftware ``Airplane``.

    The apex is at the origin of geometry axes (x aft, y right, z up), the
    trailing edge is straight at x = ``root_chord``, and the wing is symmetric
    about y = 0 with span b = ``aspect_ratio`` * ``root_chord`` / 2, i.e. a
    leading-edge sweep Lambda with AR = 4 cot(Lambda) (70.0 deg for AR = 1.456).

    PteraSoftware 5.1.0 rejects a zero chord, so the tip WingCrossSection has a
    chord of ``TIP_CHORD_FRACTION * root_chord`` (1e-6 c_r) with its leading
    edge at x = ``root_chord`` (1 - 1e-6): the planform differs from the sharp
    delta only in a 1e-6 c_r sliver at the tip.

    The wing is one ``Wing`` with type 4 symmetry (``symmetric=True``, symmetry
    plane y = 0 coincident with the wing's xz plane), which PteraSoftware meshes
    as a single panel grid spanning both halves: ``n_span // 2`` spanwise panels
    are requested per half, so the grid has ``n_chord`` x ``n_span`` panels.
    The airfoil is NACA 0012; the vortex lattice is laid on the mean camber
    line only, which is flat for a symmetric section, so the lifting surface is
    a flat plate (PteraSoftware 5.1.0 refuses "naca0000").

    Parameters
    ----------
    aspect_ratio : float, optional
        Aspect ratio b^2 / S of the full delta.
    root_chord : float, optional
        Root chord c_r, m.
    n_chord : int, optional
        Number of chordwise panels.
    n_span : int, optional
        Number of spanwise panels across the whole span; must be even.
    chord_spacing : {"cosine", "uniform"}, optional
        Chordwise panel spacing.
    span_spacing : {"cosine", "uniform"}, optional
        Spanwise panel spacing on each half (PteraSoftware's cosine spacing
        clusters panels at both the root and the tip of each half).

    Returns
    -------
    pterasoftware.geometry.airplane.Airplane
        The meshed airplane with one wing.

    Raises
    ------
    ImportError
        If PteraSoftware is not installed.
    ValueError
        If ``n_span`` is odd or a dimension is not positive.
    """
    ps = _import_pterasoftware()
    if n_span % 2 or n_span < 2:
        raise ValueError(f"n_span must be a positive even number, got {n_span}.")
    if aspect_ratio <= 0.0 or root_chord <= 0.0:
        raise ValueError("aspect_ratio and root_chord must be positive.")

    semispan = aspect_ratio * root_chord / 4.0
    tip_chord = TIP_CHORD_FRACTION * root_chord
    airfoil = ps.geometry.airfoil.Airfoil(name="naca0012")
    root = ps.geometry.wing_cross_section.WingCrossSection(
        airfoil=airfoil,
        num_spanwise_panels=n_span // 2,
        chord=root_chord,
        Lp_Wcsp_Lpp=(0.0, 0.0, 0.0),
        angles_Wcsp_to_Wcs_ixyz=(0.0, 0.0, 0.0),
        control_surface_symmetry_type="symmetric",
        spanwise_spacing=span_spacing,
    )
    tip = ps.geometry.wing_cross_section.WingCrossSection(
        airfoil=airfoil,
        num_spanwise_panels=None,
        chord=tip_chord,
        Lp_Wcsp_Lpp=(root_chord - tip_chord, semispan, 0.0),
        angles_Wcsp_to_Wcs_ixyz=(0.0, 0.0, 0.0),
        control_surface_symmetry_type="symmetric",
        spanwise_spacing=None,
    )
    wing = ps.geometry.wing.Wing(
        wing_cross_sections=[root, tip],
        name="delta",
        Ler_Gs_Cgs=(0.0, 0.0, 0.0),
        angles_Gs_to_Wn_ixyz=(0.0, 0.0, 0.0),
        symmetric=True,
        symmetryNormal_G=(0.0, 1.0, 0.0),
        symmetryPoint_G_Cg=(0.0, 0.0, 0.0),
        num_chordwise_panels=n_chord,
        chordwise_spacing=chord_spacing,
    )
    return ps.geometry.airplane.Airplane(wings=[wing], name="delta")


def _steady_operating_point(ps, alpha_deg, speed, h, h_ref_xc, root_chord):
    """Operating point for the steady case, with the ground plane if ``h`` is set.

    Parameters
    ----------
    ps : module
        The ``pterasoftware`` package.
    alpha_deg : float
        Angle of attack (= nose-up pitch over the ground), deg.
    speed : float
        Freestream speed, m/s.
    h : float or None
        Height of the reference point above the ground, m; None for no ground.
    h_ref_xc : float
        Reference point position on the root chord, fraction of root chord.
    root_chord : float
        Root chord, m.

    Returns
    -------
    tuple
        The ``OperatingPoint`` and the ground point in Earth axes (or None).
    """
    free = ps.operating_point.OperatingPoint(rho=1.225, vCg__E=speed, alpha=alpha_deg)
    if h is None:
        return free, None
    ref_e = _geometry_to_earth(free, (h_ref_xc * root_chord, 0.0, 0.0))
    # Earth z points down: the ground lies h further down than the reference.
    ground_point = (0.0, 0.0, float(ref_e[2] + h))
    op = ps.operating_point.OperatingPoint(
        rho=1.225,
        vCg__E=speed,
        alpha=alpha_deg,
        surfaceNormal_E=(0.0, 0.0, 1.0),
        surfacePoint_E_Eo=ground_point,
    )
    return op, ground_point


def _warm_up(ps, kind):
    """Compile PteraSoftware's Numba kernels once, outside the timed region.

    Parameters
    ----------
    ps : module
        The ``pterasoftware`` package.
    kind : {"steady", "unsteady"}
        Which solver to warm up (with the ground image on, so the image
        kernels are compiled too).
    """
    if _WARMED_UP[kind]:
        return
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        if kind == "steady":
            airplane = delta_airplane(n_chord=2, n_span=4)
            op, _ = _steady_operating_point(ps, 5.0, 10.0, 0.5, 1.0, 1.0)
            problem = ps.problems.SteadyProblem(airplanes=[airplane], operating_point=op)
            solver = ps.steady_ring_vortex_lattice_method.SteadyRingVortexLatticeMethodSolver(
                steady_problem=problem
            )
            solver.run(calculate_streamlines=False)
        else:
            _build_and_run_descent(
                ps, 1.456, 2, 4, 10.0, -20.0, 1.0, 0.8, 10.0, 6, True, 1.0
            )
    _WARMED_UP[kind] = True


def time_steady_ring(
    aspect_ratio=1.456,
    n_chord=32,
    n_span=64,
    alpha_deg=10.0,
    h_over_c=0.5,
    speed=10.0,
    h_ref_xc=1.0,
):
    """Time PteraSoftware's steady ring vortex lattice solver on the delta wing.

    The wing (root chord 1 m, cosine spacing both ways) flies level at
    ``speed`` with the body pitched ``alpha_deg`` nose-up. With ``h_over_c``
    set, a horizontal ground plane is put ``h_over_c`` root chords below the
    point ``h_ref_xc`` root chords aft of the apex on the root chord, and
    PteraSoftware reflects the bound rings and trailing horseshoes across it.
    The trailing horseshoe legs run 20 spans downstream along the freestream,
    i.e. parallel to the ground.

    Only ``SteadyRingVortexLatticeMethodSolver.run`` is timed; the Numba kernels
    are compiled beforehand by a small warm-up solve, and streamlines are not
    computed.

    Parameters
    ----------
    aspect_ratio : float, optional
        Aspect ratio of the delta.
    n_chord : int, optional
        Chordwise panels.
    n_span : int, optional
        Spanwise panels across the whole span.
    alpha_deg : float, optional
        Angle of attack, deg.
    h_over_c : float or None, optional
        Height of the reference point above ground over root chord; None runs
        the case out of ground effect.
    speed : float, optional
        Freestream speed, m/s.
    h_ref_xc : float, optional
        Chordwise position on the root chord where the height is measured, as a
        fraction of the root chord from the apex (1.0 = trailing edge).

    Returns
    -------
    dict
        ``seconds`` (wall time of ``run()``, s), ``CL``, ``CD`` (induced),
        ``Cm`` (about the apex, on c_ref = MAC), ``n_panels``, ``notes`` and
        ``ground_point_E`` (the plane point passed to PteraSoftware, m, Earth
        axes, z down; None without ground).

    Raises
    ------
    ImportError
        If PteraSoftware is not installed.
    ValueError
        If part of the wing would lie on or below the ground.
    """
    ps = _import_pterasoftware()
    import numba

    root_chord = 1.0
    h = None if h_over_c is None else float(h_over_c) * root_chord
    if h is not None and _lowest_clearance(h, h_ref_xc, alpha_deg, root_chord) <= 0.0:
        raise ValueError(
            f"h_over_c={h_over_c} at alpha={alpha_deg} deg puts the wing on or "
            "below the ground."
        )
    _warm_up(ps, "steady")

    airplane = delta_airplane(aspect_ratio, root_chord, n_chord, n_span, "cosine", "cosine")
    op, ground_point = _steady_operating_point(ps, alpha_deg, speed, h, h_ref_xc, root_chord)
    problem = ps.problems.SteadyProblem(airplanes=[airplane], operating_point=op)
    solver = ps.steady_ring_vortex_lattice_method.SteadyRingVortexLatticeMethodSolver(
        steady_problem=problem
    )
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        start = time.perf_counter()
        solver.run(calculate_streamlines=False)
        seconds = time.perf_counter() - start

    coefficients = airplane.forceCoefficients_W
    moments = airplane.momentCoefficients_W_CgP1
    ground = (
        "no ground"
        if h is None
        else (
            f"ground image on: plane normal_E (0,0,1), point_E {ground_point} m, "
            f"i.e. h = {h:g} m below the root-chord point x = {h_ref_xc:g} c_r"
        )
    )
    notes = (
        f"PteraSoftware {_version()} SteadyRingVortexLatticeMethodSolver; "
        f"{ground}; alpha = {alpha_deg:g} deg, V = {speed:g} m/s; "
        f"tip chord {TIP_CHORD_FRACTION:g} c_r (zero not allowed); flat plate "
        "(NACA0012 mean camber line); cosine x cosine spacing; "
        f"s_ref = {airplane.s_ref:.6g} m^2, c_ref (MAC) = {airplane.c_ref:.6g} m, "
        "Cm about the apex; bound/horseshoe vortex core radius 0 (singular "
        "Biot-Savart with relative cut-offs); CD is induced drag from the "
        "near-field force integration; Numba kernels pre-compiled by a warm-up "
        f"solve; Numba pool {numba.config.NUMBA_NUM_THREADS} threads "
        "(PteraSoftware launches at most 3/4 of them)"
    )
    if caught:
        notes += "; warnings: " + " | ".join(str(w.message) for w in caught)
    return {
        "seconds": seconds,
        "CL": float(-coefficients[2]),
        "CD": float(-coefficients[0]),
        "Cm": float(moments[1]),
        "n_panels": int(solver.num_panels),
        "notes": notes,
        "ground_point_E": ground_point,
    }


def _build_and_run_descent(
    ps,
    aspect_ratio,
    n_chord,
    n_span,
    pitch_deg,
    gamma_deg,
    h_start_over_c,
    h_end_over_c,
    speed,
    n_steps,
    prescribed_wake,
    h_ref_xc,
    ground=True,
    core_radius_scale=1.0,
):
    """Build the unsteady descent problem and run it.

    Parameters
    ----------
    ps : module
        The ``pterasoftware`` package.
    aspect_ratio, n_chord, n_span, pitch_deg, gamma_deg, h_start_over_c, \
h_end_over_c, speed, n_steps, prescribed_wake, h_ref_xc, ground, \
core_radius_scale
        See `time_unsteady_descent`.

    Returns
    -------
    dict
        ``seconds``, ``solver``, ``problem``, ``airplane``, ``delta_time``,
        ``duration``, ``sink_rate``, ``horizontal_speed``, ``ground_point``,
        ``motion`` (amplitudes and phases of the Ler motion) and ``warnings``.
    """
    import numpy as np

    root_chord = 1.0
    gamma = math.radians(gamma_deg)
    sink_rate = -speed * math.sin(gamma)
    horizontal_speed = speed * math.cos(gamma)
    drop = (h_start_over_c - h_end_over_c) * root_chord
    duration = drop / sink_rate
    delta_time = duration / (n_steps - 1)

    airplane = delta_airplane(aspect_ratio, root_chord, n_chord, n_span, "uniform", "cosine")
    free = ps.operating_point.OperatingPoint(
        rho=1.225, vCg__E=horizontal_speed, alpha=pitch_deg
    )
    ref_e = _geometry_to_earth(free, (h_ref_xc * root_chord, 0.0, 0.0))
    ground_point = (0.0, 0.0, float(ref_e[2] + h_start_over_c * root_chord))
    op = ps.operating_point.OperatingPoint(
        rho=1.225,
        vCg__E=horizontal_speed,
        alpha=pitch_deg,
        surfaceNormal_E=(0.0, 0.0, 1.0) if ground else None,
        surfacePoint_E_Eo=ground_point if ground else None,
    )

    # Earth "down" (+z_E) expressed in geometry axes: the wing's leading edge
    # root point is translated along it, so the motion is purely vertical
    # relative to the (CG-fixed, horizontal) ground whatever the pitch.
    down_g = op.T_pas_E_CgP1_to_GP1_CgP1[:3, :3] @ np.array([0.0, 0.0, 1.0])
    displacement_g = drop * down_g
    period = 4.0 * duration
    amps, periods, phases = [], [], []
    for component in displacement_g:
        if abs(component) < 1.0e-12 * drop:
            amps.append(0.0)
            periods.append(0.0)
            phases.append(0.0)
        else:
            # "uniform" spacing is a triangle wave that starts at its base value
            # and rises for a quarter period (phase 0) or falls (phase 180).
            amps.append(abs(float(component)))
            periods.append(period)
            phases.append(0.0 if component > 0.0 else 180.0)

    wing = airplane.wings[0]
    wing_movement = ps.movements.wing_movement.WingMovement(
        base_wing=wing,
        wing_cross_section_movements=[
            ps.movements.wing_cross_section_movement.WingCrossSectionMovement(
                base_wing_cross_section=section
            )
            for section in wing.wing_cross_sections
        ],
        ampLer_Gs_Cgs=amps,
        periodLer_Gs_Cgs=periods,
        spacingLer_Gs_Cgs=("uniform", "uniform", "uniform"),
        phaseLer_Gs_Cgs=phases,
    )
    airplane_movement = ps.movements.airplane_movement.AirplaneMovement(
        base_airplane=airplane, wing_movements=[wing_movement]
    )
    operating_point_movement = ps.movements.operating_point_movement.OperatingPointMovement(
        base_operating_point=op
    )
    movement = ps.movements.movement.Movement(
        airplane_movements=[airplane_movement],
        operating_point_movement=operating_point_movement,
        delta_time=delta_time,
        num_steps=n_steps,
    )
    problem = ps.problems.UnsteadyProblem(movement=movement, only_final_results=False)
    solver = ps.unsteady_ring_vortex_lattice_method.UnsteadyRingVortexLatticeMethodSolver(
        unsteady_problem=problem
    )
    with warnings.catch_warnings(record=True) as caught, _scaled_core_radius(
        ps, core_radius_scale
    ):
        warnings.simplefilter("always")
        start = time.perf_counter()
        solver.run(
            prescribed_wake=prescribed_wake,
            calculate_streamlines=False,
            show_progress=False,
        )
        seconds = time.perf_counter() - start
    return {
        "seconds": seconds,
        "solver": solver,
        "problem": problem,
        "airplane": airplane,
        "delta_time": delta_time,
        "duration": duration,
        "sink_rate": sink_rate,
        "horizontal_speed": horizontal_speed,
        "ground_point": ground_point,
        "motion": {"amp_m": amps, "period_s": periods, "phase_deg": phases},
        "warnings": [str(w.message) for w in caught],
    }


def time_unsteady_descent(
    aspect_ratio=1.456,
    n_chord=16,
    n_span=32,
    pitch_deg=10.0,
    gamma_deg=-20.0,
    h_start_over_c=3.0,
    h_end_over_c=0.4,
    speed=10.0,
    n_steps=115,
    prescribed_wake=True,
    h_ref_xc=1.0,
    ground=True,
    core_radius_scale=1.0,
):
    """Time PteraSoftware's unsteady ring solver on a descent into ground effect.

    PteraSoftware 5.1.0 only prescribes periodic motion, and the first
    airplane's CG (to which the ground plane is tied) cannot move. The descent
    is therefore a translation of the wing's leading-edge root point
    (``WingMovement.ampLer_Gs_Cgs``) with ``"uniform"`` spacing, which in 5.1.0
    is a triangle wave (``scipy.signal.sawtooth(..., 0.5)``): starting at its
    base value it moves at constant velocity for the first quarter period.
    The motion vector is Earth-vertical (x and z components in the pitched
    geometry axes), its amplitude is the height drop and its period is four
    times the descent duration, so ``n_steps`` steps of ``delta_time`` =
    duration / (``n_steps`` - 1) end exactly at ``h_end_over_c``.

    The flight path has speed ``speed`` at ``gamma_deg`` (negative = descent):
    the freestream ``vCg__E`` is the horizontal component V cos(gamma) and the
    prescribed motion supplies the sink rate -V sin(gamma). The body keeps a
    constant pitch ``pitch_deg`` over the ground (OperatingPoint ``alpha``), so
    the effective angle of attack is pitch - gamma. Uniform chordwise spacing,
    cosine spanwise spacing, ground image on throughout (the unsteady solver
    reflects bound and wake rings), wake not truncated.

    Only ``UnsteadyRingVortexLatticeMethodSolver.run`` is timed (geometry
    generation for all steps happens before, in ``Movement``), after a small
    warm-up run that compiles the Numba kernels.

    Parameters
    ----------
    aspect_ratio : float, optional
        Aspect ratio of the delta.
    n_chord : int, optional
        Chordwise panels.
    n_span : int, optional
        Spanwise panels across the whole span.
    pitch_deg : float, optional
        Nose-up pitch of the chord over the ground, deg.
    gamma_deg : float, optional
        Flight-path angle, deg (negative for a descent).
    h_start_over_c, h_end_over_c : float, optional
        Height of the reference point above ground over root chord at the first
        and the last step.
    speed : float, optional
        Flight-path speed, m/s.
    n_steps : int, optional
        Number of time steps, including step 0 at ``h_start_over_c``.
    prescribed_wake : bool, optional
        Prescribed (True) or free (False) wake.
    h_ref_xc : float, optional
        Chordwise position on the root chord where the height is measured, as a
        fraction of the root chord from the apex (1.0 = trailing edge).
    ground : bool, optional
        Put the image plane in (True) or run the same motion in free air.
    core_radius_scale : float, optional
        Factor on PteraSoftware's initial core radius r_c0 = 0.03 x standard
        mean chord (0.015 m here). 1.0 runs PteraSoftware as shipped. That core
        is far wider than the panels near the sharp tip (about 1e-3 m spanwise
        and down to 1e-8 m chordwise at 16 x 32), which makes the 5.1.0 system
        ill-conditioned and its CL meaningless, although the timing is
        unaffected; a value such as 1e-3 (applied through a temporary patch,
        see `_scaled_core_radius`) gives physically sensible loads.

    Returns
    -------
    dict
        ``seconds`` (wall time of ``run()``, s), ``n_steps``, ``n_panels``,
        ``notes``, plus ``delta_time`` (s), ``CL_start`` and ``CL_end``
        (PteraSoftware's wind-axes CL at the first and last step, referred to
        the horizontal speed) and ``h_over_c_end`` (checked from the meshed
        geometry of the last step).

    Raises
    ------
    ImportError
        If PteraSoftware is not installed.
    ValueError
        If the descent is not a descent or the wing would touch the ground.
    """
    ps = _import_pterasoftware()
    import numba
    import numpy as np

    root_chord = 1.0
    if gamma_deg >= 0.0 or h_end_over_c >= h_start_over_c:
        raise ValueError("need gamma_deg < 0 and h_end_over_c < h_start_over_c.")
    if n_steps < 2:
        raise ValueError("n_steps must be at least 2.")
    if _lowest_clearance(h_end_over_c * root_chord, h_ref_xc, pitch_deg, root_chord) <= 0.0:
        raise ValueError("the wing would touch the ground at h_end_over_c.")
    _warm_up(ps, "unsteady")

    out = _build_and_run_descent(
        ps,
        aspect_ratio,
        n_chord,
        n_span,
        pitch_deg,
        gamma_deg,
        h_start_over_c,
        h_end_over_c,
        speed,
        n_steps,
        prescribed_wake,
        h_ref_xc,
        ground=ground,
        core_radius_scale=core_radius_scale,
    )
    solver, problem = out["solver"], out["problem"]
    steady_problems = problem.steady_problems
    cl = [
        -float(sp.airplanes[0].forceCoefficients_W[2])
        for sp in steady_problems
        if sp.airplanes[0].forceCoefficients_W is not None
    ]

    # Check the final height from the meshed geometry: the root trailing edge
    # (or chosen reference) mapped into Earth axes, against the ground point.
    last = steady_problems[-1]
    last_op = last.operating_point
    panels = last.airplanes[0].wings[0].panels
    mid = panels.shape[1] // 2
    apex_g = panels[0, mid].Flpp_GP1_CgP1
    te_g = panels[-1, mid].Blpp_GP1_CgP1
    ref_g = apex_g + h_ref_xc * (te_g - apex_g)
    ref_e = _geometry_to_earth(last_op, ref_g)
    h_end_check = (out["ground_point"][2] - ref_e[2]) / root_chord

    notes = (
        f"PteraSoftware {_version()} UnsteadyRingVortexLatticeMethodSolver, "
        f"prescribed_wake={bool(prescribed_wake)}, "
        + (
            f"ground image ON (plane normal_E (0,0,1), point_E "
            f"{out['ground_point']} m, fixed to the CG); "
            if ground
            else "NO ground (free air; heights are nominal); "
        )
        + "descent = "
        "first quarter period of a 'uniform' (triangle-wave) WingMovement of "
        f"Ler_Gs_Cgs, amp {np.round(out['motion']['amp_m'], 6).tolist()} m, "
        f"period {out['motion']['period_s'][2]:.6g} s, phase "
        f"{out['motion']['phase_deg']} deg (constant velocity, Earth-vertical); "
        f"h from {h_start_over_c:g} to {h_end_over_c:g} c_r measured at root-chord "
        f"x = {h_ref_xc:g} c_r (checked end value {h_end_check:.4f}); "
        f"vCg__E = V cos(gamma) = {out['horizontal_speed']:.6g} m/s, sink "
        f"{out['sink_rate']:.6g} m/s, pitch {pitch_deg:g} deg (effective AoA "
        f"{pitch_deg - gamma_deg:g} deg); dt = {out['delta_time']:.6g} s over "
        f"{out['duration']:.6g} s; motion velocity from finite differences, zero "
        "at step 0 (impulsive start at h_start); uniform chordwise, cosine "
        "spanwise; vortex core r_c0 = 0.03 x standard mean chord "
        f"({0.03 * 0.5 * root_chord:.4g} m) x core_radius_scale "
        f"{core_radius_scale:g} on bound and wake rings, wake cores "
        "grow as r_c^2 = r_c0^2 + 4*1.25643*(nu + 1e-4|Gamma|)*age; CL (wind "
        "axes, q on horizontal speed) "
        f"step 0 {cl[0]:.4f} -> last {cl[-1]:.4f}; geometry for all steps built "
        "before the timer; Numba kernels pre-compiled by a warm-up run; Numba "
        f"pool {numba.config.NUMBA_NUM_THREADS} threads (PteraSoftware launches "
        "at most 3/4 of them)"
    )
    if out["warnings"]:
        notes += "; warnings: " + " | ".join(out["warnings"])
    if not all(0.0 < value < 5.0 for value in cl):
        notes += (
            "; WARNING: CL history is non-physical (range "
            f"{min(cl):.3g} to {max(cl):.3g}): PteraSoftware's fixed core radius "
            "is larger than the panels near the sharp tip and the system is "
            "ill-conditioned; the timing is still valid, the loads are not "
            "(try core_radius_scale=1e-3)"
        )
    return {
        "seconds": out["seconds"],
        "n_steps": int(solver.num_steps),
        "n_panels": int(solver.num_panels),
        "notes": notes,
        "delta_time": out["delta_time"],
        "CL_start": cl[0],
        "CL_end": cl[-1],
        "h_over_c_end": float(h_end_check),
    }


if __name__ == "__main__":
    results = {
        "steady_ring_ground": time_steady_ring(),
        "steady_ring_no_ground": time_steady_ring(h_over_c=None),
        "unsteady_descent": time_unsteady_descent(),
        # Same run with PteraSoftware's core radius shrunk 1000x (diagnostic
        # patch): same cost, physically sensible loads.
        "unsteady_descent_core_x1e-3": time_unsteady_descent(core_radius_scale=1.0e-3),
    }
    print(json.dumps(results, indent=2))
