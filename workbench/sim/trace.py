"""Snapshots of a dynamic simulation, kept to be drawn after it ran (in another process, for one).

:class:`SimulationTrace` is a ``recorder`` of
:func:`~workbench.sim.uncertainty.simulate_grasp`: at each call it keeps what a
viewer needs of the world as plain arrays (:class:`SimulationFrame`), reading
the simulation without changing it, so a traced sample has the outcome of an
untraced one. A trace pickles, so a worker can simulate and trace a sample
and the process holding the recording draws it
(:meth:`workbench.viz.sim_rerun.SimulationRecorder.replay`).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from workbench.sim.dynamics import DynamicWorld

__all__ = ["SimulationFrame", "SimulationTrace", "snapshot"]


@dataclass(frozen=True)
class SimulationFrame:
    """The state of a dynamic simulation at one time.

    Attributes
    ----------
    time_s
        Simulation time, s.
    object_pose, hand_pose
        ``(4, 4)`` world poses of the object and of the wrist (the table top is ``z = 0``).
    spread
        Measured spread, rad, clipped to the hand's limits.
    thetas, distals
        Measured motor value and distal joint angle per finger, rad, clipped to the
        hand's limits (a driven joint overshoots them by solver tolerances).
    contact_points, contact_normals
        ``(n, 3)`` hand-object contacts and inward normals, object frame.
    """

    time_s: float
    object_pose: np.ndarray
    hand_pose: np.ndarray
    spread: float
    thetas: dict[str, float]
    distals: dict[str, float]
    contact_points: np.ndarray
    contact_normals: np.ndarray


def snapshot(time_s: float, world: DynamicWorld) -> SimulationFrame:
    """The :class:`SimulationFrame` of ``world`` now."""
    body, hand = world.hand, world.hand.hand
    spreads = [body.joint_state(f.name, "spread") for f in hand.fingers if f.spreads]
    spread = (
        float(np.clip(np.mean(spreads), *hand.spread_limits)) if spreads else hand.spread_limits[0]
    )
    points, normals = world.contacts_in_object()
    return SimulationFrame(
        time_s=float(time_s),
        object_pose=world.object.pose(),
        hand_pose=body.pose(),
        spread=spread,
        thetas={f: float(np.clip(body.theta(f), *hand.theta_limits)) for f in hand.finger_names},
        distals={
            f: float(np.clip(body.joint_state(f, "distal"), *hand.distal_range))
            for f in hand.finger_names
        },
        contact_points=points,
        contact_normals=normals,
    )


@dataclass
class SimulationTrace:
    """A recorder that keeps a :class:`SimulationFrame` at every call.

    Attributes
    ----------
    frames
        The frames, in time order.
    """

    frames: list[SimulationFrame] = field(default_factory=list)

    def __call__(self, time_s: float, world: DynamicWorld) -> None:
        self.frames.append(snapshot(time_s, world))
