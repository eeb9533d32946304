"""A database that keeps only some force integrations ([database] integrations): the kept one
is the full database's to round-off, the others are refused by name, the file is smaller, and
the option is part of what makes a database current."""

import math

import numpy as np
import pytest

from aerodb import store
from aerodb.model import Model
from conftest import vehicle_with_controls


@pytest.fixture(scope="module")
def edge_only(coarse_controls_db, tmp_path_factory):
    """The coarse controlled vehicle of `coarse_controls_db` keeping the edge integration only (its
    tasks from the same cache: nothing solved again)."""
    from pipelines.regen import regen

    d = tmp_path_factory.mktemp("edge_only")
    text = vehicle_with_controls().replace("[database]\n", '[database]\nintegrations = ["edge"]\n', 1)
    (d / "vehicle.toml").write_text(text)
    rep = regen(d / "vehicle.toml", d / "edge.h5", coarse_controls_db.parent / "cache", n_chord=4, n_span=6,
                h_over_c=[0.4, 0.5, 0.63, 0.8, 1.0, 1.5, 2.2, 3.5, 6.0])
    assert rep.computed == 0  # the same tasks: the integrations kept are chosen when the file is assembled
    return rep.path


def test_the_kept_integration_is_the_full_databases_and_the_others_are_refused(coarse_controls_db, edge_only):
    full, edge = Model.from_dataset(store.load(coarse_controls_db)), Model.from_dataset(store.load(edge_only))
    assert full.integrations == ("pressure_jump", "kutta_joukowski", "edge") and edge.integrations == ("edge",)
    assert edge.default_integration == "edge" and full.default_integration == "pressure_jump"
    v = np.array([30.0, 1.5, 2.0])
    for h_c, theta, phi, q in ((0.45, 0.10, 0.0, 0.0), (1.2, 0.05, -0.12, 0.3), (math.inf, 0.0, 0.0, -0.2)):
        lam = np.array([-math.sin(theta), math.cos(theta) * math.sin(phi), math.cos(theta) * math.cos(phi)])
        args = (v, np.array([0.1, q, -0.05]), lam, h_c * full.c)
        a = full.loads(*args, integration="edge", deflections={"elevator": 0.05, "aileron": -0.03})
        b = edge.loads(*args, deflections={"elevator": 0.05, "aileron": -0.03})
        np.testing.assert_allclose(b.F_b, a.F_b, rtol=1e-12, atol=1e-12 * np.abs(a.F_b).max())
        np.testing.assert_allclose(b.Q_b, a.Q_b, rtol=1e-12, atol=1e-12 * np.abs(a.Q_b).max())
    for integ in ("pressure_jump", "kutta_joukowski"):
        with pytest.raises(ValueError, match=rf"keeps the edge integration\(s\) only .* not '{integ}'"):
            edge.coefficients(1.0, 0.05, integration=integ)
        with pytest.raises(ValueError, match="keeps the edge integration"):
            edge.terms(integ)
    assert edge_only.stat().st_size < 0.5 * coarse_controls_db.stat().st_size


def test_the_integrations_option_is_checked_and_makes_the_database_current(coarse_controls_db, edge_only, tmp_path):
    from pipelines.regen import regen
    from vlm import GeometryError

    ds = store.load(edge_only)
    assert ds.attrs["integrations"] == '["edge"]' and "K_F_pressure_jump" not in ds and "Kdelta_F_edge_att" in ds
    text = (edge_only.parent / "vehicle.toml").read_text()
    for bad, words in (('["edge", "trefftz"]', "integrations must be distinct names among"),
                       ('"edge"', "integrations must be list of strings")):
        (tmp_path / "bad.toml").write_text(text.replace('integrations = ["edge"]', f"integrations = {bad}"))
        with pytest.raises((ValueError, GeometryError), match=words):
            regen(tmp_path / "bad.toml", tmp_path / "bad.h5", tmp_path / "cache", n_chord=4, n_span=6,
                  h_over_c=[0.4, 0.5, 0.63, 0.8, 1.0, 1.5, 2.2, 3.5, 6.0], stop_after=0)
        assert not (tmp_path / "bad.h5").exists()
    # the same file with every integration kept is another database: not current
    (tmp_path / "all.toml").write_text(text.replace('integrations = ["edge"]\n', ""))
    import shutil

    shutil.copy(edge_only, tmp_path / "all.h5")
    rep = regen(tmp_path / "all.toml", tmp_path / "all.h5", coarse_controls_db.parent / "cache", n_chord=4, n_span=6,
                h_over_c=[0.4, 0.5, 0.63, 0.8, 1.0, 1.5, 2.2, 3.5, 6.0])
    assert rep.written and rep.computed == 0 and "K_F_pressure_jump" in store.load(tmp_path / "all.h5")
