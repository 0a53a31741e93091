"""Write ``mocap/motive_take_excerpt.csv``: the first 36 frames of a 2400-frame Motive take.

Run from the repository root::

    python tests/data/make_motive_excerpt.py

Excerpts like this one are how takes are shared as example data: the header is
the full take's (``Total Exported Frames`` 2400), the rows are the first frames,
and the frame numbers and times are the take's own clock (frame 86652 at
722.1 s, 120 Hz). One rigid body (a wrist, millimetres) and two of its markers,
one of them occluded for three frames. ``tests/test_io_mocap.py`` reads it and
compares every value with the file's cells.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd
from scipy.spatial.transform import Rotation

from workbench.io.mocap import write_motive_csv

OUT = Path(__file__).parent / "mocap" / "motive_take_excerpt.csv"
RATE_HZ = 120.0
FIRST_FRAME = 86652
TAKE_FRAMES = 2400
EXCERPT_FRAMES = 36


def take() -> pd.DataFrame:
    """The whole take in metres: a wrist turning about z while it moves along x."""
    frame = FIRST_FRAME + np.arange(TAKE_FRAMES)
    t = frame / RATE_HZ
    angle = 0.4 * np.sin(2 * np.pi * 0.5 * (t - t[0]))
    quat = Rotation.from_euler("z", angle[:, None]).as_quat()  # x, y, z, w
    centre = np.column_stack([0.30 + 0.05 * (t - t[0]), 0.12 + 0 * t, 0.25 + 0 * t])
    columns = {"time_s": np.round(t, 6)}
    for axis, k in zip("xyzw", range(4)):
        columns[f"wrist.q{axis}"] = np.round(quat[:, k], 6)
    for axis, k in zip("xyz", range(3)):
        columns[f"wrist.{axis}_m"] = centre[:, k]
    columns["wrist.marker_error_m"] = np.full(TAKE_FRAMES, 0.00021)
    offsets = {"wrist_m1": (0.02, 0.0, 0.01), "wrist_m2": (-0.015, 0.01, 0.0)}
    for name, offset in offsets.items():
        for axis, k in zip("xyz", range(3)):
            columns[f"{name}.{axis}_m"] = centre[:, k] + offset[k]
    samples = pd.DataFrame(columns)
    samples.loc[20:22, [f"wrist_m2.{a}_m" for a in "xyz"]] = np.nan
    return samples


def main() -> None:
    """Write the take, then keep its header and first ``EXCERPT_FRAMES`` rows."""
    OUT.parent.mkdir(parents=True, exist_ok=True)
    names = {
        "wrist": {"name": "Wrist", "type": "Rigid Body", "id": "1"},
        "wrist_m1": {"name": "Wrist:Marker1", "type": "Marker", "id": "11"},
        "wrist_m2": {"name": "Wrist:Marker2", "type": "Marker", "id": "12"},
    }
    write_motive_csv(
        take(),
        OUT,
        length_units="Millimeters",
        take_name="Take 2023-11-07 10.41.55 AM",
        frame_rate_hz=RATE_HZ,
        names=names,
        capture_start_time="2023-11-07 10.41.55.112 AM",
    )
    lines = OUT.read_bytes().decode().split("\r\n")
    header, rows = lines[:7], lines[7 : 7 + EXCERPT_FRAMES]
    rows = [f"{FIRST_FRAME + k},{row.partition(',')[2]}" for k, row in enumerate(rows)]
    OUT.write_bytes(("\r\n".join(header + rows) + "\r\n").encode())


if __name__ == "__main__":
    main()
