"""Recording labels from manifests, file-name patterns and key=value pairs."""

from __future__ import annotations

from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from workbench.data import MAX_TRIAL
from workbench.data.grasp_types import HUMAN_GRASP_TYPES
from workbench.errors import IngestError, UsageError
from workbench.io.ingest import meta_resolver
from workbench.io.metadata import (
    match_manifest,
    merge_meta,
    parse_meta_pairs,
    parse_name_pattern,
    read_manifest,
    recording_labels,
)

GRASP_TYPES = {"grasp_type": HUMAN_GRASP_TYPES}


def test_parse_meta_pairs_types_trial():
    assert parse_meta_pairs(["subject=s01", "trial=3", "task=a=b"]) == {
        "subject": "s01",
        "trial": 3,
        "task": "a=b",
    }
    assert parse_meta_pairs([]) == {}


@pytest.mark.parametrize(
    "pairs, field",
    [
        (["subject"], None),
        (["colour=red"], "colour"),
        (["trial=three"], "trial"),
        (["trial=-1"], "trial"),
        (["subject=a", "subject=b"], "subject"),
        (["trial=99999999999999999999"], "trial"),
    ],
)
def test_parse_meta_pairs_errors(pairs, field):
    with pytest.raises(UsageError) as caught:
        parse_meta_pairs(pairs)
    assert caught.value.field == field


def test_name_pattern_matches_the_stem():
    labels = parse_name_pattern("{subject}_{object}_{grasp_type}_t{trial}", GRASP_TYPES)
    assert labels("data/s01_mug_medium_wrap_t03.csv") == {
        "subject": "s01",
        "object": "mug",
        "grasp_type": "medium_wrap",
        "trial": 3,
    }
    with pytest.raises(IngestError) as caught:
        labels("data/s01-mug.csv")
    assert "s01-mug.csv" in str(caught.value) and "does not match" in str(caught.value)
    with pytest.raises(IngestError):
        labels("s01_mug_wrap_tx.csv")  # trial must be digits


def test_an_ambiguous_name_is_refused_naming_the_splits():
    labels = parse_name_pattern("{subject}_{object}_{grasp_type}_t{trial}")
    with pytest.raises(IngestError) as caught:
        labels("raw/s01_bottle_cap_tripod_t1.csv")
    message = str(caught.value)
    assert (
        caught.value.path.name == "s01_bottle_cap_tripod_t1.csv" and "more than one way" in message
    )
    assert "object='bottle', grasp_type='cap_tripod'" in message and "--manifest" in message


def test_known_grasp_types_settle_an_ambiguous_name_or_say_they_do_not():
    labels = parse_name_pattern("{subject}_{object}_{grasp_type}_t{trial}", GRASP_TYPES)
    assert labels("s01_mug_medium_wrap_t1.csv") == {
        "subject": "s01",
        "object": "mug",
        "grasp_type": "medium_wrap",
        "trial": 1,
    }
    assert parse_name_pattern("{subject}-{object}-{grasp_type}-t{trial}", GRASP_TYPES)(
        "s01-bottle_cap-tripod-t1.csv"
    ) == {"subject": "s01", "object": "bottle_cap", "grasp_type": "tripod", "trial": 1}
    with pytest.raises(IngestError, match="known grasp_type values do not settle it") as caught:
        labels("s01_bottle_cap_tripod_t1.csv")  # the subject could still be s01_bottle
    assert "object='bottle_cap', grasp_type='tripod'" in str(caught.value)
    assert (
        labels("s01_mug_hook_t2.csv")["grasp_type"] == "hook"
    )  # one split: an unknown type is kept


def test_name_pattern_cost_stays_bounded_on_long_names():
    labels = parse_name_pattern("{subject}_{object}_{grasp_type}_{task}_{device}_t{trial}")
    with pytest.raises(IngestError, match="does not match"):
        labels("_".join(["a"] * 120) + ".csv")  # no t<digits>: millions of splits to try one by one


@settings(deadline=None, max_examples=60)
@given(
    subject=st.text("abcxyz019", min_size=1, max_size=6),
    task=st.text("abc-_019", min_size=1, max_size=8),
    trial=st.integers(0, 999),
)
def test_name_pattern_round_trip(subject, task, trial):
    labels = parse_name_pattern("{subject}-{task}-t{trial}")
    stem = f"{subject}-{task}-t{trial:02d}"
    if "-" in task[:-1]:  # the subject could also take the task's first part
        with pytest.raises(IngestError, match="more than one way"):
            labels(stem + ".csv")
    else:
        assert labels(stem + ".csv") == {"subject": subject, "task": task, "trial": trial}


@pytest.mark.parametrize(
    "pattern", ["plain", "{colour}_{trial}", "{subject}_{subject}", "{subject}_{trial"]
)
def test_bad_patterns(pattern):
    with pytest.raises(UsageError):
        parse_name_pattern(pattern)


def test_manifest(tmp_path):
    path = tmp_path / "manifest.csv"
    path.write_text(
        "\ufefffile,subject,object,grasp_type,trial\ns01_a.csv,s01,mug,power,1\n\ns02_a.csv,s02,,precision,\n"
    )
    assert read_manifest(path) == {
        "s01_a.csv": {"subject": "s01", "object": "mug", "grasp_type": "power", "trial": 1},
        "s02_a.csv": {"subject": "s02", "grasp_type": "precision"},
    }


@pytest.mark.parametrize(
    "text, line, field",
    [
        ("", 1, None),
        ("name,subject\na.csv,s01\n", 1, "file"),
        ("file,colour\na.csv,red\n", 1, "colour"),
        ("file,subject\na.csv,s01,extra\n", 2, None),
        ("file,trial\na.csv,1\nb.csv,two\n", 3, "trial"),
        ("file,trial\na.csv,99999999999999999999\n", 2, "trial"),
        ("file,subject\na.csv,s01\na.csv,s02\n", 3, "file"),
        ("file,subject\n,s01\n", 2, "file"),
    ],
)
def test_manifest_errors_name_the_line(tmp_path, text, line, field):
    path = tmp_path / "manifest.csv"
    path.write_text(text)
    with pytest.raises(IngestError) as caught:
        read_manifest(path)
    assert caught.value.line == line and caught.value.field == field
    assert str(path) in str(caught.value)


def test_missing_manifest_is_an_ingest_error(tmp_path):
    with pytest.raises(IngestError, match="cannot read manifest"):
        read_manifest(tmp_path / "absent.csv")


def test_merge_precedence_pairs_over_manifest_over_pattern():
    from_pattern = {"subject": "s01", "object": "mug", "trial": 1}
    from_manifest = {"object": "cup", "task": "pour", "grasp_type": ""}
    from_pairs = {"task": "drink", "trial": "4"}
    assert merge_meta(from_pattern, from_manifest, from_pairs) == {
        "subject": "s01",
        "object": "cup",
        "task": "drink",
        "trial": 4,
    }
    assert merge_meta(None, {}, None) == {}


def test_recording_labels_checks_keys_and_types():
    assert recording_labels({"subject": 7, "trial": 2, "device": None}) == {
        "subject": "7",
        "trial": 2,
    }
    with pytest.raises(UsageError):
        recording_labels({"colour": "red"})
    with pytest.raises(UsageError):
        recording_labels({"trial": 2.5})
    with pytest.raises(UsageError):
        recording_labels({"trial": True})
    assert recording_labels({"trial": MAX_TRIAL}) == {"trial": MAX_TRIAL}
    with pytest.raises(UsageError) as caught:
        recording_labels({"trial": MAX_TRIAL + 1})
    assert caught.value.field == "trial"


def test_manifest_rows_match_files_by_relative_path(tmp_path, monkeypatch):
    (tmp_path / "raw" / "s01").mkdir(parents=True)
    files = [
        tmp_path / "raw" / "a.csv",
        tmp_path / "raw" / "s01" / "a.csv",
        tmp_path / "raw" / "b.csv",
    ]
    for file in files:
        file.write_text("x")
    manifest = tmp_path / "manifest.csv"
    manifest.write_text(
        "file,subject,trial\nraw/a.csv,s01,1\nraw/s01/../s01/a.csv,s02,2\nb.csv,s03,3\nraw/gone.csv,s04,4\n"
    )
    matched = match_manifest(manifest, files)
    assert [matched.labels[f] for f in files] == [
        {"subject": "s01", "trial": 1},
        {"subject": "s02", "trial": 2},
        {"subject": "s03", "trial": 3},
    ]
    assert [row.line for row in matched.unmatched] == [5]
    assert "1 row(s) matched no file given: 'raw/gone.csv' (line 5)" in matched.warning(manifest)
    monkeypatch.chdir(tmp_path / "raw")
    elsewhere = tmp_path / "lists" / "m.csv"
    elsewhere.parent.mkdir()
    elsewhere.write_text("file,subject\ns01/a.csv,s09\n")  # relative to the current folder
    assert match_manifest(elsewhere, [Path("s01/a.csv")]).labels == {
        Path("s01/a.csv"): {"subject": "s09"}
    }


@pytest.mark.parametrize(
    "rows, message, line",
    [
        ("raw/a.csv,s01\n", "no row names 1 of the files given", None),
        ("a.csv,s01\nraw/a.csv,s02\nraw/b.csv,s03\n", "also matched by the row on line 2", 3),
        ("same.csv,s01\nraw/b.csv,s03\nraw/a.csv,s04\n", "matches 2 of the files given", 2),
    ],
)
def test_manifest_match_errors(tmp_path, rows, message, line):
    (tmp_path / "raw" / "sub").mkdir(parents=True)
    names = ["raw/a.csv", "raw/b.csv"] + (
        ["raw/same.csv", "raw/sub/same.csv"] if "same" in rows else []
    )
    files = [tmp_path / name for name in names]
    for file in files:
        file.write_text("x")
    manifest = tmp_path / "manifest.csv"
    manifest.write_text("file,subject\n" + rows)
    with pytest.raises(IngestError, match=message) as caught:
        match_manifest(manifest, files)
    assert (
        caught.value.path == manifest and caught.value.line == line and caught.value.field == "file"
    )


def test_meta_resolver_labels_every_file_before_reading(tmp_path):
    (tmp_path / "raw").mkdir()
    files = [tmp_path / "raw" / "s01_mug_tripod_t1.csv", tmp_path / "raw" / "s02_cup_tripod_t2.csv"]
    manifest = tmp_path / "manifest.csv"
    manifest.write_text(
        "file,object,device\nraw/s01_mug_tripod_t1.csv,jar,\nraw/s02_cup_tripod_t2.csv,,glove_b\nraw/x.csv,jar,\n"
    )
    labels = meta_resolver(
        files,
        manifest=manifest,
        name_pattern="{subject}_{object}_{grasp_type}_t{trial}",
        meta_pairs=["task=lift"],
    )
    assert labels(files[0]) == {
        "subject": "s01",
        "object": "jar",
        "grasp_type": "tripod",
        "trial": 1,
        "task": "lift",
    }
    assert labels(files[1]) == {
        "subject": "s02",
        "object": "cup",
        "grasp_type": "tripod",
        "trial": 2,
        "device": "glove_b",
        "task": "lift",
    }
    assert len(labels.warnings) == 1 and "'raw/x.csv' (line 4)" in labels.warnings[0]
