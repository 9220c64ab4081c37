#!/usr/bin/env python3
"""The MuJoCo anchor: the paper's experiments stepped by the twin and by MuJoCo side by
side in one run, each engine's convergence in the time step measured on the same
quantity, and their real-time factors compared at equal accuracy and at equal steps.

Both engines replay the same commands: the track speeds and arm targets the twin's own
controller gave in one run of each scenario (`twin bench replay --schedule-out`), applied
open loop at their times. The twin's side is `twin bench replay --json`; MuJoCo's model
is generated here from the repository's URDF and the scenario files (see docs/
performance.md, "Against MuJoCo", for what matches and what differs).

Set-up, outside the repository's CI (which never needs MuJoCo):

    pip install mujoco==4.0.0          # numpy comes with it
    cargo build --release --bin twin

Run from the repository root (about 7 minutes on 2 cores; --rounds 3 for less):

    python3 scripts/mujoco_anchor.py

It prints the convergence table and the side-by-side table, and writes every figure to
out/mujoco-anchor/results.json. Python 3.11 or later; imports beyond the standard
library: mujoco and numpy only.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import math
import os
import statistics
import subprocess
import sys
import time
import tomllib
import xml.etree.ElementTree as ET
from pathlib import Path

import mujoco
import numpy as np

ROOT = Path(__file__).resolve().parent.parent

# The paper's four experiments (sec. V-VI).
EXPERIMENTS = ["stairs", "valley", "cave", "corridor"]
# The steps whose convergence is measured, s; the smallest is each engine's reference.
STEPS_S = [0.008, 0.004, 0.002, 0.001, 0.0005, 0.000125]
# Steps compared at equal step, s, whatever their accuracy.
EQUAL_STEPS_S = [0.008, 0.002]
# Tolerance on the corridor's heading drift: 3 % of the converged drift (issue 30 point 1
# asks this of the twin), against the engine's own run at the smallest step.
HEADING_TOLERANCE = 0.03
# Tolerance on the laser's position at the scans of an experiment that stands still (the
# stairs, the valley, the cave), against the engine's own run at the smallest step, m: the
# URG-04LX reads whole millimetres, so a pose error below one cannot show in a reading.
SCAN_POSE_TOLERANCE_M = 0.001

# The twin's physics defaults (sim/src/scenario/physics.rs, `PhysicsConfig::default`),
# for the fields a scenario's [physics] table leaves out. twin/tests/mujoco_anchor.rs
# checks that they match.
TWIN_PHYSICS_DEFAULTS = {
    "time_step_s": 0.008,
    "gravity_z_mps2": -9.81,
    "track_friction": 0.9,
    "body_friction": 0.5,
    "track_max_speed_mps": 0.5,
    "track_acceleration_mps2": 2.0,
    "track_ground_speed_error": [0.0, 0.0],
    "servo_stiffness_per_rad": 60.0,
    "servo_damping_s": 0.02,
    "servo_response_s": 0.0,
}
# The scene's default friction (sim/src/scenario/scene.rs), for the ground and each box.
TWIN_SCENE_FRICTION = 0.8
# The URG-04LX (robot/src/devices/range_finder.rs, `ScanGeometry::URG_04LX`).
URG_FIRST_STEP, URG_LAST_STEP, URG_FRONT_STEP, URG_STEPS_PER_TURN = 44, 725, 384, 1024
URG_SWEEP_NS = 100_000_000
URG_CAST_LIMIT_M = 5.8
# A belt speed (m/s) or setpoint (rad) this close to its command has reached it.
SETTLED = 1e-12
# The URDF links the twin drives as tracks (sim/src/tracks.rs).
TRACK_LINKS = ("left_track", "right_track")


# --- the robot description ------------------------------------------------------------


@dataclasses.dataclass
class Inertial:
    xyz: list[float]
    rpy: list[float]
    mass: float
    # ixx, iyy, izz, ixy, ixz, iyz (MuJoCo's fullinertia order).
    inertia: list[float]


@dataclasses.dataclass
class Collision:
    kind: str  # box, cylinder, sphere, capsule
    xyz: list[float]
    rpy: list[float]
    size: list[float]  # the URDF's: box sizes; cylinder and capsule radius, length


@dataclasses.dataclass
class Link:
    name: str
    inertial: Inertial | None
    collisions: list[Collision]


@dataclasses.dataclass
class Joint:
    name: str
    kind: str  # fixed or revolute
    parent: str
    child: str
    xyz: list[float]
    rpy: list[float]
    axis: list[float]
    lower: float
    upper: float
    effort: float
    velocity: float
    damping: float


def floats(text: str | None, default: str) -> list[float]:
    return [float(v) for v in (text or default).split()]


def origin(element: ET.Element | None) -> tuple[list[float], list[float]]:
    if element is None:
        return [0.0, 0.0, 0.0], [0.0, 0.0, 0.0]
    return floats(element.get("xyz"), "0 0 0"), floats(element.get("rpy"), "0 0 0")


def read_urdf(path: Path) -> tuple[dict[str, Link], list[Joint]]:
    """The URDF's links (inertials and collision shapes) and joints, as written."""
    robot = ET.parse(path).getroot()
    links = {}
    for element in robot.findall("link"):
        inertial = None
        if (found := element.find("inertial")) is not None:
            xyz, rpy = origin(found.find("origin"))
            i = found.find("inertia")
            inertial = Inertial(
                xyz,
                rpy,
                float(found.find("mass").get("value")),
                [float(i.get(k, "0")) for k in ("ixx", "iyy", "izz", "ixy", "ixz", "iyz")],
            )
        collisions = []
        for collision in element.findall("collision"):
            xyz, rpy = origin(collision.find("origin"))
            shape = collision.find("geometry")[0]
            if shape.tag == "box":
                size = floats(shape.get("size"), "")
            elif shape.tag in ("cylinder", "capsule"):
                size = [float(shape.get("radius")), float(shape.get("length"))]
            elif shape.tag == "sphere":
                size = [float(shape.get("radius"))]
            else:
                sys.exit(f"{path}: link {element.get('name')}: {shape.tag} collisions are not supported")
            collisions.append(Collision(shape.tag, xyz, rpy, size))
        links[element.get("name")] = Link(element.get("name"), inertial, collisions)
    joints = []
    for element in robot.findall("joint"):
        kind = element.get("type")
        if kind not in ("fixed", "revolute"):
            sys.exit(f"{path}: joint {element.get('name')}: type {kind} is not supported")
        xyz, rpy = origin(element.find("origin"))
        limit = element.find("limit")
        dynamics = element.find("dynamics")
        joints.append(
            Joint(
                element.get("name"),
                kind,
                element.find("parent").get("link"),
                element.find("child").get("link"),
                xyz,
                rpy,
                floats(element.find("axis").get("xyz") if element.find("axis") is not None else None, "1 0 0"),
                float(limit.get("lower")) if limit is not None else 0.0,
                float(limit.get("upper")) if limit is not None else 0.0,
                float(limit.get("effort")) if limit is not None else 0.0,
                float(limit.get("velocity")) if limit is not None else 0.0,
                float(dynamics.get("damping", "0")) if dynamics is not None else 0.0,
            )
        )
    return links, joints


# --- the scenario ---------------------------------------------------------------------


@dataclasses.dataclass
class Scenario:
    name: str
    path: Path
    urdf: Path
    position_m: list[float]
    rpy_deg: list[float]
    arm_deg: list[float]
    physics: dict
    ground: dict | None
    boxes: list[dict]


def read_scenario(path: Path) -> Scenario:
    with open(path, "rb") as file:
        table = tomllib.load(file)
    scene = table.get("scene", {})
    unsupported = [key for key in scene if key not in ("ground", "box") and scene[key]]
    if unsupported:
        sys.exit(f"{path}: scene elements {unsupported} have no MuJoCo counterpart here (boxes and the ground only)")
    ground = scene.get("ground", {})
    robot = table["robot"]
    return Scenario(
        name=table["name"],
        path=path,
        urdf=(path.parent / robot["urdf"]).resolve(),
        position_m=robot.get("position_m", [0.0, 0.0, 0.0]),
        rpy_deg=robot.get("rpy_deg", [0.0, 0.0, 0.0]),
        arm_deg=robot.get("arm_deg", [0.0, 0.0, 0.0]),
        physics={**TWIN_PHYSICS_DEFAULTS, **table.get("physics", {})},
        ground=None if not ground.get("enabled", True) else {"friction": ground.get("friction", TWIN_SCENE_FRICTION)},
        boxes=[{"friction": TWIN_SCENE_FRICTION, "rpy_deg": [0.0, 0.0, 0.0], **b} for b in scene.get("box", [])],
    )


# --- geometry -------------------------------------------------------------------------


def quat_from_rpy(rpy: list[float]) -> np.ndarray:
    """(w, x, y, z) of Rz(yaw) Ry(pitch) Rx(roll), the URDF's and nalgebra's convention."""
    r, p, y = (0.5 * a for a in rpy)
    cr, sr, cp, sp, cy, sy = math.cos(r), math.sin(r), math.cos(p), math.sin(p), math.cos(y), math.sin(y)
    return np.array(
        [
            cr * cp * cy + sr * sp * sy,
            sr * cp * cy - cr * sp * sy,
            cr * sp * cy + sr * cp * sy,
            cr * cp * sy - sr * sp * cy,
        ]
    )


def matrix_from_rpy(rpy: list[float]) -> np.ndarray:
    m = np.zeros(9)
    mujoco.mju_quat2Mat(m, quat_from_rpy(rpy))
    return m.reshape(3, 3)


def yaw_of(quat_wxyz: np.ndarray) -> float:
    w, x, y, z = quat_wxyz
    return math.atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))


def fmt(values) -> str:
    return " ".join(f"{float(v):.9g}" for v in values)


# --- the MuJoCo model -----------------------------------------------------------------


@dataclasses.dataclass
class Servo:
    joint: str
    lower: float
    upper: float
    velocity: float
    stiffness: float
    damping: float


@dataclasses.dataclass
class Belt:
    """A track geom driven by a surface velocity: a rotation about the track's lateral axis
    at the belt speed over the loop's radius there (its end sprockets' radius, or the
    half-height of the box between them), in the geom's own frame."""

    geom: str
    side: int  # 0 left, 1 right
    omega_per_mps: np.ndarray  # the geom-frame rotation rate per m/s of belt speed


@dataclasses.dataclass
class MujocoModel:
    xml: str
    servos: list[Servo]
    belts: list[Belt]
    arm_rad: list[float]


def build_model(scenario: Scenario, time_step_s: float, cone: str) -> MujocoModel:
    """The MJCF of `scenario`'s robot in its scene: the URDF's bodies, inertials, collision
    shapes and joints; the servos as position loops on integrated setpoints; the tracks'
    belts as geom surface velocities; the scene's ground and boxes."""
    links, joints = read_urdf(scenario.urdf)
    physics = scenario.physics
    children: dict[str, list[Joint]] = {}
    for joint in joints:
        children.setdefault(joint.parent, []).append(joint)
    roots = set(links) - {j.child for j in joints}
    if roots != {"base_link"}:
        sys.exit(f"{scenario.urdf}: the tree's root is {sorted(roots)}, not base_link")
    frictions = {b["friction"] for b in scenario.boxes} | ({scenario.ground["friction"]} if scenario.ground else set())
    if len(frictions) != 1:
        sys.exit(f"{scenario.path}: the scene's frictions {sorted(frictions)} differ; the anchor combines one")
    (scene_friction,) = frictions
    servos: list[Servo] = []
    belts: list[Belt] = []
    # The arm's joints in chain order (robot/src/kinematics/arm_joints.rs, `ArmJoints::NAMES`).
    arm_order = {name: i for i, name in enumerate(["shoulder_pitch", "elbow_pitch", "wrist_pitch"])}

    def geoms(link: Link, side: int | None) -> list[str]:
        out = []
        # Rapier averages two colliders' friction; MuJoCo takes the higher-priority geom's:
        # the robot's geoms carry the average with the scene's and win.
        own = physics["track_friction"] if side is not None else physics["body_friction"]
        mu = 0.5 * (own + scene_friction)
        for index, c in enumerate(link.collisions):
            name = f"{link.name}_{index}"
            if c.kind == "box":
                size, radius = [s / 2 for s in c.size], c.size[2] / 2
            elif c.kind in ("cylinder", "capsule"):
                size, radius = [c.size[0], c.size[1] / 2], c.size[0]
            else:
                size, radius = c.size, c.size[0]
            if side is not None:
                # The belt runs about the track link's y (its lateral axis): ω = v / r there.
                omega_in_geom = matrix_from_rpy(c.rpy).T @ np.array([0.0, 1.0 / radius, 0.0])
                belts.append(Belt(name, side, omega_in_geom))
            out.append(
                f'<geom name="{name}" type="{c.kind}" size="{fmt(size)}" pos="{fmt(c.xyz)}" '
                f'quat="{fmt(quat_from_rpy(c.rpy))}" friction="{mu:.9g} 0 0" priority="1" '
                f'contype="2" conaffinity="1" group="1"/>'
            )
        return out

    def body(name: str, joint: Joint | None, pose_xyz, pose_rpy, depth: int) -> list[str]:
        link = links[name]
        pad = "  " * depth
        side = TRACK_LINKS.index(name) if name in TRACK_LINKS else None
        lines = [f'{pad}<body name="{name}" pos="{fmt(pose_xyz)}" quat="{fmt(quat_from_rpy(pose_rpy))}">']
        if joint is None:
            lines.append(f'{pad}  <freejoint name="base"/>')
        elif joint.kind == "revolute":
            lines.append(
                f'{pad}  <joint name="{joint.name}" type="hinge" axis="{fmt(joint.axis)}" '
                f'range="{joint.lower:.9g} {joint.upper:.9g}" damping="{joint.damping:.9g}" '
                f'actuatorfrcrange="{-joint.effort:.9g} {joint.effort:.9g}" actuatorfrclimited="true"/>'
            )
            stiffness = physics["servo_stiffness_per_rad"] * joint.effort
            servos.append(
                Servo(joint.name, joint.lower, joint.upper, joint.velocity, stiffness, physics["servo_damping_s"] * stiffness)
            )
        if link.inertial is not None:
            i = link.inertial
            ixx, iyy, izz, ixy, ixz, iyz = i.inertia
            rotation = matrix_from_rpy(i.rpy)
            tensor = rotation @ np.array([[ixx, ixy, ixz], [ixy, iyy, iyz], [ixz, iyz, izz]]) @ rotation.T
            full = [tensor[0, 0], tensor[1, 1], tensor[2, 2], tensor[0, 1], tensor[0, 2], tensor[1, 2]]
            lines.append(f'{pad}  <inertial pos="{fmt(i.xyz)}" mass="{i.mass:.9g}" fullinertia="{fmt(full)}"/>')
        lines += [f"{pad}  {g}" for g in geoms(link, side)]
        if name == "laser":
            lines.append(f'{pad}  <site name="laser" pos="0 0 0"/>')
        for child in children.get(name, []):
            lines += body(child.child, child, child.xyz, child.rpy, depth + 1)
        lines.append(f"{pad}</body>")
        return lines

    start_rpy = [math.radians(a) for a in scenario.rpy_deg]
    robot_lines = body("base_link", None, scenario.position_m, start_rpy, 2)
    servos.sort(key=lambda s: arm_order[s.joint])
    if [s.joint for s in servos] != list(arm_order):
        sys.exit(f"{scenario.urdf}: the arm's joints are {[s.joint for s in servos]}")
    scene_lines = []
    if scenario.ground is not None:
        scene_lines.append(
            f'<geom name="ground" type="plane" size="0 0 1" friction="{scene_friction:.9g} 0 0" '
            f'contype="1" conaffinity="2" group="0"/>'
        )
    for b in scenario.boxes:
        rpy = [math.radians(a) for a in b["rpy_deg"]]
        scene_lines.append(
            f'<geom name="{b["name"]}" type="box" size="{fmt([s / 2 for s in b["size_m"]])}" '
            f'pos="{fmt(b["center_m"])}" quat="{fmt(quat_from_rpy(rpy))}" friction="{scene_friction:.9g} 0 0" '
            f'contype="1" conaffinity="2" group="0"/>'
        )
    actuators = []
    for s in servos:
        # The servo's setpoint is the actuator's activation, integrated from its control
        # (the setpoint's rate, moved as the twin moves it, at most the URDF velocity) and used
        # in the same step (actearly); the loop k (s - q) - d q' on top, and the twin's
        # feed-forward d s' as a motor of its own; the joint caps their sum at the effort.
        actuators.append(
            f'<general name="{s.joint}_setpoint" joint="{s.joint}" dyntype="integrator" gainprm="{s.stiffness:.9g}" '
            f'biastype="affine" biasprm="0 {-s.stiffness:.9g} {-s.damping:.9g}" actlimited="true" '
            f'actrange="{s.lower:.9g} {s.upper:.9g}" actearly="true"/>'
        )
        actuators.append(f'<motor name="{s.joint}_feedforward" joint="{s.joint}" gear="1"/>')
    xml = "\n".join(
        [
            f'<mujoco model="crawler in {scenario.name}">',
            '  <compiler angle="radian" inertiafromgeom="false" autolimits="true"/>',
            f'  <option timestep="{time_step_s:.9g}" gravity="0 0 {physics["gravity_z_mps2"]:.9g}" '
            f'integrator="implicitfast" cone="{cone}"/>',
            '  <default><geom condim="3"/></default>',
            "  <worldbody>",
            *[f"    {line}" for line in scene_lines],
            *robot_lines,
            "  </worldbody>",
            "  <actuator>",
            *[f"    {line}" for line in actuators],
            "  </actuator>",
            "</mujoco>",
        ]
    )
    return MujocoModel(xml, servos, belts, [math.radians(a) for a in scenario.arm_deg])


# --- MuJoCo's replay ------------------------------------------------------------------


def servo_error_after(error: float, dt: float, speed: float, tau: float) -> float:
    """The error left after `dt` of a servo `error` from its command, rated speed `speed`:
    the twin's `ServoResponse::error_after` (robot/src/kinematics/servo_response.rs),
    de/dt = -clamp(e / tau, +-speed) solved exactly."""
    if speed <= 0.0:
        return error
    magnitude, tau = abs(error), max(tau, 0.0)
    run_s = max(magnitude - speed * tau, 0.0) / speed
    if dt <= run_s:
        left = magnitude - speed * dt
    elif tau > 0.0:
        left = min(magnitude, speed * tau) * math.exp(-(dt - run_s) / tau)
    else:
        left = 0.0
    return math.copysign(left, error)


class MujocoReplay:
    """A scenario's MuJoCo model replaying a command schedule as the twin's bench does:
    belts ramped at the motors' acceleration, servo setpoints moved as the twin's
    (`physics.servo_response_s`, at most their rated speed),
    each command applied at the first step at or after its time."""

    def __init__(self, scenario: Scenario, time_step_s: float, cone: str):
        self.model = build_model(scenario, time_step_s, cone)
        self.m = mujoco.MjModel.from_xml_string(self.model.xml)
        # The flag MuJoCo sets when a geom's surface velocity is non-zero at compile time;
        # the belts stand still then and are set as the replay goes.
        self.m.flg_surfacevel = 1
        self.step_ns = round(time_step_s * 1e9)
        self.physics = scenario.physics
        self.ground_speed = [1.0 + e for e in self.physics["track_ground_speed_error"]]
        self.belt_geoms = [mujoco.mj_name2id(self.m, mujoco.mjtObj.mjOBJ_GEOM, b.geom) for b in self.model.belts]
        self.joint_qpos = [
            self.m.jnt_qposadr[mujoco.mj_name2id(self.m, mujoco.mjtObj.mjOBJ_JOINT, s.joint)] for s in self.model.servos
        ]
        self.laser_site = mujoco.mj_name2id(self.m, mujoco.mjtObj.mjOBJ_SITE, "laser")
        steps = np.arange(URG_FIRST_STEP, URG_LAST_STEP + 1)
        angles = (steps - URG_FRONT_STEP) * 2.0 * math.pi / URG_STEPS_PER_TURN
        self.beams_in_laser = np.stack([np.cos(angles), np.sin(angles), np.zeros_like(angles)], axis=1)
        self.ray_geom = np.zeros(len(angles), dtype=np.int32)
        self.ray_dist = np.zeros(len(angles))
        # Rays see group 0 only: the scene (the robot's geoms are group 1), as the twin's
        # beams see the static scene only.
        self.ray_groups = np.array([1, 0, 0, 0, 0, 0], dtype=np.uint8)

    def fresh(self) -> mujoco.MjData:
        """The robot at its start, at rest, the belts standing (the belts' surface
        velocity is the model's, so a replay's last belt speed is cleared)."""
        self.m.geom_surfacevel[self.belt_geoms] = 0.0
        d = mujoco.MjData(self.m)
        for i, (adr, angle) in enumerate(zip(self.joint_qpos, self.model.arm_rad)):
            d.qpos[adr] = angle
            d.act[i] = angle
        mujoco.mj_forward(self.m, d)
        return d

    def laser_position(self, d: mujoco.MjData) -> np.ndarray:
        """The laser's position in the current state (after `mj_step`, MuJoCo's kinematics
        still describe the step's start, so they are computed again)."""
        mujoco.mj_kinematics(self.m, d)
        return d.site_xpos[self.laser_site].copy()

    def scan(self, d: mujoco.MjData) -> np.ndarray:
        """One 682-beam scan from the laser's pose now: whole millimetres, 0 for no return."""
        mujoco.mj_kinematics(self.m, d)
        world_from_laser = d.site_xmat[self.laser_site].reshape(3, 3)
        directions = (self.beams_in_laser @ world_from_laser.T).ravel()
        mujoco.mj_multiRay(
            self.m, d, d.site_xpos[self.laser_site], directions, self.ray_groups, 1, -1,
            self.ray_geom, self.ray_dist, None, len(self.ray_dist), URG_CAST_LIMIT_M,
        )
        return np.where(self.ray_dist >= 0.0, np.rint(self.ray_dist * 1000.0), 0.0)

    def replay(self, schedule: dict, scans: bool, trace: bool) -> dict:
        """Steps to the schedule's end. Timed replays (`trace` off) step in runs of
        `mj_step(nstep)` while no control changes; a traced replay steps one by one and
        keeps the contacts of every step and the laser's position at the run's scans."""
        m, model, dt = self.m, self.model, self.step_ns * 1e-9
        d = self.fresh()
        commands = [(c["at_ns"], c) for c in schedule["commands"]]
        end_ns = schedule["end_ns"]
        max_speed = self.physics["track_max_speed_mps"]
        belt_change = self.physics["track_acceleration_mps2"] * dt
        targets = list(model.arm_rad)
        rates = [s.velocity * dt for s in model.servos]
        response_s = self.physics["servo_response_s"]
        belt, belt_cmd = [0.0, 0.0], [0.0, 0.0]
        now_ns, steps, next_command, next_sweep = 0, 0, 0, 0
        scans_cast, contacts, contacts_max, at_scans = 0, 0, 0, []
        scan_times, next_scan_time = schedule["scans_ns"], 0
        step_s = 0.0
        ctrl, surfacevel, act = d.ctrl, m.geom_surfacevel, d.act
        start = time.perf_counter()
        while now_ns < end_ns:
            while next_command < len(commands) and commands[next_command][0] <= now_ns:
                command = commands[next_command][1]
                if "tracks_mps" in command:
                    belt_cmd = [min(max(v, -max_speed), max_speed) for v in command["tracks_mps"]]
                else:
                    targets = [min(max(t, s.lower), s.upper) for t, s in zip(command["joints_rad"], model.servos)]
                next_command += 1
            if scans and now_ns >= next_sweep:
                self.scan(d)
                scans_cast += 1
                next_sweep += URG_SWEEP_NS
            # This step's controls, as the twin computes them before its step (a
            # remainder below SETTLED is taken as reached, so that runs of steps batch).
            steady = 1 << 62
            belts_moved = False
            for side in (0, 1):
                remaining = belt_cmd[side] - belt[side]
                if abs(remaining) > SETTLED:
                    belt[side] += min(max(remaining, -belt_change), belt_change)
                    belts_moved, steady = True, 1
                elif remaining != 0.0:
                    belt[side], belts_moved = belt_cmd[side], True
            for i, s in enumerate(model.servos):
                error = targets[i] - act[i]
                beyond = abs(error) - s.velocity * response_s
                if abs(error) <= SETTLED:
                    step = 0.0
                elif beyond >= rates[i]:
                    # A whole step at the rated speed; the steps that follow alike keep the
                    # same control.
                    step = math.copysign(rates[i], error)
                    steady = min(steady, int(beyond / rates[i]))
                else:
                    step, steady = error - servo_error_after(error, dt, s.velocity, response_s), 1
                ctrl[2 * i] = step / dt
                ctrl[2 * i + 1] = s.damping * step / dt
            if belts_moved:
                for belt_spec, geom in zip(model.belts, self.belt_geoms):
                    speed_mps = belt[belt_spec.side] * self.ground_speed[belt_spec.side]
                    surfacevel[geom, 3:] = belt_spec.omega_per_mps * speed_mps
            events = [end_ns]
            if next_command < len(commands):
                events.append(commands[next_command][0])
            if scans:
                events.append(next_sweep)
            until_event = max(1, -(-(min(events) - now_ns) // self.step_ns))
            n = 1 if trace else max(1, min(steady, until_event))
            if trace:
                before = self.laser_position(d)
            t0 = time.perf_counter()
            mujoco.mj_step(m, d, n)
            step_s += time.perf_counter() - t0
            if trace:
                contacts += d.ncon
                contacts_max = max(contacts_max, d.ncon)
                after, after_ns = self.laser_position(d), now_ns + self.step_ns
                while next_scan_time < len(scan_times) and scan_times[next_scan_time] < after_ns:
                    r = max(scan_times[next_scan_time] - now_ns, 0) / self.step_ns
                    at_scans.append((before + (after - before) * r).tolist())
                    next_scan_time += 1
            now_ns += n * self.step_ns
            steps += n
        wall_s = time.perf_counter() - start
        return {
            "time_step_s": dt,
            "sim_s": now_ns * 1e-9,
            "steps": steps,
            "scans_per_run": scans_cast,
            "wall_s": wall_s,
            "real_time_factor": now_ns * 1e-9 / wall_s,
            "step_only_real_time_factor": now_ns * 1e-9 / step_s,
            "final_position_m": d.qpos[0:3].tolist(),
            "final_yaw_rad": yaw_of(d.qpos[3:7]),
            "motion": {
                "contacts_per_step": contacts / max(steps, 1),
                "contacts_max": contacts_max,
                "laser_at_scans_m": at_scans,
            }
            if trace
            else None,
        }


# --- the twin's replay ----------------------------------------------------------------


class Twin:
    """The built `twin` program's `bench replay`, on schedules written once."""

    def __init__(self, binary: Path, out: Path):
        if not binary.is_file():
            sys.exit(f"{binary} is missing: build it first (cargo build --release --bin twin)")
        self.binary, self.out = binary, out

    def run(self, arguments: list[str]) -> str:
        command = [str(self.binary), *arguments]
        done = subprocess.run(command, cwd=ROOT, capture_output=True, text=True)
        if done.returncode != 0:
            sys.exit(f"`{' '.join(command)}` failed:\n{done.stderr}")
        return done.stdout

    def record(self, scenario: Path, name: str) -> Path:
        path = self.out / f"{name}.commands.json"
        self.run(["bench", "replay", str(scenario), "--runs", "0", "--schedule-out", str(path)])
        return path

    def replay(self, scenario: Path, schedule: Path, step_s: float, scans: bool, runs: int) -> dict:
        arguments = ["bench", "replay", str(scenario), "--schedule", str(schedule)]
        arguments += ["--set", f"physics.time_step_s={step_s!r}", "--runs", str(runs), "--json"]
        result = json.loads(self.run(arguments + (["--scans"] if scans else [])).strip().splitlines()[-1])
        if result["real_time_factor"] is not None:
            result["real_time_factor"] = result["real_time_factor"]["median"]
        return result

    def full_run_rtf(self, scenario: Path, runs: int) -> float:
        """The whole experiment's real-time factor (`twin bench run`: controller, scans,
        mapper, evaluation and the run folder), at the scenario's own step."""
        text = self.run(["bench", "run", str(scenario), "--runs", str(runs)])
        return float(text.rsplit("real-time factor median", 1)[1].split("x")[0])


# --- convergence ----------------------------------------------------------------------


def wrap(angle: float) -> float:
    return (angle + math.pi) % (2.0 * math.pi) - math.pi


def scan_pose_off_mm(at_scans: list, reference: list) -> float:
    """The largest distance of the laser's position at a scan from the reference's, mm."""
    if len(at_scans) != len(reference) or not at_scans:
        return math.nan
    return 1e3 * float(np.max(np.linalg.norm(np.array(at_scans) - np.array(reference), axis=1)))


def convergence(motions: dict, scenario: Scenario) -> dict:
    """One engine's motion at each step against its own at the smallest: the heading
    drift, the end position and the laser's position at the scans."""
    reference = motions[min(motions)]
    start_yaw = math.radians(scenario.rpy_deg[2])
    drift_ref = wrap(reference["final_yaw_rad"] - start_yaw)
    rows = {}
    for step, motion in sorted(motions.items(), reverse=True):
        drift = wrap(motion["final_yaw_rad"] - start_yaw)
        rows[step] = {
            "heading_drift_deg": math.degrees(drift),
            "heading_off_pct": 100.0 * abs(drift - drift_ref) / abs(drift_ref) if drift_ref else math.nan,
            "end_off_mm": 1e3 * float(np.linalg.norm(np.subtract(motion["final_position_m"], reference["final_position_m"]))),
            "scan_pose_off_mm": scan_pose_off_mm(motion["motion"]["laser_at_scans_m"], reference["motion"]["laser_at_scans_m"]),
            "contacts_per_step": motion["motion"]["contacts_per_step"],
        }
    return rows


def within(row: dict, rule: str) -> bool:
    if rule == "heading":
        return row["heading_off_pct"] <= 100.0 * HEADING_TOLERANCE
    return row["scan_pose_off_mm"] <= 1e3 * SCAN_POSE_TOLERANCE_M


def largest_step_within(rows: dict, rule: str) -> float:
    """The largest step at which it and every smaller step are within the tolerance of
    `rule` (the smallest step, the reference, always is)."""
    chosen = min(rows)
    for step in sorted(rows):
        if not within(rows[step], rule):
            break
        chosen = step
    return chosen


# --- the run --------------------------------------------------------------------------


def ms(step_s: float) -> str:
    return f"{step_s * 1e3:g}"


def median(values: list[float]) -> float:
    return statistics.median(values) if values else math.nan


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--experiments", nargs="+", default=EXPERIMENTS, help="scenario names under scenarios/")
    parser.add_argument("--rounds", type=int, default=5, help="timed rounds, the engines interleaved in each")
    parser.add_argument("--cone", choices=["elliptic", "pyramidal"], default="elliptic", help="MuJoCo's friction cone")
    parser.add_argument("--twin", type=Path, default=ROOT / os.environ.get("CARGO_TARGET_DIR", "target") / "release" / "twin")
    parser.add_argument("--out", type=Path, default=ROOT / "out" / "mujoco-anchor")
    args = parser.parse_args()
    if "corridor" not in args.experiments:
        sys.exit("the corridor's drive sets the steps of equal accuracy: keep it in --experiments")
    args.out.mkdir(parents=True, exist_ok=True)
    twin = Twin(args.twin if args.twin.is_absolute() else ROOT / args.twin, args.out)
    started = time.time()
    load_before = os.getloadavg()
    scenarios = {name: read_scenario(ROOT / "scenarios" / f"{name}.toml") for name in args.experiments}
    paths = {name: Path("scenarios") / f"{name}.toml" for name in args.experiments}
    schedules, schedule_paths = {}, {}
    for name in args.experiments:
        schedule_paths[name] = twin.record(paths[name], name)
        schedules[name] = json.loads(schedule_paths[name].read_text())
    models: dict = {}

    def mujoco_model(name: str, step_s: float) -> MujocoReplay:
        if (name, step_s) not in models:
            models[(name, step_s)] = MujocoReplay(scenarios[name], step_s, args.cone)
        return models[(name, step_s)]

    # Each engine's motion at each step (untimed), the engines interleaved.
    print(f"convergence: {len(args.experiments)} experiments x {len(STEPS_S)} steps x 2 engines", file=sys.stderr)
    motions = {"twin": {}, "mujoco": {}}
    for name in args.experiments:
        motions["twin"][name], motions["mujoco"][name] = {}, {}
        for step in STEPS_S:
            motions["twin"][name][step] = twin.replay(paths[name], schedule_paths[name], step, False, 0)
            motions["mujoco"][name][step] = mujoco_model(name, step).replay(schedules[name], False, True)
            models.pop((name, step), None)
    converged = {
        engine: {name: convergence(motions[engine][name], scenarios[name]) for name in args.experiments}
        for engine in motions
    }
    # Each engine's step of equal accuracy: one for all, the corridor's heading rule (the
    # drive is where the step matters most); and each standing experiment's own, its scans'
    # laser poses within SCAN_POSE_TOLERANCE_M.
    chosen = {engine: largest_step_within(converged[engine]["corridor"], "heading") for engine in motions}
    own = {
        engine: {
            name: largest_step_within(converged[engine][name], "heading" if name == "corridor" else "scan_pose")
            for name in args.experiments
        }
        for engine in motions
    }

    # The comparisons of each experiment: equal steps, and each engine at its steps of equal
    # accuracy.
    comparisons = {}
    for name in args.experiments:
        rows = [(f"equal step {ms(s)} ms", s, s) for s in EQUAL_STEPS_S]
        rows.append(("equal accuracy, the corridor's step", chosen["twin"], chosen["mujoco"]))
        if name != "corridor":
            rows.append(("equal accuracy, its own scans' step", own["twin"][name], own["mujoco"][name]))
        comparisons[name] = rows
    needed = {
        name: {"twin": sorted({c[1] for c in rows}), "mujoco": sorted({c[2] for c in rows})}
        for name, rows in comparisons.items()
    }
    rtf: dict = {}
    step_only: dict = {}
    total = args.rounds * 2 * sum(len(n["twin"]) + len(n["mujoco"]) for n in needed.values())
    done = 0
    for round_index in range(args.rounds):
        for name in args.experiments:
            for scans in (False, True):
                order = ["twin", "mujoco"] if round_index % 2 == 0 else ["mujoco", "twin"]
                steps = needed[name]
                for k in range(max(len(steps["twin"]), len(steps["mujoco"]))):
                    for engine in order:
                        if k >= len(steps[engine]):
                            continue
                        step = steps[engine][k]
                        if engine == "twin":
                            value = twin.replay(paths[name], schedule_paths[name], step, scans, 1)["real_time_factor"]
                        else:
                            result = mujoco_model(name, step).replay(schedules[name], scans, False)
                            value = result["real_time_factor"]
                            step_only.setdefault((name, step, scans), []).append(result["step_only_real_time_factor"])
                        rtf.setdefault((engine, name, step, scans), []).append(value)
                        done += 1
                print(f"  timed {done}/{total}", file=sys.stderr)
    full_runs = {name: twin.full_run_rtf(paths[name], args.rounds) for name in args.experiments}
    load_after = os.getloadavg()

    results = {
        "command": "python3 scripts/mujoco_anchor.py " + " ".join(sys.argv[1:]),
        "mujoco": mujoco.__version__,
        "numpy": np.__version__,
        "cone": args.cone,
        "rounds": args.rounds,
        "commit": subprocess.run(["git", "rev-parse", "--short", "HEAD"], cwd=ROOT, capture_output=True, text=True).stdout.strip(),
        "load_average": [load_before, load_after],
        "wall_s": time.time() - started,
        "chosen_step_s": {"corridor_heading": chosen, "own": own},
        "convergence": {e: {n: {str(s): row for s, row in rows.items()} for n, rows in c.items()} for e, c in converged.items()},
        "rtf": [{"engine": e, "experiment": n, "step_s": s, "scans": sc, "rounds": v} for (e, n, s, sc), v in rtf.items()],
        "mujoco_step_only_rtf": [{"experiment": n, "step_s": s, "scans": sc, "rounds": v} for (n, s, sc), v in step_only.items()],
        "twin_full_run_rtf": full_runs,
    }
    (args.out / "results.json").write_text(json.dumps(results, indent=1))
    print_tables(results, converged, own, comparisons, rtf, step_only, full_runs, args)


def print_tables(results, converged, own, comparisons, rtf, step_only, full_runs, args) -> None:
    print(f"{results['command']}: MuJoCo {results['mujoco']} ({args.cone} cone) and the twin at {results['commit']}, "
          f"{args.rounds} rounds, load average {results['load_average'][0][0]:.1f} -> {results['load_average'][1][0]:.1f}, "
          f"{results['wall_s'] / 60:.0f} min")
    print()
    print("Convergence: each engine against its own run at 1/8 ms (the same commands, replayed open loop);")
    print(f"the corridor's heading drift within {HEADING_TOLERANCE:.0%} of it, the laser at each standing "
          f"experiment's scans within {SCAN_POSE_TOLERANCE_M * 1e3:g} mm of it; * the largest step that and every smaller "
          "step keep within")
    print()
    names = args.experiments
    standing = [n for n in names if n != "corridor"]
    print("| " + " | ".join(
        ["engine", "step (ms)", "corridor heading drift", "off the converged", "corridor end off (mm)"]
        + [f"{n}: laser at the scans off (mm)" for n in standing]
        + ["contacts a step: " + ", ".join(names)]
    ) + " |")
    print("|---|---|---|---|---|" + "---|" * len(standing) + "---|")
    for engine in ("twin", "mujoco"):
        rows = converged[engine]["corridor"]
        for step in sorted(rows, reverse=True):
            row = rows[step]

            def mark(name: str) -> str:
                return "*" if own[engine][name] == step else ""

            cells = [engine, ms(step), f"{row['heading_drift_deg']:.3f} deg",
                     f"{row['heading_off_pct']:.1f} %{mark('corridor')}", f"{row['end_off_mm']:.1f}"]
            cells += [f"{converged[engine][n][step]['scan_pose_off_mm']:.2f}{mark(n)}" for n in standing]
            cells.append(", ".join(f"{converged[engine][n][step]['contacts_per_step']:.1f}" for n in names))
            print("| " + " | ".join(cells) + " |")
    print()
    print("Side by side: real-time factor, median of the rounds (MuJoCo's mj_step alone in brackets); "
          "twin / MuJoCo is the median of the rounds' ratios")
    print()
    print("| experiment | comparison | twin step (ms) | MuJoCo step (ms) | twin RTF | MuJoCo RTF | twin / MuJoCo | "
          "twin RTF, scans | MuJoCo RTF, scans | twin / MuJoCo, scans |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for name in names:
        for label, twin_step, mujoco_step in comparisons[name]:
            cells = []
            for scans in (False, True):
                t = rtf[("twin", name, twin_step, scans)]
                m = rtf[("mujoco", name, mujoco_step, scans)]
                only = median(step_only[(name, mujoco_step, scans)])
                cells += [f"{median(t):.1f}", f"{median(m):.1f} ({only:.1f})", f"{median([a / b for a, b in zip(t, m)]):.2f}"]
            print(f"| {name} | {label} | {ms(twin_step)} | {ms(mujoco_step)} | " + " | ".join(cells) + " |")
    print()
    print("The twin's whole experiment (`twin bench run`: controller, scans, mapper, evaluation, the run folder) "
          "at its default step: " + ", ".join(f"{n} {full_runs[n]:.1f}x" for n in names))


if __name__ == "__main__":
    main()
