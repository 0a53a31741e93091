"""Rigid objects: a mesh with mass properties and named task features.

A :class:`RigidObject` is assembled from :class:`Part` meshes, each with its own
density; the parts touch but do not overlap, so the mass, centre of mass and
inertia tensor are the sums of the parts' (the inertia moved to the common
centre of mass with the parallel-axis theorem, by trimesh). Principal moments
and axes come from :func:`trimesh.inertia.principal_axis`.

Features are named arrays in the object frame used by the task studies:

* points ``(3,)`` (e.g. ``tip``, ``head_face_center``),
* unit directions ``(3,)`` (names ending in ``_normal``, ``_axis``,
  ``_direction``, or ``axis``),
* segments ``(2, 3)`` (``edge``: its two end points),
* regions ``(2, 3)`` (names ending in ``_region``: the lower and upper
  corners of an axis-aligned box; a surface point is in the region when it
  lies in the closed box), e.g. ``thumb_region``, where a thumb may be placed.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from types import MappingProxyType

import numpy as np
import trimesh

__all__ = ["Part", "RigidObject"]


@dataclass(frozen=True, eq=False)
class Part:
    """A homogeneous part of an object.

    Parameters
    ----------
    name
        What the part is (``"blade"``, ``"handle"`` ...).
    mesh
        Closed mesh in the object frame, m.
    density
        kg/m^3.
    """

    name: str
    mesh: trimesh.Trimesh
    density: float

    def __post_init__(self) -> None:
        if not np.isfinite(self.density) or self.density <= 0:
            raise ValueError(f"part {self.name!r}: density must be positive, got {self.density!r}")
        if not self.mesh.is_watertight or self.mesh.volume <= 0:
            raise ValueError(f"part {self.name!r}: mesh must be closed with positive volume")

    @property
    def mass(self) -> float:
        """kg."""
        return float(self.density * self.mesh.volume)


def _frozen(array: np.ndarray) -> np.ndarray:
    array = np.array(array, dtype=float)
    array.setflags(write=False)
    return array


@dataclass(frozen=True, eq=False)
class RigidObject:
    """An object's shape, mass properties and task features, in its object frame.

    Build one with :meth:`from_parts`; the attributes follow from the parts.

    Attributes
    ----------
    name
        Object name (``"pencil"`` ...).
    mesh
        All parts' surfaces in one mesh, m.
    mass
        kg.
    center_mass
        ``(3,)`` centre of mass, m.
    inertia
        ``(3, 3)`` inertia tensor about the centre of mass, object axes, kg m^2.
    principal_inertia
        ``(3,)`` principal moments, kg m^2.
    principal_axes
        ``(3, 3)``; row ``i`` is the unit axis of ``principal_inertia[i]``.
    features
        Named feature arrays (module docstring), read-only.
    parts
        Names of the parts, in assembly order.
    """

    name: str
    mesh: trimesh.Trimesh
    mass: float
    center_mass: np.ndarray
    inertia: np.ndarray
    principal_inertia: np.ndarray
    principal_axes: np.ndarray
    features: Mapping[str, np.ndarray] = field(default_factory=dict)
    parts: tuple[str, ...] = ()

    @classmethod
    def from_parts(
        cls, name: str, parts: Sequence[Part], features: Mapping[str, np.ndarray] | None = None
    ) -> RigidObject:
        """Assemble an object from touching, non-overlapping parts.

        Parameters
        ----------
        name
            Object name.
        parts
            At least one :class:`Part`.
        features
            Named arrays in the object frame (module docstring); directions
            are normalised, regions must have lower <= upper corners.

        Returns
        -------
        RigidObject
        """
        if not parts:
            raise ValueError(f"object {name!r} needs at least one part")
        masses = np.array([part.mass for part in parts])
        centers = np.array([part.mesh.center_mass for part in parts])
        mass = float(masses.sum())
        center = masses @ centers / mass
        at_center = np.eye(4)
        at_center[:3, 3] = center
        inertia = np.zeros((3, 3))
        for part in parts:
            scaled = part.mesh.copy()
            scaled.density = part.density
            inertia += scaled.moment_inertia_frame(at_center)
        inertia = (inertia + inertia.T) / 2
        components, vectors = trimesh.inertia.principal_axis(inertia)
        checked = {
            key: _frozen(value)
            for key, value in cls._checked_features(name, features or {}).items()
        }
        return cls(
            name=name,
            mesh=trimesh.util.concatenate([part.mesh for part in parts]),
            mass=mass,
            center_mass=_frozen(center),
            inertia=_frozen(inertia),
            principal_inertia=_frozen(components),
            principal_axes=_frozen(vectors),
            features=MappingProxyType(checked),
            parts=tuple(part.name for part in parts),
        )

    @staticmethod
    def _checked_features(name: str, features: Mapping[str, np.ndarray]) -> dict[str, np.ndarray]:
        checked = {}
        for key, value in features.items():
            array = np.asarray(value, dtype=float)
            if not np.all(np.isfinite(array)) or array.shape not in ((3,), (2, 3)):
                raise ValueError(
                    f"object {name!r}: feature {key!r} must be finite (3,) or (2, 3), got {array.shape}"
                )
            if key.endswith(("_normal", "_axis", "_direction")) or key == "axis":
                length = np.linalg.norm(array)
                if array.shape != (3,) or length == 0:
                    raise ValueError(
                        f"object {name!r}: direction feature {key!r} must be a non-zero (3,) vector"
                    )
                array = array / length
            if key.endswith("_region") and (array.shape != (2, 3) or np.any(array[0] > array[1])):
                raise ValueError(
                    f"object {name!r}: region {key!r} must be (2, 3) with lower <= upper corner"
                )
            checked[key] = array
        return checked

    @property
    def max_radius(self) -> float:
        """Largest distance from the centre of mass to the surface, m (the default torque scale is its inverse)."""
        return float(np.linalg.norm(self.mesh.vertices - self.center_mass, axis=1).max())

    def in_region(self, region: str, points: np.ndarray) -> np.ndarray:
        """Whether points lie in a named region feature.

        Parameters
        ----------
        region
            Name of a ``*_region`` feature.
        points
            ``(..., 3)`` points in the object frame, m.

        Returns
        -------
        numpy.ndarray
            Boolean, shape ``points.shape[:-1]``; NaN points are outside.
        """
        if not region.endswith("_region") or region not in self.features:
            regions = sorted(k for k in self.features if k.endswith("_region"))
            raise ValueError(f"object {self.name!r} has no region {region!r}; regions: {regions}")
        lower, upper = self.features[region]
        points = np.asarray(points, dtype=float)
        return np.all((points >= lower) & (points <= upper), axis=-1)
