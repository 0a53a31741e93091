"""One demonstration of one modality: samples over time plus metadata.

A :class:`Recording` is what every reader returns and every study consumes.
Its samples are a :class:`pandas.DataFrame` with a ``time_s`` column (float
seconds from the start of the recording) and flat, lower-case columns that
carry their unit in :attr:`RecordingMeta.units`. Construction validates the
samples, so a Recording that exists is a Recording that obeys the data model:

- ``time_s`` is present, finite, strictly increasing (no duplicated timestamps);
- every other column is numeric and finite, except in modalities that allow
  gaps (motion capture, where an occluded marker is ``NaN``);
- every column has a unit from :data:`~workbench.data.units.KNOWN_UNITS`;
- every value lies within the range its unit may plausibly take in the
  modality (:func:`~workbench.data.units.plausible_range`: forces within
  100 kN, positions within 1 km, a time span under 10^6 s, glove values
  within [-0.25, 1.25], ...), so a corrupt file or a wrong unit is refused
  here, once for every reader;
- the modality is one of :data:`MODALITIES`.
"""

from __future__ import annotations

import dataclasses
import json
import re
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any, Final

import numpy as np
import pandas as pd

from workbench.data.units import KNOWN_UNITS, plausible_range
from workbench.errors import ValidationError

#: The four kinds of instrument the workbench ingests.
MODALITIES: Final[tuple[str, ...]] = ("glove", "tactile", "haptic", "mocap")

#: Modalities whose samples may contain NaN (a marker or body out of view).
GAP_MODALITIES: Final[frozenset[str]] = frozenset({"mocap"})

#: Metadata fields that become catalog columns (besides the bookkeeping ones).
METADATA_FIELDS: Final[tuple[str, ...]] = (
    "subject",
    "object",
    "grasp_type",
    "trial",
    "task",
    "device",
)


@dataclass(frozen=True)
class RecordingMeta:
    """Who did what, with which instrument, and where the samples came from.

    Parameters
    ----------
    modality
        One of :data:`MODALITIES`.
    units
        Unit of every sample column, ``{"time_s": "s", "fx_n": "N", ...}``.
    subject, object, grasp_type, task, device
        Free-text labels; ``None`` when unknown.
    trial
        Repetition number, ``None`` when unknown.
    sample_rate_hz
        Nominal rate of the instrument (the samples' own timestamps are the
        truth; this is what the device was set to).
    format
        Short id of the file format the samples were read from (``"motive-csv"``).
    source_path, sha256
        The source file and the SHA-256 of its bytes.
    extra
        Modality-specific metadata that must travel with the samples
        (calibration, tool mass and centre of mass, tactile layout name, ...).
        Must be JSON-serialisable.
    """

    modality: str
    units: Mapping[str, str]
    subject: str | None = None
    object: str | None = None
    grasp_type: str | None = None
    trial: int | None = None
    task: str | None = None
    device: str | None = None
    sample_rate_hz: float | None = None
    format: str | None = None
    source_path: str | None = None
    sha256: str | None = None
    extra: Mapping[str, Any] = field(default_factory=dict)

    def replace(self, **changes: Any) -> RecordingMeta:
        """Return a copy with some fields changed."""
        return dataclasses.replace(self, **changes)

    def to_json(self) -> str:
        """Serialise to a JSON string (stable key order)."""
        return json.dumps(dataclasses.asdict(self), sort_keys=True, default=_json_default)

    @classmethod
    def from_json(cls, text: str) -> RecordingMeta:
        """Inverse of :meth:`to_json`."""
        fields = json.loads(text)
        return cls(**fields)


def _json_default(value: Any) -> Any:
    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, np.ndarray):
        return value.tolist()
    raise TypeError(f"metadata value {value!r} is not JSON-serialisable")


class Recording:
    """Samples of one demonstration and its metadata, validated on construction.

    Parameters
    ----------
    samples
        One row per sample; must contain ``time_s``.
    meta
        The recording's metadata; ``meta.units`` must name a unit for every column.

    Raises
    ------
    ValidationError
        Naming the row (``frame``) and column (``field``) that break the data model.

    Examples
    --------
    >>> import pandas as pd
    >>> rec = Recording(
    ...     pd.DataFrame({"time_s": [0.0, 0.01], "thumb_mcp": [0.1, 0.2]}),
    ...     RecordingMeta(modality="glove", units={"time_s": "s", "thumb_mcp": "1"}),
    ... )
    >>> rec.n_samples
    2
    """

    __slots__ = ("_samples", "_meta")

    def __init__(self, samples: pd.DataFrame, meta: RecordingMeta) -> None:
        where = meta.source_path
        _validate_meta(meta, where)
        samples = _validate_samples(samples, meta, where)
        self._samples = samples
        self._meta = meta

    @property
    def samples(self) -> pd.DataFrame:
        """The samples (a DataFrame with ``time_s``); treat as read-only."""
        return self._samples

    @property
    def meta(self) -> RecordingMeta:
        """The recording's metadata."""
        return self._meta

    @property
    def modality(self) -> str:
        """Shortcut for ``meta.modality``."""
        return self._meta.modality

    @property
    def time_s(self) -> np.ndarray:
        """Sample times in seconds from the start."""
        return self._samples["time_s"].to_numpy()

    @property
    def n_samples(self) -> int:
        """Number of samples (rows)."""
        return len(self._samples)

    @property
    def duration_s(self) -> float:
        """Time from the first to the last sample."""
        t = self.time_s
        return float(t[-1] - t[0]) if len(t) else 0.0

    def channels(self, prefix: str = "") -> list[str]:
        """Sample columns other than ``time_s``, optionally those starting with ``prefix``."""
        return [c for c in self._samples.columns if c != "time_s" and c.startswith(prefix)]

    def values(self, columns: list[str] | None = None) -> np.ndarray:
        """The samples of ``columns`` (default: all channels) as a float array."""
        return self._samples[columns or self.channels()].to_numpy(dtype=float)

    def with_meta(self, **changes: Any) -> Recording:
        """Return the same samples with some metadata fields changed."""
        return Recording(self._samples, self._meta.replace(**changes))

    def equals(self, other: Recording) -> bool:
        """True when samples (values, columns, dtypes) and metadata are equal."""
        return (
            isinstance(other, Recording)
            and self._meta == other._meta
            and self._samples.equals(other._samples)
            and list(self._samples.columns) == list(other._samples.columns)
        )

    def __eq__(self, other: object) -> bool:
        return isinstance(other, Recording) and self.equals(other)

    __hash__ = None  # type: ignore[assignment]

    def __repr__(self) -> str:
        m = self._meta
        label = ", ".join(
            f"{k}={getattr(m, k)!r}" for k in METADATA_FIELDS if getattr(m, k) is not None
        )
        return (
            f"<Recording {m.modality}: {self.n_samples} samples x "
            f"{len(self.channels())} channels, {self.duration_s:.3f} s{', ' + label if label else ''}>"
        )


def _validate_meta(meta: RecordingMeta, where: str | None) -> None:
    if meta.modality not in MODALITIES:
        raise ValidationError(
            f"unknown modality {meta.modality!r}; expected one of {', '.join(MODALITIES)}",
            path=where,
            field="modality",
        )
    if meta.trial is not None and (not isinstance(meta.trial, (int, np.integer)) or meta.trial < 0):
        raise ValidationError(
            f"trial must be a non-negative integer, got {meta.trial!r}", path=where, field="trial"
        )
    if meta.sample_rate_hz is not None and not (
        np.isfinite(meta.sample_rate_hz) and meta.sample_rate_hz > 0
    ):
        raise ValidationError(
            f"sample rate must be positive, got {meta.sample_rate_hz!r}",
            path=where,
            field="sample_rate_hz",
        )
    try:
        meta.to_json()
    except TypeError as exc:
        raise ValidationError(str(exc), path=where, field="extra") from None


def _validate_samples(
    samples: pd.DataFrame, meta: RecordingMeta, where: str | None
) -> pd.DataFrame:
    if not isinstance(samples, pd.DataFrame):
        raise ValidationError("samples must be a pandas DataFrame", path=where)
    if "time_s" not in samples.columns:
        raise ValidationError("samples have no time column", path=where, field="time_s")
    if samples.columns.duplicated().any():
        name = samples.columns[samples.columns.duplicated()][0]
        raise ValidationError("column appears twice", path=where, field=str(name))
    for column in samples.columns:
        if not isinstance(column, str) or column != column.lower() or not _COLUMN.fullmatch(column):
            raise ValidationError(
                "column names must be flat lower-case identifiers ([a-z0-9_.])",
                path=where,
                field=str(column),
            )
        unit = meta.units.get(column)
        if unit is None:
            raise ValidationError("column has no unit in the metadata", path=where, field=column)
        if unit not in KNOWN_UNITS:
            raise ValidationError(
                f"unknown unit {unit!r}; known units: {', '.join(sorted(KNOWN_UNITS))}",
                path=where,
                field=column,
            )
        if not pd.api.types.is_numeric_dtype(samples[column]) or pd.api.types.is_bool_dtype(
            samples[column]
        ):
            raise ValidationError(
                f"column is not numeric (dtype {samples[column].dtype})", path=where, field=column
            )
    extra_units = set(meta.units) - set(samples.columns)
    if extra_units:
        raise ValidationError(
            "unit given for a column that does not exist", path=where, field=sorted(extra_units)[0]
        )

    time = samples["time_s"].to_numpy(dtype=float)
    bad = ~np.isfinite(time)
    if bad.any():
        raise ValidationError(
            "time is not finite", path=where, frame=int(np.argmax(bad)), field="time_s"
        )
    if len(time):
        low, high = plausible_range(meta.modality, meta.units["time_s"])
        with np.errstate(over="ignore"):  # a span too large for a double is infinite, and refused
            span = time - time[0]
        beyond = _outside(span, low, high)
        if beyond.any():
            row = int(np.argmax(beyond))
            raise ValidationError(
                f"time {time[row]:g} s is {span[row]:g} s from the first sample; no recording spans more than "
                f"{high:g} s",
                path=where,
                frame=row,
                field="time_s",
            )
    steps = np.diff(time)
    if (steps == 0).any():
        raise ValidationError(
            "duplicated timestamp", path=where, frame=int(np.argmax(steps == 0)) + 1, field="time_s"
        )
    if (steps < 0).any():
        raise ValidationError(
            "time decreases", path=where, frame=int(np.argmax(steps < 0)) + 1, field="time_s"
        )

    # column by column, so validation never holds a second copy of the samples
    allowed_nan = meta.modality in GAP_MODALITIES
    first_bad: tuple[int, str, str] | None = None
    for column in samples.columns.drop("time_s"):
        values = samples[column].to_numpy(dtype=float)
        invalid = np.isinf(values) if allowed_nan else ~np.isfinite(values)
        low, high = plausible_range(meta.modality, meta.units[column])
        implausible = _outside(values, low, high)
        for mask, problem in ((invalid, _not_finite), (implausible, _implausible)):
            if mask.any():
                row = int(np.argmax(mask))
                if first_bad is None or row < first_bad[0]:
                    first_bad = (row, column, problem(float(values[row]), meta, column))
    if first_bad is not None:
        row, column, message = first_bad
        raise ValidationError(message, path=where, frame=row, field=column)
    return samples.reset_index(drop=True)


def _outside(values: np.ndarray, low: float, high: float) -> np.ndarray:
    """Where finite ``values`` lie outside ``[low, high]`` (infinities too; NaN never)."""
    return (values < low) | (values > high)


def _not_finite(value: float, meta: RecordingMeta, column: str) -> str:
    return (
        "infinite value"
        if np.isinf(value)
        else f"NaN value; the {meta.modality} modality allows no gaps"
    )


def _implausible(value: float, meta: RecordingMeta, column: str) -> str:
    unit = meta.units[column]
    low, high = plausible_range(meta.modality, unit)
    unit_text = "" if unit == "1" else f" {unit}"
    return (
        f"value {value:g} is outside [{low:g}, {high:g}]{unit_text}, which no {meta.modality} instrument "
        "produces (a corrupt file or a wrong unit)"
    )


_COLUMN = re.compile(r"[a-z0-9_.]+")
