"""Dynamic grasp execution in pybullet: closing with motors, approach, lift.

The finger motors realise the coupling of paper 003 Eq. 9 and the BH8's
breakaway clutch each time step (:class:`CoupledDriver`): one ramped motor
value per finger sets both joint targets; a blocked distal link stops the
ramp (the whole finger stops), while a proximal link held back by more than
the breakaway torque is frozen where it stands and the distal joint alone
goes on closing, the law of the kinematic closing
(:mod:`workbench.sim.closing`). Default joint motors are switched off first
(pybullet locks joints with them).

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
.. [3] Barrett Technology, BarrettHand BH8-262 user manual, Sec. 9.3.1,
   Fig. 30 (TorqueSwitch operation).
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from workbench.sim.closing import CONTACT_TOL, ClosedGrasp, hand_contacts, penetration_depth
from workbench.sim.engine import pybullet as p
from workbench.sim.hand_spec import HandSpec
from workbench.sim.table_clearance import table_top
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
    "body_friction",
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
        Joint lag (rad) beyond which a joint counts as blocked: the ramp
        stops for a blocked distal joint, the clutch slips for a blocked
        proximal one.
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


def body_friction(mu: float) -> float:
    """Friction coefficient to give each body so that the contact between two of them has ``mu``.

    Bullet gives a contact the product of its two bodies' lateral friction
    coefficients (``btManifoldResult::calculateCombinedFriction``), so bodies
    that each carry ``mu`` touch with ``mu**2``; each body carries ``sqrt(mu)``.

    Raises
    ------
    ValueError
        If ``mu`` is negative or not finite.
    """
    if not (np.isfinite(mu) and mu >= 0):
        raise ValueError(f"mu must be finite and >= 0, got {mu!r}")
    return float(np.sqrt(mu))


def disable_default_motors(hand: HandBody) -> None:
    """Switch off pybullet's default joint motors, which otherwise lock every joint."""
    for index in hand.joints.values():
        p.setJointMotorControl2(
            hand.id, index, p.VELOCITY_CONTROL, force=0.0, physicsClientId=hand.client
        )


class CoupledDriver:
    """Finger motors with the coupling of paper 003 Eq. 9 and the BH8's breakaway clutch.

    Each finger's motor value ``theta_cmd`` ramps towards its goal at the
    hand's joint speed; the proximal and distal joints are position-driven to
    ``a * theta_cmd`` and ``b * theta_cmd``, the proximal with the torque
    limit ``breakaway_torque_nm``, the distal with ``max_joint_force``. While
    the distal joint trails its target by more than ``lag_tol`` (a contact
    holds the distal link) the ramp stops. When, closing, the proximal joint
    trails by more than ``lag_tol`` with its motor at the breakaway torque and
    the distal joint free, the clutch slips: the proximal target is frozen at
    the joint's current angle and the distal target alone ramps on at
    ``breakaway_rate`` times the motor speed, up to the distal limit (and
    stops while the distal joint lags); the frozen proximal joint is held with
    ``hold_torque_nm`` (the worm drive is not backdrivable). A finger driven
    open re-engages.
    The spreading fingers are driven to one common spread angle.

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
        Tracking error beyond which a joint counts as blocked, rad.

    Attributes
    ----------
    held
        ``{finger: proximal angle}`` of the fingers whose clutch has slipped.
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
        spec = hand.hand
        self.command = {f: float(v) for f, v in start.items()}
        self.goal = dict(self.command)
        self.distal = {f: spec.distal_angle(v) for f, v in self.command.items()}
        self.held: dict[str, float] = {}
        self.rate = spec.max_joint_velocity / spec.coupling[0] * time_step_s

    def _drive(self, finger: str, part: str, target: float, force: float, speed: float) -> None:
        hand = self.hand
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

    def _lag(self, finger: str, part: str, target: float) -> float:
        return target - self.hand.joint_state(finger, part)

    def _proximal_blocked(self, finger: str, target: float) -> bool:
        """Whether a contact of the proximal link itself stops it.

        The proximal joint lags its target with its motor at the breakaway
        torque while the distal link touches nothing.
        """
        hand = self.hand
        proximal, distal = hand.finger_links(finger)
        if self._lag(finger, "proximal", target) <= self.lag_tol:
            return False
        torque = p.getJointState(hand.id, proximal, physicsClientId=hand.client)[3]
        return abs(torque) >= 0.99 * hand.hand.breakaway_torque_nm and not p.getContactPoints(
            bodyA=hand.id, linkIndexA=distal, physicsClientId=hand.client
        )

    def step(self) -> None:
        """Advance the ramps and set this step's motor targets."""
        spec = self.hand.hand
        speed = spec.max_joint_velocity
        for finger, part in self.hand.joints:
            if part == "spread":
                self._drive(finger, part, self.spread, spec.max_joint_force, speed)
        a, b = spec.coupling
        distal_speed = max(b, spec.breakaway_rate) / a * speed
        for finger, command in self.command.items():
            goal = self.goal[finger]
            distal_free = self._lag(finger, "distal", self.distal[finger]) <= self.lag_tol
            if finger in self.held and goal < command:
                del self.held[finger]
            if (
                finger not in self.held
                and goal > command
                and distal_free
                and self._proximal_blocked(finger, a * command)
            ):
                self.held[finger] = self.hand.joint_state(finger, "proximal")
            if finger in self.held:
                if distal_free:
                    self.distal[finger] = min(
                        self.distal[finger] + spec.breakaway_rate * self.rate,
                        spec.distal_limits[1],
                    )
                proximal, torque = self.held[finger], spec.hold_torque_nm
            else:
                if distal_free and self._lag(finger, "proximal", a * command) <= self.lag_tol:
                    step = np.clip(goal - command, -self.rate, self.rate)
                    self.command[finger] = command = command + float(step)
                    self.distal[finger] = b * command
                proximal, torque = a * command, spec.breakaway_torque_nm
            self._drive(finger, "proximal", proximal, torque, speed)
            self._drive(finger, "distal", self.distal[finger], spec.max_joint_force, distal_speed)


def _closing_steps(
    hand: HandSpec,
    preshape: Mapping[str, float],
    closing: Sequence[str],
    settings: DynamicsSettings,
) -> int:
    """Steps for the slowest closing finger: its coupled travel, then its distal travel alone.

    With the motor at speed ``w``, a finger whose proximal link stops at
    ``theta_c`` needs ``(theta_c - theta_0) / w`` for the coupled phase and
    ``(D - b theta_c) / (k w)`` for the distal joint alone (distal limit
    ``D``, breakaway rate ``k``); the sum is linear in ``theta_c``, so its
    largest value is at ``theta_0`` or at the proximal limit.
    """
    a, b = hand.coupling
    lo, hi = hand.theta_limits
    k, upper = hand.breakaway_rate, hand.distal_limits[1]

    def travel(start: float) -> float:
        alone = [max(0.0, upper - b * theta) / k for theta in (start, hi)]
        return max(alone[0], hi - start + alone[1])

    motor = max(travel(preshape.get(f, lo)) for f in closing) if closing else 0.0
    return settings.steps(motor * a / hand.max_joint_velocity + settings.settle_s)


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
    distals = {f: hand.joint_state(f, "distal") for f in spec.finger_names}
    touched = {f: bool(thetas[f] < spec.theta_limits[1] - np.radians(0.5)) for f in closing}
    return ClosedGrasp(
        wrist=np.array(wrist, dtype=float),
        spread=float(spread),
        thetas=thetas,
        distals=distals,
        touched=touched,
        broke_away={f: f in driver.held for f in closing},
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
        Friction coefficient of the contacts between hand, object and table;
        each body gets :func:`body_friction` of it.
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
        self._target_rotation: bytes | None = None
        self._target_quaternion: list[float] = []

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
        mu = body_friction(self.friction)
        half = [0.5, 0.5, 0.025]
        table = p.createCollisionShape(p.GEOM_BOX, halfExtents=half, physicsClientId=client)
        self.table = p.createMultiBody(
            0.0, table, basePosition=[0, 0, -half[2]], physicsClientId=client
        )
        p.changeDynamics(self.table, -1, lateralFriction=mu, physicsClientId=client)
        self.object = ObjectBody(client, self.obj_spec, lateral_friction=mu)
        self.hand = HandBody(client, self.hand_spec, fixed_base=False, lateral_friction=mu)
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
        out[2, 3] = -table_top(self.obj_spec)
        return out

    def place_hand(self, world_wrist: np.ndarray) -> None:
        """Teleport the hand (and its constraint target) to ``world_wrist``."""
        self.hand.set_pose(world_wrist)
        p.resetBaseVelocity(self.hand.id, [0, 0, 0], [0, 0, 0], physicsClientId=self.client)
        self.move_hand(world_wrist)

    def move_hand(self, world_wrist: np.ndarray) -> None:
        """Set the constraint target of the hand to ``world_wrist``.

        A path that keeps the orientation (a lift) sets the same rotation at
        every step: its quaternion is converted once (scipy converts one matrix
        in about 0.1 ms), for as long as the rotation stays the same to the bit.
        """
        target = world_wrist @ self.hand.wrist_inertial
        rotation = target[:3, :3].tobytes()
        if rotation != self._target_rotation:
            self._target_quaternion = matrix_to_pose(target)[1]
            self._target_rotation = rotation
        p.changeConstraint(
            self.constraint,
            jointChildPivot=list(map(float, target[:3, 3])),
            jointChildFrameOrientation=self._target_quaternion,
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
