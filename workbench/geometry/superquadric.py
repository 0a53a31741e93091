"""Superellipsoids (superquadrics) with a pose: surface, inside-outside function, normals, meshes.

A superellipsoid centred in its model frame with semi-axes ``a1, a2, a3`` along
x, y, z and shape exponents ``beta1, beta2`` has the parametric surface
(paper 002, Eq. 1)::

    x(v, u) = (a1 cos^b1(v) cos^b2(u),  a2 cos^b1(v) sin^b2(u),  a3 sin^b1(v))

for ``-pi/2 <= v <= pi/2`` and ``-pi <= u <= pi``, where ``c^b`` is the signed
power ``sign(c) |c|^b``, and the inside-outside function (Eq. 2-3)::

    F(p) = ((x/a1)^(2/b2) + (y/a2)^(2/b2))^(b2/b1) + (z/a3)^(2/b1)

with ``F = 1`` on the surface, ``F < 1`` inside and ``F > 1`` outside. ``beta2``
shapes the cross-sections parallel to the xy-plane and ``beta1`` the profile
along z: ``beta1 = beta2 = 1`` is an ellipsoid, ``beta1 -> 0, beta2 = 1`` a
cylinder, both -> 0 a box. Exponents are restricted to ``(0, 2]`` (convex
shapes, for which ``F`` has a finite gradient everywhere but at the centre).

``F`` is homogeneous, ``F(s p) = s^(2/beta1) F(p)`` for ``s > 0``; this gives
the exact radial projection of any point onto the surface and makes the normal
direction constant along rays from the centre, which the functions below use.

The pose maps model coordinates to world coordinates, ``p_world = R p + t``,
with ``t = position`` and ``R`` the rotation of the scalar-last unit
quaternion ``quaternion`` (paper 002, Sec. 3.1).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import trimesh
from scipy.spatial.transform import Rotation
from scipy.special import beta as beta_function

__all__ = ["Superquadric"]

# Trigonometric values this close to zero are rounding errors of cos(pi/2),
# sin(pi) ...; they are set to zero before the signed powers, which would
# otherwise magnify them (1e-16 ** 0.1 = 0.025).
_TRIG_ZERO = 1e-12


def _signed_power(values: np.ndarray, exponent: float) -> np.ndarray:
    values = np.where(np.abs(values) < _TRIG_ZERO, 0.0, values)
    return np.sign(values) * np.abs(values) ** exponent


def _as_points(points: np.ndarray) -> np.ndarray:
    array = np.asarray(points, dtype=float)
    if array.ndim == 0 or array.shape[-1] != 3:
        raise ValueError(f"points must have shape (..., 3), got {array.shape}")
    return array


@dataclass(frozen=True, eq=False)
class Superquadric:
    """A superellipsoid with a pose (paper 002, Eq. 1-3).

    Parameters
    ----------
    semi_axes
        ``(a1, a2, a3)``, the extents along the model x, y, z axes, m; positive.
    beta1, beta2
        Shape exponents in ``(0, 2]``: ``beta1`` for the profile along z,
        ``beta2`` for the cross-sections parallel to the xy-plane.
    position
        ``(3,)`` position of the model origin in the world frame, m.
    quaternion
        ``(4,)`` orientation of the model frame, scalar last ``(x, y, z, w)``;
        normalised on construction.

    References
    ----------
    Paper 002 (Szynkiewicz), Sec. 3.1, Eq. 1-3.
    """

    semi_axes: np.ndarray
    beta1: float
    beta2: float
    position: np.ndarray = field(default_factory=lambda: np.zeros(3))
    quaternion: np.ndarray = field(default_factory=lambda: np.array([0.0, 0.0, 0.0, 1.0]))

    def __post_init__(self) -> None:
        axes = np.asarray(self.semi_axes, dtype=float)
        if axes.shape != (3,) or not np.all(np.isfinite(axes)) or np.any(axes <= 0):
            raise ValueError(f"semi_axes must be three positive lengths, got {self.semi_axes!r}")
        for name in ("beta1", "beta2"):
            value = float(getattr(self, name))
            if not 0.0 < value <= 2.0:
                raise ValueError(f"{name} must be in (0, 2], got {value!r}")
            object.__setattr__(self, name, value)
        position = np.asarray(self.position, dtype=float)
        if position.shape != (3,) or not np.all(np.isfinite(position)):
            raise ValueError(f"position must be three finite numbers, got {self.position!r}")
        quaternion = np.asarray(self.quaternion, dtype=float)
        norm = np.linalg.norm(quaternion) if quaternion.shape == (4,) else np.nan
        if not np.isfinite(norm) or norm == 0:
            raise ValueError(f"quaternion must be a non-zero (x, y, z, w), got {self.quaternion!r}")
        for name, value in (
            ("semi_axes", axes),
            ("position", position),
            ("quaternion", quaternion / norm),
        ):
            value.setflags(write=False)
            object.__setattr__(self, name, value)

    @property
    def rotation(self) -> Rotation:
        """Orientation of the model frame in the world frame."""
        return Rotation.from_quat(self.quaternion)

    @property
    def volume(self) -> float:
        """Enclosed volume, m^3: ``2 a1 a2 a3 b1 b2 B(b1/2 + 1, b1) B(b2/2, b2/2)``.

        References
        ----------
        Jaklič, Leonardis and Solina, *Segmentation and Recovery of
        Superquadrics*, Kluwer 2000, Sec. 2.5 (volume via the beta function).
        """
        a1, a2, a3 = self.semi_axes
        b1, b2 = self.beta1, self.beta2
        return float(
            2.0
            * a1
            * a2
            * a3
            * b1
            * b2
            * beta_function(b1 / 2 + 1, b1)
            * beta_function(b2 / 2, b2 / 2)
        )

    def to_model(self, points: np.ndarray) -> np.ndarray:
        """World points ``(..., 3)`` in model coordinates."""
        points = _as_points(points)
        flat = points.reshape(-1, 3) - self.position
        return self.rotation.inv().apply(flat).reshape(points.shape)

    def to_world(self, points: np.ndarray) -> np.ndarray:
        """Model points ``(..., 3)`` in world coordinates."""
        points = _as_points(points)
        return (self.rotation.apply(points.reshape(-1, 3)) + self.position).reshape(points.shape)

    def surface(self, v: np.ndarray | float, u: np.ndarray | float) -> np.ndarray:
        """Surface points for parameters ``(v, u)`` (Eq. 1), in the world frame.

        Parameters
        ----------
        v
            Latitude-like parameter in ``[-pi/2, pi/2]``.
        u
            Longitude-like parameter in ``[-pi, pi]``; broadcast against ``v``.

        Returns
        -------
        numpy.ndarray
            Shape ``broadcast(v, u).shape + (3,)``, m.
        """
        v, u = np.broadcast_arrays(np.asarray(v, dtype=float), np.asarray(u, dtype=float))
        return self.to_world(
            self._model_surface(np.cos(v) * np.cos(u), np.cos(v) * np.sin(u), np.sin(v))
        )

    def _model_surface(
        self, cos_v_cos_u: np.ndarray, cos_v_sin_u: np.ndarray, sin_v: np.ndarray
    ) -> np.ndarray:
        """Eq. 1 in the model frame from the direction cosines of ``(v, u)``."""
        cos_v = np.hypot(cos_v_cos_u, cos_v_sin_u)
        with np.errstate(invalid="ignore", divide="ignore"):
            cos_u = np.where(cos_v > 0, cos_v_cos_u / cos_v, 1.0)
            sin_u = np.where(cos_v > 0, cos_v_sin_u / cos_v, 0.0)
        ring = _signed_power(cos_v, self.beta1)
        return np.stack(
            [
                self.semi_axes[0] * ring * _signed_power(cos_u, self.beta2),
                self.semi_axes[1] * ring * _signed_power(sin_u, self.beta2),
                self.semi_axes[2] * _signed_power(sin_v, self.beta1),
            ],
            axis=-1,
        )

    def _model_inside_outside(self, local: np.ndarray) -> np.ndarray:
        """Eq. 3 on model-frame points, scaled so no power overflows for moderate points."""
        scaled = np.abs(local) / self.semi_axes
        largest = scaled.max(axis=-1)
        with np.errstate(invalid="ignore", divide="ignore", over="ignore"):
            unit = scaled / np.where(largest > 0, largest, 1.0)[..., None]
            ring = unit[..., 0] ** (2 / self.beta2) + unit[..., 1] ** (2 / self.beta2)
            on_unit = ring ** (self.beta2 / self.beta1) + unit[..., 2] ** (2 / self.beta1)
            return np.where(largest == 0, 0.0, largest ** (2 / self.beta1) * on_unit)

    def inside_outside(self, points: np.ndarray) -> np.ndarray:
        """Inside-outside function ``F(p)`` (Eq. 3) of world points.

        Parameters
        ----------
        points
            ``(..., 3)`` world points, m.

        Returns
        -------
        numpy.ndarray
            Shape ``points.shape[:-1]``: 1 on the surface, < 1 inside, > 1
            outside, 0 at the centre; NaN where a point is not finite.
        """
        return self._model_inside_outside(self.to_model(points))

    def _model_project(self, local: np.ndarray) -> np.ndarray:
        with np.errstate(invalid="ignore", divide="ignore"):
            scale = self._model_inside_outside(local) ** (-self.beta1 / 2)
            projected = local * scale[..., None]
        projected[~np.isfinite(scale)] = np.nan
        return projected

    def project(self, points: np.ndarray) -> np.ndarray:
        """Project world points radially (along the ray from the centre) onto the surface.

        Parameters
        ----------
        points
            ``(..., 3)`` world points, m.

        Returns
        -------
        numpy.ndarray
            Same shape; the points ``c + s (p - c)``, ``s > 0``, with ``F = 1``,
            where ``c`` is :attr:`position`. NaN for the centre itself.
        """
        return self.to_world(self._model_project(self.to_model(points)))

    def _model_normals(self, local: np.ndarray) -> np.ndarray:
        on_surface = self._model_project(local)
        scaled = on_surface / self.semi_axes
        magnitude = np.abs(scaled)
        ring = magnitude[..., 0] ** (2 / self.beta2) + magnitude[..., 1] ** (2 / self.beta2)
        with np.errstate(invalid="ignore", divide="ignore"):
            ring_factor = np.where(ring > 0, ring ** (self.beta2 / self.beta1 - 1), 0.0)
        gradient = np.empty_like(on_surface)
        for axis in (0, 1):
            gradient[..., axis] = ring_factor * magnitude[..., axis] ** (2 / self.beta2 - 1)
        gradient[..., 2] = magnitude[..., 2] ** (2 / self.beta1 - 1)
        gradient *= np.sign(scaled) / self.semi_axes
        with np.errstate(invalid="ignore", divide="ignore"):
            return gradient / np.linalg.norm(gradient, axis=-1, keepdims=True)

    def normals(self, points: np.ndarray) -> np.ndarray:
        """Outward unit normals: the normalised gradient of ``F`` (Eq. 3).

        The direction of ``grad F`` is constant along rays from the centre, so
        for a point off the surface this is the normal at its radial
        projection (:meth:`project`).

        Parameters
        ----------
        points
            ``(..., 3)`` world points, m.

        Returns
        -------
        numpy.ndarray
            Same shape, unit vectors in the world frame; NaN at the centre.
        """
        return self.rotation.apply(
            self._model_normals(self.to_model(points)).reshape(-1, 3)
        ).reshape(np.shape(points))

    def mesh(self, n_v: int = 48, n_u: int = 96) -> trimesh.Trimesh:
        """Watertight triangle mesh of the surface in the world frame.

        Vertices are Eq. 1 evaluated on a regular ``(v, u)`` grid (``n_v``
        latitudes including both poles, ``n_u`` longitudes), which puts
        vertices densely along the rounded edges of box-like shapes.

        Parameters
        ----------
        n_v, n_u
            Grid size; at least 3 and 4.

        Returns
        -------
        trimesh.Trimesh
        """
        if n_v < 3 or n_u < 4:
            raise ValueError(f"need n_v >= 3 and n_u >= 4, got {n_v}, {n_u}")
        sphere = trimesh.creation.uv_sphere(radius=1.0, count=[n_v, n_u])
        direction = sphere.vertices
        local = self._model_surface(direction[:, 0], direction[:, 1], direction[:, 2])
        return trimesh.Trimesh(vertices=self.to_world(local), faces=sphere.faces, process=True)

    def sample_surface(
        self,
        n: int,
        seed: int | np.random.Generator | None = None,
        mesh_resolution: tuple[int, int] = (64, 128),
    ) -> tuple[np.ndarray, np.ndarray]:
        """Draw roughly area-uniform points on the surface, with their normals.

        Points are drawn uniformly by area on :meth:`mesh` and then projected
        radially onto the exact surface, so every returned point has
        ``F = 1`` to rounding.

        Parameters
        ----------
        n
            Number of points (0 gives empty arrays).
        seed
            Seed or generator for the draw.
        mesh_resolution
            ``(n_v, n_u)`` of the mesh the points are drawn on.

        Returns
        -------
        points : numpy.ndarray
            ``(n, 3)`` world points, m.
        normals : numpy.ndarray
            ``(n, 3)`` outward unit normals.
        """
        if n < 0:
            raise ValueError(f"n must be non-negative, got {n}")
        if n == 0:
            return np.empty((0, 3)), np.empty((0, 3))
        rng = np.random.default_rng(seed)
        drawn, _ = trimesh.sample.sample_surface(self.mesh(*mesh_resolution), n, seed=rng)
        local = self._model_project(self.to_model(np.asarray(drawn)))
        return self.to_world(local), self.rotation.apply(self._model_normals(local))
