"""Everyday tools of the task studies, assembled from primitives with realistic SI dimensions.

The task-oriented grasping papers use a pencil (writing), a knife (cutting,
butter spreading), a hammer (striking) and a screwdriver (paper 000), a light
bulb, a hammer and a cup (paper 001), and a mug among the everyday objects of
paper 003. The papers give no dimensions; the defaults below are those of
common household items, and every dimension is a keyword argument.

Conventions, shared by all builders: ``z`` is the long (or symmetry) axis;
the origin is the end a hand holds or the base the object stands on, as each
builder says; parts touch but do not overlap (see
:mod:`workbench.geometry.rigid_object`), and densities come from
:data:`DENSITY_KG_M3`. Each builder returns a :class:`RigidObject` whose
features name what the task studies need (tips, edges, faces, axes and a
``thumb_region`` where a thumb may be placed).

With the default dimensions the masses come out at about: pencil 4 g, knife
62 g, hammer 0.60 kg, screwdriver 67 g, light bulb 22 g, cup 0.19 kg and mug
0.34 kg (``tests/test_geometry_objects.py`` keeps them in realistic ranges).
"""

from __future__ import annotations

from collections.abc import Mapping
from types import MappingProxyType

import numpy as np
import trimesh

from workbench.geometry.primitives import (
    box_mesh,
    cone_mesh,
    cylinder_mesh,
    hollow_sphere_mesh,
    revolved_mesh,
    tube_mesh,
)
from workbench.geometry.rigid_object import Part, RigidObject

__all__ = [
    "DENSITY_KG_M3",
    "cup",
    "hammer",
    "knife",
    "light_bulb",
    "mug",
    "pencil",
    "screwdriver",
]

#: Densities of the materials the tools are made of, kg/m^3 (handbook values), read-only.
DENSITY_KG_M3: Mapping[str, float] = MappingProxyType(
    {
        "cedar": 450.0,  # incense cedar, pencil wood
        "pencil_lead": 2100.0,  # graphite-clay core
        "steel": 7850.0,  # blades, hammer heads, screwdriver shafts
        "polypropylene": 905.0,  # knife and screwdriver handles
        "hickory": 830.0,  # hammer handles
        "glass": 2500.0,  # soda-lime glass: bulb globe and insulator
        "aluminium": 2700.0,  # lamp base shell
        "porcelain": 2400.0,  # cup
        "stoneware": 2300.0,  # mug
    }
)


def _moved(mesh: trimesh.Trimesh, z: float) -> trimesh.Trimesh:
    """The mesh shifted by ``z`` along the axis."""
    return mesh.apply_translation([0.0, 0.0, z])


def _slab(lower: tuple[float, float, float], upper: tuple[float, float, float]) -> trimesh.Trimesh:
    """Axis-aligned box between two corners."""
    lower_a, upper_a = np.asarray(lower, dtype=float), np.asarray(upper, dtype=float)
    return box_mesh(upper_a - lower_a).apply_translation((lower_a + upper_a) / 2)


def _check(condition: bool, message: str) -> None:
    if not condition:
        raise ValueError(message)


def pencil(
    length: float = 0.175,
    across_flats: float = 0.0074,
    tip_length: float = 0.018,
    core_diameter: float = 0.002,
) -> RigidObject:
    """A sharpened hexagonal wooden pencil.

    Body: hexagonal prism (circumradius ``across_flats / sqrt(3)``) from
    ``z = 0`` (the back end) to ``length - tip_length``; tip: hexagonal cone
    up to the point at ``z = length``. The graphite core is not meshed: the
    wood's density is raised to the area-weighted mean of cedar and core.

    Parameters
    ----------
    length, across_flats, tip_length, core_diameter
        m; a standard pencil is 175-190 mm long and 7-7.5 mm across flats.

    Returns
    -------
    RigidObject
        Features: ``tip`` (the point), ``axis`` (+z, back to tip),
        ``thumb_region`` (the grip band 15-45 mm from the tip).
    """
    _check(length > 0.045, "a pencil must be longer than its 45 mm grip band")
    _check(0 < tip_length < length, "tip_length must be in (0, length)")
    radius = across_flats / np.sqrt(3.0)
    hex_area = 1.5 * np.sqrt(3.0) * radius**2
    core_area = np.pi * core_diameter**2 / 4
    _check(0 < core_area < hex_area, "core_diameter must be positive and fit inside the hexagon")
    density = (
        DENSITY_KG_M3["cedar"] * (hex_area - core_area) + DENSITY_KG_M3["pencil_lead"] * core_area
    ) / hex_area
    body_length = length - tip_length
    body = _moved(cylinder_mesh(radius, body_length, sections=6), z=body_length / 2)
    tip = _moved(cone_mesh(radius, tip_length, sections=6), z=body_length)
    grip = [length - 0.045, length - 0.015]
    return RigidObject.from_parts(
        "pencil",
        [Part("body", body, density), Part("tip", tip, density)],
        {
            "tip": [0.0, 0.0, length],
            "axis": [0.0, 0.0, 1.0],
            "thumb_region": [[-radius, -radius, grip[0]], [radius, radius, grip[1]]],
        },
    )


def knife(
    blade_length: float = 0.12,
    blade_width: float = 0.02,
    blade_thickness: float = 0.0015,
    handle_length: float = 0.105,
    handle_width: float = 0.022,
    handle_thickness: float = 0.016,
) -> RigidObject:
    """A table/utility knife: steel blade on a polypropylene handle.

    Handle: box ``z in [0, handle_length]`` (``z = 0`` is the butt); blade: a
    thin box beyond it, in the yz-plane (thickness along x), its cutting edge
    along ``y = -blade_width / 2`` and its spine along ``+y``.

    Returns
    -------
    RigidObject
        Features: ``edge`` (segment, blade root to tip, along the cutting
        edge), ``blade_normal`` (+x), ``cutting_direction`` (-y, the way the
        edge moves into the material), ``tip``, ``axis`` (+z),
        ``thumb_region`` (the 40 mm of handle next to the blade).
    """
    _check(
        blade_width <= handle_width and blade_thickness <= handle_thickness,
        "the blade must fit the handle's end",
    )
    handle = _slab(
        (-handle_thickness / 2, -handle_width / 2, 0.0),
        (handle_thickness / 2, handle_width / 2, handle_length),
    )
    end = handle_length + blade_length
    blade = _slab(
        (-blade_thickness / 2, -blade_width / 2, handle_length),
        (blade_thickness / 2, blade_width / 2, end),
    )
    return RigidObject.from_parts(
        "knife",
        [
            Part("handle", handle, DENSITY_KG_M3["polypropylene"]),
            Part("blade", blade, DENSITY_KG_M3["steel"]),
        ],
        {
            "edge": [[0.0, -blade_width / 2, handle_length], [0.0, -blade_width / 2, end]],
            "blade_normal": [1.0, 0.0, 0.0],
            "cutting_direction": [0.0, -1.0, 0.0],
            "tip": [0.0, 0.0, end],
            "axis": [0.0, 0.0, 1.0],
            "thumb_region": [
                [-handle_thickness / 2, -handle_width / 2, max(handle_length - 0.04, 0.0)],
                [handle_thickness / 2, handle_width / 2, handle_length],
            ],
        },
    )


def hammer(
    handle_length: float = 0.30,
    handle_radius: float = 0.012,
    head_length: float = 0.10,
    head_width: float = 0.025,
    head_height: float = 0.025,
) -> RigidObject:
    """A 16-oz claw-style hammer: hickory handle, steel head.

    Handle: cylinder ``z in [0, handle_length]`` (``z = 0`` is the butt);
    head: box on top of it, ``head_length`` along x, centred on the axis.

    Returns
    -------
    RigidObject
        Features: ``head_face_center`` and ``head_face_normal`` (the striking
        face at ``x = +head_length / 2``, normal +x), ``axis`` (+z),
        ``thumb_region`` (handle, 20-120 mm from the butt, where a power grasp
        holds it).
    """
    handle = _moved(cylinder_mesh(handle_radius, handle_length), z=handle_length / 2)
    top = handle_length + head_height
    head = _slab(
        (-head_length / 2, -head_width / 2, handle_length), (head_length / 2, head_width / 2, top)
    )
    return RigidObject.from_parts(
        "hammer",
        [
            Part("handle", handle, DENSITY_KG_M3["hickory"]),
            Part("head", head, DENSITY_KG_M3["steel"]),
        ],
        {
            "head_face_center": [head_length / 2, 0.0, handle_length + head_height / 2],
            "head_face_normal": [1.0, 0.0, 0.0],
            "axis": [0.0, 0.0, 1.0],
            "thumb_region": [
                [-handle_radius, -handle_radius, min(0.02, handle_length)],
                [handle_radius, handle_radius, min(0.12, handle_length)],
            ],
        },
    )


def screwdriver(
    handle_length: float = 0.10,
    handle_radius: float = 0.0125,
    shaft_length: float = 0.10,
    shaft_radius: float = 0.003,
    tip_length: float = 0.006,
    tip_thickness: float = 0.0008,
) -> RigidObject:
    """A flat-blade screwdriver: polypropylene handle, steel shaft and blade.

    Handle ``z in [0, handle_length]`` (``z = 0`` is the butt), shaft beyond
    it, and a flat blade ``2 shaft_radius`` wide (along y) and
    ``tip_thickness`` thick (along x) at the end.

    Returns
    -------
    RigidObject
        Features: ``tip`` (centre of the blade's end), ``axis`` (+z),
        ``blade_normal`` (+x), ``thumb_region`` (the handle).
    """
    _check(shaft_radius < handle_radius, "shaft_radius must be smaller than handle_radius")
    shaft_end = handle_length + shaft_length
    end = shaft_end + tip_length
    handle = _moved(cylinder_mesh(handle_radius, handle_length), z=handle_length / 2)
    shaft = _moved(
        cylinder_mesh(shaft_radius, shaft_length, sections=32), z=handle_length + shaft_length / 2
    )
    blade = _slab(
        (-tip_thickness / 2, -shaft_radius, shaft_end), (tip_thickness / 2, shaft_radius, end)
    )
    return RigidObject.from_parts(
        "screwdriver",
        [
            Part("handle", handle, DENSITY_KG_M3["polypropylene"]),
            Part("shaft", shaft, DENSITY_KG_M3["steel"]),
            Part("blade", blade, DENSITY_KG_M3["steel"]),
        ],
        {
            "tip": [0.0, 0.0, end],
            "axis": [0.0, 0.0, 1.0],
            "blade_normal": [1.0, 0.0, 0.0],
            "thumb_region": [
                [-handle_radius, -handle_radius, 0.0],
                [handle_radius, handle_radius, handle_length],
            ],
        },
    )


def light_bulb(
    globe_radius: float = 0.030,
    glass_thickness: float = 0.0006,
    base_radius: float = 0.0135,
    base_height: float = 0.022,
    base_wall: float = 0.0003,
    insulator_thickness: float = 0.003,
) -> RigidObject:
    """An A60 bulb with an E27 screw base (the neck is not modelled).

    Base: aluminium tube ``z in [0, base_height]`` (``z = 0`` is the contact
    end) closed at the bottom by a glass insulator disc; globe: a glass shell
    whose outer surface meets the tube's inner radius at the tube's top edge.

    Returns
    -------
    RigidObject
        Features: ``thread_axis`` (+z, from the base towards the globe),
        ``thread_center`` (on the axis, mid-height of the thread),
        ``base_contact`` (centre of the bottom), ``globe_center``,
        ``thumb_region`` (the globe from its equator 15 mm down to its top,
        where fingers turn it).
    """
    inner = base_radius - base_wall
    _check(inner < globe_radius, "the base's inner radius must be smaller than the globe")
    center = base_height + np.sqrt(globe_radius**2 - inner**2)
    _check(insulator_thickness < center - globe_radius, "the insulator must end below the globe")
    shell = _moved(tube_mesh(inner, base_radius, base_height), z=base_height / 2)
    insulator = _moved(cylinder_mesh(inner, insulator_thickness), z=insulator_thickness / 2)
    globe = _moved(hollow_sphere_mesh(globe_radius, glass_thickness), z=center)
    return RigidObject.from_parts(
        "light_bulb",
        [
            Part("base", shell, DENSITY_KG_M3["aluminium"]),
            Part("insulator", insulator, DENSITY_KG_M3["glass"]),
            Part("globe", globe, DENSITY_KG_M3["glass"]),
        ],
        {
            "thread_axis": [0.0, 0.0, 1.0],
            "thread_center": [0.0, 0.0, base_height / 2],
            "base_contact": [0.0, 0.0, 0.0],
            "globe_center": [0.0, 0.0, center],
            "thumb_region": [
                [-globe_radius, -globe_radius, center - 0.015],
                [globe_radius, globe_radius, center + globe_radius],
            ],
        },
    )


def _vessel(
    radius: float, height: float, wall: float, base: float, sections: int
) -> trimesh.Trimesh:
    """Open cylindrical vessel standing on ``z = 0``: base disc and wall, one solid of revolution."""
    _check(0 < wall < radius and 0 < base < height, "wall and base must be thinner than the vessel")
    inner = radius - wall
    profile = [
        [0.0, 0.0],
        [radius, 0.0],
        [radius, height],
        [inner, height],
        [inner, base],
        [0.0, base],
    ]
    return revolved_mesh(np.array(profile), sections=sections)


def cup(
    radius: float = 0.0375, height: float = 0.09, wall: float = 0.003, base: float = 0.005
) -> RigidObject:
    """A porcelain cup without a handle, standing on its base at ``z = 0``.

    Returns
    -------
    RigidObject
        Features: ``axis`` (+z), ``opening_center`` (centre of the rim
        plane), ``base_center``, ``thumb_region`` (the outer wall's middle
        third in height).
    """
    body = _vessel(radius, height, wall, base, sections=64)
    return RigidObject.from_parts(
        "cup",
        [Part("body", body, DENSITY_KG_M3["porcelain"])],
        {
            "axis": [0.0, 0.0, 1.0],
            "opening_center": [0.0, 0.0, height],
            "base_center": [0.0, 0.0, 0.0],
            "thumb_region": [[-radius, -radius, height / 3], [radius, radius, 2 * height / 3]],
        },
    )


def mug(
    radius: float = 0.041,
    height: float = 0.095,
    wall: float = 0.005,
    base: float = 0.006,
    handle_reach: float = 0.025,
    handle_width: float = 0.012,
    handle_bar: float = 0.008,
    handle_bottom: float = 0.02,
    handle_top: float = 0.08,
) -> RigidObject:
    """A stoneware mug with a D-shaped handle on +x.

    Body as :func:`cup`; the handle is three bars of square-ish section
    ``handle_bar`` x ``handle_width``: two reaching ``handle_reach`` out from
    the wall at heights ``handle_bottom`` and ``handle_top`` (outer faces),
    and an upright joining their outer ends. The bars' inner faces lie in the
    plane ``x = radius``, touching the wall along its line ``y = 0``.

    Returns
    -------
    RigidObject
        Features: ``axis`` (+z), ``opening_center``, ``base_center``,
        ``handle_center`` (middle of the upright), ``thumb_region`` (the top
        bar, where the thumb rests when the fingers hook the handle).
    """
    _check(
        0 <= handle_bottom and handle_top <= height and handle_top - handle_bottom > 2 * handle_bar,
        "the handle must fit the mug's height and leave room between its bars",
    )
    _check(handle_reach > handle_bar, "handle_reach must exceed handle_bar")
    body = _vessel(radius, height, wall, base, sections=64)
    half = handle_width / 2
    outer = radius + handle_reach
    bottom_bar = _slab((radius, -half, handle_bottom), (outer, half, handle_bottom + handle_bar))
    top_bar = _slab((radius, -half, handle_top - handle_bar), (outer, half, handle_top))
    upright = _slab(
        (outer - handle_bar, -half, handle_bottom + handle_bar),
        (outer, half, handle_top - handle_bar),
    )
    density = DENSITY_KG_M3["stoneware"]
    return RigidObject.from_parts(
        "mug",
        [
            Part("body", body, density),
            Part("handle_bottom", bottom_bar, density),
            Part("handle_top", top_bar, density),
            Part("handle_upright", upright, density),
        ],
        {
            "axis": [0.0, 0.0, 1.0],
            "opening_center": [0.0, 0.0, height],
            "base_center": [0.0, 0.0, 0.0],
            "handle_center": [outer - handle_bar / 2, 0.0, (handle_bottom + handle_top) / 2],
            "thumb_region": [[radius, -half, handle_top - handle_bar], [outer, half, handle_top]],
        },
    )
