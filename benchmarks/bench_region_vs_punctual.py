"""Stages of the region-versus-punctual study on iobject-default, and contact-extraction accuracy.

Prints the time of each stage of ``analyses/region_vs_punctual.py`` run as the
study runs it (the parallel map over recordings, then every frame of one
movement), with the study's own parameters, and the distance from each k-means
centroid to the generator's true pad centre on the middle frame of every
precision hold (the ground truth ``raw/ground_truth.json``), for the
workbench's observation and for the paper's literal one.

Run: ``python benchmarks/bench_region_vs_punctual.py [--jobs 2]`` after
``workbench datasets make``.
"""

from __future__ import annotations

import argparse
import importlib.util
import json
import time
from functools import partial
from pathlib import Path

import numpy as np
import pandas as pd

from workbench.data import Dataset, load_builtin_layout
from workbench.data.grasp_types import iobject_grasp_type
from workbench.geometry.iobject import shell_point
from workbench.parallel import parallel_map
from workbench.report.parameters import parameter_defaults
from workbench.tactile import extract_contacts

ROOT = Path(__file__).resolve().parents[1]


def _study():
    spec = importlib.util.spec_from_file_location(
        "region_vs_punctual", ROOT / "analyses" / "region_vs_punctual.py"
    )
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def _circular_error(found: np.ndarray, truth: np.ndarray, period: float) -> float:
    du = np.abs(np.mod(found[:, None, 0] - truth[None, :, 0] + period / 2, period) - period / 2)
    return float(np.hypot(du, found[:, None, 1] - truth[None, :, 1]).min(axis=0).max())


def extraction_errors(dataset: Dataset) -> pd.DataFrame:
    """Largest centroid-to-pad distance per precision recording, two observation choices."""
    layout = load_builtin_layout("iobject")
    truth = {
        r["file"]: r
        for r in json.loads((dataset.path / "raw" / "ground_truth.json").read_text())["recordings"]
    }
    rows = []
    for row in dataset.catalog.itertuples():
        grasp = iobject_grasp_type(row.grasp_type)
        if grasp.power:
            continue
        entry = truth[Path(row.source_path).name]
        pads = np.array([[c["u_m"], c["v_m"]] for c in entry["contacts"]])
        first, last = entry["held_frames"]
        pressure = (
            dataset.read(row.recording_id).samples[layout.tactels].to_numpy()[(first + last) // 2]
        )
        for name, options in (
            ("workbench", {}),
            ("paper literal", dict(pressure_weight=1.0, spatial="separate")),
        ):
            contacts = extract_contacts(pressure, layout, grasp.n_contacts, shell_point, **options)
            rows.append(
                {
                    "grasp_type": row.grasp_type,
                    "observation": name,
                    "error_mm": 1e3
                    * _circular_error(contacts.sheet_centroids, pads, layout.wrap_u_m),
                }
            )
    return pd.DataFrame(rows)


def _read_and_evaluate(evaluate, dataset_path: str, params: dict, recording_id: str):
    """The study's hold evaluation of one recording, read in the worker."""
    return evaluate(Dataset.open(dataset_path).read(recording_id), params=params, seed=0)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--jobs", type=int, default=2)
    args = parser.parse_args()
    study = _study()
    params = parameter_defaults(study.PARAMETERS)
    dataset = Dataset.open(ROOT / "datasets" / "iobject-default")
    catalog = dataset.catalog
    items = list(catalog.recording_id)

    start = time.perf_counter()
    holds = parallel_map(
        partial(_read_and_evaluate, study._evaluate_hold, str(dataset.path), params),
        items,
        n_jobs=args.jobs,
    )
    hold_s = time.perf_counter() - start
    n_frames = sum(len(h.table) for h in holds)
    print(
        f"holds: {len(items)} recordings, {n_frames} frames, {hold_s:.1f} s "
        f"({hold_s / n_frames * 1e3:.0f} ms per frame "
        f"wall, {args.jobs} workers)"
    )

    chosen = catalog[catalog.grasp_type == params["evolution_grasp_type"]].iloc[0]
    every = np.arange(0, int(chosen.n_samples), params["evolution_stride"])
    chunks = np.array_split(every, 2 * args.jobs)
    start = time.perf_counter()
    parallel_map(
        partial(study._evaluate_frames, params=params, seed=0),
        [(str(dataset.path), chosen.recording_id, chosen.grasp_type, c) for c in chunks],
        n_jobs=args.jobs,
    )
    movement_s = time.perf_counter() - start
    print(
        f"time evolution: {len(every)} frames of {chosen.recording_id}, {movement_s:.1f} s (target 60 s)"
    )
    print(f"study compute: {hold_s + movement_s:.1f} s (target 5 min for the whole study)")

    errors = extraction_errors(dataset)
    summary = errors.groupby("observation")["error_mm"].describe(percentiles=[0.5, 0.9])[
        ["count", "50%", "90%", "max"]
    ]
    within = (
        errors.assign(within=errors.error_mm < 10)
        .groupby("observation")["within"]
        .mean()
        .rename("share < 10 mm")
    )
    print("\ncontact extraction: largest centroid-to-pad distance on the middle held frame (mm)")
    print(summary.join(within).round(2).to_string())


if __name__ == "__main__":
    main()
