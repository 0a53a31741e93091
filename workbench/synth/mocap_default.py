"""``mocap-default``: Motive CSV takes of a thumb placing itself on the planning objects.

Each file is one demonstration (:mod:`workbench.synth.mocap_demonstration`):
the rigid bodies ``Thumb`` and ``Object`` and their markers, 120 Hz,
millimetres, blank cells where occluded, written by
:func:`workbench.io.mocap.write_motive_csv`. The ground truth
(``ground_truth.json``) gives per file the object and its dimensions, the
thumb placement (contact point on the surface and thumb direction, object
frame, m) and the thumb body's ``contact_offset_m`` and ``thumb_axis`` to pass
to :func:`workbench.geometry.body_frames.thumb_placement`. Parameters and their physical
reasons: ``datasets/mocap-default/README.md``.
"""

from __future__ import annotations

import functools
import inspect
import json
import zlib
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from workbench.docstrings import fill_doc
from workbench.geometry import RigidObject, make_object, objects, tools
from workbench.io.mocap import write_motive_csv
from workbench.parallel import parallel_map
from workbench.synth.generator import Generator
from workbench.synth.mocap_demonstration import (
    UP,
    MocapObservation,
    ThumbBody,
    demonstrate,
    object_markers,
    observe,
    rest_rotation,
    sample_placement,
)

NAME = "mocap-default"
RATE_HZ = 120.0
#: Height of the table top above Motive's floor (+y up), m.
TABLE_HEIGHT_M = 0.74
SUBJECTS = ("s01", "s02", "s03", "s04")
TRIALS = (1, 2, 3)
#: Per object: its builder (for the dimensions), the object axis that points
#: up when it rests on the table, and the grasp types demonstrated on it.
OBJECTS: dict[
    str, tuple[Callable[..., RigidObject], tuple[float, float, float], tuple[str, ...]]
] = {
    "sphere": (objects.sphere, (0.0, 0.0, 1.0), ("power_sphere", "precision_sphere")),
    "box": (objects.box, (0.0, 0.0, 1.0), ("medium_wrap", "three_finger_thumb")),
    "cylinder": (objects.cylinder, (0.0, 0.0, 1.0), ("medium_wrap", "four_finger_thumb")),
    "torus": (objects.torus, (0.0, 0.0, 1.0), ("small_wrap", "lateral_pinch")),
    "cone": (objects.cone, (0.0, 0.0, 1.0), ("power_sphere", "tripod")),
    "hammer": (tools.hammer, (0.0, 1.0, 0.0), ("small_wrap", "adducted_thumb")),
    "screwdriver": (tools.screwdriver, (1.0, 0.0, 0.0), ("small_wrap", "adducted_thumb")),
    "knife": (tools.knife, (1.0, 0.0, 0.0), ("small_wrap", "lateral_pinch")),
    "light_bulb": (tools.light_bulb, (0.0, 0.0, 1.0), ("precision_sphere", "tripod")),
}
#: Thumbnail cluster: three 9.5 mm markers on a plate, body coordinates
#: (x along the thumb, z dorsal), m; a scalene triangle of 16-22 mm sides.
THUMB_CLUSTER_M = np.array(
    [[0.014, 0.002, 0.000], [-0.004, 0.009, 0.001], [-0.006, -0.007, -0.001]]
)
#: Pivot (cluster centroid, 9 mm above the nail plate) to pad surface, m:
#: uniform over adult distal-phalanx thicknesses of 12-16 mm plus the plate.
PAD_DEPTH_RANGE_M = (0.021, 0.025)
#: Standard deviation of a marker coordinate, m (OptiTrack residuals 0.2-0.5 mm).
MARKER_NOISE_RANGE_M = (0.0002, 0.0005)
#: Column prefix -> Motive asset name and ID of the two rigid bodies.
BODIES = {"thumb": ("Thumb", "1"), "object": ("Object", "2")}


def dimensions(name: str) -> dict[str, float]:
    """The dimensions (m) and densities (kg/m^3) an object of the dataset is built with."""
    builder = OBJECTS[name][0]
    return {key: p.default for key, p in inspect.signature(builder).parameters.items()}


@functools.cache
def _object(name: str) -> RigidObject:
    """The object, built once per process (objects are immutable)."""
    return make_object(name, **dimensions(name))


def _rng(seed: int, *key: object) -> np.random.Generator:
    """A generator for one named part of the dataset, whatever else is generated."""
    words = [zlib.crc32(str(part).encode()) for part in key]
    return np.random.default_rng(np.random.SeedSequence([seed, *words]))


def thumb_body(seed: int, subject: str) -> ThumbBody:
    """The thumb body of one subject (pad depth drawn once per subject)."""
    return ThumbBody.for_thumb(
        _rng(seed, "thumb", subject).uniform(*PAD_DEPTH_RANGE_M), THUMB_CLUSTER_M
    )


def _file_name(subject: str, object_name: str, grasp_type: str, trial: int) -> str:
    return f"{subject}_{object_name}_{grasp_type}_t{trial}.csv"


def _columns(
    observation: MocapObservation, time: np.ndarray
) -> tuple[pd.DataFrame, dict[str, dict[str, str]]]:
    """Recording columns and Motive names of the two bodies and their markers."""
    data: dict[str, np.ndarray] = {"time_s": time}
    names: dict[str, dict[str, str]] = {}
    for body, (motive_name, body_id) in BODIES.items():
        for axis, q in enumerate(("qx", "qy", "qz", "qw")):
            data[f"{body}.{q}"] = observation.quaternions[body][:, axis]
        for axis, p in enumerate(("x_m", "y_m", "z_m")):
            data[f"{body}.{p}"] = observation.positions[body][:, axis]
        data[f"{body}.marker_error_m"] = observation.marker_error_m[body]
        names[body] = {"name": motive_name, "type": "Rigid Body", "id": body_id}
    for body, (motive_name, body_id) in BODIES.items():
        for k in range(observation.markers[body].shape[1]):
            prefix = f"{body}_marker{k + 1}"
            for axis, p in enumerate(("x_m", "y_m", "z_m")):
                data[f"{prefix}.{p}"] = observation.markers[body][:, k, axis]
            names[prefix] = {
                "name": f"{motive_name}:Marker{k + 1}",
                "type": "Marker",
                "id": f"{body_id}{k + 1:02d}",
            }
    return pd.DataFrame(data), names


def _make_file(item: tuple[Path, int, str, str, str, int]) -> dict[str, Any]:
    """Write one take; return its ground truth."""
    raw_dir, seed, subject, object_name, grasp_type, trial = item
    name = _file_name(subject, object_name, grasp_type, trial)
    rng = _rng(seed, name)
    obj = _object(object_name)
    rest = rest_rotation(np.array(OBJECTS[object_name][1]), rng.uniform(-np.pi, np.pi))
    lowest = (rest.apply(obj.mesh.vertices) @ UP).min()
    table_position = np.array(
        [rng.uniform(-0.2, 0.2), TABLE_HEIGHT_M - lowest, rng.uniform(-0.2, 0.2)]
    )
    body = thumb_body(seed, subject)
    placement = sample_placement(obj, grasp_type, rest, rng)
    markers = object_markers(obj, rest, rng, avoid_m=placement.point_m)
    demonstration = demonstrate(placement, body, rest, table_position, rng, rate_hz=RATE_HZ)
    noise = rng.uniform(*MARKER_NOISE_RANGE_M)
    observation = observe(
        demonstration, {"thumb": body.markers, "object": markers}, rng, noise_m=noise
    )
    samples, names = _columns(observation, demonstration.time_s)
    write_motive_csv(
        samples, raw_dir / name, length_units="Millimeters", frame_rate_hz=RATE_HZ, names=names
    )
    return {
        "file": name,
        "subject": subject,
        "object": object_name,
        "grasp_type": grasp_type,
        "trial": trial,
        "object_dimensions": dimensions(object_name),
        "placement_point_m": placement.point_m.tolist(),
        "surface_normal": placement.normal.tolist(),
        "thumb_direction": placement.direction.tolist(),
        "contact_offset_m": body.contact_offset_m.tolist(),
        "thumb_axis": body.thumb_axis.tolist(),
        "pad_normal": body.pad_normal.tolist(),
        "thumb_markers_m": body.markers.tolist(),
        "object_markers_m": markers.tolist(),
        "marker_noise_m": noise,
        "contact_start_s": demonstration.contact_start_s,
        "lift_start_s": demonstration.lift_start_s,
        "n_frames": len(demonstration.time_s),
    }


@fill_doc
def generate(
    raw_dir: Path,
    seed: int,
    n_jobs: int | None = None,
    scheduler: str | None = None,
    *,
    subjects: tuple[str, ...] = SUBJECTS,
    object_names: tuple[str, ...] | None = None,
    trials: tuple[int, ...] = TRIALS,
) -> pd.DataFrame:
    """Write the takes and ``ground_truth.json`` into ``raw_dir``; return the manifest.

    Parameters
    ----------
    %(raw_dir)s
    %(seed)s
    %(n_jobs_scheduler)s
    subjects, object_names, trials
        Restrict the dataset (default: all of :data:`SUBJECTS`,
        :data:`OBJECTS`, :data:`TRIALS`).

    Returns
    -------
    pandas.DataFrame
        ``file``, ``subject``, ``object``, ``grasp_type``, ``trial``.
    """
    unknown = sorted(set(object_names or ()) - set(OBJECTS))
    if unknown:
        raise ValueError(f"unknown objects {unknown}; known: {sorted(OBJECTS)}")
    items = [
        (Path(raw_dir), seed, subject, name, grasp_type, trial)
        for name in (object_names or tuple(OBJECTS))
        for grasp_type in OBJECTS[name][2]
        for subject in subjects
        for trial in trials
    ]
    truths = parallel_map(_make_file, items, n_jobs=n_jobs, scheduler=scheduler, desc="mocap takes")
    ground_truth = {
        "world": {"up": UP.tolist(), "table_height_m": TABLE_HEIGHT_M, "rate_hz": RATE_HZ},
        "bodies": {"thumb": "thumb", "object": "object"},
        "files": {truth["file"]: truth for truth in truths},
    }
    (Path(raw_dir) / "ground_truth.json").write_text(
        json.dumps(ground_truth, indent=1, sort_keys=True)
    )
    return pd.DataFrame(truths, columns=["file", "subject", "object", "grasp_type", "trial"])


GENERATOR = Generator(
    name=NAME,
    modality="mocap",
    description="Synthetic OptiTrack Motive takes of a thumb placed on the planning objects (paper 003, Sec. 5.2)",
    generate=generate,
    small={"subjects": ("s01",), "trials": (1,)},
)
