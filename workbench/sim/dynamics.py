"""Dynamic grasp execution in pybullet: closing with motors, approach, lift.

The finger motors realise the coupling of paper 003 Eq. 9 each time step
(:class:`CoupledDriver`): one ramped motor value per finger sets both joint
targets, and the ramp stops while a contact holds either joint back, so a
blocked distal link stops the whole finger, as the fixed coupling of the
kinematic closing does (:mod:`workbench.sim.closing`). Default joint motors
are switched off first (pybullet locks joints with them).

:func:`dynamic_close` closes a fixed-base hand on a static object (the check
that the kinematic closing agrees with the dynamic one).
:class:`DynamicWorld` is the sampling simulation of paper 002 Sec. 4: the
object rests on a table under gravity, the hand (a free body held by a fixed
constraint that is moved) approaches along its approach direction (the palm
normal), closes, and lifts.

References
----------
.. [1] Paper 002, Sec. 4 (grasp descriptors; simulated closing "until contact
   is made or joint limits are reached"; full rigid-body dynamics of the
   object with the hand and the supporting plane).
.. [2] Paper 003, Eq. 9 (coupling).
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from workbench.sim.closing import CONTACT_TOL, ClosedGrasp, hand_contacts, penetration_depth
from workbench.sim.engine import pybullet as p
from workbench.sim.hand_spec import HandSpec
from workbench.sim.world import (
    GraspWorld,
    HandBody,
    ObjectBody,
    PybulletClient,
    SimObject,
    matrix_to_pose,
)

#: Position gain of the joint motors (pybullet's default, 0.1, tracks too slowly for the ramps).
POSITION_GAIN = 0.5

__all__ = [
    "DynamicWorld",
    "DynamicsSettings",
    "CoupledDriver",
    "disable_default_motors",
    "dynamic_close",
]


@dataclass(frozen=True)
class DynamicsSettings:
    """Parameters of the dynamic simulations (SI units).

    Parameters
    ----------
    time_step_s
        Physics time step.
    settle_s
        Extra closing time after the slowest finger could have reached its limit.
    lag_tol
        Distal lag (rad) beyond which the proximal target is frozen.
    approach_distance_m, approach_speed_m_s
        Start of the approach, behind the grasp pose along the approach
        direction, and the approach speed.
    lift_height_m, lift_speed_m_s, hold_s
        Lift after closing and the time held at the top.
    hand_max_force_n
        Force limit of the constraint that carries the hand.
    solver_iterations
        pybullet's ``numSolverIterations``.
    gravity_m_s2
        Magnitude of gravity along ``-z`` (dynamic world only).
    """

    time_step_s: float = 1.0 / 240.0
    settle_s: float = 0.3
    lag_tol: float = np.radians(1.0)
    approach_distance_m: float = 0.05
    approach_speed_m_s: float = 0.15
    lift_height_m: float = 0.10
    lift_speed_m_s: float = 0.15
    hold_s: float = 0.25
    hand_max_force_n: float = 300.0
    solver_iterations: int = 50
    gravity_m_s2: float = 9.81

    def __post_init__(self) -> None:
        for key in ("time_step_s", "approach_speed_m_s", "lift_speed_m_s", "hand_max_force_n"):
            if not getattr(self, key) > 0:
                raise ValueError(f"{key} must be positive")

    def steps(self, seconds: float) -> int:
        """Number of time steps covering ``seconds``."""
        return max(1, int(np.ceil(seconds / self.time_step_s)))


def disable_default_motors(hand: HandBody) -> None:
    """Switch off pybullet's default joint motors, which otherwise lock every joint."""
    for index in hand.joints.values():
        p.setJointMotorControl2(
            hand.id, index, p.VELOCITY_CONTROL, force=0.0, physicsClientId=hand.client
        )


class CoupledDriver:
    """Finger motors that keep the coupling of paper 003 Eq. 9 while they move.

    Each finger's motor value ``theta_cmd`` ramps towards its goal at the
    hand's joint speed; the proximal and distal joints are position-driven to
    ``a * theta_cmd`` and ``b * theta_cmd``. While either joint trails its
    target by more than ``lag_tol`` (a link is blocked by a contact) the ramp
    stops, so neither joint runs ahead of the other. The spreading fingers are
    driven to one common spread angle.

    Parameters
    ----------
    hand
        The hand.
    start
        Initial motor value per finger, rad (every finger).
    spread
        Spread target, rad.
    time_step_s
        Physics time step, s.
    lag_tol
        Tracking error that stops a finger's ramp, rad.
    """

    def __init__(
        self,
        hand: HandBody,
        start: Mapping[str, float],
        spread: float,
        time_step_s: float,
        lag_tol: float,
    ):
        self.hand, self.spread, self.lag_tol = hand, float(spread), lag_tol
        self.command = {f: float(v) for f, v in start.items()}
        self.goal = dict(self.command)
        self.rate = hand.hand.max_joint_velocity / hand.hand.coupling[0] * time_step_s

    def step(self) -> None:
        """Advance the ramps and set this step's motor targets."""
        hand, spec = self.hand, self.hand.hand
        force, speed = spec.max_joint_force, spec.max_joint_velocity
        for (_finger, part), index in hand.joints.items():
            if part == "spread":
                p.setJointMotorControl2(
                    hand.id,
                    index,
                    p.POSITION_CONTROL,
                    targetPosition=self.spread,
                    force=force,
                    maxVelocity=speed,
                    positionGain=POSITION_GAIN,
                    physicsClientId=hand.client,
                )
        for finger, command in self.command.items():
            proximal_target, distal_target = spec.joint_angles(command)
            lag = max(
                proximal_target - hand.joint_state(finger, "proximal"),
                distal_target - hand.joint_state(finger, "distal"),
            )
            if lag <= self.lag_tol:
                step = np.clip(self.goal[finger] - command, -self.rate, self.rate)
                self.command[finger] = command = command + float(step)
            for part, target in zip(("proximal", "distal"), spec.joint_angles(command)):
                p.setJointMotorControl2(
                    hand.id,
                    hand.joints[finger, part],
                    p.POSITION_CONTROL,
                    targetPosition=float(target),
                    force=force,
                    maxVelocity=speed,
                    positionGain=POSITION_GAIN,
                    physicsClientId=hand.client,
                )


def _closing_steps(
    hand: HandSpec,
    preshape: Mapping[str, float],
    closing: Sequence[str],
    settings: DynamicsSettings,
) -> int:
    a = hand.coupling[0]
    lo, hi = hand.theta_limits
    travel = max((hi - preshape.get(f, lo)) * a for f in closing) if closing else 0.0
    return settings.steps(travel / hand.max_joint_velocity + settings.settle_s)


def dynamic_close(
    world: GraspWorld,
    wrist: np.ndarray,
    *,
    spread: float,
    preshape: Mapping[str, float],
    closing: Sequence[str],
    settings: DynamicsSettings = DynamicsSettings(),
    contact_tol: float = CONTACT_TOL,
) -> ClosedGrasp:
    """Close the fingers with motors in a static world (no gravity, fixed hand, static object).

    Parameters
    ----------
    world
        Static planning world.
    wrist
        ``T_world_wrist`` (4 x 4).
    spread, preshape, closing
        As for :func:`~workbench.sim.closing.close_hand`.
    settings
        Time step, settling time and lag tolerance.
    contact_tol
        m.

    Returns
    -------
    ClosedGrasp
        ``touched`` is True for a finger that stopped short of its limit.
    """
    hand = world.hand
    hand.set_pose(wrist)
    hand.set_configuration(spread, preshape)
    disable_default_motors(hand)
    p.setTimeStep(settings.time_step_s, physicsClientId=world.client)
    spec = world.hand_spec
    driver = CoupledDriver(
        hand,
        {f: preshape.get(f, spec.theta_limits[0]) for f in spec.finger_names},
        spread,
        settings.time_step_s,
        settings.lag_tol,
    )
    driver.goal.update({f: spec.theta_limits[1] for f in closing})
    for _ in range(_closing_steps(spec, preshape, closing, settings)):
        driver.step()
        p.stepSimulation(physicsClientId=world.client)
    thetas = {f: hand.theta(f) for f in spec.finger_names}
    touched = {f: bool(thetas[f] < spec.theta_limits[1] - np.radians(0.5)) for f in closing}
    return ClosedGrasp(
        wrist=np.array(wrist, dtype=float),
        spread=float(spread),
        thetas=thetas,
        touched=touched,
        contacts=hand_contacts(world, contact_tol),
        penetration=penetration_depth(world),
    )


class DynamicWorld(PybulletClient):
    """Object on a table under gravity and a hand carried by a moving fixed constraint.

    The table top is the plane ``z = 0``. Use as a context manager (the
    client is disconnected on exit).

    Parameters
    ----------
    hand
        The hand description.
    obj
        The object.
    settings
        Simulation parameters.
    friction
        Friction coefficient of hand, object and table.
    recorder
        Called as ``recorder(time_s, world)`` every ``record_every`` steps
        (e.g. to log hand and object poses on a time timeline).
    record_every
        Steps between recorder calls.
    """

    def __init__(
        self,
        hand: HandSpec,
        obj: SimObject,
        settings: DynamicsSettings = DynamicsSettings(),
        friction: float = 0.9,
        recorder: Callable[[float, DynamicWorld], None] | None = None,
        record_every: int = 8,
    ):
        self.hand_spec, self.obj_spec, self.settings, self.friction = hand, obj, settings, friction
        self.recorder, self.record_every = recorder, max(1, int(record_every))
        self.steps_done = 0

    def _build(self) -> None:
        client = self.client
        s = self.settings
        p.setGravity(0, 0, -s.gravity_m_s2, physicsClientId=client)
        p.setTimeStep(s.time_step_s, physicsClientId=client)
        p.setPhysicsEngineParameter(
            numSolverIterations=s.solver_iterations,
            deterministicOverlappingPairs=1,
            physicsClientId=client,
        )
        half = [0.5, 0.5, 0.025]
        table = p.createCollisionShape(p.GEOM_BOX, halfExtents=half, physicsClientId=client)
        self.table = p.createMultiBody(
            0.0, table, basePosition=[0, 0, -half[2]], physicsClientId=client
        )
        p.changeDynamics(self.table, -1, lateralFriction=self.friction, physicsClientId=client)
        self.object = ObjectBody(client, self.obj_spec, lateral_friction=self.friction)
        self.hand = HandBody(
            client, self.hand_spec, fixed_base=False, lateral_friction=self.friction
        )
        disable_default_motors(self.hand)
        self.constraint = p.createConstraint(
            self.hand.id,
            -1,
            -1,
            -1,
            p.JOINT_FIXED,
            [0, 0, 0],
            [0, 0, 0],
            [0, 0, 0],
            physicsClientId=client,
        )

    def resting_pose(self) -> np.ndarray:
        """``T_world_object`` of the object standing in its own frame's orientation on the table."""
        out = np.eye(4)
        out[2, 3] = -float(self.obj_spec.mesh.vertices[:, 2].min())
        return out

    def place_hand(self, world_wrist: np.ndarray) -> None:
        """Teleport the hand (and its constraint target) to ``world_wrist``."""
        self.hand.set_pose(world_wrist)
        p.resetBaseVelocity(self.hand.id, [0, 0, 0], [0, 0, 0], physicsClientId=self.client)
        self.move_hand(world_wrist)

    def move_hand(self, world_wrist: np.ndarray) -> None:
        """Set the constraint target of the hand to ``world_wrist``."""
        position, quaternion = matrix_to_pose(world_wrist @ self.hand.wrist_inertial)
        p.changeConstraint(
            self.constraint,
            jointChildPivot=position,
            jointChildFrameOrientation=quaternion,
            maxForce=self.settings.hand_max_force_n,
            physicsClientId=self.client,
        )

    def driver(self, start: Mapping[str, float], spread: float) -> CoupledDriver:
        """A :class:`CoupledDriver` for this world's hand."""
        return CoupledDriver(
            self.hand, start, spread, self.settings.time_step_s, self.settings.lag_tol
        )

    def run(self, steps: int, driver: CoupledDriver, path=None) -> None:
        """Step the simulation, driving the fingers and, if ``path(k)`` is given, the hand target."""
        for k in range(steps):
            if path is not None:
                self.move_hand(path(k))
            driver.step()
            p.stepSimulation(physicsClientId=self.client)
            self.steps_done += 1
            if self.recorder is not None and self.steps_done % self.record_every == 0:
                self.recorder(self.steps_done * self.settings.time_step_s, self)

    def contacts_in_object(self) -> tuple[np.ndarray, np.ndarray]:
        """Current hand-object contact points and inward normals in the object frame."""
        rows = p.getContactPoints(self.hand.id, self.object.id, physicsClientId=self.client)
        world_object = self.object.pose()
        inverse = np.linalg.inv(world_object)
        points = np.array([r[6] for r in rows], dtype=float).reshape(-1, 3)
        normals = -np.array([r[7] for r in rows], dtype=float).reshape(-1, 3)
        return points @ inverse[:3, :3].T + inverse[:3, 3], normals @ inverse[:3, :3].T

    def closing_steps(self, preshape: Mapping[str, float], closing: Sequence[str]) -> int:
        """Steps for the closing phase."""
        return _closing_steps(self.hand_spec, preshape, closing, self.settings)
