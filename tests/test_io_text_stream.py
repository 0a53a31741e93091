"""The streaming parse of numeric blocks: the same table and the same errors as a one-go parse, in bounded memory."""

from __future__ import annotations

import json
import subprocess
import sys

import numpy as np
import pandas as pd
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from workbench.errors import IngestError
from workbench.io import text
from workbench.io.text import read_numeric_arrow, read_numeric_columns, read_numeric_table

NAMES = ["a", "b", "c"]


def write(tmp_path, data: bytes, name: str = "f.csv"):
    path = tmp_path / name
    path.write_bytes(data)
    return path


def rows_text(values: np.ndarray, ends: list[str], blank_every: int = 0) -> str:
    lines = []
    for k, row in enumerate(values):
        if blank_every and k % blank_every == 0:
            lines.append(ends[k % len(ends)])
        cells = ["" if np.isnan(v) else repr(float(v)) for v in row]
        lines.append(",".join(cells) + ends[k % len(ends)])
    return "".join(lines)


@pytest.fixture(params=["one piece", "pieces", "pieces, column by column"])
def small_batches(request, monkeypatch):
    """Batches of a few rows, so that small files take many batches; streamed as one piece or as several."""
    monkeypatch.setattr(text, "_BLOCK_SIZE", 256)
    if request.param != "one piece":
        monkeypatch.setattr(text, "_PIECE_BYTES", 1000)
        monkeypatch.setattr(text.pa, "cpu_count", lambda: 3)
    if (
        request.param == "pieces, column by column"
    ):  # the copy without RecordBatch.to_tensor (pyarrow < 16)
        monkeypatch.setattr(text, "_TO_TENSOR", False)


def test_columns_layout_and_table_share_the_array(tmp_path):
    path = write(tmp_path, b"# h\nx,y\n1,2\n3,4\n5,6\n")
    names, values = read_numeric_columns(path, skip_lines=1)
    assert names == ["x", "y"]
    assert values.dtype == np.float64 and values.shape == (2, 3)
    assert values.flags.c_contiguous and values.flags.writeable
    np.testing.assert_array_equal(values, [[1, 3, 5], [2, 4, 6]])
    table = read_numeric_table(path, skip_lines=1)
    pd.testing.assert_frame_equal(table, pd.DataFrame(values.T, columns=names))
    assert isinstance(table.index, pd.RangeIndex)


@pytest.mark.parametrize(
    ("ends", "blank_every", "last_end"),
    [
        (["\n"], 0, True),
        (["\r\n"], 7, True),
        (["\n"], 1, False),  # every other line empty: the array gives up the room counted for them
        (["\r"], 0, True),  # lone CR line ends are not counted ahead: the array grows
        (["\r", "\n", "\r\n"], 5, False),
    ],
)
def test_many_batches_give_the_one_go_table(tmp_path, small_batches, ends, blank_every, last_end):
    rng = np.random.default_rng(3)
    values = rng.normal(size=(500, 3))
    values[rng.random(values.shape) < 0.05] = np.nan
    body = rows_text(values, ends, blank_every)
    if not last_end:
        body = body.rstrip("\r\n")
    path = write(tmp_path, ("a,b,c\n" + body).encode())
    table = read_numeric_table(path, skip_lines=0, allow_missing=True)
    np.testing.assert_array_equal(table.to_numpy(), values)
    pd.testing.assert_frame_equal(
        table, read_numeric_arrow(path, skip_lines=0, allow_missing=True).to_pandas()
    )


@pytest.mark.parametrize(
    ("bad", "field", "words"),
    [("1.0,x,2.0", "b", "not a number"), ("1.0,2.0", "c", "cells"), ("1.0,,2.0", "b", "blank")],
)
def test_errors_in_a_late_batch_name_line_and_field(tmp_path, small_batches, bad, field, words):
    lines = [f"{k}.5,{k},{-k}" for k in range(400)]
    lines[350] = bad
    path = write(tmp_path, ("# h\n" + "\n".join(lines) + "\n").encode())
    with pytest.raises(IngestError) as info:
        read_numeric_table(path, skip_lines=1, names=NAMES)
    assert (info.value.line, info.value.field) == (352, field)
    assert words in info.value.message
    with pytest.raises(IngestError) as whole:
        read_numeric_arrow(path, skip_lines=1, names=NAMES)
    assert str(whole.value) == str(info.value)


def test_only_empty_lines_is_no_data(tmp_path):
    path = write(tmp_path, b"a,b\n\n\r\n\n")
    with pytest.raises(IngestError, match="no data rows") as info:
        read_numeric_table(path, skip_lines=0)
    assert info.value.line == 2


@settings(max_examples=60, deadline=None)
@given(
    values=st.lists(
        st.lists(
            st.floats(allow_infinity=True, width=64) | st.just(float("nan")), min_size=3, max_size=3
        ),
        min_size=1,
        max_size=60,
    ),
    ends=st.lists(st.sampled_from(["\n", "\r\n", "\r"]), min_size=1, max_size=3),
    blank_every=st.integers(0, 4),
    block_size=st.sampled_from([64, 200, 1 << 20]),
    piece_bytes=st.sampled_from([1, 100, 8 << 20]),
)
def test_stream_equals_one_go_property(
    tmp_path_factory, values, ends, blank_every, block_size, piece_bytes
):
    values = np.array(values, dtype=float)
    path = write(
        tmp_path_factory.mktemp("stream"),
        ("a,b,c\n" + rows_text(values, ends, blank_every)).encode(),
    )
    with pytest.MonkeyPatch.context() as patch:
        patch.setattr(text, "_BLOCK_SIZE", block_size)
        patch.setattr(text, "_PIECE_BYTES", piece_bytes)
        patch.setattr(text.pa, "cpu_count", lambda: 4)
        outcomes = []
        for read in (read_numeric_table, lambda *a, **k: read_numeric_arrow(*a, **k).to_pandas()):
            try:
                outcomes.append(read(path, skip_lines=0, allow_missing=True))
            except IngestError as exc:  # a row longer than a small block: both refuse it alike
                outcomes.append(str(exc))
    if isinstance(outcomes[0], str) or isinstance(outcomes[1], str):
        assert block_size < 1 << 20 and outcomes[0] == outcomes[1]
        return
    pd.testing.assert_frame_equal(outcomes[0], outcomes[1])
    np.testing.assert_array_equal(outcomes[0].to_numpy(), values)


_MEMORY_PROBE = """
import sys, json, tracemalloc
import numpy as np, pandas as pd, pyarrow as pa
from workbench.io import read_recording
from workbench.io.mocap import write_motive_csv

n = 100_000
rng = np.random.default_rng(0)
columns = {"time_s": np.arange(n) / 120.0}
for b in range(2):
    q = rng.normal(size=(n, 4))
    q /= np.linalg.norm(q, axis=1, keepdims=True)
    for k, f in enumerate(("qx", "qy", "qz", "qw")):
        columns[f"b{b}.{f}"] = q[:, k]
    for f in ("x_m", "y_m", "z_m"):
        columns[f"b{b}.{f}"] = rng.uniform(-1, 1, n)
for m in range(4):
    for f in ("x_m", "y_m", "z_m"):
        columns[f"m{m}.{f}"] = np.where(rng.random(n) < 0.02, np.nan, rng.uniform(-1, 1, n))
write_motive_csv(pd.DataFrame(columns), sys.argv[1], length_units="Millimeters", frame_rate_hz=120.0)
del columns
pool = pa.default_memory_pool()
arrow_before = pool.max_memory()
tracemalloc.start()
samples = read_recording(sys.argv[1], "mocap").samples
numpy_peak = tracemalloc.get_traced_memory()[1]
print(json.dumps({"numpy": numpy_peak, "arrow": pool.max_memory() - arrow_before,
                  "frame": int(samples.memory_usage(deep=True).sum())}))
"""


def test_motive_reader_holds_the_samples_about_once(tmp_path):
    """Peak of numpy's (traced) and pyarrow's allocations while reading a 21.6 MB take: well under 2x."""
    output = subprocess.run(
        [sys.executable, "-c", _MEMORY_PROBE, str(tmp_path / "take.csv")],
        capture_output=True,
        text=True,
    )
    assert output.returncode == 0, output.stderr
    peaks = json.loads(output.stdout)
    assert (peaks["numpy"] + peaks["arrow"]) / peaks["frame"] < 2.0, peaks
