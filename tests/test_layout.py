"""TactileLayout: validation, grids, CSV round trips and the shipped iObject layout."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from workbench.data.layout import (
    LAYOUT_COLUMNS,
    TactileLayout,
    builtin_layout_names,
    load_builtin_layout,
    read_layout,
    tactel_name,
    write_layout,
)
from workbench.errors import IngestError
from workbench.geometry.iobject import iobject_layout


def flat_sheet(
    n_rows: int = 2, n_cols: int = 3, pitch: float = 0.01, skip: tuple[int, int] | None = None
) -> TactileLayout:
    """A flat sheet in the z = 0 plane, normals -z, optionally with one cell empty."""
    cells = [(r, c) for r in range(n_rows) for c in range(n_cols) if (r, c) != skip]
    rows = np.array([r for r, _ in cells])
    cols = np.array([c for _, c in cells])
    table = pd.DataFrame(
        {
            "tactel": [tactel_name(r, c) for r, c in cells],
            "row": rows,
            "col": cols,
            "u_m": (cols + 0.5) * pitch,
            "v_m": (rows + 0.5) * pitch,
            "x_m": (cols + 0.5) * pitch,
            "y_m": (rows + 0.5) * pitch,
            "z_m": np.zeros(len(cells)),
            "nx": np.zeros(len(cells)),
            "ny": np.zeros(len(cells)),
            "nz": -np.ones(len(cells)),
            "area_m2": np.full(len(cells), pitch**2),
            "face": np.zeros(len(cells), dtype=int),
        }
    )
    return TactileLayout(table=table, name="sheet", n_rows=n_rows, n_cols=n_cols)


def test_columns_are_normalised_in_order_and_copied():
    layout = flat_sheet()
    shuffled = layout.table[list(reversed(LAYOUT_COLUMNS))]
    again = TactileLayout(table=shuffled, name="sheet", n_rows=2, n_cols=3)
    assert list(again.table.columns) == list(LAYOUT_COLUMNS)
    assert again == layout
    shuffled.loc[0, "x_m"] = 99.0
    assert again.table.loc[0, "x_m"] != 99.0


@pytest.mark.parametrize(
    "column, value, message",
    [
        ("nx", 0.5, "column 'nx': tactel 't_0_1'"),
        ("area_m2", 0.0, "column 'area_m2': tactel 't_0_1'"),
        ("row", 5, "column 'row': tactel 't_0_1'"),
        ("col", -1, "column 'col': tactel 't_0_1'"),
        ("x_m", np.nan, "column 'x_m': tactel 't_0_1'"),
        ("tactel", "t_0_0", "column 'tactel': tactel 't_0_0'"),
        ("face", -2, "column 'face': tactel 't_0_1'"),
    ],
)
def test_validation_names_column_and_tactel(column, value, message):
    table = flat_sheet().table.copy()
    table[column] = table[column].astype(object)
    table.loc[1, column] = value
    with pytest.raises(ValueError, match=message.replace("(", r"\(")):
        TactileLayout(table=table, name="sheet", n_rows=2, n_cols=3)


def test_duplicate_tactels_are_rejected():
    table = flat_sheet().table.copy()
    table.loc[1, ["tactel", "col"]] = ["t_0_0", 0]
    with pytest.raises(ValueError, match="column 'tactel': tactel 't_0_0' appears more than once"):
        TactileLayout(table=table, name="sheet", n_rows=2, n_cols=3)


def test_bad_metadata_and_missing_column():
    table = flat_sheet().table
    with pytest.raises(ValueError, match="n_rows"):
        TactileLayout(table=table, name="sheet", n_rows=0, n_cols=3)
    with pytest.raises(ValueError, match="wrap_u_m"):
        TactileLayout(table=table, name="sheet", n_rows=2, n_cols=3, wrap_u_m=-1.0)
    with pytest.raises(ValueError, match="u outside"):
        TactileLayout(table=table, name="sheet", n_rows=2, n_cols=3, wrap_u_m=0.02)
    with pytest.raises(ValueError, match="name"):
        TactileLayout(table=table, name=" padded", n_rows=2, n_cols=3)
    with pytest.raises(ValueError, match="lacks column"):
        TactileLayout(table=table.drop(columns="face"), name="sheet", n_rows=2, n_cols=3)


def test_grid_round_trip_with_hole_and_dataframe_input():
    layout = flat_sheet(skip=(1, 1))
    values = np.arange(2 * layout.n_tactels, dtype=float).reshape(2, layout.n_tactels)
    grid = layout.to_grid(values)
    assert grid.shape == (2, 2, 3)
    assert np.isnan(grid[:, 1, 1]).all()
    assert grid[1, 0, 2] == values[1, layout.tactels.index("t_0_2")]
    np.testing.assert_array_equal(layout.from_grid(grid), values)
    frame = pd.DataFrame(values, columns=layout.tactels)[list(reversed(layout.tactels))]
    frame.insert(0, "time_s", [0.0, 1.0])
    np.testing.assert_array_equal(layout.to_grid(frame), grid)
    np.testing.assert_array_equal(layout.to_grid(frame.iloc[1]), grid[1])
    with pytest.raises(ValueError, match="last axis"):
        layout.to_grid(np.zeros(3))
    with pytest.raises(ValueError, match="lack tactel"):
        layout.to_grid(frame.drop(columns="t_0_0"))
    with pytest.raises(ValueError, match="grid must end"):
        layout.from_grid(np.zeros((3, 2)))


def test_positions_and_normals_follow_table_order():
    layout = flat_sheet()
    assert layout.positions().shape == (6, 3)
    np.testing.assert_array_equal(layout.normals(), np.tile([0.0, 0.0, -1.0], (6, 1)))
    np.testing.assert_array_equal(layout.sheet_positions(), layout.positions()[:, :2])


@settings(deadline=None, max_examples=25)
@given(
    coords=st.lists(st.floats(-1e3, 1e3, allow_nan=False, width=64), min_size=6, max_size=6),
    area=st.floats(1e-12, 1.0),
    name=st.text(st.characters(blacklist_categories=("Cs",)), min_size=1, max_size=12),
)
def test_csv_round_trip_is_exact(tmp_path_factory, coords, area, name):
    table = flat_sheet().table.copy()
    table["x_m"] = coords
    table["area_m2"] = area
    direction = np.array([0.3, -0.4, 1.0 / 3.0])
    table[["nx", "ny", "nz"]] = direction / np.linalg.norm(direction)
    name = name.splitlines()[0].strip() if name.strip() else ""
    layout = TactileLayout(table=table, name=name or "x", n_rows=2, n_cols=3, wrap_u_m=0.1)
    path = write_layout(layout, tmp_path_factory.mktemp("layout") / "layout.csv")
    assert read_layout(path) == layout


def test_read_errors_name_file_and_field(tmp_path):
    path = write_layout(flat_sheet(), tmp_path / "ok.csv")
    text = path.read_text()
    bad = tmp_path / "bad.csv"
    bad.write_text(text.replace("# n_rows: 2", "# n_rows: two"))
    with pytest.raises(IngestError, match="bad.csv, line 3, field 'n_rows'"):
        read_layout(bad)
    bad.write_text(text.replace("# n_cols: 3\n", ""))
    with pytest.raises(IngestError, match="field 'n_cols'"):
        read_layout(bad)
    lines = text.splitlines(keepends=True)
    lines[-1] = lines[-1].replace(",-1.0,", ",-2.0,")
    bad.write_text("".join(lines))
    with pytest.raises(IngestError, match="field 'nz'|field 'nx'"):
        read_layout(bad)
    with pytest.raises(IngestError, match="cannot read"):
        read_layout(tmp_path / "missing.csv")


def test_shipped_iobject_layout_equals_generated():
    assert "iobject" in builtin_layout_names()
    shipped, generated = load_builtin_layout("iobject"), iobject_layout()
    assert (shipped.name, shipped.grid_shape, shipped.wrap_u_m) == (
        generated.name,
        generated.grid_shape,
        0.2,
    )
    pd.testing.assert_frame_equal(
        shipped.table, generated.table, check_exact=False, rtol=0, atol=1e-15
    )
    with pytest.raises(ValueError, match="unknown built-in layout"):
        load_builtin_layout("../layout")


def test_a_layout_file_that_is_not_text_is_an_ingest_error(tmp_path):
    from workbench.data.layout import read_layout
    from workbench.errors import IngestError

    path = tmp_path / "binary.csv"
    path.write_bytes(b"# tactile layout\n\xff\xfe\x00bad")
    with pytest.raises(IngestError, match="not UTF-8"):
        read_layout(path)
