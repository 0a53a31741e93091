"""Dataset store: round trips, idempotent re-adds, conflicts and atomic writes."""

from __future__ import annotations

import hashlib
import os
from pathlib import Path

import pandas as pd
import pytest
from conftest import make_glove_recording

from workbench.data import (
    CATALOG_COLUMNS,
    Dataset,
    Recording,
    make_recording_id,
    read_recording_file,
)
from workbench.errors import DatasetError


def snapshot(folder: Path) -> dict[str, str]:
    """Every file under ``folder`` with the SHA-256 of its bytes."""
    return {
        str(p.relative_to(folder)): hashlib.sha256(p.read_bytes()).hexdigest()
        for p in sorted(folder.rglob("*"))
        if p.is_file()
    }


def test_round_trip(tmp_path):
    ds = Dataset.create(tmp_path / "ds", description="test")
    recs = [make_glove_recording(trial=t) for t in (1, 2, 3)]
    result = ds.add(recs)
    assert result.added == [
        "glove-s01-mug-medium_wrap-t01",
        "glove-s01-mug-medium_wrap-t02",
        "glove-s01-mug-medium_wrap-t03",
    ]
    reopened = Dataset.open(tmp_path / "ds")
    assert list(reopened.catalog.columns) == list(CATALOG_COLUMNS)
    assert len(reopened) == 3
    for rec, rid in zip(recs, reopened.ids()):
        assert reopened.read(rid) == rec
        assert read_recording_file(tmp_path / "ds" / "recordings" / f"{rid}.parquet") == rec
    row = reopened.catalog.iloc[0]
    assert row["n_samples"] == 50 and row["sample_rate_hz"] == 100.0 and row["trial"] == 1
    assert (tmp_path / "ds" / "dataset.json").is_file()


def test_filter_and_read_many(tmp_path):
    ds = Dataset.create(tmp_path / "ds")
    ds.add([make_glove_recording(trial=t, subject=s) for s in ("s01", "s02") for t in (1, 2)])
    assert len(ds.filter("subject == 's02'")) == 2
    assert len(ds.filter("trial > 1", subject="s01")) == 1
    assert [r.meta.trial for r in ds.read_many(query="subject == 's01'")] == [1, 2]
    with pytest.raises(DatasetError, match="invalid catalog query"):
        ds.filter("subject ==")
    with pytest.raises(DatasetError, match="no recording"):
        ds.read("glove-nobody")


def test_re_adding_the_same_source_is_idempotent(tmp_path):
    ds = Dataset.create(tmp_path / "ds")
    rec = make_glove_recording()
    ds.add([rec])
    before = snapshot(tmp_path / "ds")
    result = ds.add([rec])
    assert result.added == [] and result.skipped == [make_recording_id(rec.meta)]
    assert "already present" in result.summary()
    assert snapshot(tmp_path / "ds") == before


def test_conflicting_ids_and_relabelled_sources_are_refused(tmp_path):
    ds = Dataset.create(tmp_path / "ds")
    ds.add([make_glove_recording()])
    other_file_same_id = make_glove_recording(sha256="f" * 64)
    with pytest.raises(DatasetError, match="already taken"):
        ds.add([other_file_same_id])
    same_file_other_labels = make_glove_recording().with_meta(subject="s09")
    with pytest.raises(DatasetError, match="already in the dataset"):
        ds.add([same_file_other_labels])
    with pytest.raises(DatasetError, match="both be named"):
        ds.add(
            [
                make_glove_recording(trial=7, sha256="a" * 64),
                make_glove_recording(trial=7, sha256="b" * 64),
            ]
        )


def test_ids_are_readable_and_fall_back_to_the_file_stem():
    rec = make_glove_recording(trial=3)
    assert make_recording_id(rec.meta) == "glove-s01-mug-medium_wrap-t03"
    bare = rec.meta.replace(
        subject=None, object=None, grasp_type=None, trial=None, source_path="/x/Take 12.csv"
    )
    assert make_recording_id(bare) == "glove-take_12"


def test_failure_while_reading_leaves_the_dataset_unchanged(tmp_path):
    ds = Dataset.create(tmp_path / "ds")
    ds.add([make_glove_recording(trial=1)])
    before = snapshot(tmp_path / "ds")

    def recordings():
        yield make_glove_recording(trial=2)
        yield make_glove_recording(trial=3)
        raise DatasetError("reader failed on the third file")

    with pytest.raises(DatasetError, match="third file"):
        ds.add(recordings())
    assert snapshot(tmp_path / "ds") == before
    assert Dataset.open(tmp_path / "ds").ids() == ["glove-s01-mug-medium_wrap-t01"]


def fail_catalog_commit(monkeypatch) -> None:
    """Make the atomic replace of ``catalog.parquet`` (the commit point) fail with a full disk."""
    real_replace = os.replace

    def failing_replace(src, dst):
        if Path(dst).name == "catalog.parquet":
            raise OSError("disk full")
        return real_replace(src, dst)

    monkeypatch.setattr(os, "replace", failing_replace)


def test_failure_during_commit_rolls_back(tmp_path, monkeypatch):
    ds = Dataset.create(tmp_path / "ds")
    ds.add([make_glove_recording(trial=1)])
    before = snapshot(tmp_path / "ds")
    fail_catalog_commit(monkeypatch)
    with pytest.raises(OSError, match="disk full"):
        ds.add([make_glove_recording(trial=2), make_glove_recording(trial=3)])
    monkeypatch.undo()
    assert snapshot(tmp_path / "ds") == before


def fixed_reading(recording, scale: float = 0.5):
    """``recording`` read again from the same bytes with other sensor values (a fixed calibration)."""
    samples = recording.samples.copy()
    samples[["thumb_mcp", "index_mcp"]] *= scale
    return Recording(samples, recording.meta)


def test_replace_reads_a_source_again_under_its_id(tmp_path):
    ds = Dataset.create(tmp_path / "ds")
    first, other = make_glove_recording(trial=1), make_glove_recording(trial=2)
    ds.add([first, other])
    rid, other_id = make_recording_id(first.meta), make_recording_id(other.meta)
    other_file = tmp_path / "ds" / "recordings" / f"{other_id}.parquet"
    other_bytes = other_file.read_bytes()
    new_file = make_glove_recording(trial=3)
    new_id = make_recording_id(new_file.meta)
    result = ds.add([fixed_reading(first), new_file], replace=True)
    assert result.replaced == [rid] and result.added == [new_id]
    assert "added 1 recording(s), replaced 1" in result.summary()
    reopened = Dataset.open(tmp_path / "ds")
    assert reopened.ids() == [other_id, rid, new_id]
    assert reopened.read(rid) == fixed_reading(first)
    assert other_file.read_bytes() == other_bytes
    assert ds.add([fixed_reading(first)]).skipped == [rid]


def test_replace_under_a_new_id_removes_the_old_recording(tmp_path):
    ds = Dataset.create(tmp_path / "ds")
    first = make_glove_recording()
    ds.add([first])
    old = make_recording_id(first.meta)
    relabelled = first.with_meta(subject="s09")
    result = ds.add([relabelled], replace=True)
    new = make_recording_id(relabelled.meta)
    assert result.replaced == [new] and result.added == [] and new != old
    assert Dataset.open(tmp_path / "ds").ids() == [new]
    assert sorted(p.stem for p in (tmp_path / "ds" / "recordings").iterdir()) == [new]


def test_replace_keeps_ids_of_other_sources_and_the_all_or_nothing_rule(tmp_path, monkeypatch):
    ds = Dataset.create(tmp_path / "ds")
    ds.add([make_glove_recording(trial=1), make_glove_recording(trial=2)])
    before = snapshot(tmp_path / "ds")
    taken = make_glove_recording(trial=1).with_meta(trial=2)
    with pytest.raises(DatasetError, match="already taken"):
        ds.add([taken], replace=True)
    assert snapshot(tmp_path / "ds") == before

    def recordings():
        yield fixed_reading(make_glove_recording(trial=1))
        raise DatasetError("reader failed on the second file")

    with pytest.raises(DatasetError, match="second file"):
        ds.add(recordings(), replace=True)
    assert snapshot(tmp_path / "ds") == before
    fail_catalog_commit(monkeypatch)
    with pytest.raises(OSError, match="disk full"):
        ds.add(
            [
                fixed_reading(make_glove_recording(trial=1)),
                make_glove_recording(trial=2).with_meta(subject="s05"),
            ],
            replace=True,
        )
    monkeypatch.undo()
    assert snapshot(tmp_path / "ds") == before


def test_leftovers_of_a_crash_are_removed_by_the_next_write(tmp_path):
    ds = Dataset.create(tmp_path / "ds")
    ds.add([make_glove_recording(trial=1)])
    (tmp_path / "ds" / ".staging-crashed").mkdir()
    orphan = tmp_path / "ds" / "recordings" / "glove-orphan.parquet"
    orphan.write_bytes(b"half written")
    ds.add([make_glove_recording(trial=2)])
    assert not orphan.exists() and not list((tmp_path / "ds").glob(".staging-*"))
    assert len(Dataset.open(tmp_path / "ds")) == 2


def test_open_errors(tmp_path):
    with pytest.raises(DatasetError, match="not a dataset"):
        Dataset.open(tmp_path)
    (tmp_path / "dataset.json").write_text("{not json")
    with pytest.raises(DatasetError, match="invalid JSON"):
        Dataset.open(tmp_path)
    (tmp_path / "dataset.json").write_text('{"schema_version": 99}')
    with pytest.raises(DatasetError, match="schema version"):
        Dataset.open(tmp_path)
    Dataset.create(tmp_path / "ds")
    with pytest.raises(DatasetError, match="already exists"):
        Dataset.create(tmp_path / "ds")
    assert len(Dataset.create(tmp_path / "ds", exist_ok=True)) == 0


def test_writes_are_deterministic(tmp_path):
    for name in ("a", "b"):
        Dataset.create(tmp_path / name, name="same").add(
            [make_glove_recording(trial=t) for t in (1, 2)]
        )
    assert snapshot(tmp_path / "a") == snapshot(tmp_path / "b")
    assert isinstance(pd.read_parquet(tmp_path / "a" / "catalog.parquet"), pd.DataFrame)


def test_sources_inside_the_dataset_are_recorded_relative_to_it(tmp_path):
    ds = Dataset.create(tmp_path / "ds")
    inside = make_glove_recording(trial=1).with_meta(
        source_path=str(tmp_path / "ds" / "raw" / "a.csv")
    )
    outside = make_glove_recording(trial=2).with_meta(source_path=str(tmp_path / "elsewhere.csv"))
    ds.add([inside, outside])
    reopened = Dataset.open(tmp_path / "ds")
    assert list(reopened.catalog.source_path) == ["raw/a.csv", str(tmp_path / "elsewhere.csv")]
    assert reopened.read(reopened.ids()[0]).meta.source_path == "raw/a.csv"


def tampered_catalog(folder: Path, **columns) -> Path:
    """Rewrite the catalog of ``folder`` with some columns replaced (a list per column) or dropped (``None``)."""
    file = folder / "catalog.parquet"
    catalog = pd.read_parquet(file)
    for name, values in columns.items():
        if values is None:
            catalog = catalog.drop(columns=name)
        else:
            catalog[name] = values
    catalog.to_parquet(file, index=False)
    return file


@pytest.mark.parametrize(
    "rid", ["../../secret", "glove-s01/../../x", "/etc/passwd", "", "Glove-S01", "a" * 201]
)
def test_ids_read_from_a_catalog_are_checked_like_new_ones(tmp_path, rid):
    folder = tmp_path / "ds"
    Dataset.create(folder).add([make_glove_recording()])
    (tmp_path / "secret.parquet").write_bytes(
        (folder / "recordings" / "glove-s01-mug-medium_wrap-t01.parquet").read_bytes()
    )
    file = tampered_catalog(folder, recording_id=[rid])
    with pytest.raises(DatasetError) as caught:
        Dataset.open(folder).read(rid)
    assert (
        caught.value.path == file
        and caught.value.field == "recording_id"
        and repr(rid) in str(caught.value)
    )


def test_a_catalog_listing_an_id_twice_is_refused(tmp_path):
    folder = tmp_path / "ds"
    Dataset.create(folder).add([make_glove_recording(trial=t) for t in (1, 2)])
    file = tampered_catalog(folder, recording_id=["glove-a", "glove-a"])
    with pytest.raises(DatasetError, match="listed twice") as caught:
        Dataset.open(folder)
    assert caught.value.path == file


def test_damaged_dataset_files_give_one_typed_error_naming_the_file(tmp_path):
    folder = tmp_path / "ds"
    Dataset.create(folder).add([make_glove_recording()])
    good_catalog = (folder / "catalog.parquet").read_bytes()
    (folder / "catalog.parquet").write_bytes(good_catalog[: len(good_catalog) // 2])
    with pytest.raises(DatasetError, match="cannot read the catalog") as caught:
        Dataset.open(folder)
    assert caught.value.path == folder / "catalog.parquet"
    (folder / "catalog.parquet").write_bytes(good_catalog)
    for missing in ("recording_id", "trial", "sha256"):
        tampered_catalog(folder, **{missing: None})
        with pytest.raises(DatasetError, match="lacks column") as caught:
            Dataset.open(folder)
        assert caught.value.path == folder / "catalog.parquet" and caught.value.field == missing
        (folder / "catalog.parquet").write_bytes(good_catalog)
    tampered_catalog(folder, n_samples=["many"])
    with pytest.raises(DatasetError, match="catalog column has type .*string, not int64") as caught:
        Dataset.open(folder)
    assert caught.value.field == "n_samples"
    (folder / "catalog.parquet").write_bytes(good_catalog)
    for text, kind in (
        ("[1, 2]", "an array"),
        ('"name"', "a string"),
        ("null", "null"),
        ("3", "a number"),
    ):
        (folder / "dataset.json").write_text(text)
        with pytest.raises(DatasetError, match=f"must hold a JSON object, not {kind}") as caught:
            Dataset.open(folder)
        assert caught.value.path == folder / "dataset.json"
    (folder / "dataset.json").write_bytes(b"\xff\xfe{")
    with pytest.raises(DatasetError, match="cannot read") as caught:
        Dataset.open(folder)
    assert caught.value.path == folder / "dataset.json"


def test_a_failed_first_ingest_leaves_a_folder_that_was_not_a_dataset_as_it_was(tmp_path):
    folder = tmp_path / "notes"
    folder.mkdir()
    (folder / "notes.txt").write_text("keep me")
    before = snapshot(folder)

    def recordings():
        yield make_glove_recording(trial=1)
        raise DatasetError("reader failed on the second file")

    with pytest.raises(DatasetError, match="second file"):
        Dataset.open_or_new(folder).add(recordings())
    assert snapshot(folder) == before and sorted(p.name for p in folder.iterdir()) == ["notes.txt"]
    with pytest.raises(DatasetError, match="reader failed"):
        Dataset.open_or_new(tmp_path / "new" / "deeper").add(recordings())
    assert not (tmp_path / "new").exists()
    ds = Dataset.open_or_new(folder)
    ds.add([make_glove_recording(trial=1)])
    assert (
        Dataset.open(folder).ids() == ["glove-s01-mug-medium_wrap-t01"]
        and (folder / "notes.txt").is_file()
    )


@pytest.mark.parametrize("leftover", ["catalog.parquet", "recordings/x.parquet"])
def test_a_folder_with_store_files_but_no_dataset_json_is_not_taken_over(tmp_path, leftover):
    folder = tmp_path / "other"
    (folder / leftover).parent.mkdir(parents=True, exist_ok=True)
    (folder / leftover).write_text("someone else's")
    before = snapshot(folder)
    with pytest.raises(DatasetError, match="it is not a dataset"):
        Dataset.open_or_new(folder).add([make_glove_recording()])
    assert snapshot(folder) == before


def test_non_ascii_labels_give_distinct_readable_ids():
    a = make_recording_id(make_glove_recording().meta.replace(subject="日本"))
    b = make_recording_id(make_glove_recording().meta.replace(subject="中国"))
    assert a != b and a.startswith("glove-") and a.endswith("-mug-medium_wrap-t01")
    assert make_recording_id(
        make_glove_recording().meta.replace(subject="José", object="Crème brûlée")
    ) == ("glove-jose-creme_brulee-medium_wrap-t01")
    mixed = make_recording_id(make_glove_recording().meta.replace(subject="s01_日本"))
    assert mixed.split("-")[1].startswith("s01_") and len(mixed.split("-")[1]) == len("s01_") + 8


def test_non_ascii_labels_can_be_stored_side_by_side(tmp_path):
    ds = Dataset.create(tmp_path / "ds")
    ds.add(
        [
            make_glove_recording(sha256="a" * 64).with_meta(subject="日本"),
            make_glove_recording(sha256="b" * 64).with_meta(subject="中国"),
        ]
    )
    reopened = Dataset.open(tmp_path / "ds")
    assert sorted(reopened.catalog.subject) == sorted(["日本", "中国"])
    assert all(reopened.read(rid).meta.subject in ("日本", "中国") for rid in reopened.ids())


def test_long_labels_are_cut_and_stay_unique(tmp_path):
    long_a, long_b = "x" * 299 + "a", "x" * 299 + "b"
    ds = Dataset.create(tmp_path / "ds")
    ds.add(
        [
            make_glove_recording(sha256="a" * 64).with_meta(object=long_a),
            make_glove_recording(sha256="b" * 64).with_meta(object=long_b),
        ]
    )
    ids = Dataset.open(tmp_path / "ds").ids()
    assert len(set(ids)) == 2 and all(
        len(rid) <= 200 and rid.startswith("glove-s01-xxxx") for rid in ids
    )
    assert sorted(Dataset.open(tmp_path / "ds").catalog.object) == [long_a, long_b]
    bare = make_glove_recording().meta.replace(
        subject=None,
        object=None,
        grasp_type=None,
        trial=None,
        source_path="/x/" + "y" * 250 + ".csv",
    )
    assert len(make_recording_id(bare)) <= 200


def test_a_trial_the_catalog_cannot_hold_is_a_typed_error(tmp_path):
    rec = make_glove_recording().with_meta(trial=99999999999999999999)
    with pytest.raises(DatasetError) as caught:
        Dataset.create(tmp_path / "ds").add([rec])
    assert caught.value.field == "trial" and "99999999999999999999" in str(caught.value)
    assert len(Dataset.open(tmp_path / "ds")) == 0
