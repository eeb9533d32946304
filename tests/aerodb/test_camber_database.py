"""A cambered wing's database: the mean line enters every unit problem through the boundary
condition's normals, so the model still is the solver at the nodes, to round-off."""

import math
import sys
from pathlib import Path

sys.path.append(str(Path(__file__).parent))  # the solver helper of test_model

from test_model import _solver  # noqa: E402


def test_the_model_of_a_cambered_tapered_wing_is_the_solver_at_its_nodes():
    """NACA 4412 at the root to 2408 at the tip (interpolated along the span), swept and tapered:
    at h/c 1, pitch 4 and roll 5 deg (nodes), both integrations, with and without rates and
    sideslip, the frozen body-x-wake model equals the solver to 1e-12; camber lifts at alpha 0."""
    from aerodb.database import build_database
    from aerodb.model import Model
    from vlm.geometry import geometry_from_text

    lat = geometry_from_text("""
[[surface]]
name = "wing"
n_chord = 6
n_span = 6
[[surface.section]]
leading_edge = [0.0, 0.0, 0.0]
chord = 1.0
camber = "4412"
[[surface.section]]
leading_edge = [-0.2, 2.0, 0.0]
chord = 0.6
camber = "2408"
""", "cambered.toml")
    rad = math.radians
    ds = build_database(lat, [0.5, 1.0, 2.0, 4.0], "trailing_edge", pitch_nodes=[rad(0.0), rad(4.0), rad(8.0)],
                        roll_nodes=[0.0, rad(5.0)])
    model = Model.from_dataset(ds)
    th, ph = rad(4.0), rad(5.0)
    worst = 0.0
    for integration in ("pressure_jump", "kutta_joukowski"):
        for alpha, beta, rates in ((0.0, 0.0, (0, 0, 0)), (6.0, 4.0, (0.06, -0.12, 0.05))):
            m = model.coefficients(1.0, rad(alpha), rad(beta), theta=th, phi=ph, p_hat=rates[0], q_hat=rates[1],
                                   r_hat=rates[2], quasi_steady=True, integration=integration, wake="body_x")
            s = _solver(lat, 1.0, rad(alpha), th, ph, rad(beta), rates, integration, "body_x")
            worst = max(worst, max(abs(m[k] - s[k]) for k in ("CL", "CD", "CY", "Cl", "Cm", "Cn")))
            if alpha == 0.0:
                assert m["CL"] > 0.2  # the camber's lift
    assert worst < 1e-12
