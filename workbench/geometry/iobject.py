"""The iObject: a can-sized decagonal prism covered with a 20 x 11 tactel sheet.

The iObject of the grasp-quality study has the size and shape of a 330 ml soft
drink can, weighs 330 g and carries 220 tactels on its decagonal shell; rolled
out flat the tactile sheet measures 200 mm x 115 mm and holds 20 x 11 tactels
with a spatial resolution of 10 mm (paper 004, Sec. IV-B).

Geometry and frames, as modelled here:

* **Shell.** A right prism over a regular decagon. The sheet's 200 mm length is
  the perimeter, so each of the 10 faces is ``FACE_WIDTH_M`` = 20 mm wide and
  carries 2 tactel columns; the apothem is ``w / (2 tan(pi/10))`` = 30.78 mm
  and the circumradius ``w / (2 sin(pi/10))`` = 32.36 mm. The shell is as tall
  as the sheet, ``HEIGHT_M`` = 115 mm (the height of a 330 ml can).
* **Object frame.** ``z`` is the prism axis, pointing from the base to the
  top; the origin is the centre of mass, which is taken to be the geometric
  centre (the can is modelled as a uniformly filled solid; the paper does not
  give the mass distribution), so the base is at ``z = -HEIGHT_M / 2``.
  Vertex ``k`` of the decagon lies at azimuth ``36 k`` degrees, vertex 0 on
  the +x axis, and face ``k`` joins vertex ``k`` to vertex ``k + 1``.
* **Sheet coordinates.** ``u`` runs along the perimeter, counter-clockwise
  seen from the top (right-handed about +z), starting at vertex 0 and
  wrapping at ``CIRCUMFERENCE_M``; ``v`` runs up from the base edge,
  ``v = z + HEIGHT_M / 2``.
* **Tactels.** Column ``c`` is centred at ``u = (c + 1/2) * 10 mm`` (so face
  ``k`` holds columns ``2k`` and ``2k + 1``); the 11 rows at 10 mm pitch span
  110 mm of the 115 mm sheet and are centred on it, leaving a 2.5 mm
  unsensed border at the base and at the top: row ``r`` is centred at
  ``v = 7.5 mm + r * 10 mm``, row 0 nearest the base. Each tactel senses a
  10 mm x 10 mm cell (the pitch), so the sensed area is 200 mm x 110 mm.
"""

from __future__ import annotations

import numpy as np
import pandas as pd
import trimesh

from workbench.data.layout import TactileLayout, tactel_name

__all__ = [
    "APOTHEM_M",
    "CENTER_OF_MASS_M",
    "CIRCUMFERENCE_M",
    "CIRCUMRADIUS_M",
    "FACE_WIDTH_M",
    "HEIGHT_M",
    "MASS_KG",
    "N_COLS",
    "N_FACES",
    "N_ROWS",
    "ROW_OFFSET_M",
    "TACTEL_AREA_M2",
    "TACTEL_PITCH_M",
    "face_normals",
    "iobject_layout",
    "iobject_mesh",
    "shell_point",
    "shell_uv",
]

#: Number of flat faces of the shell.
N_FACES: int = 10
#: Tactel grid of the rolled-out sheet (rows along the height, columns around).
N_ROWS: int = 11
N_COLS: int = 20
#: Tactel pitch, m (paper 004: spatial resolution 10 mm).
TACTEL_PITCH_M: float = 0.010
#: Perimeter of the decagon = length of the rolled-out sheet, m (paper 004: 200 mm).
CIRCUMFERENCE_M: float = N_COLS * TACTEL_PITCH_M
#: Height of the shell = width of the rolled-out sheet, m (paper 004: 115 mm).
HEIGHT_M: float = 0.115
#: Width of one face, m.
FACE_WIDTH_M: float = CIRCUMFERENCE_M / N_FACES
#: Distance from the axis to the middle of a face, m.
APOTHEM_M: float = FACE_WIDTH_M / (2.0 * np.tan(np.pi / N_FACES))
#: Distance from the axis to a vertical edge of the prism, m.
CIRCUMRADIUS_M: float = FACE_WIDTH_M / (2.0 * np.sin(np.pi / N_FACES))
#: ``v`` of the centre of tactel row 0 (the sensed rows are centred on the sheet), m.
ROW_OFFSET_M: float = (HEIGHT_M - (N_ROWS - 1) * TACTEL_PITCH_M) / 2.0
#: Sensing area of one tactel, m^2.
TACTEL_AREA_M2: float = TACTEL_PITCH_M**2
#: Mass, kg (paper 004: 330 g).
MASS_KG: float = 0.330
#: Centre of mass in the object frame, m: the origin (geometric centre, filled can).
CENTER_OF_MASS_M: np.ndarray = np.zeros(3)
CENTER_OF_MASS_M.setflags(write=False)

_VERTEX_ANGLES = 2.0 * np.pi * np.arange(N_FACES + 1) / N_FACES
_VERTICES_XY = CIRCUMRADIUS_M * np.column_stack([np.cos(_VERTEX_ANGLES), np.sin(_VERTEX_ANGLES)])


def face_normals() -> np.ndarray:
    """Inward unit normals of the 10 faces, shape ``(10, 3)``; row ``k`` is face ``k``."""
    middle = 2.0 * np.pi * (np.arange(N_FACES) + 0.5) / N_FACES
    return np.column_stack([-np.cos(middle), -np.sin(middle), np.zeros(N_FACES)])


def shell_point(u_m: np.ndarray | float, v_m: np.ndarray | float) -> tuple[np.ndarray, np.ndarray]:
    """Map rolled-out sheet coordinates onto the decagonal shell.

    Parameters
    ----------
    u_m
        Position along the perimeter, m; any real value, taken modulo
        :data:`CIRCUMFERENCE_M` (so ``u`` and ``u + 0.2`` give the same point).
    v_m
        Height above the base edge, m, in ``[0, HEIGHT_M]``. Broadcast against
        ``u_m``.

    Returns
    -------
    points : numpy.ndarray
        Shape ``broadcast(u_m, v_m).shape + (3,)``: positions in the object
        frame (module docstring), m.
    normals : numpy.ndarray
        Same shape: inward unit normals of the face each point lies on. A
        point exactly on a vertical edge belongs to the face that starts
        there. Where ``u`` or ``v`` is not finite, or ``v`` is outside
        ``[0, HEIGHT_M]``, both are NaN.

    References
    ----------
    Paper 004, Sec. IV-B (the sheet is the rolled-out decagon surface, Fig. 5a).
    """
    u, v = np.broadcast_arrays(np.asarray(u_m, dtype=float), np.asarray(v_m, dtype=float))
    valid = np.isfinite(u) & np.isfinite(v) & (v >= 0.0) & (v <= HEIGHT_M)
    along = np.mod(np.where(valid, u, 0.0), CIRCUMFERENCE_M) / FACE_WIDTH_M
    face = np.minimum(np.floor(along).astype(int), N_FACES - 1)
    fraction = (along - face)[..., None]
    xy = (1.0 - fraction) * _VERTICES_XY[face] + fraction * _VERTICES_XY[face + 1]
    points = np.concatenate([xy, (v - HEIGHT_M / 2.0)[..., None]], axis=-1)
    normals = face_normals()[face]
    points[~valid] = np.nan
    normals[~valid] = np.nan
    return points, normals


def shell_uv(points: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Sheet coordinates of object-frame points (the inverse of :func:`shell_point`).

    Each point is assigned to the face its azimuth falls in and projected
    onto that face along the face normal; points on the shell map back
    exactly, points off it (e.g. a fingertip marker a few mm outside) land at
    their foot on the face.

    Parameters
    ----------
    points
        ``(..., 3)`` positions in the object frame, m.

    Returns
    -------
    u_m, v_m : numpy.ndarray
        Each of shape ``points.shape[:-1]``; ``u`` in ``[0, CIRCUMFERENCE_M)``,
        ``v = z + HEIGHT_M / 2`` (not clipped to the sheet). NaN for points
        that are not finite or lie on the axis.
    """
    points = np.asarray(points, dtype=float)
    if points.ndim == 0 or points.shape[-1] != 3:
        raise ValueError(f"points must have shape (..., 3), got {points.shape}")
    x, y, z = np.moveaxis(points, -1, 0)
    valid = np.isfinite(x) & np.isfinite(y) & np.isfinite(z) & (np.hypot(x, y) > 0)
    azimuth = np.mod(np.arctan2(np.where(valid, y, 0.0), np.where(valid, x, 1.0)), 2.0 * np.pi)
    face = np.minimum((azimuth / (2.0 * np.pi) * N_FACES).astype(int), N_FACES - 1)
    edge = _VERTICES_XY[face + 1] - _VERTICES_XY[face]
    along = (
        np.einsum("...i,...i->...", np.stack([x, y], -1) - _VERTICES_XY[face], edge)
        / FACE_WIDTH_M**2
    )
    u = np.mod((face + np.clip(along, 0.0, 1.0)) * FACE_WIDTH_M, CIRCUMFERENCE_M)
    return np.where(valid, u, np.nan), np.where(valid, z + HEIGHT_M / 2.0, np.nan)


def iobject_layout() -> TactileLayout:
    """The iObject's 220-tactel layout (geometry in the module docstring).

    Returns
    -------
    TactileLayout
        Name ``"iobject"``, grid 11 x 20, ``wrap_u_m`` = 0.2 m, tactels in
        row-major order (``t_0_0``, ``t_0_1``, ..., ``t_10_19``).

    References
    ----------
    Paper 004, Sec. IV-B: 220 tactels, 20 x 11 on a 200 x 115 mm sheet, 10 mm resolution.
    """
    rows, cols = np.meshgrid(np.arange(N_ROWS), np.arange(N_COLS), indexing="ij")
    rows, cols = rows.ravel(), cols.ravel()
    u = (cols + 0.5) * TACTEL_PITCH_M
    v = ROW_OFFSET_M + rows * TACTEL_PITCH_M
    points, normals = shell_point(u, v)
    table = pd.DataFrame(
        {
            "tactel": [tactel_name(r, c) for r, c in zip(rows, cols)],
            "row": rows,
            "col": cols,
            "u_m": u,
            "v_m": v,
            "x_m": points[:, 0],
            "y_m": points[:, 1],
            "z_m": points[:, 2],
            "nx": normals[:, 0],
            "ny": normals[:, 1],
            "nz": normals[:, 2],
            "area_m2": np.full(rows.size, TACTEL_AREA_M2),
            "face": np.floor(u / FACE_WIDTH_M).astype(int),
        }
    )
    return TactileLayout(
        table=table, name="iobject", n_rows=N_ROWS, n_cols=N_COLS, wrap_u_m=CIRCUMFERENCE_M
    )


def iobject_mesh() -> trimesh.Trimesh:
    """Closed decagonal prism of the iObject shell in the object frame.

    Returns
    -------
    trimesh.Trimesh
        Watertight prism, circumradius :data:`CIRCUMRADIUS_M`, height
        :data:`HEIGHT_M`, centred on the origin with vertex 0 on +x.
    """
    return trimesh.creation.cylinder(radius=CIRCUMRADIUS_M, height=HEIGHT_M, sections=N_FACES)
