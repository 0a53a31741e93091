"""The iObject decagonal shell: layout geometry, shell mapping and mesh."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from workbench.geometry import iobject as io


def test_decagon_dimensions_follow_from_the_face_width():
    assert io.FACE_WIDTH_M == pytest.approx(0.020)
    assert io.CIRCUMFERENCE_M == pytest.approx(0.200)
    # A face is a chord of the circumcircle, tangent to the incircle.
    assert 2 * io.CIRCUMRADIUS_M * np.sin(np.pi / 10) == pytest.approx(io.FACE_WIDTH_M)
    assert io.CIRCUMRADIUS_M**2 - io.APOTHEM_M**2 == pytest.approx((io.FACE_WIDTH_M / 2) ** 2)
    assert io.APOTHEM_M == pytest.approx(0.030777, abs=1e-6)


def test_layout_has_220_tactels_on_an_11_by_20_grid():
    layout = io.iobject_layout()
    assert layout.n_tactels == 220
    assert layout.grid_shape == (11, 20)
    assert layout.wrap_u_m == pytest.approx(io.CIRCUMFERENCE_M)
    grid = layout.to_grid(np.arange(220.0))
    assert not np.isnan(grid).any()
    assert layout.tactels[:2] == ["t_0_0", "t_0_1"] and layout.tactels[-1] == "t_10_19"


def test_tactels_lie_on_their_faces_with_unit_inward_normals():
    layout = io.iobject_layout()
    points, normals, faces = layout.positions(), layout.normals(), layout.table["face"].to_numpy()
    np.testing.assert_allclose(np.linalg.norm(normals, axis=1), 1.0, atol=1e-15)
    np.testing.assert_array_equal(faces, layout.table["col"].to_numpy() // 2)
    np.testing.assert_allclose(normals, io.face_normals()[faces], atol=0)
    # Each tactel is on its face's plane: the inward normal reaches the axis after one apothem.
    np.testing.assert_allclose(-np.einsum("ij,ij->i", points, normals), io.APOTHEM_M, rtol=1e-12)
    # Inward: stepping along the normal moves towards the axis.
    radial = np.linalg.norm(points[:, :2], axis=1)
    assert np.all(np.linalg.norm((points + 1e-3 * normals)[:, :2], axis=1) < radial)
    # Within the face's width, and two columns per face at +-5 mm from the face centre.
    centres = -io.APOTHEM_M * io.face_normals()[faces]
    offsets = np.linalg.norm((points - centres)[:, :2], axis=1)
    np.testing.assert_allclose(offsets, io.TACTEL_PITCH_M / 2, rtol=1e-9)


def test_rows_are_centred_on_the_sheet_and_the_origin_is_the_centre_of_mass():
    layout = io.iobject_layout()
    z = layout.positions()[:, 2]
    np.testing.assert_allclose(
        np.unique(np.round(z, 12)), np.round(np.linspace(-0.05, 0.05, 11), 12)
    )
    v = layout.table["v_m"].to_numpy()
    assert v.min() == pytest.approx(0.0075) and v.max() == pytest.approx(io.HEIGHT_M - 0.0075)
    np.testing.assert_allclose(layout.positions().mean(axis=0), io.CENTER_OF_MASS_M, atol=1e-15)


def test_areas_sum_to_the_sensed_shell_area():
    layout = io.iobject_layout()
    sensed = io.CIRCUMFERENCE_M * io.N_ROWS * io.TACTEL_PITCH_M
    assert layout.table["area_m2"].sum() == pytest.approx(sensed, rel=1e-12)
    assert sensed <= io.CIRCUMFERENCE_M * io.HEIGHT_M
    # The sensed area is the lateral shell area minus the 2.5 mm borders.
    lateral = io.iobject_mesh().area - 2 * 10 * io.APOTHEM_M * io.FACE_WIDTH_M / 2
    assert sensed == pytest.approx(lateral - 2 * 0.0025 * io.CIRCUMFERENCE_M, rel=1e-12)


def test_shell_point_reproduces_the_layout():
    layout = io.iobject_layout()
    points, normals = io.shell_point(layout.table["u_m"], layout.table["v_m"])
    np.testing.assert_allclose(points, layout.positions(), atol=1e-15)
    np.testing.assert_allclose(normals, layout.normals(), atol=0)


@settings(deadline=None, max_examples=50)
@given(u=st.floats(-1.0, 1.0), v=st.floats(0.0, io.HEIGHT_M), turns=st.integers(-5, 5))
def test_shell_point_wraps_and_stays_on_the_shell(u, v, turns):
    point, normal = io.shell_point(u, v)
    wrapped, wrapped_normal = io.shell_point(u + turns * io.CIRCUMFERENCE_M, v)
    np.testing.assert_allclose(wrapped, point, atol=1e-12)
    assert point.shape == (3,)
    assert -point @ normal == pytest.approx(io.APOTHEM_M, rel=1e-9)
    assert io.APOTHEM_M - 1e-12 <= np.linalg.norm(point[:2]) <= io.CIRCUMRADIUS_M + 1e-12
    assert point[2] == pytest.approx(v - io.HEIGHT_M / 2)
    if np.all(np.isfinite(wrapped_normal)) and not np.allclose(wrapped_normal, normal):
        # Only at a vertical edge may rounding put the wrapped point on the neighbouring face.
        assert np.linalg.norm(point[:2]) == pytest.approx(io.CIRCUMRADIUS_M, rel=1e-9)


@settings(deadline=None, max_examples=50)
@given(u=st.floats(-1.0, 1.0), v=st.floats(0.0, io.HEIGHT_M), lift=st.floats(0.0, 0.01))
def test_shell_uv_inverts_shell_point_and_projects_along_the_normal(u, v, lift):
    point, normal = io.shell_point(u, v)
    # A point lifted off the shell (outwards, like a fingertip marker) maps to its foot on the face.
    back_u, back_v = io.shell_uv(point - lift * normal)
    assert back_v == pytest.approx(v, abs=1e-12)
    # Compare on the circle so that u = 0 and u = 0.2 agree.
    gap = abs(back_u - np.mod(u, io.CIRCUMFERENCE_M))
    assert min(gap, io.CIRCUMFERENCE_M - gap) < 1e-9


def test_shell_uv_of_the_layout_and_degenerate_points():
    layout = io.iobject_layout()
    u, v = io.shell_uv(layout.positions())
    np.testing.assert_allclose(u, layout.table["u_m"], atol=1e-12)
    np.testing.assert_allclose(v, layout.table["v_m"], atol=1e-15)
    u, v = io.shell_uv(np.array([[0.0, 0.0, 0.01], [np.nan, 0.0, 0.0]]))
    assert np.isnan(u).all() and np.isnan(v).all()
    with pytest.raises(ValueError):
        io.shell_uv(np.zeros(2))


def test_shell_point_is_continuous_across_the_seam_and_arc_length_preserving():
    eps = 1e-9
    before, _ = io.shell_point(io.CIRCUMFERENCE_M - eps, 0.05)
    after, _ = io.shell_point(eps, 0.05)
    # The seam is a vertical edge where the faces turn by 36 degrees: the chord is 2 eps cos(18 deg).
    assert np.linalg.norm(before - after) == pytest.approx(2 * eps * np.cos(np.pi / 10), rel=1e-5)
    u = np.linspace(0, io.CIRCUMFERENCE_M, 2001)
    path, _ = io.shell_point(u, 0.0)
    assert np.linalg.norm(np.diff(path, axis=0), axis=1).sum() == pytest.approx(
        io.CIRCUMFERENCE_M, rel=1e-12
    )
    vertex, _ = io.shell_point(0.0, 0.0)
    np.testing.assert_allclose(vertex, [io.CIRCUMRADIUS_M, 0.0, -io.HEIGHT_M / 2], atol=1e-15)


def test_shell_point_outside_the_sheet_is_nan_and_broadcasts():
    points, normals = io.shell_point(np.array([0.01, np.nan, 0.02]), np.array([[-0.001], [0.05]]))
    assert points.shape == normals.shape == (2, 3, 3)
    assert np.isnan(points[0]).all() and np.isnan(points[1, 1]).all()
    assert np.isfinite(points[1, [0, 2]]).all()


def test_mesh_is_the_closed_decagonal_prism():
    mesh = io.iobject_mesh()
    assert mesh.is_watertight and mesh.is_winding_consistent
    assert mesh.volume == pytest.approx(
        io.CIRCUMFERENCE_M * io.APOTHEM_M / 2 * io.HEIGHT_M, rel=1e-12
    )
    np.testing.assert_allclose(mesh.center_mass, io.CENTER_OF_MASS_M, atol=1e-15)
    layout = io.iobject_layout()
    distance = np.abs(mesh.nearest.signed_distance(layout.positions()))
    assert distance.max() < 1e-12
