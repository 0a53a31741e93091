"""Calibration of resistive tactels: ADC counts to pressure in kPa and back.

The iObject's tactels are resistive: conductive foam between electrodes whose
resistance falls as it is pressed, read through a voltage divider by a 12-bit
ADC. The output "has the characteristic hyperbolic output curve [...] a
fine-grained signal near the low first contact range while still being able to
output discriminating values for high finger forces", and the softer foam used
in the grasp-quality study has a measurement range of 1 to 30 kPa; the tactels
differ slightly in sensitivity (paper 004, Sec. IV-B). The workbench models
this as a saturating hyperbola with a per-tactel gain and offset:

    counts_i(P) = offset_i + gain_i * full_scale * P / (P + p_half)        (1)

and reads a pressure by inverting (1) per tactel: with
``y = (counts_i - offset_i) / (gain_i * full_scale)``,

    P = p_half * y / (1 - y)                                              (2)

Pressures below ``noise_floor_kpa`` (including the small negative values that
readings just below the offset give) read 0; readings at or above the curve's
value at ``p_max_kpa`` (the foam's saturation) read ``p_max_kpa``.

Default parameters (:data:`DEFAULT_CALIBRATION`): ``full_scale = 4095`` (a
12-bit ADC), ``p_half = 10 kPa`` (so 1 kPa reads 372 counts, 30 kPa 3071:
the 1 to 30 kPa range spans three quarters of the ADC range), gain 1 and
offset 0 for every tactel, a noise floor of 0.5 kPa (half of the lowest
pressure of the sensitive range) and saturation at ``p_max = 100 kPa``.

Calibration file
----------------
UTF-8 JSON holding the parameters; ``gain`` and ``offset_count`` are either
one number for every tactel or an object mapping every tactel of the layout
(``t_<row>_<col>``) to its own value; missing keys take the defaults::

    {"model": "hyperbolic", "p_half_kpa": 10.0, "full_scale_count": 4095,
     "adc_max_count": 4095, "noise_floor_kpa": 0.5, "p_max_kpa": 100.0,
     "gain": {"t_0_0": 0.97, "t_0_1": 1.02, ...}, "offset_count": 12}
"""

from __future__ import annotations

import json
from collections.abc import Mapping, Sequence
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from workbench.data import file_sha256
from workbench.docstrings import fill_doc
from workbench.errors import IngestError
from workbench.io.text import read_fields_file

__all__ = [
    "DEFAULT_CALIBRATION",
    "TactileCalibration",
    "read_tactile_calibration",
    "write_tactile_calibration",
]

_MODEL = "hyperbolic"
_FILE_FIELDS = (
    "p_half_kpa",
    "full_scale_count",
    "adc_max_count",
    "noise_floor_kpa",
    "p_max_kpa",
    "gain",
    "offset_count",
)


def _is_number(value: Any) -> bool:
    return (
        isinstance(value, (int, float, np.integer, np.floating))
        and not isinstance(value, bool)
        and np.isfinite(value)
    )


@dataclass(frozen=True)
class TactileCalibration:
    """Parameters of the hyperbolic tactel model (module docstring, Eq. 1).

    Parameters
    ----------
    p_half_kpa
        Pressure at which a tactel of gain 1 reads half of ``full_scale_count``.
    full_scale_count
        Counts a tactel of gain 1 approaches at infinite pressure.
    adc_max_count
        Largest count the ADC can report (4095 for 12 bits); larger counts are invalid.
    noise_floor_kpa
        Pressures below this read 0.
    p_max_kpa
        Saturation: the largest pressure a reading can mean.
    gain, offset_count
        One value for every tactel, or tactel name -> value.
    source, sha256
        ``"default"`` or the calibration file and its SHA-256.

    Raises
    ------
    ValueError
        If a parameter is not finite, not positive where it must be, or
        ``noise_floor_kpa >= p_max_kpa``.

    References
    ----------
    "Evaluation of grasp quality measures on human grasps with a sensorized
    object" (paper 004), Sec. IV-B: resistive tactels with a hyperbolic output
    curve, measurement range 1 to 30 kPa, small tactel-to-tactel variations.
    """

    p_half_kpa: float = 10.0
    full_scale_count: float = 4095.0
    adc_max_count: float = 4095.0
    noise_floor_kpa: float = 0.5
    p_max_kpa: float = 100.0
    gain: float | Mapping[str, float] = 1.0
    offset_count: float | Mapping[str, float] = 0.0
    source: str = "default"
    sha256: str | None = field(default=None)

    def __post_init__(self) -> None:
        for name in ("p_half_kpa", "full_scale_count", "adc_max_count", "p_max_kpa"):
            value = getattr(self, name)
            if not _is_number(value) or not value > 0:
                raise ValueError(f"{name} must be a positive number, got {value!r}")
        if not _is_number(self.noise_floor_kpa) or not 0 <= self.noise_floor_kpa < self.p_max_kpa:
            raise ValueError(
                f"noise_floor_kpa must be in [0, p_max_kpa), got {self.noise_floor_kpa!r}"
            )
        for name in ("gain", "offset_count"):
            value = getattr(self, name)
            entries = value.values() if isinstance(value, Mapping) else [value]
            for entry in entries:
                if not _is_number(entry) or (name == "gain" and not entry > 0):
                    raise ValueError(
                        f"{name} entries must be {'positive ' if name == 'gain' else ''}numbers, got {entry!r}"
                    )

    def per_tactel(self, name: str, tactels: Sequence[str]) -> np.ndarray:
        """``gain`` or ``offset_count`` for each of ``tactels``, as an array.

        Raises
        ------
        ValueError
            If a per-tactel mapping lacks one of ``tactels``.
        """
        value = getattr(self, name)
        if not isinstance(value, Mapping):
            return np.full(len(tactels), float(value))
        missing = [t for t in tactels if t not in value]
        if missing:
            raise ValueError(f"{name} has no value for tactel {missing[0]!r}")
        return np.array([value[t] for t in tactels], dtype=float)

    @property
    def saturation_fraction(self) -> float:
        """``P / (P + p_half)`` at ``p_max_kpa``: the reading fraction of saturation."""
        return self.p_max_kpa / (self.p_max_kpa + self.p_half_kpa)

    def to_pressure(
        self, counts: np.ndarray, tactels: Sequence[str], *, out: np.ndarray | None = None
    ) -> np.ndarray:
        """Pressures in kPa of ADC readings (module docstring, Eq. 2).

        Parameters
        ----------
        counts
            Readings, shape ``(..., len(tactels))``, in ``[0, adc_max_count]``.
        tactels
            The tactel of each entry along the last axis.
        out
            Optional float64 array of the same shape for the result (may be ``counts`` itself).

        Returns
        -------
        numpy.ndarray
            kPa; 0 below ``noise_floor_kpa``, ``p_max_kpa`` at and above saturation.
        """
        scale = 1.0 / (self.per_tactel("gain", tactels) * self.full_scale_count)
        y = np.subtract(counts, self.per_tactel("offset_count", tactels), out=out, dtype=float)
        y *= scale
        saturated = y >= self.saturation_fraction
        np.copyto(y, self.saturation_fraction, where=saturated)
        np.divide(y, 1.0 - y, out=y)  # Eq. 2, in place: P = p_half * y / (1 - y)
        y *= self.p_half_kpa
        np.copyto(y, self.p_max_kpa, where=saturated)
        np.copyto(y, 0.0, where=y < self.noise_floor_kpa)
        return y

    def to_counts(
        self, pressure_kpa: np.ndarray, tactels: Sequence[str], *, exact: bool = False
    ) -> np.ndarray:
        """ADC readings of pressures (module docstring, Eq. 1).

        Parameters
        ----------
        pressure_kpa
            Non-negative pressures, shape ``(..., len(tactels))``; values above
            ``p_max_kpa`` read as saturated.
        tactels
            The tactel of each entry along the last axis.
        exact
            ``False``: rounded to whole counts and clipped to
            ``[0, adc_max_count]``, as the ADC reports them (int64);
            ``True``: the curve's real values (float64).

        Returns
        -------
        numpy.ndarray

        Raises
        ------
        ValueError
            If a pressure is negative or not finite.
        """
        pressure = np.asarray(pressure_kpa, dtype=float)
        if not np.isfinite(pressure).all() or (pressure < 0).any():
            raise ValueError("pressures must be finite and non-negative")
        pressure = np.minimum(pressure, self.p_max_kpa)
        gain = self.per_tactel("gain", tactels) * self.full_scale_count
        counts = self.per_tactel("offset_count", tactels) + gain * pressure / (
            pressure + self.p_half_kpa
        )
        if exact:
            return counts
        return np.clip(np.rint(counts), 0, self.adc_max_count).astype(np.int64)

    def to_dict(self) -> dict[str, Any]:
        """JSON-serialisable parameters (the calibration file's fields plus source and sha256)."""
        document = {"model": _MODEL, **asdict(self)}
        for name in ("gain", "offset_count"):
            value = getattr(self, name)
            document[name] = (
                {k: float(v) for k, v in value.items()}
                if isinstance(value, Mapping)
                else float(value)
            )
        return document


#: The documented default parameters (module docstring).
DEFAULT_CALIBRATION = TactileCalibration()


def read_tactile_calibration(path: str | Path) -> TactileCalibration:
    """Read a calibration file (format in the module docstring).

    Parameters
    ----------
    path
        The JSON file.

    Returns
    -------
    TactileCalibration
        With ``source`` the path as given and the file's SHA-256.

    Raises
    ------
    IngestError
        If the file cannot be read, is not JSON, names another model or an
        unknown field, or holds an invalid value (naming the field).
    """
    document = read_fields_file(path, "calibration file")
    if document.get("model", _MODEL) != _MODEL:
        raise IngestError(
            f"unknown calibration model {document['model']!r}; expected {_MODEL!r}",
            path=path,
            field="model",
        )
    unknown = sorted(set(document) - set(_FILE_FIELDS) - {"model"})
    if unknown:
        raise IngestError("unknown calibration field", path=path, field=unknown[0])
    values = {k: document[k] for k in _FILE_FIELDS if k in document}
    try:
        return TactileCalibration(**values, source=str(path), sha256=file_sha256(path))
    except (ValueError, TypeError) as exc:
        name = str(exc).split(" ")[0]
        raise IngestError(
            str(exc), path=path, field=name if name in _FILE_FIELDS else None
        ) from None


@fill_doc
def write_tactile_calibration(calibration: TactileCalibration, path: str | Path) -> Path:
    """Write a calibration file (format in the module docstring), deterministically.

    Parameters
    ----------
    calibration
        The parameters to store.
    %(destination)s

    Returns
    -------
    pathlib.Path
        The path written.
    """
    document = {k: v for k, v in calibration.to_dict().items() if k in _FILE_FIELDS or k == "model"}
    path = Path(path)
    path.write_text(json.dumps(document, indent=1) + "\n", encoding="utf-8")
    return path
