"""What blocks the thumb-constrained power grasps: the open fingers of the preshape at the palm-contact flexions.

Run: ``python benchmarks/bench_power_preshape.py [--placements CSV] [--objects cylinder torus knife]``

For the demonstrated placement of every power take of the given objects
(``placement_recovery.csv`` of the thumb-constrained planning study), the
power search of one placement (:func:`~workbench.sim.thumb_search.search_placement`)
is run and each candidate at a thumb flexion where the palm touches is
printed with its status, the palm's clearance and, per non-thumb finger:

* ``open``: the clearance of its links in the preshape (thumb on its
  placement, the finger open at ``theta = 0``, its proximal link in the palm
  plane), and which link is the nearest;
* ``knuckle``: the clearance of the ball of the link radius about its
  proximal joint, which no flexion of the finger moves (the capsule of the
  proximal link ends in it), from the signed distance of the joint to the
  mesh (:func:`trimesh.proximity.signed_distance`);
* ``preflexed``: the best clearance over preflexions of the finger from
  0 to the joint limit in 5-degree steps, and the flexion that reaches it.

A finger whose knuckle ball is inside the object cannot be preshaped clear
of it at that wrist pose. The thumb direction is also printed in the object's
principal axes (smallest principal moment first), and the whole search is
repeated with the thumb direction reversed (the thumb pointing against the
demonstrated one), for comparison.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np
import pandas as pd
import trimesh

from workbench.data.grasp_types import HUMAN_TO_ROBOT
from workbench.geometry import make_object
from workbench.report.study import load_study_module
from workbench.sim import BARRETT_BH8, GraspWorld, SimObject
from workbench.sim.grasp_types import grasp_type
from workbench.sim.kinematics import finger_frames, wrist_from_thumb
from workbench.sim.surface import surface_points_normals
from workbench.sim.thumb_search import search_placement

POWER = grasp_type("power")
PREFLEXIONS = np.radians(np.arange(0.0, 141.0, 5.0))

#: The study's parameters (its objects' dimensions), read from the script in analyses/.
PARAMETERS = load_study_module(
    "thumb_constrained_planning", Path(__file__).resolve().parents[1]
).PARAMETERS


def _finger_clearances(world: GraspWorld, finger: str, wrist: np.ndarray) -> str:
    hand, spec = world.hand, world.hand_spec
    proximal, distal = hand.finger_links(finger)
    hand.set_theta(finger, 0.0)
    per_link = {
        part: world.distance(0.05, [link])
        for part, link in zip(("proximal", "distal"), (proximal, distal))
    }
    nearest = min(per_link, key=per_link.get)
    # the search's wrist pose is in the object frame (thumb_search._evaluate)
    knuckle = (wrist @ finger_frames(spec, finger).knuckle)[:3, 3]
    inside = trimesh.proximity.signed_distance(world.obj_spec.mesh, [knuckle])[0]
    preflexed = []
    for theta in PREFLEXIONS:
        hand.set_theta(finger, theta)
        preflexed.append(world.distance(0.05, [proximal, distal]))
    hand.set_theta(finger, 0.0)
    best = int(np.argmax(preflexed))
    return (
        f"{finger} open {1e3 * per_link[nearest]:6.1f} ({nearest:8s}) "
        f"knuckle {1e3 * (-inside - spec.link_radius):6.1f} "
        f"preflexed {1e3 * preflexed[best]:6.1f} at {np.degrees(PREFLEXIONS[best]):3.0f}"
    )


def diagnose(obj: SimObject, point, direction) -> None:
    """Print the palm-contact candidates of one power placement and the search with the direction reversed."""
    surface, normals = surface_points_normals(obj.mesh, np.atleast_2d(point))
    point, normal = surface[0], normals[0]
    moments, axes = np.linalg.eigh(obj.mesh.moment_inertia)
    print(
        f"  thumb direction in the principal axes (moments {np.round(moments / moments.max(), 2)}): "
        f"{np.round(axes.T @ direction, 2)}"
    )
    hand = BARRETT_BH8
    thumb = POWER.thumb_finger(hand)
    with GraspWorld(hand, obj) as world:
        for sign in (1.0, -1.0):
            found = search_placement(world, POWER, point, normal, sign * direction)
            valid = found[found["status"] == "ok"]
            counts = found["status"].value_counts().to_dict()
            best = valid["epsilon"].max() if len(valid) else np.nan
            print(
                f"  direction {'demonstrated' if sign > 0 else 'reversed':12s}: {len(found)} candidates, "
                f"{counts}, preshape penetrates {int(found['preshape_penetrates'].sum())}, "
                f"best epsilon {best:.3f}, stable {int(found['stable'].sum())}"
            )
            if sign < 0:
                continue
            for _, row in found[found["flexion"] == "palm_contact"].iterrows():
                theta3 = np.radians(row["theta3_deg"])
                wrist = wrist_from_thumb(
                    hand,
                    point,
                    normal,
                    direction,
                    theta33=np.radians(row["theta33_deg"]),
                    theta3=theta3,
                    thumb=thumb,
                )
                world.hand.set_pose(wrist)
                world.hand.set_configuration(0.0, {thumb: theta3})
                fingers = " | ".join(
                    _finger_clearances(world, f, wrist) for f in POWER.closing_fingers(hand)
                )
                print(
                    f"    pitch {row['theta33_deg']:3.0f} flexion {row['theta3_deg']:6.1f} {row['status']:12s} "
                    f"palm {1e3 * row['palm_clearance_m']:5.1f} | {fingers}"
                )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument(
        "--placements", default="reports/thumb_constrained_planning/placement_recovery.csv"
    )
    parser.add_argument("--objects", nargs="+", default=["cylinder", "torus", "knife"])
    args = parser.parse_args()
    placements = pd.read_csv(args.placements)
    takes = placements[
        placements["object"].isin(args.objects)
        & (placements["grasp_type"].map(HUMAN_TO_ROBOT) == "power")
        & placements["valid"].astype(bool)
    ].drop_duplicates(["object", "grasp_type"])
    print("clearances in mm (negative: inside the object)")
    for _, take in takes.iterrows():
        name = take["object"]
        obj = SimObject.from_rigid(make_object(name, **PARAMETERS["objects"][name]))
        print(f"{take['recording_id']}:")
        diagnose(
            obj,
            take[["px_m", "py_m", "pz_m"]].to_numpy(float),
            take[["dx", "dy", "dz"]].to_numpy(float),
        )


if __name__ == "__main__":
    main()
