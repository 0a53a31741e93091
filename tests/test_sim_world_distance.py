"""The planning world's distance queries equal pybullet's closest points over every piece, unpruned."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from workbench.geometry import make_object
from workbench.sim import BARRETT_BH8, GraspWorld, SimObject
from workbench.sim.engine import pybullet as p

CAP = 0.05


def _unpruned(world: GraspWorld, link: int, cap: float) -> float:
    """The smallest distance of ``link`` to any piece (and the table), every body queried within ``cap``."""
    bodies = [piece.id for piece in world.pieces]
    if world.table is not None:
        bodies.append(world.table)
    distances = [
        row[8]
        for body in bodies
        for row in p.getClosestPoints(
            world.hand.id, body, cap, linkIndexA=link, physicsClientId=world.client
        )
    ]
    return min([cap, *distances])


@pytest.mark.parametrize(
    ("name", "dimensions", "table_height"),
    [
        ("sphere", {"radius": 0.04}, None),
        ("torus", {"major_radius": 0.05, "minor_radius": 0.015}, -0.016),
    ],
)
def test_distance_and_closest_points_equal_the_unpruned_queries(name, dimensions, table_height):
    obj = SimObject.from_rigid(make_object(name, **dimensions))
    rng = np.random.default_rng(7)
    with GraspWorld(BARRETT_BH8, obj, table_height=table_height) as world:
        # one piece (the sphere) skips the bounding-box test; many (the torus) prune with it
        assert (len(world.pieces) == 1) == (name == "sphere")
        hand = world.hand
        near = []
        for _ in range(40):
            wrist = np.eye(4)
            wrist[:3, :3] = Rotation.random(random_state=rng).as_matrix()
            wrist[:3, 3] = rng.uniform(-0.15, 0.15, 3)
            hand.set_pose(wrist)
            hand.set_configuration(
                rng.uniform(0, np.pi), {f: rng.uniform(0, 2.4) for f in ("F1", "F2", "F3")}
            )
            for link in hand.links:
                distance = world.distance(CAP, [link])
                assert distance == _unpruned(world, link, CAP)
                near.append(distance < CAP)
                rows = world.closest(CAP, link)
                assert sorted(r[8] for r in rows) == sorted(
                    r[8]
                    for piece in world.pieces
                    for r in p.getClosestPoints(
                        hand.id, piece.id, CAP, linkIndexA=link, physicsClientId=world.client
                    )
                )
        # the poses reach the object (penetrations included) as well as miss it
        assert 0.2 < np.mean(near) < 0.9
