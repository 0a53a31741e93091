"""The contact model (friction, cones, torque scale) and the registry of quality measures."""

import dataclasses

import numpy as np
import pytest
from test_grasp_measures import OCTAHEDRON, TETRAHEDRON, R

from workbench.data.grasp_types import IOBJECT_GRASP_TYPES
from workbench.grasp import (
    QUALITY_MEASURES,
    ContactModel,
    QualityMeasures,
    default_torque_scale,
    grasp_wrench_space,
    quality_measure,
    quality_measures,
)


def test_the_model_is_frozen_and_checked():
    model = ContactModel(0.4)
    assert (model.n_edges, model.unit_edges, model.torque_scale, model.soft_finger) == (
        8,
        False,
        None,
        False,
    )
    with pytest.raises(dataclasses.FrozenInstanceError):
        model.mu = 0.5
    for bad in (
        dict(mu=-0.1),
        dict(mu=0.4, n_edges=0),
        dict(mu=0.4, n_edges=2.5),
        dict(mu=0.4, torque_scale=0.0),
        dict(mu=0.4, soft_finger=True),
        dict(mu=0.4, soft_finger=True, torsional_friction=-1.0),
    ):
        with pytest.raises(ValueError):
            ContactModel(**bad)


def test_one_rule_for_the_default_torque_scale():
    c = np.array([0.0, 0.0, 0.1])
    points = np.array([[0.1, 0.0, 0.1], [0.0, -0.2, 0.1]])
    surface = np.array([[0.0, 0.0, 0.6]])
    default = ContactModel(0.5)
    assert default.torque_scale_for(c, points) == default_torque_scale(c, points=points) == 5.0
    assert default.torque_scale_for(c, points, surface) == 2.0
    assert default.torque_scale_for(c, np.empty((0, 3))) == 1.0
    assert default.torque_scale_of(0.25) == 4.0 and default.torque_scale_of(0.0) == 1.0
    fixed = ContactModel(0.5, torque_scale=3.0)
    assert fixed.torque_scale_for(c, points, surface) == fixed.torque_scale_of(0.25) == 3.0
    # the wrench space and the measures apply the same rule
    hull = grasp_wrench_space(points, -points, default, center_of_mass=c)
    w = hull.points
    np.testing.assert_allclose(w[:, 3:], 5.0 * np.cross(np.repeat(points - c, 8, axis=0), w[:, :3]))
    q = quality_measures(points, -points, default, center_of_mass=c, surface_points=surface)
    assert q.torque_scale == 2.0


def test_the_registry_is_the_list_of_measures():
    names = [m.name for m in QUALITY_MEASURES]
    assert names == ["q1", "q2", "q3", "q4", "q5", "q6"]
    fields = [f.name for f in dataclasses.fields(QualityMeasures)]
    assert fields == [*names, "force_closure", "n_contacts", "torque_scale"]
    assert [m.name for m in QUALITY_MEASURES if not m.higher_is_better] == ["q3"]
    assert [m.name for m in QUALITY_MEASURES if m.wrench_space] == ["q1", "q2"]
    assert quality_measure("q4").min_contacts == 4
    with pytest.raises(ValueError, match="known: q1"):
        quality_measure("q7")


def test_validity_per_grasp_type_follows_the_number_of_contacts():
    valid = {
        name: [g.id for g in IOBJECT_GRASP_TYPES if quality_measure(name).valid_for(g.n_contacts)]
        for name in ("q1", "q4", "q5")
    }
    assert len(valid["q1"]) == 9
    # Q4 needs four contacts: 5 and 4 fingers and the power grasp
    assert valid["q4"] == ["side_5", "side_4", "side_power", "top_5", "top_4"]
    # Q5 and Q6 are not used for two fingers
    assert "side_2" not in valid["q5"] and "top_2" not in valid["q5"] and len(valid["q5"]) == 7
    assert quality_measure("q6").valid_for(3) and not quality_measure("q6").valid_for(2)


@pytest.mark.parametrize("directions", [OCTAHEDRON, TETRAHEDRON])
def test_each_registered_function_computes_its_measure(directions):
    contact = ContactModel(0.5, torque_scale=1 / R)
    points, normals = R * directions, -directions
    together = quality_measures(points, normals, contact, center_of_mass=np.zeros(3))
    for m in QUALITY_MEASURES:
        alone = m.function(points, normals, contact, np.zeros(3))
        assert alone == pytest.approx(getattr(together, m.name), rel=1e-9, abs=1e-15), m.name
