"""The FMM far field of vortex segments (vlm.fmm) against the direct kernels."""

import math

import numpy as np
import pytest

from vlm import delta_wing
from vlm.fmm import segment_velocity_fmm, split_segments
from vlm.kernels import reflect_points, segment_velocity
from vlm.unsteady import Kinematics, UnsteadySettings, march

pytest.importorskip("fmm3dpy")

GROUND = np.array([0.0, 0.0, 1.0, 0.0])


def _rolled_wake(rng, rows=30, nodes=25):
    """A wavy, noisy wake grid above the ground (z down) and its segments with random strengths."""
    x = np.linspace(0.0, 3.0, rows)[:, None] * np.ones(nodes)
    y = np.ones(rows)[:, None] * np.linspace(-0.7, 0.7, nodes)
    z = -0.3 - 0.05 * np.sin(3 * x) * np.cos(2 * y) + 0.02 * rng.normal(size=x.shape)
    w = np.stack([x, y, z], axis=-1)
    a = np.concatenate([w[:, :-1].reshape(-1, 3), w[:-1].reshape(-1, 3)])
    b = np.concatenate([w[:, 1:].reshape(-1, 3), w[1:].reshape(-1, 3)])
    return w.reshape(-1, 3), a, b, rng.normal(size=len(a))


@pytest.mark.parametrize("rc", [1e-6, 0.02])
def test_fmm_velocities_equal_direct_on_a_wake_with_its_image(rc):
    """Wake on its own nodes (targets on the segments' ends, inside the core of their neighbours) and
    on points off the sheet, images included: within 1e-6 of the direct kernel's largest velocity."""
    rng = np.random.default_rng(1)
    nodes, a, b, g = _rolled_wake(rng)
    a = np.concatenate([a, reflect_points(a, GROUND)])
    b = np.concatenate([b, reflect_points(b, GROUND)])
    g = np.concatenate([g, -g])
    for pts in (nodes, nodes + np.array([0.013, 0.007, 0.11])):
        ref = segment_velocity(pts, a, b, g, rc)
        got = segment_velocity_fmm(pts, a, b, g, rc, tol=1e-8)
        err = np.max(np.abs(got - ref)) / np.max(np.abs(ref))
        print(f"rc {rc}: FMM vs direct {err:.2e}")
        assert err < 1e-6


def test_split_segments_keep_the_velocity():
    """A long segment cut into pieces (the FMM's max_length) induces the same velocity."""
    a, b, g = np.array([[0.0, 0.0, 0.0]]), np.array([[30.0, 0.0, 0.0]]), np.array([1.3])
    a2, b2, g2 = split_segments(a, b, g, 0.25)
    assert len(a2) == 120 and np.allclose(b2[-1], b[0]) and np.all(g2 == 1.3)
    pts = np.array([[0.5, 0.2, 0.1], [29.0, -0.4, 0.3], [12.0, 0.0, 2.0]])
    assert np.allclose(segment_velocity(pts, a2, b2, g2, 1e-6), segment_velocity(pts, a, b, g, 1e-6),
                       rtol=1e-12, atol=1e-14)


def test_fmm_refuses_bad_settings():
    from vlm import InputError
    with pytest.raises(ValueError, match="tolerance"):
        segment_velocity_fmm(np.zeros((1, 3)), np.zeros((1, 3)), np.ones((1, 3)), np.ones(1), 1e-6, tol=0.5)
    with pytest.raises(InputError, match="leading-edge sheets"):
        UnsteadySettings(free_wake=True, le_separation="free_sheets", fmm_above_wake_panels=0)


@pytest.mark.slow
def test_free_wake_descent_with_fmm_keeps_the_lift():
    """The Fig. 2b free-wake descent (AR-1.456 delta, gamma -20 deg, pitch 10 deg), coarse: every
    wake velocity by the FMM gives the direct march's CL at every step within 1e-5."""
    lat = delta_wing(aspect_ratio=1.456, n_chord=4, n_span=8, chord_spacing="uniform", span_spacing="uniform")
    kin = Kinematics(10.0, math.radians(-20.0), math.radians(10.0), h_start=1.0, h_end=0.5, height_point="trailing_edge")
    cl = {}
    for fmm in (None, 0):
        res = march(lat, kin, UnsteadySettings(steps_per_chord=4, free_wake=True, fmm_above_wake_panels=fmm))
        cl[fmm] = np.array([r["CL"] for r in res.series])
    err = np.max(np.abs(cl[0] / cl[None] - 1))
    print(f"{len(cl[0])} steps, largest relative CL change {err:.2e}")
    assert err < 1e-5
