"""Why the thumb-constrained lateral pinches are not stable: epsilon by the number of contacts.

Run: ``python benchmarks/bench_lateral_pinch.py [--placements CSV]``

For the demonstrated placement of the first lateral-pinch take of every object
(``placement_recovery.csv`` of the thumb-constrained planning study), the
lateral-pinch search of that placement
(:func:`~workbench.sim.thumb_search.search_placement`: F1 as the thumb against
F2 at a 90-degree spread) is run and its valid candidates are grouped by their
number of contacts, with the largest and the median epsilon of each group and
the number in force closure. Two fingertip contacts with friction cannot resist
a torque about the line through them, so their epsilon is 0 whatever the
friction (paper 003's point contacts, 8-edge pyramids); only candidates where
more links touch can be stable.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import pandas as pd

from workbench.geometry import make_object
from workbench.report.study import load_study_module
from workbench.sim import BARRETT_BH8, GraspWorld, SimObject
from workbench.sim.surface import surface_points_normals
from workbench.sim.thumb_search import search_placement

#: The study's parameters (its objects' dimensions), read from the script in analyses/.
PARAMETERS = load_study_module(
    "thumb_constrained_planning", Path(__file__).resolve().parents[1]
).PARAMETERS


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument(
        "--placements", default="reports/thumb_constrained_planning/placement_recovery.csv"
    )
    args = parser.parse_args()
    placements = pd.read_csv(args.placements)
    takes = placements[
        placements["valid"].astype(bool) & (placements["grasp_type"] == "lateral_pinch")
    ].drop_duplicates("object")
    for _, take in takes.iterrows():
        name = take["object"]
        obj = SimObject.from_rigid(make_object(name, **PARAMETERS["objects"][name]))
        point, normal = surface_points_normals(
            obj.mesh, take[["px_m", "py_m", "pz_m"]].to_numpy(float)[None]
        )
        with GraspWorld(BARRETT_BH8, obj) as world:
            found = search_placement(
                world,
                "lateral_pinch",
                point[0],
                normal[0],
                take[["dx", "dy", "dz"]].to_numpy(float),
            )
        valid = found[found["status"] == "ok"]
        print(
            f"{take['recording_id']}: {len(found)} candidates, {len(valid)} valid, "
            f"{int(valid['force_closure'].sum())} in force closure"
        )
        groups = valid.groupby("n_contacts")["epsilon"].agg(["count", "max", "median"])
        print(groups.rename(columns={"count": "valid", "max": "best epsilon"}).to_string())


if __name__ == "__main__":
    main()
