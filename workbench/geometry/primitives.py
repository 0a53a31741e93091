"""Closed triangle meshes of the primitive shapes objects are built from.

Every function returns a watertight :class:`trimesh.Trimesh` in SI units (m)
with ``z`` as the axis of symmetry. Sphere, box, cylinder, tube, torus and hollow
sphere are centred on the origin; the cone has its base centre at the origin
and its apex at ``(0, 0, height)``; a revolved profile keeps the heights it is
given. Round shapes are polyhedra: a cylinder of ``sections`` sides has the
volume ``sections / 2 * r^2 * sin(2 pi / sections) * h``, which approaches
``pi r^2 h`` as ``sections`` grows.
"""

from __future__ import annotations

import numpy as np
import trimesh

__all__ = [
    "box_mesh",
    "cone_mesh",
    "cylinder_mesh",
    "hollow_sphere_mesh",
    "revolved_mesh",
    "sphere_mesh",
    "torus_mesh",
    "tube_mesh",
]


def _positive(**lengths: float) -> None:
    for name, value in lengths.items():
        if not np.isfinite(value) or value <= 0:
            raise ValueError(f"{name} must be a positive length, got {value!r}")


def _sections(sections: int, minimum: int = 3) -> int:
    if int(sections) != sections or sections < minimum:
        raise ValueError(f"sections must be an integer >= {minimum}, got {sections!r}")
    return int(sections)


def sphere_mesh(radius: float, subdivisions: int = 4) -> trimesh.Trimesh:
    """Icosphere of the given radius centred on the origin.

    Parameters
    ----------
    radius
        m.
    subdivisions
        Icosahedron subdivisions (4: 2562 vertices, volume 0.2 % below the sphere's).
    """
    _positive(radius=radius)
    return trimesh.creation.icosphere(subdivisions=subdivisions, radius=radius)


def box_mesh(extents: np.ndarray) -> trimesh.Trimesh:
    """Box with edge lengths ``extents = (lx, ly, lz)`` centred on the origin."""
    extents = np.asarray(extents, dtype=float)
    if extents.shape != (3,):
        raise ValueError(f"extents must be three lengths, got {extents!r}")
    _positive(**{f"extents[{i}]": float(e) for i, e in enumerate(extents)})
    return trimesh.creation.box(extents=extents)


def cylinder_mesh(radius: float, height: float, sections: int = 64) -> trimesh.Trimesh:
    """Prism over a regular ``sections``-gon of circumradius ``radius``, centred, axis z.

    The first polygon vertex lies on +x (``sections = 6`` is a hexagonal pencil,
    ``sections = 10`` the iObject).
    """
    _positive(radius=radius, height=height)
    return trimesh.creation.cylinder(radius=radius, height=height, sections=_sections(sections))


def cone_mesh(radius: float, height: float, sections: int = 64) -> trimesh.Trimesh:
    """Cone over a regular ``sections``-gon, base centre at the origin, apex at ``(0, 0, height)``."""
    _positive(radius=radius, height=height)
    return trimesh.creation.cone(radius=radius, height=height, sections=_sections(sections))


def torus_mesh(
    major_radius: float, minor_radius: float, major_sections: int = 64, minor_sections: int = 32
) -> trimesh.Trimesh:
    """Torus around the z axis centred on the origin; requires ``minor_radius < major_radius``."""
    _positive(major_radius=major_radius, minor_radius=minor_radius)
    if minor_radius >= major_radius:
        raise ValueError(
            f"minor_radius ({minor_radius}) must be smaller than major_radius ({major_radius})"
        )
    return trimesh.creation.torus(
        major_radius=major_radius,
        minor_radius=minor_radius,
        major_sections=_sections(major_sections),
        minor_sections=_sections(minor_sections),
    )


def tube_mesh(
    inner_radius: float, outer_radius: float, height: float, sections: int = 64
) -> trimesh.Trimesh:
    """Thick-walled tube (annulus extruded along z), centred on the origin."""
    _positive(inner_radius=inner_radius, outer_radius=outer_radius, height=height)
    if inner_radius >= outer_radius:
        raise ValueError(
            f"inner_radius ({inner_radius}) must be smaller than outer_radius ({outer_radius})"
        )
    return trimesh.creation.annulus(
        r_min=inner_radius, r_max=outer_radius, height=height, sections=_sections(sections)
    )


def revolved_mesh(profile_rz: np.ndarray, sections: int = 64) -> trimesh.Trimesh:
    """Solid of revolution of a closed profile about the z axis.

    Parameters
    ----------
    profile_rz
        ``(n, 2)`` polyline of ``(r, z)`` points, ``r >= 0``, starting and
        ending on the axis (``r = 0``), traversed so that the enclosed region
        lies to its left in the (r, z) half-plane (e.g. outward along the
        base, up the outside, back down the inside of a cup).
    sections
        Number of angular sections.
    """
    profile = np.asarray(profile_rz, dtype=float)
    if profile.ndim != 2 or profile.shape[1] != 2 or len(profile) < 3:
        raise ValueError(f"profile_rz must be (n >= 3, 2), got {profile.shape}")
    if np.any(profile[:, 0] < 0) or profile[0, 0] != 0 or profile[-1, 0] != 0:
        raise ValueError("profile_rz must have r >= 0 and start and end on the axis (r = 0)")
    mesh = trimesh.creation.revolve(profile, sections=_sections(sections))
    if mesh.volume <= 0:
        raise ValueError(
            "profile_rz is traversed the wrong way round (the solid has negative volume)"
        )
    return mesh


def hollow_sphere_mesh(radius: float, thickness: float, subdivisions: int = 4) -> trimesh.Trimesh:
    """Spherical shell: outer sphere ``radius`` and an inward-facing inner sphere ``radius - thickness``.

    The two surfaces together bound the shell, so the mesh's volume and mass
    properties are the shell's.
    """
    _positive(radius=radius, thickness=thickness)
    if thickness >= radius:
        raise ValueError(f"thickness ({thickness}) must be smaller than radius ({radius})")
    inner = sphere_mesh(radius - thickness, subdivisions)
    inner.invert()
    return trimesh.util.concatenate([sphere_mesh(radius, subdivisions), inner])
