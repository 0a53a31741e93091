"""Friction of the dynamic world: contacts between two bodies get the coefficient asked for."""

from __future__ import annotations

import numpy as np
import pybullet as p
import pytest

from workbench.geometry import make_object
from workbench.sim import BARRETT_BH8, DynamicWorld, SimObject
from workbench.sim.dynamics import body_friction

MU = 0.9


def _slide_on_incline(each: float, angle: float, seconds: float = 1.0) -> float:
    """Distance a box slides in ``seconds`` on a plane tilted by ``angle``, both bodies with friction ``each``, m."""
    client = p.connect(p.DIRECT)
    try:
        p.setGravity(0, 0, -9.81, physicsClientId=client)
        tilt = p.getQuaternionFromEuler([angle, 0.0, 0.0])
        normal = np.array(p.getMatrixFromQuaternion(tilt)).reshape(3, 3)[:, 2]
        plane = p.createMultiBody(
            0.0,
            p.createCollisionShape(p.GEOM_BOX, halfExtents=[1, 1, 0.05], physicsClientId=client),
            baseOrientation=tilt,
            physicsClientId=client,
        )
        box = p.createMultiBody(
            0.2,
            p.createCollisionShape(p.GEOM_BOX, halfExtents=[0.03] * 3, physicsClientId=client),
            basePosition=(0.08 * normal).tolist(),
            baseOrientation=tilt,
            physicsClientId=client,
        )
        for body in (plane, box):
            p.changeDynamics(body, -1, lateralFriction=each, physicsClientId=client)
        start = np.array(p.getBasePositionAndOrientation(box, physicsClientId=client)[0])
        for _ in range(int(240 * seconds)):
            p.stepSimulation(physicsClientId=client)
        end = np.array(p.getBasePositionAndOrientation(box, physicsClientId=client)[0])
        return float(np.linalg.norm(end - start))
    finally:
        p.disconnect(client)


def test_body_friction_is_the_square_root():
    assert body_friction(MU) == pytest.approx(np.sqrt(MU))
    assert body_friction(0.0) == 0.0
    for bad in (-0.1, np.nan, np.inf):
        with pytest.raises(ValueError):
            body_friction(bad)


def test_a_box_holds_on_a_slope_steeper_than_mu_squared_only_with_body_friction():
    # tan(40.5 deg) = 0.854 lies between mu**2 = 0.81 and mu = 0.9: Coulomb friction of mu holds
    # the box, the product of two bodies' mu does not.
    angle = np.radians(40.5)
    assert MU**2 < np.tan(angle) < MU
    assert _slide_on_incline(body_friction(MU), angle) < 2e-3
    assert _slide_on_incline(MU, angle) > 0.1


def test_dynamic_world_bodies_carry_body_friction():
    obj = SimObject.from_rigid(make_object("sphere", radius=0.04))
    with DynamicWorld(BARRETT_BH8, obj, friction=MU) as world:
        bodies = [(world.table, -1), (world.object.id, -1)] + [
            (world.hand.id, link) for link in world.hand.links
        ]
        coefficients = [
            p.getDynamicsInfo(body, link, physicsClientId=world.client)[1] for body, link in bodies
        ]
    assert np.allclose(coefficients, np.sqrt(MU))
