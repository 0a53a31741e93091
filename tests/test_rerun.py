"""Rerun logging: what the helpers log is in the .rrd file when read back."""

from __future__ import annotations

import numpy as np
import pyarrow as pa

from workbench.viz.rerun import (
    label_colors,
    log_arrows,
    log_line_strips,
    log_markdown,
    log_mesh,
    log_points,
    log_tactile_image,
    log_time_series,
    read_rrd,
    study_recording,
)


def _column(batches: list[pa.RecordBatch], suffix: str) -> list:
    values = []
    for batch in batches:
        for name in batch.schema.names:
            if name.endswith(suffix):
                values.extend(batch.column(name).to_pylist())
    return values


def _write(path):
    with study_recording("demo", path) as stream:
        log_markdown(stream, "notes", "# Demo\nparameters")
        log_mesh(stream, "world/object", np.eye(3), np.array([[0, 1, 2]]))
        log_points(
            stream,
            "world/contacts",
            np.array([[0.0, 0.0, 0.1], [0.0, 0.1, 0.0]]),
            labels=["thumb", "index"],
            static=True,
        )
        log_time_series(stream, "series/q1", np.arange(5) * 0.1, np.arange(5.0) ** 2)
        log_time_series(
            stream, "series/pair", np.arange(3) * 0.5, np.ones((3, 2)), names=["region", "punctual"]
        )
        log_line_strips(
            stream, "world/lpp", [np.zeros((4, 3)), np.ones((2, 3))], labels=["a", "b"], static=True
        )
        for i in range(2):
            stream.set_time("time", duration=i * 0.01)
            log_arrows(stream, "world/forces", np.zeros((1, 3)), np.array([[0.0, 0.0, i + 1.0]]))
            log_tactile_image(stream, "world/tactile", np.full((11, 20), float(i)), vmax=10.0)


def test_logged_entities_read_back(tmp_path):
    path = tmp_path / "demo" / "demo.rrd"
    _write(path)
    chunks = read_rrd(path)
    assert {
        "/notes",
        "/world/object",
        "/world/contacts",
        "/series/q1",
        "/series/pair",
        "/world/lpp",
        "/world/forces",
        "/world/tactile",
    } <= set(chunks)
    assert _column(chunks["/world/contacts"], "labels") == [["thumb", "index"]]
    scalars = _column(chunks["/series/q1"], "Scalars:scalars")
    assert [s[0] for s in scalars] == [0.0, 1.0, 4.0, 9.0, 16.0]
    times = _column(chunks["/series/q1"], "time")
    assert len(times) == 5
    assert _column(chunks["/series/pair"], "names") == [["region", "punctual"]]
    assert len(_column(chunks["/world/tactile"], "buffer")) == 2
    assert _column(chunks["/notes"], "text") == [["# Demo\nparameters"]]


def test_no_wall_clock_timeline_and_same_content_twice(tmp_path):
    _write(tmp_path / "a.rrd")
    _write(tmp_path / "b.rrd")
    a, b = read_rrd(tmp_path / "a.rrd"), read_rrd(tmp_path / "b.rrd")
    for batches in a.values():
        for batch in batches:
            assert not any(name in ("log_time", "log_tick") for name in batch.schema.names)

    def content(chunks):
        return {
            entity: [
                {n: batch.column(n).to_pylist() for n in batch.schema.names if "RowId" not in n}
                for batch in batches
            ]
            for entity, batches in chunks.items()
        }

    assert content(a) == content(b)


def test_label_colors_are_stable():
    colors = label_colors(["b", "a", "b"])
    assert list(colors) == ["a", "b"]
    assert colors["a"].dtype == np.uint8 and colors["a"].shape == (3,)
    assert not np.array_equal(colors["a"], colors["b"])
