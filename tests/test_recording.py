"""Recording validation: every rule of the data model rejects what it should."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest
from conftest import make_glove_recording

from workbench.data import Recording, RecordingMeta
from workbench.errors import ValidationError


def _meta(modality="glove", columns=("time_s", "a"), units=None, **kw):
    units = units or {c: ("s" if c == "time_s" else "1") for c in columns}
    return RecordingMeta(modality=modality, units=units, source_path="f.csv", **kw)


def _rec(data, modality="glove", units=None, **kw):
    frame = pd.DataFrame(data)
    return Recording(frame, _meta(modality, tuple(frame.columns), units, **kw))


def test_valid_recording_exposes_samples_and_metadata():
    rec = make_glove_recording(n=11)
    assert rec.n_samples == 11
    assert rec.duration_s == pytest.approx(0.10)
    assert rec.channels() == ["thumb_mcp", "index_mcp"]
    assert rec.values().shape == (11, 2)
    assert "glove" in repr(rec) and "s01" in repr(rec)


@pytest.mark.parametrize(
    ("data", "field", "frame", "message"),
    [
        ({"a": [1.0, 2.0]}, "time_s", None, "no time column"),
        ({"time_s": [0.0, np.nan, 0.2], "a": [1, 2, 3]}, "time_s", 1, "not finite"),
        ({"time_s": [0.0, np.inf], "a": [1, 2]}, "time_s", 1, "not finite"),
        ({"time_s": [0.0, 0.1, 0.1], "a": [1, 2, 3]}, "time_s", 2, "duplicated"),
        ({"time_s": [0.0, 0.2, 0.1], "a": [1, 2, 3]}, "time_s", 2, "decreases"),
        ({"time_s": [0.0, 0.1, 0.2], "a": [1.0, np.nan, 3.0]}, "a", 1, "NaN"),
        ({"time_s": [0.0, 0.1], "a": [1.0, np.inf]}, "a", 1, "infinite"),
        ({"time_s": [0.0, 0.1], "a": ["x", "y"]}, "a", None, "not numeric"),
        ({"time_s": [0.0, 0.1], "a": [True, False]}, "a", None, "not numeric"),
        ({"time_s": [0.0, 0.1], "Fx": [1.0, 2.0]}, "Fx", None, "lower-case"),
    ],
)
def test_rejected_samples_name_the_frame_and_field(data, field, frame, message):
    with pytest.raises(ValidationError) as info:
        _rec(data)
    err = info.value
    assert err.field == field
    assert err.frame == frame
    assert message in str(err)
    assert "f.csv" in str(err)


def test_mocap_allows_nan_gaps_but_not_infinities():
    rec = _rec(
        {"time_s": [0.0, 0.1, 0.2], "thumb.x_m": [0.1, np.nan, 0.1]},
        modality="mocap",
        units={"time_s": "s", "thumb.x_m": "m"},
    )
    assert np.isnan(rec.values()[1, 0])
    with pytest.raises(ValidationError, match="infinite"):
        _rec(
            {"time_s": [0.0, 0.1], "thumb.x_m": [0.1, np.inf]},
            modality="mocap",
            units={"time_s": "s", "thumb.x_m": "m"},
        )


def test_units_must_be_known_and_complete():
    with pytest.raises(ValidationError, match="unknown unit") as info:
        _rec(
            {"time_s": [0.0], "fx_n": [1.0]},
            modality="haptic",
            units={"time_s": "s", "fx_n": "lbf"},
        )
    assert info.value.field == "fx_n"
    with pytest.raises(ValidationError, match="no unit") as info:
        _rec({"time_s": [0.0], "fx_n": [1.0]}, modality="haptic", units={"time_s": "s"})
    assert info.value.field == "fx_n"
    with pytest.raises(ValidationError, match="does not exist"):
        _rec({"time_s": [0.0]}, units={"time_s": "s", "ghost": "1"})


def test_metadata_rules():
    with pytest.raises(ValidationError, match="unknown modality"):
        _rec({"time_s": [0.0]}, modality="eeg")
    with pytest.raises(ValidationError) as info:
        _rec({"time_s": [0.0]}, trial=-1)
    assert info.value.field == "trial"
    with pytest.raises(ValidationError) as info:
        _rec({"time_s": [0.0]}, sample_rate_hz=0.0)
    assert info.value.field == "sample_rate_hz"
    with pytest.raises(ValidationError) as info:
        _rec({"time_s": [0.0]}, extra={"bad": object()})
    assert info.value.field == "extra"


def test_metadata_json_round_trip():
    meta = make_glove_recording().meta.replace(
        extra={"calibration": {"min": [1, 2], "max": [3.5, 4]}}
    )
    assert RecordingMeta.from_json(meta.to_json()) == meta


def test_equality_compares_samples_and_metadata():
    a, b = make_glove_recording(), make_glove_recording()
    assert a == b
    assert a != make_glove_recording(trial=2)
    assert a != b.with_meta(subject="s02")
