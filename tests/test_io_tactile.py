"""Tests of the tactile readers, writers and the resistive calibration model."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from workbench.data.layout import TactileLayout, load_builtin_layout, tactel_name, write_layout
from workbench.errors import FormatError, IngestError
from workbench.io import read_recording
from workbench.io.tactile import (
    read_iobject_csv,
    read_iobject_npy,
    read_iobject_npz,
    write_iobject_csv,
    write_iobject_npy,
    write_iobject_npz,
)
from workbench.io.tactile.calibration import (
    DEFAULT_CALIBRATION,
    TactileCalibration,
    read_tactile_calibration,
    write_tactile_calibration,
)

SAMPLES = Path(__file__).resolve().parents[1] / "datasets" / "samples" / "tactile"
LAYOUT = load_builtin_layout("iobject")
TACTELS = LAYOUT.tactels


def quantisation_bound(
    pressure: np.ndarray, calibration: TactileCalibration, gain: np.ndarray
) -> np.ndarray:
    """Half a count's worth of pressure at ``pressure``: |dP/dcount| / 2 from Eq. 2, plus rounding slack."""
    y = pressure / (pressure + calibration.p_half_kpa)
    return (
        0.5 * calibration.p_half_kpa / (gain * calibration.full_scale_count * (1 - y) ** 2) * 1.05
        + 1e-9
    )


def pressures(n_frames: int, seed: int) -> np.ndarray:
    """Zero or between the noise floor and 40 kPa."""
    rng = np.random.default_rng(seed)
    p = rng.uniform(DEFAULT_CALIBRATION.noise_floor_kpa + 0.05, 40.0, (n_frames, LAYOUT.n_tactels))
    p[rng.random(p.shape) < 0.6] = 0.0
    return p


def test_default_curve_matches_its_documentation():
    counts = DEFAULT_CALIBRATION.to_counts(np.array([[1.0], [30.0]]), ["t_0_0"])
    assert counts[:, 0].tolist() == [372, 3071]  # module docstring: 1 kPa -> 372, 30 kPa -> 3071
    assert DEFAULT_CALIBRATION.full_scale_count == 4095  # 12-bit ADC


def test_curve_is_monotonic_and_inverts():
    p = np.linspace(0.0, DEFAULT_CALIBRATION.p_max_kpa, 2001)[:, None]
    counts = DEFAULT_CALIBRATION.to_counts(p, ["t_0_0"], exact=True)
    assert (np.diff(counts[:, 0]) > 0).all()
    back = DEFAULT_CALIBRATION.to_pressure(counts, ["t_0_0"])
    above = p[:, 0] >= DEFAULT_CALIBRATION.noise_floor_kpa
    np.testing.assert_allclose(back[above, 0], p[above, 0], rtol=1e-9)
    np.testing.assert_array_equal(back[~above, 0], 0.0)


def test_noise_floor_offset_and_saturation():
    calibration = TactileCalibration(offset_count=20.0, noise_floor_kpa=0.5)
    readings = np.array([[0.0], [15.0], [20.0], [4095.0]])
    p = calibration.to_pressure(readings, ["t_0_0"])[:, 0]
    assert p[0] == p[1] == p[2] == 0.0  # below the offset or the noise floor
    assert p[3] == calibration.p_max_kpa  # saturated


def test_per_tactel_gain_scales_the_reading():
    gain = {"t_0_0": 1.0, "t_0_1": 0.8}
    calibration = TactileCalibration(gain=gain, offset_count={"t_0_0": 10.0, "t_0_1": 30.0})
    p = np.array([[5.0, 5.0], [25.0, 25.0]])
    counts = calibration.to_counts(p, ["t_0_0", "t_0_1"], exact=True)
    assert counts[0, 1] - 30 == pytest.approx(0.8 * (counts[0, 0] - 10))
    np.testing.assert_allclose(calibration.to_pressure(counts, ["t_0_0", "t_0_1"]), p, rtol=1e-12)
    with pytest.raises(ValueError):
        calibration.per_tactel("gain", ["t_5_5"])


@pytest.mark.parametrize(
    "kwargs",
    [
        {"p_half_kpa": 0.0},
        {"noise_floor_kpa": 200.0},
        {"gain": {"t_0_0": -1.0}},
        {"adc_max_count": float("nan")},
    ],
)
def test_calibration_refuses_bad_parameters(kwargs):
    with pytest.raises(ValueError):
        TactileCalibration(**kwargs)


def test_to_counts_refuses_negative_pressure():
    with pytest.raises(ValueError):
        DEFAULT_CALIBRATION.to_counts(np.array([[-1.0]]), ["t_0_0"])


def test_calibration_file_round_trip_and_errors(tmp_path):
    gain = {t: 0.9 + 0.001 * i for i, t in enumerate(TACTELS)}
    calibration = TactileCalibration(gain=gain, offset_count=12.0, noise_floor_kpa=0.3)
    path = write_tactile_calibration(calibration, tmp_path / "cal.json")
    again = read_tactile_calibration(path)
    assert again.gain == gain and again.offset_count == 12.0 and again.noise_floor_kpa == 0.3
    assert again.source == str(path) and len(again.sha256) == 64
    assert (
        write_tactile_calibration(again, tmp_path / "cal2.json").read_bytes() == path.read_bytes()
    )
    path.write_text('{"model": "linear"}')
    with pytest.raises(IngestError) as info:
        read_tactile_calibration(path)
    assert info.value.field == "model"
    path.write_text('{"p_half_kpa": -2}')
    with pytest.raises(IngestError) as info:
        read_tactile_calibration(path)
    assert info.value.field == "p_half_kpa"


WRITERS = {
    "iobject-csv": lambda t, grid, path, **kw: write_iobject_csv(
        t, grid, path.with_suffix(".csv"), **kw
    ),
    "iobject-npz": lambda t, grid, path, **kw: write_iobject_npz(
        t, grid, path.with_suffix(".npz"), **kw
    ),
}


@pytest.mark.parametrize("format_id", sorted(WRITERS))
def test_round_trip_of_known_pressures(tmp_path, format_id):
    gain = {
        t: g for t, g in zip(TACTELS, np.random.default_rng(5).uniform(0.9, 1.05, len(TACTELS)))
    }
    calibration = TactileCalibration(gain=gain, offset_count=10.0)
    p = pressures(40, seed=6)
    counts = calibration.to_counts(p, TACTELS)
    time_s = np.arange(40) / 300.0
    path = WRITERS[format_id](time_s, LAYOUT.to_grid(counts), tmp_path / "frames")
    recording = read_recording(
        path, "tactile", calibration=calibration, meta={"subject": "s02", "trial": 1}
    )
    assert recording.meta.format == format_id
    assert list(recording.samples.columns) == ["time_s", *TACTELS]
    assert set(recording.meta.units.values()) == {"s", "kPa"}
    np.testing.assert_array_equal(recording.time_s, time_s)
    read = recording.values(TACTELS)
    g = calibration.per_tactel("gain", TACTELS)
    assert (np.abs(read - p) <= quantisation_bound(p, calibration, g)).all()
    np.testing.assert_array_equal(read == 0, p == 0)
    assert recording.meta.extra["calibration"]["offset_count"] == 10.0
    assert recording.meta.extra["layout"]["name"] == "iobject"
    assert recording.meta.sample_rate_hz == 300.0 and recording.meta.subject == "s02"


@settings(max_examples=15, deadline=None)
@given(
    seed=st.integers(0, 2**32 - 1),
    n_frames=st.integers(1, 12),
    rate=st.sampled_from([100.0, 300.0]),
)
def test_round_trip_property_csv(tmp_path_factory, seed, n_frames, rate):
    p = pressures(n_frames, seed)
    counts = DEFAULT_CALIBRATION.to_counts(p, TACTELS)
    path = write_iobject_csv(
        None, LAYOUT.to_grid(counts), tmp_path_factory.mktemp("t") / "f.csv", sample_rate_hz=rate
    )
    recording = read_iobject_csv(path)
    np.testing.assert_allclose(recording.time_s, np.arange(n_frames) / rate, atol=1e-12)
    expected = DEFAULT_CALIBRATION.to_pressure(counts.astype(float), TACTELS)
    np.testing.assert_array_equal(recording.values(TACTELS), expected)


def test_npy_round_trip_and_deterministic_npz(tmp_path):
    p = pressures(10, seed=7)
    grid = LAYOUT.to_grid(DEFAULT_CALIBRATION.to_counts(p, TACTELS))
    recording = read_iobject_npy(write_iobject_npy(grid, tmp_path / "f.npy"), sample_rate_hz=100.0)
    np.testing.assert_array_equal(recording.time_s, np.arange(10) / 100.0)
    a = write_iobject_npz(np.arange(10) / 300.0, grid, tmp_path / "a.npz")
    b = write_iobject_npz(np.arange(10) / 300.0, grid, tmp_path / "b.npz")
    assert a.read_bytes() == b.read_bytes()
    np.testing.assert_array_equal(read_iobject_npz(a).values(), recording.values())


def test_csv_column_order_does_not_matter(tmp_path):
    counts = DEFAULT_CALIBRATION.to_counts(pressures(5, seed=8), TACTELS)
    path = write_iobject_csv(np.arange(5) / 300.0, LAYOUT.to_grid(counts), tmp_path / "a.csv")
    lines = path.read_text().splitlines()
    order = np.random.default_rng(9).permutation(len(lines[5].split(",")))
    other = tmp_path / "b.csv"
    other.write_text(
        "\n".join(lines[:5] + [",".join(np.array(line.split(","))[order]) for line in lines[5:]])
        + "\n"
    )
    assert read_iobject_csv(other).samples.equals(read_iobject_csv(path).samples)


def test_dropped_frames_and_frame_time(tmp_path):
    frame = np.array([100, 101, 103, 104, 107])
    grid = np.zeros((5, *LAYOUT.grid_shape), dtype=int)
    recording = read_iobject_csv(write_iobject_csv(None, grid, tmp_path / "f.csv", frame=frame))
    assert (
        recording.meta.extra["dropped_frames"] == 3 and recording.meta.extra["first_frame"] == 100
    )
    np.testing.assert_allclose(recording.time_s, (frame - 100) / 300.0, atol=1e-12)


def small_layout(tmp_path) -> Path:
    """A 2 x 3 sheet with one empty cell: 5 tactels on a flat plate."""
    cells = [(0, 0), (0, 1), (0, 2), (1, 0), (1, 2)]
    table = pd.DataFrame(
        {
            "tactel": [tactel_name(r, c) for r, c in cells],
            "row": [r for r, _ in cells],
            "col": [c for _, c in cells],
            "u_m": [0.005 + 0.01 * c for _, c in cells],
            "v_m": [0.005 + 0.01 * r for r, _ in cells],
            "x_m": [0.01 * c for _, c in cells],
            "y_m": [0.01 * r for r, _ in cells],
            "z_m": 0.0,
            "nx": 0.0,
            "ny": 0.0,
            "nz": -1.0,
            "area_m2": 1e-4,
            "face": 0,
        }
    )
    return write_layout(
        TactileLayout(table, name="plate", n_rows=2, n_cols=3), tmp_path / "plate.csv"
    )


def test_other_layouts_are_data(tmp_path):
    layout_path = small_layout(tmp_path)
    grid = np.zeros((3, 2, 3), dtype=int)
    grid[:, 0, 1] = [0, 372, 3071]
    frames = write_iobject_csv(
        np.arange(3) / 100.0, grid, tmp_path / "plate_frames.csv", layout="plate.csv"
    )
    recording = read_recording(frames, "tactile")
    assert recording.channels() == ["t_0_0", "t_0_1", "t_0_2", "t_1_0", "t_1_2"]
    np.testing.assert_allclose(recording.samples["t_0_1"], [0.0, 1.0, 30.0], rtol=1e-3)
    assert recording.meta.extra["layout"]["name"] == "plate"
    assert recording.meta.extra["layout"]["source"] == str(layout_path)
    with pytest.raises(IngestError) as info:  # the iObject layout does not fit these columns
        read_iobject_csv(frames, layout="iobject")
    assert "wrong number of tactels" in info.value.message and info.value.line == 6
    npz = write_iobject_npz(np.arange(3) / 100.0, grid, tmp_path / "plate.npz", layout="plate.csv")
    assert read_iobject_npz(npz).samples.equals(recording.samples)


@pytest.mark.parametrize(
    ("value", "words"),
    [(-1, "negative count"), (4096, "above the ADC maximum"), ("nan", "not finite")],
)
def test_bad_readings_name_line_and_tactel(tmp_path, value, words):
    path = write_iobject_csv(
        np.arange(4) / 300.0, np.zeros((4, *LAYOUT.grid_shape), dtype=int), tmp_path / "f.csv"
    )
    lines = path.read_text().splitlines()
    cells = lines[8].split(",")
    cells[2 + 37] = str(value)
    lines[8] = ",".join(cells)
    path.write_text("\n".join(lines) + "\n")
    with pytest.raises(IngestError) as info:
        read_recording(path, "tactile")
    assert (info.value.line, info.value.field) == (9, TACTELS[37])
    assert words in info.value.message


def test_negative_pressure_in_kpa_files(tmp_path):
    grid = np.zeros((3, *LAYOUT.grid_shape))
    grid[1, 4, 7] = 12.5
    path = write_iobject_npz(np.arange(3) / 300.0, grid, tmp_path / "p.npz", values="kPa")
    recording = read_recording(path, "tactile")
    assert recording.samples["t_4_7"][1] == 12.5 and recording.meta.extra["calibration"] is None
    members = dict(np.load(path))
    members["pressure_kpa"][2, 0, 0] = -0.5
    np.savez(tmp_path / "neg.npz", **members)
    with pytest.raises(IngestError) as info:
        read_recording(tmp_path / "neg.npz", "tactile")
    assert (info.value.frame, info.value.field) == (2, "t_0_0")
    assert "negative pressure" in info.value.message


def test_npz_member_errors(tmp_path):
    grid = np.zeros((3, *LAYOUT.grid_shape), dtype=np.uint16)
    np.savez(tmp_path / "shape.npz", time_s=np.arange(3) / 300.0, counts=grid[:, :, :10])
    with pytest.raises(IngestError) as info:
        read_recording(tmp_path / "shape.npz", "tactile")
    assert info.value.field == "counts" and "wrong number of tactels" in info.value.message
    np.savez(tmp_path / "time.npz", time_s=np.array([0.0, 0.1, 0.1]), counts=grid)
    with pytest.raises(IngestError) as info:
        read_recording(tmp_path / "time.npz", "tactile")
    assert (info.value.frame, info.value.field) == (2, "time_s")
    np.savez(tmp_path / "short.npz", time_s=np.arange(2) / 300.0, counts=grid)
    with pytest.raises(IngestError) as info:
        read_recording(tmp_path / "short.npz", "tactile")
    assert info.value.field == "time_s"


def test_detection_and_wrong_format(tmp_path):
    for name, format_id in [
        ("s01_power_iobject.csv", "iobject-csv"),
        ("s01_pinch_iobject.npz", "iobject-npz"),
        ("s02_tripod_iobject.npy", "iobject-npy"),
    ]:
        recording = read_recording(SAMPLES / name, "tactile")
        assert recording.meta.format == format_id and recording.n_samples > 0
    with pytest.raises(FormatError, match="it looks like iobject-csv"):
        read_recording(SAMPLES / "s01_power_iobject.csv", "tactile", format="iobject-npz")
    with pytest.raises(FormatError):
        read_recording(SAMPLES / "iobject_calibration.json", "tactile")


def test_sample_with_calibration_file_and_dropped_frame():
    recording = read_recording(
        SAMPLES / "s01_pinch_iobject.npz",
        "tactile",
        calibration=str(SAMPLES / "iobject_calibration.json"),
    )
    assert (
        recording.meta.extra["dropped_frames"] == 1 and recording.meta.extra["first_frame"] == 1000
    )
    assert recording.meta.extra["calibration"]["offset_count"] == 8.0
    assert recording.values().max() > 20.0  # the pinch peaks near 28 kPa


@pytest.mark.parametrize(
    "kwargs",
    [
        {"counts": np.zeros((2, 11, 19))},
        {"counts": np.full((2, 11, 20), 0.5)},
        {"counts": np.full((2, 11, 20), -1)},
        {"counts": np.zeros((2, 11, 20)), "time_s": np.zeros(3)},
        {"counts": np.zeros((2, 11, 20)), "values": "volts"},
        {"counts": np.zeros((2, 11, 20)), "layout": "no_such_layout"},
    ],
)
def test_writers_refuse_bad_input(tmp_path, kwargs):
    counts = kwargs.pop("counts")
    time_s = kwargs.pop("time_s", np.arange(len(counts)) / 300.0)
    with pytest.raises(ValueError):
        write_iobject_csv(time_s, counts, tmp_path / "x.csv", **kwargs)
