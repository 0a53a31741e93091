"""One writer at a time: concurrent ingests, the bounded wait, what cleanup may remove."""

from __future__ import annotations

import multiprocessing
import os
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest
from conftest import make_glove_recording
from test_dataset import snapshot

from workbench.data import Dataset
from workbench.data.writer_lock import writer_lock
from workbench.errors import DatasetBusyError, DatasetError
from workbench.io import ingest_files

SAMPLE = (
    Path(__file__).resolve().parents[1]
    / "datasets"
    / "samples"
    / "glove"
    / "s01_medium_wrap_5dt_scaled.csv"
)
ROOT = Path(__file__).resolve().parents[1]
N_FILES = 10


def glove_files(folder: Path, group: str, n: int = N_FILES) -> list[Path]:
    """``n`` 5DT glove files, each with its own bytes (the first sample of one sensor differs)."""
    folder.mkdir(parents=True, exist_ok=True)
    lines = SAMPLE.read_text().splitlines(keepends=True)
    first = next(i for i, line in enumerate(lines) if line.startswith("0.0,"))
    files = []
    for index in range(n):
        cells = lines[first].split(",")
        cells[1] = f"0.{index + 1:03d}{sum(map(ord, group)) % 1000:03d}"
        path = folder / f"{group}_{index:02d}.csv"
        path.write_text("".join(lines[:first] + [",".join(cells)] + lines[first + 1 :]))
        files.append(path)
    return files


def _writer(barrier, results, jobs: list[tuple[str, list[str]]]) -> None:
    """Add each group of files to its dataset, all writers starting each round together."""
    for dataset_dir, files in jobs:
        barrier.wait()
        result = ingest_files(files, "glove", Dataset.open(dataset_dir))
        results.put((dataset_dir, len(result.added)))


def start_datasets(tmp_path: Path, repetitions: int) -> list[tuple[Path, dict[str, list[Path]]]]:
    """Datasets of 10 recordings each (group ``base``), and per dataset two more groups of 10 files, ``a`` and ``b``."""
    rounds = []
    for rep in range(repetitions):
        folder = tmp_path / f"ds{rep}"
        groups = {
            w: glove_files(tmp_path / "raw" / f"r{rep}", f"{w}{rep}") for w in ("base", "a", "b")
        }
        ingest_files(groups["base"], "glove", Dataset.create(folder))
        rounds.append((folder, groups))
    return rounds


def assert_complete(folder: Path, files: list[Path]) -> None:
    """Every file is in the catalog, every catalog row has its recording, nothing else is left."""
    ds = Dataset.open(folder)
    assert sorted(ds.ids()) == sorted(f"glove-{p.stem}" for p in files)
    assert sorted(p.stem for p in (folder / "recordings").iterdir()) == sorted(ds.ids())
    for rid in ds.ids():
        assert ds.read(rid).n_samples > 0
    assert not list(folder.glob(".staging-*"))


def test_two_processes_adding_to_one_dataset_lose_nothing(tmp_path):
    repetitions = 10
    rounds = start_datasets(tmp_path, repetitions)
    context = multiprocessing.get_context("spawn")
    barrier, results = context.Barrier(2), context.Queue()
    writers = [
        context.Process(
            target=_writer,
            args=(
                barrier,
                results,
                [(str(folder), [str(p) for p in groups[w]]) for folder, groups in rounds],
            ),
        )
        for w in ("a", "b")
    ]
    for writer in writers:
        writer.start()
    reported = [results.get(timeout=300) for _ in range(2 * repetitions)]
    for writer in writers:
        writer.join(timeout=60)
        assert writer.exitcode == 0
    assert sorted(reported) == sorted((str(folder), N_FILES) for folder, _ in rounds for _ in "ab")
    for folder, groups in rounds:
        assert_complete(folder, groups["base"] + groups["a"] + groups["b"])
        assert len(Dataset.open(folder)) == 3 * N_FILES


def test_two_ingest_commands_on_one_dataset_lose_nothing(tmp_path):
    rounds = start_datasets(tmp_path, 2)
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    for folder, groups in rounds:
        commands = [
            [
                sys.executable,
                "-m",
                "workbench",
                "ingest",
                "glove",
                *map(str, groups[w]),
                "--dataset",
                str(folder),
                "--quiet",
            ]
            for w in ("a", "b")
        ]
        runs = [
            subprocess.Popen(c, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env)
            for c in commands
        ]
        outputs = [run.communicate(timeout=300) for run in runs]
        for run, (out, err) in zip(runs, outputs):
            assert run.returncode == 0, err
            assert f"added {N_FILES} recording(s)" in out
        assert_complete(folder, groups["base"] + groups["a"] + groups["b"])


def test_a_second_writer_waits_then_adds_on_top_of_the_new_catalog(tmp_path):
    folder = tmp_path / "ds"
    Dataset.create(folder)
    holding, release = threading.Event(), threading.Event()

    def first_writer() -> None:
        with Dataset.open(folder).transaction() as tx:
            tx.add(make_glove_recording(trial=1))
            holding.set()
            release.wait(timeout=60)

    first = threading.Thread(target=first_writer)
    first.start()
    assert holding.wait(timeout=60)
    second_result = []
    second = threading.Thread(
        target=lambda: second_result.append(
            Dataset.open(folder).add([make_glove_recording(trial=2)], wait_s=60)
        )
    )
    second.start()
    second.join(timeout=0.5)
    assert second.is_alive(), "the second writer must wait for the first"
    release.set()
    first.join(timeout=60)
    second.join(timeout=60)
    assert second_result[0].added == ["glove-s01-mug-medium_wrap-t02"]
    assert Dataset.open(folder).ids() == [
        "glove-s01-mug-medium_wrap-t01",
        "glove-s01-mug-medium_wrap-t02",
    ]


def test_the_wait_is_bounded_and_the_waiting_writer_leaves_the_dataset_alone(tmp_path):
    folder = tmp_path / "ds"
    Dataset.create(folder).add([make_glove_recording(trial=1)])
    with Dataset.open(folder).transaction() as tx:
        tx.add(make_glove_recording(trial=2))
        staging = tx.staging
        started = time.monotonic()
        with pytest.raises(
            DatasetBusyError, match="another process is writing to this dataset"
        ) as caught:
            Dataset.open(folder).add([make_glove_recording(trial=3)], wait_s=0.3)
        assert 0.3 <= time.monotonic() - started < 10
        assert caught.value.path == folder
        assert (
            staging.is_dir() and len(list(staging.glob("*.parquet"))) == 1
        )  # not removed as stale
    assert Dataset.open(folder).ids() == [
        "glove-s01-mug-medium_wrap-t01",
        "glove-s01-mug-medium_wrap-t02",
    ]


def test_cleanup_removes_only_what_an_ended_writer_left(tmp_path):
    folder = tmp_path / "ds"
    Dataset.create(folder).add([make_glove_recording(trial=1)])
    (folder / ".staging-ended").mkdir()
    (folder / ".staging-ended" / "glove-x.parquet").write_bytes(b"half")
    (folder / ".catalog.parquet.tmp123").write_bytes(b"half")
    (folder / "recordings" / "glove-orphan.parquet").write_bytes(b"moved, never committed")
    kept = {
        folder / "notes.txt": b"the researcher's",
        folder / "recordings" / "readme.md": b"not a recording file",
    }
    for path, data in kept.items():
        path.write_bytes(data)
    outside = tmp_path / "outside"
    outside.mkdir()
    (outside / "glove-precious.parquet").write_bytes(b"outside the dataset")
    (folder / "recordings" / "glove-link.parquet").symlink_to(outside / "glove-precious.parquet")
    (folder / ".staging-link").symlink_to(outside, target_is_directory=True)
    Dataset.open(folder).add([make_glove_recording(trial=2)])
    assert (
        not (folder / ".staging-ended").exists()
        and not (folder / ".catalog.parquet.tmp123").exists()
    )
    assert not (folder / "recordings" / "glove-orphan.parquet").exists()
    assert all(path.read_bytes() == data for path, data in kept.items())
    assert (folder / "recordings" / "glove-link.parquet").is_symlink() and (
        folder / ".staging-link"
    ).is_symlink()
    assert (outside / "glove-precious.parquet").read_bytes() == b"outside the dataset"
    assert len(Dataset.open(folder)) == 2


@pytest.mark.parametrize("name", ["recordings", "catalog.parquet", "dataset.json"])
def test_a_symlinked_part_of_a_dataset_is_refused_and_nothing_outside_is_touched(tmp_path, name):
    folder = tmp_path / "ds"
    Dataset.create(folder).add([make_glove_recording(trial=1)])
    outside = tmp_path / "outside"
    (folder / name).rename(outside)
    (folder / name).symlink_to(outside, target_is_directory=outside.is_dir())
    if outside.is_dir():
        (outside / "glove-precious.parquet").write_bytes(b"outside the dataset")
    before = snapshot(outside) if outside.is_dir() else outside.read_bytes()
    with pytest.raises(DatasetError, match="is a symlink") as caught:
        Dataset.open(folder).add([make_glove_recording(trial=2)])
    assert caught.value.path == folder / name
    assert (snapshot(outside) if outside.is_dir() else outside.read_bytes()) == before


def test_a_lock_held_elsewhere_blocks_creation_too(tmp_path):
    folder = tmp_path / "ds"
    folder.mkdir()
    with writer_lock(folder, 0):
        with pytest.raises(DatasetBusyError):
            Dataset.create(folder, wait_s=0.1)
    assert [p.name for p in folder.iterdir()] == [".lock"]


_KILLED_WRITER = """
import sys, time
sys.path.insert(0, sys.argv[2])
from conftest import make_glove_recording
from workbench.data import Dataset
with Dataset.open(sys.argv[1]).transaction() as tx:
    tx.add(make_glove_recording(trial=2))
    print("staged", flush=True)
    time.sleep(600)
"""


def test_a_killed_writer_leaves_the_dataset_unlocked_and_its_staging_is_removed(tmp_path):
    folder = tmp_path / "ds"
    Dataset.create(folder).add([make_glove_recording(trial=1)])
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    writer = subprocess.Popen(
        [sys.executable, "-c", _KILLED_WRITER, str(folder), str(Path(__file__).parent)],
        stdout=subprocess.PIPE,
        text=True,
        env=env,
    )
    try:
        assert writer.stdout.readline().strip() == "staged"
        assert len(list(folder.glob(".staging-*"))) == 1
        with pytest.raises(DatasetBusyError):
            Dataset.open(folder).add([make_glove_recording(trial=3)], wait_s=0.1)
    finally:
        writer.kill()
        writer.wait(timeout=60)
    Dataset.open(folder).add([make_glove_recording(trial=3)], wait_s=10)
    assert Dataset.open(folder).ids() == [
        "glove-s01-mug-medium_wrap-t01",
        "glove-s01-mug-medium_wrap-t03",
    ]
    assert not list(folder.glob(".staging-*"))
