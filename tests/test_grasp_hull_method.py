"""The switch between the compiled Quickhull and Qhull: same answers on analytic grasps, env var honoured."""

import numpy as np
import pytest
from test_grasp_measures import AXES, OCTAHEDRON, OCTAHEDRON_T, on_sphere

import workbench.grasp.epsilon as epsilon_module
import workbench.grasp.hull as hull_module
from workbench.grasp import (
    HULL_ENVIRONMENT,
    ContactModel,
    WrenchHull,
    epsilon_quality,
    grasp_epsilon_quality,
    hull_method,
    primitive_wrenches,
)


def _no_quickhull(monkeypatch):
    """Make any call of the compiled Quickhull fail."""

    def refuse(points):
        raise AssertionError("the compiled Quickhull was called")

    monkeypatch.setattr(hull_module, "quickhull", refuse)
    monkeypatch.setattr(epsilon_module, "quickhull", refuse)


@pytest.mark.parametrize(
    "mu, n_edges, factor", [(0.5, 4, np.sqrt(1 / 3)), (1.0, 8, np.sqrt(2 / 3))]
)
def test_both_builders_give_the_octahedral_grasp(mu, n_edges, factor):
    for volume in (True, False):
        quick = on_sphere(OCTAHEDRON, mu=mu, n_edges=n_edges, tangents=OCTAHEDRON_T, volume=volume)
        qhull = on_sphere(
            OCTAHEDRON,
            mu=mu,
            n_edges=n_edges,
            tangents=OCTAHEDRON_T,
            volume=volume,
            hull_method="qhull",
        )
        assert quick.force_closure and qhull.force_closure
        assert qhull.q1 == pytest.approx(mu * factor, rel=1e-9)
        assert qhull.q1 == pytest.approx(quick.q1, rel=1e-9)
        if volume:
            assert qhull.q2 == pytest.approx(quick.q2, rel=1e-9) and qhull.q2 > 0
        assert qhull.q4 == pytest.approx(quick.q4, rel=1e-9)


def test_both_builders_agree_on_antipodal_contacts():
    pair = np.array([AXES[0], -AXES[0]])
    for method in ("quickhull", "qhull"):
        hard = on_sphere(pair, mu=0.8, hull_method=method)
        assert not hard.force_closure and hard.q1 == 0.0 and hard.q2 == 0.0
    soft = [
        on_sphere(pair, mu=0.8, soft_finger=True, torsional_friction=0.005, hull_method=m)
        for m in ("quickhull", "qhull")
    ]
    assert soft[0].force_closure and soft[1].force_closure
    assert soft[1].q1 == pytest.approx(soft[0].q1, rel=1e-9)
    assert soft[1].q2 == pytest.approx(soft[0].q2, rel=1e-9)


def test_qhull_never_calls_the_compiled_code(monkeypatch):
    _no_quickhull(monkeypatch)
    q = on_sphere(OCTAHEDRON, mu=0.5, n_edges=8, tangents=OCTAHEDRON_T, hull_method="qhull")
    assert q.force_closure and q.q1 == pytest.approx(0.5 * np.sqrt(2 / 3), rel=1e-9)
    fast = on_sphere(OCTAHEDRON, mu=0.5, tangents=OCTAHEDRON_T, volume=False, hull_method="qhull")
    assert fast.q1 == pytest.approx(q.q1, rel=1e-9)


def test_the_environment_variable_chooses_the_builder(monkeypatch):
    w = primitive_wrenches(
        0.05 * OCTAHEDRON,
        -OCTAHEDRON,
        ContactModel(0.5, torque_scale=20.0),
        center_of_mass=np.zeros(3),
    )
    monkeypatch.delenv(HULL_ENVIRONMENT, raising=False)
    assert hull_method() == "quickhull" and WrenchHull(w).method == "quickhull"
    default = WrenchHull(w)
    monkeypatch.setenv(HULL_ENVIRONMENT, "qhull")
    assert hull_method() == "qhull" and hull_method("quickhull") == "quickhull"
    _no_quickhull(monkeypatch)
    hull = WrenchHull(w)
    assert hull.method == "qhull" and hull.qhull_options == "default"
    assert hull.q1 == pytest.approx(default.q1, rel=1e-9)
    assert hull.volume == pytest.approx(default.volume, rel=1e-9)
    assert epsilon_quality(w).q1 == pytest.approx(default.q1, rel=1e-9)
    contacts = grasp_epsilon_quality(
        0.05 * OCTAHEDRON, -OCTAHEDRON, ContactModel(0.5), center_of_mass=np.zeros(3)
    )
    assert contacts.force_closure
    monkeypatch.setenv(HULL_ENVIRONMENT, "qhul")
    with pytest.raises(ValueError, match="WORKBENCH_HULL"):
        WrenchHull(w)
    with pytest.raises(ValueError, match="method"):
        hull_method("cgal")
