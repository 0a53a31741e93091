"""Task designs of the haptic demonstrations: how each tool moves and what pushes back.

Seven tasks of papers 000 and 001 (Lin & Sun): writing with a pencil, cutting
and spreading butter with a knife, striking with a hammer, driving a
screwdriver, screwing in a light bulb, lifting and tilting a cup. Each
``design_*`` function draws one trial (its parameters uniformly from the
ranges written in it, scaled by the subject's :class:`Style`) and returns a
:class:`~workbench.synth.haptic_dynamics.TaskDesign`, which
:func:`~workbench.synth.haptic_dynamics.simulate` turns into a log. World
frame: ``+z`` up, the environment's working surface at ``z = 0`` (paper,
bread, nail, screw, socket, table). Tool frames, features, masses and inertias
are those of :mod:`workbench.geometry.tools`. Every parameter and its physical
reason is listed in ``datasets/haptic-default/README.md``.

References
----------
Lin, Y. and Sun, Y. (2013). Task-oriented grasp planning based on disturbance
distribution. ISRR 2013, Sec. 3 (pencil, knife cutting and butter spreading,
hammer; screwdriver in Fig. 3).
Lin, Y. and Sun, Y. Task-based grasp quality measures for grasp synthesis
(paper 001), Sec. II-A (data collection) and III (light bulb, hammer, cup).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from scipy.spatial.transform import Rotation

from workbench.geometry import RigidObject
from workbench.synth.hand_motion import minimum_jerk, phase
from workbench.synth.haptic_dynamics import GRAVITY_M_S2, TaskDesign

__all__ = [
    "RATE_HZ",
    "TASKS",
    "Style",
    "design_bulb",
    "design_cup",
    "design_cutting",
    "design_screwing",
    "design_spreading",
    "design_striking",
    "design_writing",
    "draw_style",
]

#: The PHANTOM Omni log rate of papers 000 and 001, Hz.
RATE_HZ = 100.0
UP = np.array([0.0, 0.0, 1.0])
#: Coefficient of restitution of the hammer face on a nail driven into wood.
RESTITUTION = 0.2


@dataclass(frozen=True)
class Style:
    """How one subject performs: force and speed relative to the average subject."""

    force_scale: float
    speed_scale: float


def draw_style(rng: np.random.Generator) -> Style:
    """A subject's style: forces x U(0.8, 1.25), speeds x U(0.85, 1.2)."""
    return Style(force_scale=rng.uniform(0.8, 1.25), speed_scale=rng.uniform(0.85, 1.2))


class _Timeline:
    """Consecutive named segments sampled at :data:`RATE_HZ`."""

    def __init__(self, segments: list[tuple[str, float]]) -> None:
        self.names = [name for name, _ in segments]
        self.durations = np.array([duration for _, duration in segments])
        self.starts = np.concatenate([[0.0], np.cumsum(self.durations)[:-1]])
        self.time = np.arange(int(self.durations.sum() * RATE_HZ) + 1) / RATE_HZ
        self.index = np.clip(
            np.searchsorted(self.starts, self.time, side="right") - 1, 0, len(segments) - 1
        )

    @property
    def phase(self) -> np.ndarray:
        return np.array(self.names, dtype=object)[self.index]

    def tau(self, k: int) -> np.ndarray:
        """Normalised time of segment ``k`` (0 before it, 1 after it)."""
        return phase(self.time, self.starts[k], self.durations[k])

    def where(self, k: int) -> np.ndarray:
        return self.index == k

    def of(self, name: str) -> list[int]:
        return [k for k, n in enumerate(self.names) if n == name]


def _frame(x_world: np.ndarray, z_world: np.ndarray) -> Rotation:
    """Rotations taking tool ``z`` to ``z_world`` and tool ``x`` as close as possible to ``x_world``.

    Both are ``(3,)`` or ``(T, 3)`` (broadcast); a single pair gives a single rotation.
    """
    z = z_world / np.linalg.norm(z_world, axis=-1, keepdims=True)
    x = x_world - np.sum(x_world * z, axis=-1, keepdims=True) * z
    x = x / np.linalg.norm(x, axis=-1, keepdims=True)
    return Rotation.from_matrix(np.stack([x, np.cross(z, x), z], axis=-1))


def _tremor(time: np.ndarray, rng: np.random.Generator, amplitude_m: float) -> np.ndarray:
    """Physiological tremor: a sinusoid of 8-12 Hz and random phase per axis, m."""
    frequency = rng.uniform(8.0, 12.0, size=3)
    offset = rng.uniform(0.0, 2 * np.pi, size=3)
    return amplitude_m * np.sin(2 * np.pi * np.outer(time, frequency) + offset)


def _envelope(time: np.ndarray, start: float, end: float, width_s: float) -> np.ndarray:
    """1 between ``start`` and ``end``, rising and falling along minimum-jerk edges of ``width_s``; 0 outside."""
    rise = minimum_jerk(phase(time, start, width_s))
    fall = 1.0 - minimum_jerk(phase(time, end - width_s, width_s))
    return np.where((time >= start) & (time <= end), rise * fall, 0.0)


def _ramp(line: _Timeline, k: int, width_s: float) -> np.ndarray:
    """:func:`_envelope` of segment ``k``."""
    return _envelope(line.time, line.starts[k], line.starts[k] + line.durations[k], width_s)


def _hover(line: _Timeline, height_m: float, gap: str | None = None) -> np.ndarray:
    """Height of a tool above its surface: down from ``height_m`` in the first segment,
    up to it in the last, a ``sin^2`` hop in every ``gap`` segment, 0 elsewhere (in contact)."""
    last = len(line.names) - 1
    lift = np.zeros(len(line.time))
    for k, name in enumerate(line.names):
        tau = line.tau(k)
        if k == 0:
            profile = 1.0 - minimum_jerk(tau)
        elif k == last:
            profile = minimum_jerk(tau)
        elif name == gap:
            profile = np.sin(np.pi * tau) ** 2
        else:
            continue
        lift = np.where(line.where(k), height_m * profile, lift)
    return lift


def _design(
    task: str,
    tool: RigidObject,
    line: _Timeline,
    rotation: Rotation,
    contact_world: np.ndarray,
    contact_tool: np.ndarray,
    normal_force: np.ndarray,
    mu: float,
    rng: np.random.Generator,
    torsion: np.ndarray | None = None,
    tremor_m: float = 5e-5,
    placed_tool: np.ndarray | None = None,
) -> TaskDesign:
    """Place the tool so that its point ``placed_tool`` (default: the contact point) lies on
    ``contact_world``; add tremor to the free phases."""
    n = len(line.time)
    contact_tool = np.broadcast_to(contact_tool, (n, 3))
    placed = contact_tool if placed_tool is None else np.broadcast_to(placed_tool, (n, 3))
    com = contact_world + rotation.apply(tool.center_mass - placed)
    free = (normal_force <= 0)[:, None]
    com = com + np.where(free, _tremor(line.time, rng, tremor_m), 0.0)
    return TaskDesign(
        task=task,
        tool=tool.name,
        time_s=line.time,
        com_m=com,
        rotation=rotation,
        contact_point_m=np.array(contact_tool),
        normal=np.tile(UP, (n, 1)),
        normal_force_n=np.maximum(normal_force, 0.0),
        torsion_limit_nm=np.zeros(n) if torsion is None else torsion,
        mu=mu,
        phase=line.phase,
    )


def design_writing(tool: RigidObject, style: Style, rng: np.random.Generator) -> TaskDesign:
    """Cursive writing: words of looping strokes on paper, the pencil lifted between words.

    The tip follows a prolate cycloid (loops of 2-3 mm at 2.5-3.5 Hz riding on
    a 15-25 mm/s progression), 4-5 words of 1.2-1.8 s with 0.25-0.35 s pen-up
    gaps (4 mm lift); the pencil leans 50-60 deg to the paper; the normal load
    is 0.8-1.6 N, modulated +-20 % with the strokes; graphite on paper, mu = 0.3.
    """
    speed = style.speed_scale
    segments: list[tuple[str, float]] = [("approach", 0.3 / speed)]
    for word in range(rng.integers(4, 6)):
        if word:
            segments.append(("pen_up", rng.uniform(0.25, 0.35) / speed))
        segments.append(("writing", rng.uniform(1.2, 1.8) / speed))
    segments.append(("pen_up", 0.3 / speed))
    line = _Timeline(segments)
    t = line.time
    radius, height = rng.uniform(0.002, 0.003), rng.uniform(0.002, 0.003)
    omega = 2 * np.pi * rng.uniform(2.5, 3.5) * speed
    progression = rng.uniform(0.015, 0.025) * speed
    lift = _hover(line, 0.004, "pen_up")
    tip = np.column_stack(
        [progression * t + radius * np.sin(omega * t), height * (1.0 - np.cos(omega * t)), lift]
    )
    elevation = np.deg2rad(
        rng.uniform(50.0, 60.0) + 2.0 * np.sin(omega * t + rng.uniform(0, 2 * np.pi))
    )
    azimuth = np.deg2rad(rng.uniform(100.0, 130.0))
    axis = np.column_stack(
        [
            np.cos(elevation) * np.cos(azimuth),
            np.cos(elevation) * np.sin(azimuth),
            -np.sin(elevation),
        ]
    )
    rotation = _frame(np.cross(axis, UP), axis)
    load = (
        rng.uniform(0.8, 1.6)
        * style.force_scale
        * (1.0 + 0.2 * np.sin(omega * t + rng.uniform(0, 2 * np.pi)))
    )
    envelope = sum(_ramp(line, k, 0.06) for k in line.of("writing"))
    return _design(
        "writing", tool, line, rotation, tip, tool.features["tip"], load * envelope, 0.3, rng
    )


def design_cutting(tool: RigidObject, style: Style, rng: np.random.Generator) -> TaskDesign:
    """Sawing through a loaf: the edge slides back and forth along the knife while sinking.

    Blade vertical, edge down, the knife's axis along world ``x``; strokes of
    +-25-40 mm at 0.8-1.3 Hz for 5-7 cycles, the kerf deepening 2-5 mm/s; the
    loaf is 80 mm wide, so the load acts at the middle of the engaged edge;
    push 5-10 N, 25 % more on the forward stroke; steel on moist crumb with
    the kerf's drag, mu = 0.4.
    """
    speed = style.speed_scale
    frequency = rng.uniform(0.8, 1.3) * speed
    line = _Timeline(
        [
            ("approach", 0.5 / speed),
            ("sawing", rng.integers(5, 8) / frequency),
            ("withdraw", 0.4 / speed),
        ]
    )
    t = line.time
    saw = line.tau(1) * line.durations[1]
    amplitude = rng.uniform(0.025, 0.040)
    ends = np.minimum(1.0, 4 * np.minimum(line.tau(1), 1.0 - line.tau(1)))
    stroke = amplitude * np.sin(2 * np.pi * frequency * saw) * np.sin(0.5 * np.pi * ends) ** 2
    depth = rng.uniform(0.002, 0.005) * saw - _hover(line, 0.03)
    root, tip = tool.features["edge"]
    origin_x = -0.5 * (root[2] + tip[2]) + stroke
    half_loaf = 0.04
    low = np.maximum(root[2], -half_loaf - origin_x)
    high = np.minimum(tip[2], half_loaf - origin_x)
    engaged = np.column_stack(
        [np.full_like(t, root[0]), np.full_like(t, root[1]), 0.5 * (low + high)]
    )
    beat = 2 * np.pi * frequency * saw + rng.uniform(0.0, 2 * np.pi, size=(2, 1))
    wobble_deg = 1.5 * np.column_stack([np.sin(beat[0]), np.zeros_like(t), 0.7 * np.sin(beat[1])])
    wobble = Rotation.from_rotvec(np.deg2rad(wobble_deg))
    rotation = wobble * _frame(np.array([0.0, 1.0, 0.0]), np.array([1.0, 0.0, 0.0]))
    contact_world = np.column_stack([origin_x + engaged[:, 2], np.zeros_like(t), -depth])
    push = (
        rng.uniform(5.0, 10.0)
        * style.force_scale
        * (1.0 + 0.25 * np.sin(2 * np.pi * frequency * saw))
    )
    load = push * _ramp(line, 1, 0.1)
    return _design("cutting", tool, line, rotation, contact_world, engaged, load, 0.4, rng)


def design_spreading(tool: RigidObject, style: Style, rng: np.random.Generator) -> TaskDesign:
    """Spreading butter: strokes along the knife with one blade face, flip, stroke back with the other.

    The blade lies 15-25 deg off flat, its tip 8-12 deg down; 6-8 strokes of
    60-90 mm in 0.5-0.7 s, each followed by a 0.3-0.4 s lift (1 cm) and roll
    of the knife onto its other face; the butter layer spreads the 1.5-3 N
    load over the face, so it acts at the face's centre; butter on bread,
    mu = 0.2.
    """
    speed = style.speed_scale
    segments: list[tuple[str, float]] = [("approach", 0.4 / speed)]
    for stroke in range(rng.integers(6, 9)):
        if stroke:
            segments.append(("flip", rng.uniform(0.3, 0.4) / speed))
        segments.append(("stroke", rng.uniform(0.5, 0.7) / speed))
    segments.append(("withdraw", 0.4 / speed))
    line = _Timeline(segments)
    strokes, flips = line.of("stroke"), line.of("flip")
    yaw, pitch, tilt = (
        rng.uniform(-np.pi, np.pi),
        np.deg2rad(rng.uniform(8, 12)),
        np.deg2rad(rng.uniform(15, 25)),
    )
    heading = np.array([np.cos(yaw), np.sin(yaw), 0.0])
    length = rng.uniform(0.06, 0.09)
    flipped = sum(minimum_jerk(line.tau(k)) for k in flips)
    roll = tilt + np.pi * flipped
    base = _frame(-UP, np.cos(pitch) * heading - np.sin(pitch) * UP)
    rotation = base * Rotation.from_rotvec(np.outer(roll, UP))
    face = np.where(np.cos(np.pi * flipped) > 0, 1.0, -1.0)
    vertices = tool.mesh.vertices
    half_thickness = np.abs(vertices[vertices[:, 2] > tool.features["edge"][0, 2] + 1e-9, 0]).max()
    middle = np.mean(tool.features["edge"][:, 2])
    contact_tool = np.column_stack(
        [face * half_thickness, np.zeros_like(face), np.full_like(face, middle)]
    )
    travel = length * sum(
        (-1) ** order * minimum_jerk(line.tau(k)) for order, k in enumerate(strokes)
    )
    # The blade's mid-plane rides one half-thickness above the bread, the lower face on it.
    height = _hover(line, 0.01, "flip") + half_thickness * np.cos(tilt)
    contact_world = travel[:, None] * heading + height[:, None] * UP
    load = rng.uniform(1.5, 3.0) * style.force_scale * sum(_ramp(line, k, 0.08) for k in strokes)
    return _design(
        "spreading",
        tool,
        line,
        rotation,
        contact_world,
        contact_tool,
        load,
        0.2,
        rng,
        placed_tool=[0.0, 0.0, middle],
    )


def design_striking(tool: RigidObject, style: Style, rng: np.random.Generator) -> TaskDesign:
    """Driving a nail: the hammer swings about the elbow, strikes, rests on the nail, rises again.

    The elbow is 0.30 m behind the butt; 5-7 strikes, each a 0.35-0.5 s raise
    to 45-65 deg, a swing at constant angular acceleration reaching a face
    speed of 2.5-4 m/s, and an impact: a half-sine contact force of 20-30 ms
    (the virtual scene's soft contact) whose impulse ``(1 + e) m_eff v`` stops
    the head (restitution e = 0.2, effective mass ``I_elbow / r^2``), driving
    the nail 2-4 mm; then 0.15-0.25 s resting on the nail with 2-4 N. The
    strike lands within +-5 mm of the face centre; steel on steel, mu = 0.4.
    The trial starts with the face resting on the nail for 0.8 s.
    """
    speed = style.speed_scale
    face_tool = tool.features["head_face_center"]
    elbow_tool = np.array([0.0, 0.0, -0.30])
    at_impact = _frame(-UP, np.array([0.0, 1.0, 0.0]))
    elbow = at_impact.apply(elbow_tool - face_tool)
    # The swing axis is world x = tool -y through the elbow.
    lever = np.linalg.norm((face_tool - elbow_tool)[[0, 2]])
    effective_mass = (
        tool.inertia[1, 1] + tool.mass * np.sum((tool.center_mass - elbow_tool)[[0, 2]] ** 2)
    ) / lever**2
    segments: list[tuple[str, float]] = [("press", 0.8)]
    plan = []
    sunk = 0.0
    for _ in range(int(rng.integers(5, 8))):
        start = -sunk / lever
        top = np.deg2rad(rng.uniform(45.0, 65.0))
        omega = rng.uniform(2.5, 4.0) * speed / lever
        drive = rng.uniform(0.002, 0.004)
        plan.append(
            (start, top, omega, drive, rng.uniform(0.020, 0.030), rng.uniform(-0.005, 0.005, 2))
        )
        segments += [
            ("raise", rng.uniform(0.35, 0.5) / speed),
            ("swing", 2 * (top - start) / omega),
            ("press", rng.uniform(0.15, 0.25)),
        ]
        sunk += drive
    line = _Timeline(segments)
    t = line.time
    angle = np.zeros_like(t)
    load = rng.uniform(2.0, 4.0) * style.force_scale * _ramp(line, 0, 0.05)
    contact_tool = np.tile(face_tool, (len(t), 1))
    for k, (start, top, omega, drive, width, spot) in enumerate(plan):
        raise_k, swing_k, press_k = 1 + 3 * k, 2 + 3 * k, 3 + 3 * k
        angle = np.where(
            line.where(raise_k), start + (top - start) * minimum_jerk(line.tau(raise_k)), angle
        )
        since = t - line.starts[swing_k]
        angle = np.where(
            line.where(swing_k), top - 0.25 * omega**2 / (top - start) * since**2, angle
        )
        after = t - line.starts[press_k]
        stopping = drive / (lever * omega)
        stop = start - drive / lever * (1.0 - np.exp(-np.maximum(after, 0.0) / stopping))
        angle = np.where(line.where(press_k), stop, angle)
        peak = (1.0 + RESTITUTION) * effective_mass * omega * lever * np.pi / (2 * width)
        end = line.starts[press_k] + line.durations[press_k]
        pulse = np.where(
            (after >= 0) & (after <= width),
            peak * np.sin(np.pi * np.clip(after / width, 0, 1)),
            0.0,
        )
        resting = (
            rng.uniform(2.0, 4.0)
            * style.force_scale
            * _envelope(t, line.starts[press_k] + width, end, 0.05)
        )
        load = load + pulse + resting
        aimed = face_tool + np.array([0.0, spot[0], spot[1]])
        contact_tool = np.where(line.where(press_k)[:, None], aimed, contact_tool)
    swing = Rotation.from_rotvec(np.outer(angle, [1.0, 0.0, 0.0]))
    rotation = swing * at_impact
    contact_world = elbow + swing.apply(at_impact.apply(contact_tool - elbow_tool))
    return _design("striking", tool, line, rotation, contact_world, contact_tool, load, 0.4, rng)


def _threaded(
    task: str,
    tool: RigidObject,
    style: Style,
    rng: np.random.Generator,
    *,
    contact_tool: np.ndarray,
    axis_down: bool,
    strokes: tuple[int, int],
    turn_deg: tuple[float, float],
    turn_s: tuple[float, float],
    regrip_s: tuple[float, float],
    pitch_m: float,
    push_n: tuple[float, float],
    hold_n: tuple[float, float],
    mu: float,
    axial_load: Callable[[np.ndarray, float], np.ndarray],
    thread_torque: Callable[[np.ndarray, np.ndarray], np.ndarray],
) -> TaskDesign:
    """Turning a threaded part in strokes with regrips: the screwdriver and the light bulb.

    The part turns clockwise seen from above (a right-hand thread going in)
    only during the strokes, sinking ``pitch_m`` per turn. The normal load is
    the hand's push (``push_n`` while turning, ``hold_n`` while regripping)
    plus ``axial_load(depth, final_depth)``; the torsional limit is ``thread_torque(load,
    depth)``.
    """
    speed = style.speed_scale
    segments: list[tuple[str, float]] = [("approach", 0.4 / speed)]
    for stroke in range(int(rng.integers(*strokes))):
        if stroke:
            segments.append(("regrip", rng.uniform(*regrip_s) / speed))
        segments.append(("turn", rng.uniform(*turn_s) / speed))
    segments.append(("release", 0.3 / speed))
    line = _Timeline(segments)
    turns = line.of("turn")
    angle = -sum(np.deg2rad(rng.uniform(*turn_deg)) * minimum_jerk(line.tau(k)) for k in turns)
    depth = pitch_m * np.abs(angle) / (2 * np.pi)
    base = Rotation.from_rotvec([np.pi, 0.0, 0.0]) if axis_down else Rotation.identity()
    rotation = Rotation.from_rotvec(np.outer(angle, UP)) * base
    contact_world = np.column_stack([np.zeros((len(angle), 2)), _hover(line, 0.02) - depth])
    push, hold = rng.uniform(*push_n) * style.force_scale, rng.uniform(*hold_n) * style.force_scale
    hand = hold + (push - hold) * sum(_ramp(line, k, 0.08) for k in turns)
    touching = _envelope(line.time, line.starts[1], line.starts[-1], 0.1)
    load = touching * (hand + axial_load(depth, float(depth[-1])))
    torsion = thread_torque(load, depth)
    return _design(
        task, tool, line, rotation, contact_world, contact_tool, load, mu, rng, torsion=torsion
    )


def _power_screw(mu: float, radius_m: float, pitch_m: float) -> float:
    """Torque per newton of axial load of a thread, ``mu r / cos(30 deg) + p / (2 pi)``, m.

    The raising torque of a power screw for a small lead angle (Shigley's
    Mechanical Engineering Design, Sec. 8-2), with the 30 deg flank
    half-angle of ISO metric threads taken for the wood screw and for the
    rounded Edison thread alike.
    """
    return mu * radius_m / np.cos(np.deg2rad(30.0)) + pitch_m / (2 * np.pi)


def design_screwing(tool: RigidObject, style: Style, rng: np.random.Generator) -> TaskDesign:
    """Driving a 4 mm wood screw: 8-10 strokes of 80-120 deg in 0.45-0.65 s, regrips of 0.25-0.4 s.

    Push 15-30 N while turning, 4-8 N while regripping; thread pitch 1.8 mm,
    mean radius 1.75 mm, steel in wood mu = 0.4. The wood also presses on the
    engaged thread with 4e4 N per metre of engagement (the screw starts
    5-10 mm in), which adds flank friction but no axial load on the tool.
    """
    engaged = rng.uniform(0.005, 0.010)
    mu, radius, pitch = 0.4, 0.00175, 0.0018
    return _threaded(
        "screwing",
        tool,
        style,
        rng,
        contact_tool=tool.features["tip"],
        axis_down=True,
        strokes=(8, 11),
        turn_deg=(80.0, 120.0),
        turn_s=(0.45, 0.65),
        regrip_s=(0.25, 0.4),
        pitch_m=pitch,
        push_n=(15.0, 30.0),
        hold_n=(4.0, 8.0),
        mu=mu,
        axial_load=lambda depth, final: np.zeros_like(depth),
        thread_torque=lambda load, depth: (
            load * _power_screw(mu, radius, pitch)
            + (load > 0) * 4e4 * (engaged + depth) * mu * radius / np.cos(np.deg2rad(30.0))
        ),
    )


def design_bulb(tool: RigidObject, style: Style, rng: np.random.Generator) -> TaskDesign:
    """Screwing an E27 bulb into a lamp socket: 6-8 strokes of 100-150 deg, regrips of 0.3-0.45 s.

    Push 1-3 N while turning, 0.5-1 N while regripping; E27 pitch 3.63 mm,
    thread radius 13.2 mm, aluminium on brass mu = 0.35. The socket's centre
    contact, a 3000 N/m leaf spring, touches the base 0.6 turn before the
    bulb seats and is compressed from then on, so the load and the torque rise.
    """
    mu, radius, pitch = 0.35, 0.0132, 0.00363
    return _threaded(
        "bulb",
        tool,
        style,
        rng,
        contact_tool=tool.features["thread_center"],
        axis_down=False,
        strokes=(6, 9),
        turn_deg=(100.0, 150.0),
        turn_s=(0.5, 0.7),
        regrip_s=(0.3, 0.45),
        pitch_m=pitch,
        push_n=(1.0, 3.0),
        hold_n=(0.5, 1.0),
        mu=mu,
        axial_load=lambda depth, final: 3000.0 * np.maximum(0.0, depth - (final - 0.6 * pitch)),
        thread_torque=lambda load, depth: load * _power_screw(mu, radius, pitch),
    )


def design_cup(tool: RigidObject, style: Style, rng: np.random.Generator) -> TaskDesign:
    """Lifting a cup off the table, tilting it as in pouring, and setting it down.

    Rest 1 s while the hand takes the weight over (the table's support falls
    from ``m g`` to 0 in the last 0.3 s), lift 10-15 cm in 0.6-0.9 s, tilt
    60-90 deg about the rim in 0.8-1.2 s, hold 0.8-1.2 s, tilt back, lower to
    the table 3-8 cm away, and rest while the table takes the weight back;
    porcelain on wood, mu = 0.5 (the cup never slides).
    """
    speed = style.speed_scale
    moving = ((0.6, 0.9), (0.8, 1.2), (0.8, 1.2), (0.8, 1.2), (0.6, 0.9))
    durations = [1.0] + [rng.uniform(*bounds) / speed for bounds in moving] + [1.0]
    line = _Timeline(
        list(zip(("rest", "lift", "tilt", "hold", "untilt", "lower", "rest"), durations))
    )
    yaw = rng.uniform(-np.pi, np.pi)
    toward = np.array([np.cos(yaw), np.sin(yaw), 0.0])
    height, shift = rng.uniform(0.10, 0.15), rng.uniform(0.03, 0.08)
    radius = np.abs(tool.mesh.bounds[:, 0]).max()
    opening = np.asarray(tool.features["opening_center"])
    tilt = np.deg2rad(rng.uniform(60.0, 90.0)) * (
        minimum_jerk(line.tau(2)) - minimum_jerk(line.tau(4))
    )
    turn = Rotation.from_rotvec(np.outer(tilt, np.cross(UP, toward)))
    base = (minimum_jerk(line.tau(1)) - minimum_jerk(line.tau(5)))[:, None] * height * UP
    base = base + minimum_jerk(line.tau(5))[:, None] * shift * toward
    rim = opening + radius * np.array([1.0, 0.0, 0.0])
    rotation = turn * Rotation.from_rotvec([0.0, 0.0, yaw])
    lip = base + Rotation.from_rotvec([0.0, 0.0, yaw]).apply(rim)
    bottom = lip + rotation.apply(-rim)
    weight = -tool.mass * GRAVITY_M_S2[2]
    support = weight * (1.0 - minimum_jerk(phase(line.time, 0.7, 0.3))) * line.where(0)
    support = support + weight * minimum_jerk(phase(line.time, line.starts[6], 0.3)) * line.where(6)
    return _design(
        "cup",
        tool,
        line,
        rotation,
        bottom,
        tool.features["base_center"],
        support,
        0.5,
        rng,
        tremor_m=1e-4,
    )


#: Task name -> (tool name, design function).
TASKS: dict[str, tuple[str, Callable[[RigidObject, Style, np.random.Generator], TaskDesign]]] = {
    "writing": ("pencil", design_writing),
    "cutting": ("knife", design_cutting),
    "spreading": ("knife", design_spreading),
    "striking": ("hammer", design_striking),
    "screwing": ("screwdriver", design_screwing),
    "bulb": ("light_bulb", design_bulb),
    "cup": ("cup", design_cup),
}
