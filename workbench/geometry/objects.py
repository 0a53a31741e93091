"""The object registry: every object a study can name, built with given dimensions.

``make_object(name, **dims)`` builds the primitive test objects of paper 003
(Sec. 5.4: sphere, box, cylinder, torus, cone), a superquadric (paper 002), the
iObject (paper 004) and the tools of :mod:`workbench.geometry.tools`. Primitive
objects are homogeneous with ``density`` (default :data:`DEFAULT_DENSITY_KG_M3`,
a solid plastic close to water) and carry the mesh frames of
:mod:`workbench.geometry.primitives`.
"""

from __future__ import annotations

import inspect
from collections.abc import Callable

import numpy as np

from workbench.geometry import iobject as iobject_geometry
from workbench.geometry import tools
from workbench.geometry.primitives import (
    box_mesh,
    cone_mesh,
    cylinder_mesh,
    sphere_mesh,
    torus_mesh,
)
from workbench.geometry.rigid_object import Part, RigidObject
from workbench.geometry.superquadric import Superquadric

__all__ = ["DEFAULT_DENSITY_KG_M3", "make_object", "object_names"]

#: Density of the primitive objects unless given, kg/m^3.
DEFAULT_DENSITY_KG_M3: float = 1000.0

_AXIS = {"axis": [0.0, 0.0, 1.0]}


def sphere(radius: float = 0.04, density: float = DEFAULT_DENSITY_KG_M3) -> RigidObject:
    """Solid sphere centred on the origin."""
    return RigidObject.from_parts("sphere", [Part("sphere", sphere_mesh(radius), density)])


def box(
    extents: tuple[float, float, float] = (0.06, 0.06, 0.10), density: float = DEFAULT_DENSITY_KG_M3
) -> RigidObject:
    """Solid box centred on the origin, edges along the axes."""
    return RigidObject.from_parts("box", [Part("box", box_mesh(np.asarray(extents)), density)])


def cylinder(
    radius: float = 0.035, height: float = 0.12, density: float = DEFAULT_DENSITY_KG_M3
) -> RigidObject:
    """Solid cylinder (64-gon prism) centred on the origin; feature ``axis`` (+z)."""
    return RigidObject.from_parts(
        "cylinder", [Part("cylinder", cylinder_mesh(radius, height), density)], _AXIS
    )


def cone(
    radius: float = 0.04, height: float = 0.10, density: float = DEFAULT_DENSITY_KG_M3
) -> RigidObject:
    """Solid cone, base centre at the origin; features ``axis`` (+z, towards the apex) and ``apex``."""
    features = {**_AXIS, "apex": [0.0, 0.0, height]}
    return RigidObject.from_parts(
        "cone", [Part("cone", cone_mesh(radius, height), density)], features
    )


def torus(
    major_radius: float = 0.05, minor_radius: float = 0.015, density: float = DEFAULT_DENSITY_KG_M3
) -> RigidObject:
    """Solid torus around the z axis centred on the origin; feature ``axis`` (+z)."""
    mesh = torus_mesh(major_radius, minor_radius)
    return RigidObject.from_parts("torus", [Part("torus", mesh, density)], _AXIS)


def superquadric(
    semi_axes: tuple[float, float, float] = (0.03, 0.03, 0.06),
    beta1: float = 0.5,
    beta2: float = 1.0,
    density: float = DEFAULT_DENSITY_KG_M3,
) -> RigidObject:
    """Solid superellipsoid (paper 002, Eq. 1) centred on the origin; see :class:`Superquadric`."""
    mesh = Superquadric(np.asarray(semi_axes, dtype=float), beta1, beta2).mesh()
    return RigidObject.from_parts("superquadric", [Part("superquadric", mesh, density)])


def iobject() -> RigidObject:
    """The iObject (paper 004) as a homogeneous prism of mass 0.33 kg, frame of :mod:`~workbench.geometry.iobject`.

    Features: ``axis`` (+z), ``top_center``, ``base_center``.
    """
    mesh = iobject_geometry.iobject_mesh()
    half = iobject_geometry.HEIGHT_M / 2
    return RigidObject.from_parts(
        "iobject",
        [Part("shell", mesh, iobject_geometry.MASS_KG / mesh.volume)],
        {**_AXIS, "top_center": [0.0, 0.0, half], "base_center": [0.0, 0.0, -half]},
    )


_BUILDERS: dict[str, Callable[..., RigidObject]] = {
    "sphere": sphere,
    "box": box,
    "cylinder": cylinder,
    "cone": cone,
    "torus": torus,
    "superquadric": superquadric,
    "iobject": iobject,
    "pencil": tools.pencil,
    "knife": tools.knife,
    "hammer": tools.hammer,
    "screwdriver": tools.screwdriver,
    "light_bulb": tools.light_bulb,
    "cup": tools.cup,
    "mug": tools.mug,
}


def object_names() -> list[str]:
    """Names :func:`make_object` accepts."""
    return sorted(_BUILDERS)


def make_object(name: str, **dims: float) -> RigidObject:
    """Build a named object.

    Parameters
    ----------
    name
        One of :func:`object_names`.
    **dims
        Dimensions (m) and densities (kg/m^3) accepted by that object's
        builder; unspecified ones take the builder's defaults.

    Returns
    -------
    RigidObject

    Raises
    ------
    ValueError
        For an unknown name, an unknown keyword or an invalid dimension.
    """
    if name not in _BUILDERS:
        raise ValueError(f"unknown object {name!r}; known: {object_names()}")
    builder = _BUILDERS[name]
    parameters = inspect.signature(builder).parameters
    unknown = sorted(set(dims) - set(parameters))
    if unknown:
        raise ValueError(
            f"object {name!r} has no dimension(s) {unknown}; it accepts {list(parameters)}"
        )
    return builder(**dims)
