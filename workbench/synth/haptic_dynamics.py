"""The wrench a hand feels through a tool: contact with friction, gravity and inertia.

The model behind the ``haptic-default`` dataset (card:
``datasets/haptic-default/README.md``). Lin & Sun (ISRR 2013, Eq. 6) split the
wrench measured on a tool during a demonstration into the contact wrench
``w_c`` (the environment on the tool) and the non-contact wrench ``w_n``
(gravity and the forces of acceleration, acting at the centre of mass),
``w = w_c + w_n``. This module computes both from a task design
(:class:`TaskDesign`: the tool's motion and the contact's normal load) and
logs what a sensor between hand and tool sees: the load the tool puts on the
hand, ``w_c + m g - (m a, I dw + w x I w)``, in the tool frame about the
centre of mass.

Motion. The tool moves along the C2 cubic splines through its 100 Hz design
samples: :class:`scipy.interpolate.CubicSpline` through the centre-of-mass
positions and :class:`scipy.spatial.transform.RotationSpline` through the
orientations (whose first and second derivatives are the body-frame angular
velocity and acceleration). Velocities and accelerations are those of the
splines at the samples, so the non-contact wrench follows exactly from the
logged poses, the tool's mass, centre of mass and inertia.

Contact. At the contact point ``p`` (tool coordinates) with unit normal
``n`` (world, from the environment into the tool) and normal load
``f_n >= 0``, the environment applies

- the normal force ``f_n n``;
- Coulomb friction against the sliding velocity ``v_s`` of the tool's
  material point at ``p`` (its velocity projected on the tangent plane):
  ``f_t = -mu f_n v_s / max(|v_s|, v_stick)``, so ``|f_t| = mu f_n`` while
  sliding faster than ``v_stick`` and, below it, a sticking force that
  vanishes with the slip (the regularised Coulomb law of rigid-body
  simulators such as ODE, used by the CHAI3D scene of the paper);
- a torsional friction torque about ``n`` against the spin rate
  ``omega_n`` (threads, the slot of a screw): ``-T_max omega_n /
  max(|omega_n|, spin_stick) n``, with the design's limit ``T_max``.

References
----------
Lin, Y. and Sun, Y. (2013). Task-oriented grasp planning based on disturbance
distribution. ISRR 2013, Sec. 2.2, Eq. 6.
Lin, Y. and Sun, Y. Task-based grasp quality measures for grasp synthesis
(paper 001), Sec. II-A (contact and non-contact wrenches; the latter act at the centre of mass).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.interpolate import CubicSpline
from scipy.spatial.transform import Rotation, RotationSpline

from workbench.geometry import RigidObject

__all__ = [
    "GRAVITY_M_S2",
    "HapticLog",
    "TaskDesign",
    "contact_wrench",
    "friction_forces",
    "non_contact_wrench",
    "simulate",
    "tool_motion",
]

#: Gravity in the world frame (``+z`` up), m/s^2.
GRAVITY_M_S2 = np.array([0.0, 0.0, -9.81])
#: Slip speed below which friction sticks (the regularisation of Coulomb's law), m/s.
V_STICK_M_S = 1e-3
#: Spin rate below which torsional friction sticks, rad/s.
SPIN_STICK_RAD_S = 1e-2


@dataclass(frozen=True)
class TaskDesign:
    """A task as designed: how the tool moves and how hard the environment pushes back.

    Attributes
    ----------
    task, tool
        Task name and the tool's :func:`~workbench.geometry.make_object` name.
    time_s
        ``(T,)`` sample times (100 Hz).
    com_m
        ``(T, 3)`` world position of the tool's centre of mass, m.
    rotation
        Tool-to-world :class:`~scipy.spatial.transform.Rotation`, length ``T``.
    contact_point_m
        ``(T, 3)`` contact point in tool coordinates, m.
    normal
        ``(T, 3)`` unit contact normal, world, from the environment into the tool.
    normal_force_n
        ``(T,)`` normal load, N; 0 where the tool touches nothing.
    torsion_limit_nm
        ``(T,)`` largest torsional friction torque about the normal, N m.
    mu
        Coulomb friction coefficient of the contact.
    phase
        ``(T,)`` name of the task phase of every sample.
    """

    task: str
    tool: str
    time_s: np.ndarray
    com_m: np.ndarray
    rotation: Rotation
    contact_point_m: np.ndarray
    normal: np.ndarray
    normal_force_n: np.ndarray
    torsion_limit_nm: np.ndarray
    mu: float
    phase: np.ndarray


@dataclass(frozen=True)
class HapticLog:
    """A simulated demonstration: what the device logs and the truth behind it.

    Attributes
    ----------
    time_s
        ``(T,)`` s.
    position_m, quaternion
        ``(T, 3)`` tool-origin positions and ``(T, 4)`` scalar-last tool-to-world
        quaternions (what the file's ``tool.*`` columns hold).
    wrench
        ``(T, 6)`` logged wrench: tool frame, about the centre of mass.
    contact_wrench
        ``(T, 6)`` the contact part alone (same frame and point).
    contact
        ``(T,)`` bool, the environment touches the tool.
    contact_point_world_m
        ``(T, 3)`` world contact point, m.
    normal_force_n, tangential_force_n
        ``(T,)`` normal load and ``(T, 3)`` friction force (world), N.
    slip_velocity_m_s
        ``(T, 3)`` sliding velocity of the tool at the contact (world), m/s.
    spin_rad_s, torsion_nm
        ``(T,)`` spin rate about the normal and the torsional friction torque
        along the normal.
    """

    time_s: np.ndarray
    position_m: np.ndarray
    quaternion: np.ndarray
    wrench: np.ndarray
    contact_wrench: np.ndarray
    contact: np.ndarray
    contact_point_world_m: np.ndarray
    normal_force_n: np.ndarray
    tangential_force_n: np.ndarray
    slip_velocity_m_s: np.ndarray
    spin_rad_s: np.ndarray
    torsion_nm: np.ndarray


def tool_motion(
    time_s: np.ndarray, com_m: np.ndarray, rotation: Rotation
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Velocity and acceleration of the centre of mass, body angular velocity and acceleration.

    The derivatives of the cubic splines through the samples (module
    docstring) at the sample times.

    Returns
    -------
    velocity, acceleration
        ``(T, 3)`` world, m/s and m/s^2.
    omega_body, omega_dot_body
        ``(T, 3)`` tool frame, rad/s and rad/s^2.
    """
    position = CubicSpline(time_s, com_m, axis=0)
    orientation = RotationSpline(time_s, rotation)
    return position(time_s, 1), position(time_s, 2), orientation(time_s, 1), orientation(time_s, 2)


def non_contact_wrench(
    rotation: Rotation,
    acceleration: np.ndarray,
    omega_body: np.ndarray,
    omega_dot_body: np.ndarray,
    mass_kg: float,
    inertia: np.ndarray,
) -> np.ndarray:
    """Gravity plus the d'Alembert inertial wrench, tool frame, about the centre of mass.

    ``[R^T m (g - a) ; -(I dw + w x I w)]`` (Euler's equations in the body
    frame); gravity has no moment about the centre of mass (paper 000, Sec. 2.2).

    Returns
    -------
    numpy.ndarray
        ``(T, 6)``.
    """
    force = rotation.inv().apply(mass_kg * (GRAVITY_M_S2 - acceleration))
    spin = omega_body @ inertia.T
    torque = -(omega_dot_body @ inertia.T + np.cross(omega_body, spin))
    return np.hstack([force, torque])


def friction_forces(
    normal: np.ndarray,
    normal_force_n: np.ndarray,
    point_velocity: np.ndarray,
    omega_world: np.ndarray,
    mu: float,
    torsion_limit_nm: np.ndarray,
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Regularised Coulomb friction against sliding and spinning (module docstring).

    Parameters
    ----------
    normal
        ``(T, 3)`` unit normals, world.
    normal_force_n
        ``(T,)`` normal loads, N.
    point_velocity
        ``(T, 3)`` velocity of the tool's material point at the contact, world.
    omega_world
        ``(T, 3)`` tool angular velocity, world.
    mu
        Friction coefficient.
    torsion_limit_nm
        ``(T,)`` largest torsional torque.

    Returns
    -------
    tangential, slip, spin, torsion
        ``(T, 3)`` friction force, ``(T, 3)`` sliding velocity, ``(T,)`` spin
        rate about the normal and ``(T,)`` torsional torque along the normal.
    """
    slip = point_velocity - np.sum(point_velocity * normal, axis=1, keepdims=True) * normal
    speed = np.linalg.norm(slip, axis=1, keepdims=True)
    tangential = -mu * normal_force_n[:, None] * slip / np.maximum(speed, V_STICK_M_S)
    spin = np.sum(omega_world * normal, axis=1)
    torsion = -torsion_limit_nm * spin / np.maximum(np.abs(spin), SPIN_STICK_RAD_S)
    return tangential, slip, spin, torsion


def contact_wrench(
    rotation: Rotation,
    contact_point_m: np.ndarray,
    center_mass: np.ndarray,
    force_world: np.ndarray,
    torque_world: np.ndarray,
) -> np.ndarray:
    """A force at a tool point plus a pure torque, as a wrench in the tool frame about the centre of mass.

    Returns
    -------
    numpy.ndarray
        ``(T, 6)``: ``[R^T f ; (p - c) x R^T f + R^T tau]``.
    """
    inverse = rotation.inv()
    force = inverse.apply(force_world)
    return np.hstack(
        [force, np.cross(contact_point_m - center_mass, force) + inverse.apply(torque_world)]
    )


def simulate(design: TaskDesign, tool: RigidObject) -> HapticLog:
    """Run a task design through the contact and rigid-body model.

    Parameters
    ----------
    design
        The task (motion of the centre of mass, orientation, contact load).
    tool
        The tool: mass, centre of mass and inertia.

    Returns
    -------
    HapticLog
        The logged pose and wrench, and the contact truth.
    """
    rotation = design.rotation
    center = np.array(tool.center_mass)
    velocity, acceleration, omega_body, omega_dot_body = tool_motion(
        design.time_s, design.com_m, rotation
    )
    omega_world = rotation.apply(omega_body)
    lever = rotation.apply(design.contact_point_m - center)
    point_velocity = velocity + np.cross(omega_world, lever)
    tangential, slip, spin, torsion = friction_forces(
        design.normal,
        design.normal_force_n,
        point_velocity,
        omega_world,
        design.mu,
        design.torsion_limit_nm,
    )
    force = design.normal_force_n[:, None] * design.normal + tangential
    contact = contact_wrench(
        rotation, design.contact_point_m, center, force, torsion[:, None] * design.normal
    )
    inertia = np.array(tool.inertia)
    logged = contact + non_contact_wrench(
        rotation, acceleration, omega_body, omega_dot_body, tool.mass, inertia
    )
    return HapticLog(
        time_s=design.time_s,
        position_m=design.com_m - rotation.apply(center),
        quaternion=rotation.as_quat(canonical=True),
        wrench=logged,
        contact_wrench=contact,
        contact=design.normal_force_n > 0,
        contact_point_world_m=design.com_m + lever,
        normal_force_n=design.normal_force_n,
        tangential_force_n=tangential,
        slip_velocity_m_s=slip,
        spin_rad_s=spin,
        torsion_nm=torsion,
    )
