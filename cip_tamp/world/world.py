"""World: one PyBullet client holding a robot and a scene, stepped at a fixed rate, with sensors.

Why a class that owns its client: no global simulator state, so several worlds (e.g. parallel
environments) live in one process, and nothing above this layer imports pybullet.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import NamedTuple, TypeVar

import numpy as np
import pinocchio as pin
import pybullet as p
from typing_extensions import Self

from cip_tamp.errors import CipTampError, ConfigError, UnknownNameError
from cip_tamp.robot.spec import RobotSpec, load_robot_spec
from cip_tamp.scene import Domain, Scene, load_domain
from cip_tamp.schema import require
from cip_tamp.world.camera import RGBD, CameraSpec, link_cloud, render
from cip_tamp.world.sim_object import SimObject
from cip_tamp.world.sim_robot import SimRobot
from cip_tamp.world.tactile import TactileReading, TactileSensor

W = TypeVar("W", bound="World")
OVERLAP_TOLERANCE = 0.005  # m: deeper overlap of an object's own parts in an initial state is refused
TorqueController = Callable[[np.ndarray, np.ndarray], np.ndarray]  # (q, dq) -> arm torques


# Camera directions in an object's frame (towards the robot, sideways, up) for the views right and left
# of a link, preferred first: one view from each side sees both sides of a bar; the steeper ones stand
# in when the line of sight is blocked (the arm at home hides a drawer's handle from the left, an open
# door can from the right).
VIEW_OFFSETS: tuple[tuple[tuple[float, float, float], ...], ...] = tuple(
    ((-1.0, side * 0.7, 0.6), (-1.0, side * 0.35, 0.9), (-0.6, side * 0.3, 1.2)) for side in (-1.0, 1.0))


@dataclass(frozen=True)
class WorldConfig:
    physics_hz: int = 240
    control_hz: int = 20
    gravity: float = -9.81
    taxels: int = 3  # per finger pad

    def __post_init__(self) -> None:
        require(self.physics_hz > 0 and self.control_hz > 0, "control_hz", "rates must be positive")
        require(self.physics_hz % self.control_hz == 0, "physics_hz",
                f"must be a multiple of control_hz ({self.control_hz})")
        require(self.taxels >= 1, "taxels", "expected at least one taxel per finger")

    @property
    def substeps(self) -> int:
        return self.physics_hz // self.control_hz


class Proprioception(NamedTuple):
    q: np.ndarray
    dq: np.ndarray
    X_WT: pin.SE3  # TCP pose
    gripper_width: float


class Observation(NamedTuple):
    """Everything but cameras, read once per control step."""

    proprio: Proprioception
    tactile: TactileReading
    parts: dict[str, tuple[float, float]]  # part name → (joint position, velocity)


@dataclass
class Activity:
    """What the layers above are doing right now, told to the world for observers (a recorder's caption
    and camera); the physics ignores it. Why here: the world is the one object every layer shares."""

    step: str = ""  # the plan step being executed, e.g. "open_door door1"
    phase: str = ""  # transit, approach, grasp, policy, open, retreat, ...
    part: str | None = None  # the part being worked (a camera looks at its handle)


class Contact(NamedTuple):
    robot_link: str
    object: str
    link: str
    position: np.ndarray  # on the object, world frame
    normal: np.ndarray  # from the object towards the robot
    force: float


class World:
    def __init__(self, scene: Scene, robot: RobotSpec, config: WorldConfig = WorldConfig(), gui: bool = False,
                 domain: Domain | None = None) -> None:
        self.config, self.domain = config, domain
        self.client = p.connect(p.GUI if gui else p.DIRECT)
        if self.client < 0:
            raise CipTampError("could not connect to PyBullet (is another GUI window open?)")
        p.setGravity(0, 0, config.gravity, physicsClientId=self.client)
        p.setTimeStep(1.0 / config.physics_hz, physicsClientId=self.client)
        self.robot = SimRobot(self.client, robot)
        self.tactile_sensor = TactileSensor(self.client, self.robot.body, self.robot.pads, config.taxels)
        self.objects: dict[str, SimObject] = {}
        self.observers: list[Callable[[World], None]] = []  # called after every step_physics (e.g. a recorder)
        self.activity = Activity()
        try:
            self.reset(scene=scene, seed=scene.seed)
        except CipTampError:  # e.g. an impossible initial state: no client left behind
            self.close()
            raise

    @classmethod
    def from_domain(cls, domain: str | Domain, seed: int = 0, robot: str | RobotSpec = "panda",
                    config: WorldConfig = WorldConfig(), gui: bool = False) -> World:
        domain = load_domain(domain) if isinstance(domain, str) else domain
        spec = load_robot_spec(robot) if isinstance(robot, str) else robot
        return cls(domain.sample_scene(seed), spec, config, gui, domain)

    # ---- lifecycle -------------------------------------------------------------------------------
    def reset(self, seed: int | None = None, scene: Scene | None = None) -> Scene:
        """Robot home, parts in the scene's initial state (closed unless its ``initial`` says otherwise); a new
        ``seed`` re-samples the scene from the domain (if any)."""
        if scene is None and seed is not None and self.domain is not None and seed != self.scene.seed:
            scene = self.domain.sample_scene(seed)
        if scene is not None:
            for obj in self.objects.values():
                p.removeBody(obj.body, physicsClientId=self.client)
            self.scene = scene
            self.objects = {o.name: SimObject(self.client, o) for o in scene.objects}
        else:
            for obj in self.objects.values():
                for d in obj.drives:
                    obj.set_joint(d.joint.name, 0.0)
        initial = self.scene.initial_positions()
        for part, q in initial.items():
            self.set_object_joint(part, q)
        if initial:
            self._refuse_overlapping_parts()
        self.rng = np.random.default_rng(self.scene.seed if seed is None else seed)
        self.robot.reset()
        self.time = 0.0
        return self.scene

    def _refuse_overlapping_parts(self) -> None:
        """An initial state whose parts intersect (a drawer open through a closed door) is no state at all:
        the solver would fling them apart at the first step. Measured in the kitchen: 2.6 mm (door 0.7,
        drawer 0.9) settles within 0.013 of travel; 18 mm (door 0.65) and deeper jump to either stop."""
        p.performCollisionDetection(physicsClientId=self.client)
        for obj in self.objects.values():
            for c in p.getContactPoints(bodyA=obj.body, bodyB=obj.body, physicsClientId=self.client):
                if c[8] < -OVERLAP_TOLERANCE:
                    a, b = (obj.index.link_names[i] for i in (c[3], c[4]))
                    state = ", ".join(f"{k} {v:.2f}" for k, v in self.scene.initial.items())
                    raise ConfigError(self.domain.source if self.domain else self.scene.domain, "initial",
                                      f"in the scene of seed {self.scene.seed} ({state}) {a} and {b} overlap by "
                                      f"{-c[8] * 1e3:.0f} mm; open the part in the way further or start the "
                                      f"other nearer closed")

    def close(self) -> None:
        if self.client >= 0:
            p.disconnect(physicsClientId=self.client)
            self.client = -1

    def __enter__(self) -> Self:
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    # ---- stepping and commands -------------------------------------------------------------------
    @property
    def dt(self) -> float:
        return 1.0 / self.config.physics_hz

    def step_physics(self, n: int = 1, controller: TorqueController | None = None) -> None:
        """``n`` physics steps, updating friction and catches; the arm gets ``controller(q, dq)`` torques
        recomputed every physics step (a torque loop faster than the control rate), else the last ones."""
        robot, objects, client = self.robot, list(self.objects.values()), self.client
        for _ in range(n):
            if controller is not None:
                robot.set_torques(controller(*robot.state()))
            robot.apply_torques()
            for obj in objects:
                obj.update_drives()
            p.stepSimulation(physicsClientId=client)
        self.time += n * self.dt
        for observer in self.observers:
            observer(self)

    def step(self, controller: TorqueController | None = None) -> Observation:
        """One control step (``physics_hz / control_hz`` physics steps), then every non-camera sensor."""
        self.step_physics(self.config.substeps, controller)
        return self.observe()

    def set_arm_torques(self, tau: np.ndarray) -> None:
        """Joint torques in ``arm_joints`` order, clipped to the torque limits, held until replaced."""
        self.robot.set_torques(tau)

    def set_arm_positions(self, q: np.ndarray, gripper_width: float | None = None) -> None:
        """Teleport the arm (tests and setup only: no physics in between)."""
        self.robot.reset(q, gripper_width)

    def command_gripper(self, width: float | None = None, force: float | None = None) -> None:
        """Drive the fingers to a total ``width`` (``None``: close) with at most ``force`` per finger."""
        self.robot.command_gripper(0.0 if width is None else width, force)

    def apply_force(self, obj: str, link: str, force_W: np.ndarray, point_W: np.ndarray) -> None:
        """An external force for the *next* physics step only (PyBullet clears it after each step)."""
        o = self.object(obj)
        p.applyExternalForce(o.body, o.index.link(link), list(map(float, force_W)), list(map(float, point_W)),
                             p.WORLD_FRAME, physicsClientId=self.client)

    # ---- state and sensors -----------------------------------------------------------------------
    def object(self, name: str) -> SimObject:
        if name not in self.objects:
            raise UnknownNameError("object", name, list(self.objects))
        return self.objects[name]

    def _part(self, part: str):
        obj, pt = self.scene.part(part)
        return self.objects[obj.name], pt

    def arm_state(self) -> tuple[np.ndarray, np.ndarray]:
        return self.robot.state()

    def proprioception(self) -> Proprioception:
        q, dq = self.robot.state()
        return Proprioception(q, dq, self.robot.tcp_pose(), self.robot.gripper_width())

    def tactile(self) -> TactileReading:
        return self.tactile_sensor.read()

    def object_joint_state(self, part: str) -> tuple[float, float]:
        """Position and velocity of a part's joint (e.g. ``door1``: hinge angle, rad)."""
        obj, pt = self._part(part)
        return obj.joint_state(pt.joint)

    def object_joint_positions(self) -> dict[str, dict[str, float]]:
        """Every object's joint positions (object → joint → position): what a planning scene syncs to."""
        return {name: o.joint_positions() for name, o in self.objects.items()}

    def set_object_joint(self, part: str, value: float) -> None:
        """Teleport a part's joint (tests and setup only)."""
        obj, pt = self._part(part)
        obj.set_joint(pt.joint, value)

    def observe(self) -> Observation:
        parts = {name: self.object_joint_state(name) for name in self.scene.parts}
        return Observation(self.proprioception(), self.tactile(), parts)

    def link_pose(self, obj: str, link: str) -> pin.SE3:
        return self.object(obj).link_pose(link)

    def contacts(self, obj: str | None = None) -> list[Contact]:
        """Robot contacts with one object (or with any object)."""
        targets = [self.object(obj)] if obj else list(self.objects.values())
        out = []
        for o in targets:
            for c in p.getContactPoints(bodyA=self.robot.body, bodyB=o.body, physicsClientId=self.client):
                out.append(Contact(self.robot.index.link_names[c[3]], o.name, o.index.link_names[c[4]],
                                   np.array(c[6]), np.array(c[7]), c[9]))
        return out

    def robot_links_touching(self, obj: str) -> set[str]:
        return {c.robot_link for c in self.contacts(obj)}

    # ---- cameras ---------------------------------------------------------------------------------
    def render(self, camera: CameraSpec) -> RGBD:
        return render(self.client, camera)

    def views_of(self, obj: str, link: str, distance: float = 0.5, width: int = 160, height: int = 120
                 ) -> list[CameraSpec]:
        """Two cameras on the robot's side of an object looking at the link, one right and one left of
        it: on each side the first of :data:`VIEW_OFFSETS` whose line of sight to the link's origin is
        not blocked by anything else (the preferred one if all are)."""
        o = self.object(obj)
        seen = (o.body, o.index.link(link))  # a ray that first hits the link itself is clear
        target = self.link_pose(obj, link).translation
        R_WO = self.scene.object(obj).X_WO.rotation
        cams = []
        for offsets in VIEW_OFFSETS:
            eyes = [target + distance * R_WO @ (np.array(d) / np.linalg.norm(d)) for d in offsets]
            hits = p.rayTestBatch([tuple(e) for e in eyes], [tuple(target)] * len(eyes), physicsClientId=self.client)
            clear = [e for e, h in zip(eyes, hits, strict=True) if h[0] < 0 or (h[0], h[1]) == seen]
            cams.append(CameraSpec(tuple((clear or eyes)[0]), tuple(target), width=width, height=height))
        return cams

    def point_cloud(self, obj: str, link: str, cameras: list[CameraSpec] | None = None) -> np.ndarray:
        """World-frame points (N, 3) of one object link, merged over ``cameras`` (default: two views)."""
        o = self.object(obj)
        cams = cameras if cameras is not None else self.views_of(obj, link)
        return link_cloud([self.render(c) for c in cams], o.body, o.index.link(link))
