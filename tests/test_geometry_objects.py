"""Primitive meshes, rigid-object mass properties, tools and the object registry."""

from __future__ import annotations

import numpy as np
import pytest
import trimesh
from hypothesis import given, settings
from hypothesis import strategies as st

from workbench.geometry import iobject as io
from workbench.geometry.objects import make_object, object_names
from workbench.geometry.primitives import (
    box_mesh,
    cone_mesh,
    cylinder_mesh,
    hollow_sphere_mesh,
    revolved_mesh,
    sphere_mesh,
    torus_mesh,
    tube_mesh,
)
from workbench.geometry.rigid_object import Part, RigidObject
from workbench.geometry.tools import DENSITY_KG_M3

TOOLS = ["pencil", "knife", "hammer", "screwdriver", "light_bulb", "cup", "mug"]


def polygon_area(circumradius: float, sections: int) -> float:
    return sections / 2 * circumradius**2 * np.sin(2 * np.pi / sections)


lengths = st.floats(0.005, 0.3)


@settings(deadline=None, max_examples=20)
@given(r=lengths, h=lengths, sections=st.integers(3, 80))
def test_prism_cone_and_tube_volumes_are_exact(r, h, sections):
    cylinder = cylinder_mesh(r, h, sections)
    cone = cone_mesh(r, h, sections)
    tube = tube_mesh(r / 2, r, h, sections)
    for mesh in (cylinder, cone, tube):
        assert mesh.is_watertight and mesh.is_winding_consistent
    assert cylinder.volume == pytest.approx(polygon_area(r, sections) * h, rel=1e-9)
    assert cone.volume == pytest.approx(polygon_area(r, sections) * h / 3, rel=1e-9)
    assert tube.volume == pytest.approx(
        (polygon_area(r, sections) - polygon_area(r / 2, sections)) * h, rel=1e-9
    )
    np.testing.assert_allclose(cylinder.center_mass, 0.0, atol=1e-12)
    np.testing.assert_allclose(cone.center_mass, [0.0, 0.0, h / 4], atol=1e-12)


def test_round_primitives_approach_the_analytic_volumes():
    assert sphere_mesh(0.04).volume == pytest.approx(4 / 3 * np.pi * 0.04**3, rel=5e-3)
    torus = 2 * np.pi**2 * 0.05 * 0.015**2
    assert torus_mesh(0.05, 0.015).volume == pytest.approx(torus, rel=1e-2)
    assert torus_mesh(0.05, 0.015, 128, 64).volume == pytest.approx(torus, rel=2.5e-3)
    shell = hollow_sphere_mesh(0.03, 0.001)
    assert shell.is_watertight
    assert shell.volume == pytest.approx(4 / 3 * np.pi * (0.03**3 - 0.029**3), rel=5e-3)
    assert box_mesh([0.01, 0.02, 0.03]).volume == pytest.approx(6e-6, rel=1e-12)
    cup = revolved_mesh(
        np.array([[0, 0], [0.04, 0], [0.04, 0.1], [0.035, 0.1], [0.035, 0.01], [0, 0.01]]), 128
    )
    expected = np.pi * 0.04**2 * 0.01 + np.pi * (0.04**2 - 0.035**2) * 0.09
    assert cup.is_watertight and cup.volume == pytest.approx(expected, rel=2e-3)


@pytest.mark.parametrize(
    "call",
    [
        lambda: sphere_mesh(0.0),
        lambda: box_mesh([0.1, -0.1, 0.1]),
        lambda: cylinder_mesh(0.1, 0.1, sections=2),
        lambda: torus_mesh(0.01, 0.02),
        lambda: tube_mesh(0.02, 0.01, 0.1),
        lambda: hollow_sphere_mesh(0.01, 0.02),
        lambda: revolved_mesh(np.array([[0.01, 0], [0.02, 0], [0, 1]])),
        lambda: revolved_mesh(
            np.array([[0, 0.01], [0.035, 0.01], [0.035, 0.1], [0.04, 0.1], [0.04, 0], [0, 0]])
        ),
    ],
)
def test_bad_primitive_dimensions_raise_value_error(call):
    with pytest.raises(ValueError):
        call()


def test_two_part_mass_properties_follow_the_parallel_axis_theorem():
    a, b = 0.02, 0.04
    lower = box_mesh([a, a, a]).apply_translation([0, 0, a / 2])
    upper = box_mesh([a, a, b]).apply_translation([0, 0, a + b / 2])
    obj = RigidObject.from_parts(
        "stack", [Part("lower", lower, 1000.0), Part("upper", upper, 3000.0)]
    )
    m1, m2 = 1000.0 * a**3, 3000.0 * a * a * b
    z1, z2 = a / 2, a + b / 2
    zc = (m1 * z1 + m2 * z2) / (m1 + m2)
    assert obj.mass == pytest.approx(m1 + m2)
    np.testing.assert_allclose(obj.center_mass, [0, 0, zc], atol=1e-15)
    ixx = m1 * (2 * a**2) / 12 + m1 * (z1 - zc) ** 2 + m2 * (a**2 + b**2) / 12 + m2 * (z2 - zc) ** 2
    izz = m1 * (2 * a**2) / 12 + m2 * (2 * a**2) / 12
    np.testing.assert_allclose(obj.inertia, np.diag([ixx, ixx, izz]), rtol=1e-9, atol=1e-18)
    np.testing.assert_allclose(np.sort(obj.principal_inertia), np.sort([ixx, ixx, izz]), rtol=1e-9)
    assert obj.parts == ("lower", "upper")
    with pytest.raises(ValueError, match="density"):
        Part("bad", lower, 0.0)
    with pytest.raises(ValueError, match="at least one part"):
        RigidObject.from_parts("empty", [])


def test_inertia_rotates_with_the_object():
    base = make_object("box", extents=(0.02, 0.04, 0.08))
    rotation = trimesh.transformations.rotation_matrix(0.7, [1, 2, 3])
    turned = RigidObject.from_parts(
        "box", [Part("box", base.mesh.copy().apply_transform(rotation), 1000.0)]
    )
    np.testing.assert_allclose(
        turned.inertia, rotation[:3, :3] @ base.inertia @ rotation[:3, :3].T, atol=1e-15
    )
    np.testing.assert_allclose(
        np.sort(turned.principal_inertia), np.sort(base.principal_inertia), rtol=1e-9
    )
    # The smallest principal axis of a long box is its long edge, turned.
    smallest = turned.principal_axes[np.argmin(turned.principal_inertia)]
    assert abs(smallest @ (rotation[:3, :3] @ [0, 0, 1])) == pytest.approx(1.0)


def test_primitive_objects_match_analytic_mass_properties():
    sphere = make_object("sphere", radius=0.05, density=500.0)
    mass = 500.0 * 4 / 3 * np.pi * 0.05**3
    assert sphere.mass == pytest.approx(mass, rel=5e-3)
    np.testing.assert_allclose(
        sphere.inertia, np.eye(3) * 0.4 * mass * 0.05**2, rtol=1.5e-2, atol=1e-12
    )
    cone = make_object("cone", radius=0.04, height=0.1)
    np.testing.assert_allclose(cone.center_mass, [0, 0, 0.025], atol=1e-12)
    np.testing.assert_allclose(cone.features["apex"], [0, 0, 0.1])
    torus = make_object("torus")
    assert torus.max_radius == pytest.approx(0.065, rel=1e-3)
    superquadric = make_object("superquadric", semi_axes=(0.02, 0.03, 0.05), beta1=1.0, beta2=1.0)
    assert superquadric.mass == pytest.approx(1000.0 * 4 / 3 * np.pi * 0.02 * 0.03 * 0.05, rel=3e-3)


def test_iobject_object_has_the_paper_mass_and_centre():
    obj = make_object("iobject")
    assert obj.mass == pytest.approx(io.MASS_KG, rel=1e-12)
    np.testing.assert_allclose(obj.center_mass, io.CENTER_OF_MASS_M, atol=1e-15)
    np.testing.assert_allclose(obj.features["top_center"], [0, 0, io.HEIGHT_M / 2])


@pytest.mark.parametrize("name", TOOLS)
def test_tools_are_closed_realistic_and_their_features_are_on_the_object(name):
    obj = make_object(name)
    assert obj.mesh.is_watertight
    assert np.all(obj.principal_inertia > 0)
    np.testing.assert_allclose(np.abs(np.linalg.det(obj.principal_axes)), 1.0, atol=1e-9)
    realistic_mass = {
        "pencil": (0.003, 0.010),
        "knife": (0.03, 0.15),
        "hammer": (0.4, 0.9),
        "screwdriver": (0.03, 0.15),
        "light_bulb": (0.015, 0.06),
        "cup": (0.1, 0.35),
        "mug": (0.25, 0.45),
    }[name]
    assert realistic_mass[0] <= obj.mass <= realistic_mass[1]
    lower, upper = obj.mesh.bounds
    for key, value in obj.features.items():
        if key.endswith(("_normal", "_axis", "_direction")) or key == "axis":
            assert np.linalg.norm(value) == pytest.approx(1.0)
        elif key.endswith("_region"):
            # Some surface of the object lies inside every region.
            assert obj.in_region(key, obj.mesh.sample(4000, seed=0)).any(), key
        else:
            points = np.atleast_2d(value)
            assert np.all(points >= lower - 1e-12) and np.all(points <= upper + 1e-12), key


@settings(deadline=None, max_examples=10)
@given(name=st.sampled_from(TOOLS), scale=st.floats(0.5, 2.0))
def test_scaling_every_dimension_scales_mass_and_inertia(name, scale):
    import inspect

    from workbench.geometry import tools

    defaults = {k: p.default for k, p in inspect.signature(getattr(tools, name)).parameters.items()}
    base = make_object(name)
    scaled = make_object(name, **{k: scale * v for k, v in defaults.items()})
    assert scaled.mass == pytest.approx(base.mass * scale**3, rel=1e-9)
    np.testing.assert_allclose(scaled.center_mass, base.center_mass * scale, atol=1e-12)
    np.testing.assert_allclose(
        scaled.inertia, base.inertia * scale**5, rtol=1e-7, atol=1e-15 * scale**5
    )
    for key, value in base.features.items():
        if key.endswith("_region"):
            continue  # hand-sized bands (e.g. 15-45 mm from a pencil's tip) do not scale with the tool
        expected = (
            value
            if key.endswith(("_normal", "_axis", "_direction")) or key == "axis"
            else value * scale
        )
        np.testing.assert_allclose(scaled.features[key], expected, atol=1e-12)


def test_tool_features_are_where_the_tasks_need_them():
    pencil = make_object("pencil")
    np.testing.assert_allclose(pencil.features["tip"], [0, 0, pencil.mesh.bounds[1, 2]])
    knife = make_object("knife")
    edge = knife.features["edge"]
    # The edge lies on the blade's surface, and the blade normal is orthogonal to it.
    assert (
        np.abs(knife.mesh.nearest.signed_distance(np.linspace(edge[0], edge[1], 5))).max() < 1e-12
    )
    assert abs(knife.features["blade_normal"] @ (edge[1] - edge[0])) < 1e-15
    hammer = make_object("hammer")
    face = hammer.features["head_face_center"]
    assert abs(hammer.mesh.nearest.signed_distance([face])[0]) < 1e-12
    assert (
        hammer.mesh.nearest.signed_distance([face + 1e-3 * hammer.features["head_face_normal"]])[0]
        < 0
    )
    # Most of a hammer's mass is in its head: the centre of mass is near the head.
    assert hammer.center_mass[2] > 0.8 * hammer.mesh.bounds[1, 2]
    screwdriver = make_object("screwdriver")
    np.testing.assert_allclose(screwdriver.features["tip"][2], screwdriver.mesh.bounds[1, 2])
    bulb = make_object("light_bulb")
    np.testing.assert_allclose(
        np.cross(bulb.features["thread_axis"], bulb.principal_axes[0]), 0.0, atol=1e-6
    )
    mug = make_object("mug")
    assert mug.center_mass[0] > 0  # the handle on +x pulls the centre of mass off the axis
    assert mug.in_region("thumb_region", [mug.features["handle_center"] + [0, 0, 0.03]]).all()
    with pytest.raises(ValueError, match="no region"):
        mug.in_region("edge", np.zeros(3))


def test_densities_are_physical():
    assert 300 <= DENSITY_KG_M3["cedar"] <= 600
    assert 7700 <= DENSITY_KG_M3["steel"] <= 8000
    pencil = make_object("pencil", core_diameter=0.0021)
    lighter = make_object("pencil", core_diameter=0.0010)
    assert pencil.mass > lighter.mass


def test_registry_builds_every_name_and_rejects_bad_arguments():
    assert set(TOOLS) | {
        "sphere",
        "box",
        "cylinder",
        "cone",
        "torus",
        "iobject",
        "superquadric",
    } == set(object_names())
    longer = make_object("pencil", length=0.19)
    assert longer.mesh.bounds[1, 2] == pytest.approx(0.19)
    with pytest.raises(ValueError, match="unknown object"):
        make_object("spoon")
    with pytest.raises(ValueError, match="no dimension"):
        make_object("pencil", radius=0.01)
    with pytest.raises(ValueError):
        make_object("mug", handle_top=0.2)
    with pytest.raises(ValueError):
        make_object("knife", blade_width=0.05)
