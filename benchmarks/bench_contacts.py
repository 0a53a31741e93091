"""Reading contacts back on a decomposed object's mesh: MeshProximity against trimesh, side by side.

Run: ``python benchmarks/bench_contacts.py [--study-reports reports/thumb_constrained_planning]``

Data: for every object of several convex pieces in the thumb-constrained
planning study's ``best_grasps.csv``, the demonstration of each of its
object / grasp-type pairs (``placement_recovery.csv``: the measured thumb
placement and direction) is searched as the study searches it
(:func:`~workbench.sim.thumb_search.search_placement`, the pair's robot grasp
type, the paper's 5-degree grid), and the engine's closest points of every
closing are kept: the points :func:`~workbench.sim.mesh_contacts.contacts_on_mesh`
reads back on the mesh. Each closing's points are then given, one closing at
a time as in the search, to :func:`trimesh.proximity.closest_point` and to
:meth:`~workbench.geometry.mesh_proximity.MeshProximity.closest` (its trees
built once, the build timed apart), alternately, best of three rounds. The
script prints the time per closing of each, the ratio, the share of points
with a near-tie (sent on to trimesh), and whether every value is identical.
"""

from __future__ import annotations

import argparse
import os
import time
from functools import partial
from pathlib import Path
from unittest import mock

import numpy as np
import pandas as pd
import trimesh

from workbench.geometry import make_object
from workbench.geometry.mesh_proximity import MeshProximity
from workbench.report.study import load_study_module
from workbench.sim import BARRETT_BH8, GraspWorld, SimObject, closing
from workbench.sim.surface import surface_points_normals
from workbench.sim.thumb_search import search_placement

#: The study's parameters (its objects' dimensions), read from the script in analyses/.
PARAMETERS = load_study_module(
    "thumb_constrained_planning", Path(__file__).resolve().parents[1]
).PARAMETERS


def closing_points(obj: SimObject, takes: pd.DataFrame) -> list[np.ndarray]:
    """The engine's closest points of every closing of the searches of ``takes``."""
    kept: list[np.ndarray] = []
    original = closing.contacts_on_mesh

    def keep(obj_, points, *args):
        if len(points):
            kept.append(np.array(points))
        return original(obj_, points, *args)

    with (
        GraspWorld(BARRETT_BH8, obj) as world,
        mock.patch.object(closing, "contacts_on_mesh", keep),
    ):
        for _, take in takes.iterrows():
            point, normal = surface_points_normals(
                obj.mesh, take[["px_m", "py_m", "pz_m"]].to_numpy(float)[None]
            )
            search_placement(
                world,
                take["robot_grasp_type"],
                point[0],
                normal[0],
                take[["dx", "dy", "dz"]].to_numpy(float),
            )
    return kept


def pass_time(func, calls: list[np.ndarray]) -> float:
    """Wall time, s, of one pass of ``func`` over ``calls``."""
    start = time.perf_counter()
    for points in calls:
        func(points)
    return time.perf_counter() - start


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--study-reports", default="reports/thumb_constrained_planning")
    parser.add_argument("--rounds", type=int, default=3)
    args = parser.parse_args()
    reports = Path(args.study_reports)
    pairs = pd.read_csv(reports / "best_grasps.csv")
    placements = pd.read_csv(reports / "placement_recovery.csv")
    takes = pairs.merge(placements, on=["recording_id", "object"])
    print(
        f"machine: {os.cpu_count()} CPUs, load average {os.getloadavg()[0]:.2f}; one process; "
        f"data: the demonstrations of {reports / 'best_grasps.csv'}"
    )
    for name, group in takes.groupby("object", sort=False):
        obj = SimObject.from_rigid(make_object(name, **PARAMETERS["objects"][name]))
        if len(obj.pieces) == 1:
            continue
        calls = closing_points(obj, group)
        start = time.perf_counter()
        proximity = MeshProximity(obj.mesh)
        build = time.perf_counter() - start
        same = all(
            all(np.array_equal(a, b) for a, b in zip(proximity.closest(points), theirs))
            for points, theirs in (
                (points, trimesh.proximity.closest_point(obj.mesh, points)) for points in calls
            )
        )
        with mock.patch.object(
            trimesh.proximity, "closest_point", wraps=trimesh.proximity.closest_point
        ) as fallback:
            for points in calls:
                proximity.closest(points)
        tied = sum(len(c.args[1]) for c in fallback.call_args_list)
        n_points = sum(map(len, calls))
        theirs = ours = np.inf
        for _ in range(args.rounds):
            theirs = min(
                theirs, pass_time(partial(trimesh.proximity.closest_point, obj.mesh), calls)
            )
            ours = min(ours, pass_time(proximity.closest, calls))
        print(
            f"{name:12s} {len(obj.pieces):2d} pieces, {len(obj.mesh.faces):5d} faces, "
            f"{len(group)} searches: {len(calls)} closings, {n_points} points "
            f"({100 * tied / n_points:.1f} % near-ties sent on to trimesh); per closing "
            f"trimesh {1e6 * theirs / len(calls):6.0f} us, MeshProximity {1e6 * ours / len(calls):5.0f} us, "
            f"x{theirs / ours:.1f} (trees built once in {1e3 * build:.0f} ms); "
            f"identical: {same}"
        )


if __name__ == "__main__":
    main()
