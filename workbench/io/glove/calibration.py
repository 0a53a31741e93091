"""Calibration of data-glove bend sensors: raw counts to 0 (open) .. 1 (closed).

A bend sensor's raw reading depends on the hand that wears the glove, so each
sensor is calibrated by the reading of the open hand (``raw_min``) and of the
closed hand (``raw_max``), and the scaled value is the proportion of bending in
the sensor's range of motion (paper 003, Sec. 6: "0 being fully open and 1
being fully closed"):

    scaled = clip((raw - raw_min) / (raw_max - raw_min), 0, 1)

as the 5DT SDK's scaled output does. The minimum and maximum come either from
a calibration file recorded in a separate calibration session or from the
session itself (each sensor's smallest and largest reading, which suits the
papers' protocol: every recording goes from the open to the closed hand).

Calibration file
----------------
UTF-8 JSON with one ``raw_min`` and one ``raw_max`` object mapping sensor
names (the Recording's column names, e.g. ``thumb_mcp``) to raw values, and an
optional free-text ``glove``::

    {"glove": "5DT Data Glove 14 Ultra",
     "raw_min": {"thumb_mcp": 812, "thumb_ip": 990, ...},
     "raw_max": {"thumb_mcp": 3410, "thumb_ip": 3650, ...}}
"""

from __future__ import annotations

import json
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from workbench.data import file_sha256
from workbench.docstrings import fill_doc
from workbench.errors import IngestError
from workbench.io.text import read_fields_file

__all__ = [
    "GloveCalibration",
    "read_glove_calibration",
    "session_calibration",
    "write_glove_calibration",
]


@dataclass(frozen=True)
class GloveCalibration:
    """Per-sensor raw readings of the open and of the closed hand.

    Parameters
    ----------
    raw_min, raw_max
        Sensor name -> raw reading of the open hand (``raw_min``) and of the
        closed hand (``raw_max``); both name the same sensors.
    source
        Where the numbers come from: ``"session"`` or the calibration file's path.
    sha256
        SHA-256 of the calibration file, ``None`` for a session calibration.

    Raises
    ------
    ValueError
        If the two mappings name different sensors or hold non-finite values.
    """

    raw_min: Mapping[str, float]
    raw_max: Mapping[str, float]
    source: str = "session"
    sha256: str | None = None

    def __post_init__(self) -> None:
        if set(self.raw_min) != set(self.raw_max):
            odd = sorted(set(self.raw_min) ^ set(self.raw_max))[0]
            raise ValueError(f"sensor {odd!r} has only one of raw_min and raw_max")
        for name in self.raw_min:
            if not (np.isfinite(self.raw_min[name]) and np.isfinite(self.raw_max[name])):
                raise ValueError(f"sensor {name!r} has a non-finite calibration value")

    def scale(self, raw: np.ndarray, sensors: list[str]) -> np.ndarray:
        """Scale raw readings to 0 (open) .. 1 (closed).

        Parameters
        ----------
        raw
            Array ``(n_samples, len(sensors))`` of raw readings.
        sensors
            The sensor of each column; each must be calibrated.

        Returns
        -------
        numpy.ndarray
            ``clip((raw - raw_min) / (raw_max - raw_min), 0, 1)`` per column
            (paper 003, Sec. 6); a sensor whose ``raw_max`` does not exceed its
            ``raw_min`` (it never moved) reads 0.

        Raises
        ------
        ValueError
            If a sensor is not calibrated.

        References
        ----------
        Lin & Sun, "Robot grasp planning based on demonstrated grasp
        strategies", IJRR 2015, Sec. 6 (bend values scaled to 0 .. 1).
        """
        missing = [s for s in sensors if s not in self.raw_min]
        if missing:
            raise ValueError(f"sensor {missing[0]!r} is not calibrated")
        lo = np.array([self.raw_min[s] for s in sensors], dtype=float)
        span = np.array([self.raw_max[s] for s in sensors], dtype=float) - lo
        moving = span > 0
        scaled = np.zeros(np.shape(raw), dtype=float)
        np.divide(np.asarray(raw, dtype=float) - lo, span, out=scaled, where=moving)
        return np.clip(scaled, 0.0, 1.0, out=scaled)

    def to_dict(self) -> dict[str, Any]:
        """JSON-serialisable description (for ``RecordingMeta.extra``)."""
        return {
            "source": self.source,
            "sha256": self.sha256,
            "raw_min": {k: float(v) for k, v in self.raw_min.items()},
            "raw_max": {k: float(v) for k, v in self.raw_max.items()},
        }


def session_calibration(raw: np.ndarray, sensors: list[str]) -> GloveCalibration:
    """Calibrate each sensor by its own smallest and largest reading in a session.

    Parameters
    ----------
    raw
        Array ``(n_samples, len(sensors))`` of finite raw readings, at least one row.
    sensors
        The sensor of each column.

    Returns
    -------
    GloveCalibration
        With ``source="session"``.
    """
    raw = np.asarray(raw, dtype=float)
    if raw.ndim != 2 or raw.shape[1] != len(sensors) or raw.shape[0] == 0:
        raise ValueError(f"raw must have shape (n >= 1, {len(sensors)}), got {raw.shape}")
    lo, hi = raw.min(axis=0), raw.max(axis=0)
    return GloveCalibration(
        raw_min=dict(zip(sensors, lo.tolist())),
        raw_max=dict(zip(sensors, hi.tolist())),
        source="session",
    )


def read_glove_calibration(path: str | Path) -> GloveCalibration:
    """Read a calibration file (format in the module docstring).

    Parameters
    ----------
    path
        The JSON file.

    Returns
    -------
    GloveCalibration
        With ``source`` the path as given and the file's SHA-256.

    Raises
    ------
    IngestError
        If the file cannot be read, is not JSON, lacks ``raw_min``/``raw_max``
        or holds a value that is not a finite number (naming the field).
    """
    document = read_fields_file(path, "calibration file")
    tables = {}
    for key in ("raw_min", "raw_max"):
        table = document.get(key)
        if not isinstance(table, dict):
            raise IngestError(f"calibration file lacks a '{key}' object", path=path, field=key)
        for name, value in table.items():
            if (
                isinstance(value, bool)
                or not isinstance(value, (int, float))
                or not np.isfinite(value)
            ):
                raise IngestError(
                    f"{key} of {name!r} is not a finite number", path=path, field=name
                )
        tables[key] = {str(k): float(v) for k, v in table.items()}
    try:
        return GloveCalibration(**tables, source=str(path), sha256=file_sha256(path))
    except ValueError as exc:
        raise IngestError(str(exc), path=path) from None


@fill_doc
def write_glove_calibration(
    calibration: GloveCalibration, path: str | Path, *, glove: str | None = None
) -> Path:
    """Write a calibration file (format in the module docstring), deterministically.

    Parameters
    ----------
    calibration
        The calibration to store.
    %(destination)s
    glove
        Optional name of the glove.

    Returns
    -------
    pathlib.Path
        The path written.
    """
    document: dict[str, Any] = {} if glove is None else {"glove": glove}
    document["raw_min"] = {k: float(v) for k, v in calibration.raw_min.items()}
    document["raw_max"] = {k: float(v) for k, v in calibration.raw_max.items()}
    path = Path(path)
    path.write_text(json.dumps(document, indent=1) + "\n", encoding="utf-8")
    return path
