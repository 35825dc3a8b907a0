"""The controllers in PyBullet: OSC tracking, σ over 200 random rollouts, null-space recovery,
Γ holding a handle, and B's reasons, each in a scene built for it."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pybullet as p
import pytest

from cip_tamp.control import (
    ControlConfig,
    ControlLoop,
    FailureConfig,
    Reason,
    SafetyConfig,
    StepEvidence,
    SuccessConfig,
    Termination,
    Verdict,
    encode_action,
    opening,
    pose_error,
)
from cip_tamp.learning.tasks import open_fraction
from cip_tamp.robot import IKConfig, NoIKSolution, load_robot_spec, solve_ik
from cip_tamp.scene import Scene
from cip_tamp.scene.articulation import Part
from cip_tamp.world import World

K_MAX = np.full(3, 300.0)
SPEC = load_robot_spec("panda")
LOWER, UPPER = np.array(SPEC.limits.lower), np.array(SPEC.limits.upper)
MARGIN = FailureConfig().joint_limit_margin


@pytest.fixture(scope="module")
def free_world():
    with World(Scene("empty", 0, ()), SPEC) as world:
        yield world


def _hold(loop: ControlLoop, X_WD: pin.SE3, gripper: float = 1.0, **kw):
    """One policy step heading for ``X_WD`` at full stiffness (what a scripted expert sends)."""
    q, _ = loop.world.arm_state()
    return loop.step(encode_action(loop.model.forward_kinematics(q), X_WD, K_MAX, K_MAX, gripper), **kw)


def test_osc_reaches_50_random_reachable_targets(free_world):
    loop = ControlLoop(free_world)
    home = np.array(SPEC.home)
    X_home = loop.model.forward_kinematics(home)
    rng = np.random.default_rng(0)
    steps_needed = []
    while len(steps_needed) < 50:
        d = rng.normal(size=3)
        d *= rng.uniform(0.05, 0.25) / np.linalg.norm(d)
        X = pin.SE3(pin.exp3(rng.uniform(-0.3, 0.3, 3)) @ X_home.rotation, X_home.translation + d)
        try:
            solve_ik(loop.model, X, config=IKConfig(solutions=1))
        except NoIKSolution:
            continue
        free_world.set_arm_positions(home)
        loop.reset()
        for step in range(41):  # 40 policy steps = 2 s of sim
            e = pose_error(loop.model.forward_kinematics(free_world.arm_state()[0]), X)
            if np.linalg.norm(e[:3]) < 0.005 and np.linalg.norm(e[3:]) < 0.05:
                break
            _hold(loop, X, gripper=-1.0)
        assert np.linalg.norm(e[:3]) < 0.005 and np.linalg.norm(e[3:]) < 0.05, f"target {len(steps_needed)}: {e}"
        steps_needed.append(step)


def _starts(world: World, n: int, seed: int = 0) -> list[tuple[np.ndarray, int]]:
    """Random arm configurations free of self-collision, one joint between σ2 and σ1 of a limit."""
    rng = np.random.default_rng(seed)
    out = []
    while len(out) < n:
        q = rng.uniform(LOWER + 0.3, UPPER - 0.3)
        j, d = rng.integers(7), rng.uniform(0.2, 0.3)
        q[j] = LOWER[j] + d if rng.random() < 0.5 else UPPER[j] - d
        world.set_arm_positions(q)
        p.performCollisionDetection(physicsClientId=world.client)
        if not p.getContactPoints(bodyA=world.robot.body, bodyB=world.robot.body, physicsClientId=world.client):
            out.append((q, int(rng.integers(1 << 31))))
    return out


def _rollout(loop: ControlLoop, q0: np.ndarray, seed: int, stop_at_margin: bool) -> tuple[float, float]:
    """100 random actions; (closest approach to any limit, peak |τ|/limit commanded)."""
    loop.world.set_arm_positions(q0)
    loop.reset()
    rng = np.random.default_rng(seed)
    closest, peak = np.inf, 0.0
    for _ in range(100):
        report = loop.step(rng.uniform(-1.0, 1.0, 13))
        q, _ = loop.world.arm_state()
        closest = min(closest, float(np.min(np.minimum(q - LOWER, UPPER - q))))
        peak = max(peak, float(np.max(report.peak_torque / np.array(SPEC.limits.torque))))
        if stop_at_margin and closest < MARGIN:
            break
    return closest, peak


@pytest.mark.slow
def test_safety_envelope_keeps_random_rollouts_off_the_limits(free_world):
    starts = _starts(free_world, 200)
    on = ControlLoop(free_world, ControlConfig(safety=SafetyConfig(enabled=True)))
    results = [_rollout(on, q0, seed, stop_at_margin=False) for q0, seed in starts]
    closest = min(r[0] for r in results)
    assert closest > MARGIN, f"with σ a joint came within {closest:.3f} rad of a limit"
    assert max(r[1] for r in results) <= 1.0 + 1e-9
    off = ControlLoop(free_world, ControlConfig(safety=SafetyConfig(enabled=False)))
    entered = sum(_rollout(off, q0, seed, stop_at_margin=True)[0] < MARGIN for q0, seed in starts)
    assert entered >= 20, f"without σ only {entered}/200 rollouts entered the margin: the test cannot fail"


def test_nullspace_moves_the_joint_off_its_limit_and_not_the_tcp(free_world):
    loop = ControlLoop(free_world)
    q0 = np.array(SPEC.home)
    q0[2] = UPPER[2] - 0.25  # joint 3, between σ1 and σ2: only the null-space term acts
    free_world.set_arm_positions(q0)
    loop.reset()
    X0 = loop.model.forward_kinematics(q0)
    drift = 0.0
    for _ in range(20):  # 1 s
        _hold(loop, X0, gripper=-1.0)
        drift = max(drift, float(np.linalg.norm(loop.model.forward_kinematics(free_world.arm_state()[0]).translation
                                                - X0.translation)))
    q1, _ = free_world.arm_state()
    assert UPPER[2] - q1[2] > 0.29 and drift < 0.01, (UPPER[2] - q1[2], drift)
    assert loop.safety.counters.nullspace > 0 and loop.safety.counters.restoring == 0


# Drawer seed 1: its handle is reachable with a horizontal grasp (seed 0's misses IK by 5 mm).
R_HT = np.array([[0.0, 0.0, 1.0], [0.0, -1.0, 0.0], [1.0, 0.0, 0.0]])  # approach = handle x, bar = TCP x


def _grasp_q(loop: ControlLoop, X_WG: pin.SE3) -> np.ndarray:
    """The best-ranked IK solution (manipulability × limit penalty): the first one found had joint 5
    at its limit, so σ fought the grasp and B would have failed it at once."""
    return solve_ik(loop.model, X_WG, config=IKConfig(solutions=8, restarts=60))[0].q


@pytest.fixture()
def held_drawer():
    """A Panda holding drawer1's bar handle, the drawer 0.1 m open."""
    with World.from_domain("drawer", seed=1) as world:
        obj, part = world.scene.part("drawer1")
        world.set_object_joint("drawer1", 0.10)
        X_WG = world.link_pose(obj.name, part.handle_link) * pin.SE3(R_HT, np.zeros(3))
        loop = ControlLoop(world)
        world.set_arm_positions(_grasp_q(loop, X_WG), 0.08)
        loop.reset()
        for _ in range(15):
            _hold(loop, X_WG)
        yield world, loop, obj.name, part, X_WG


def test_held_handle_stays_held_under_a_20N_pull_along_the_approach_axis(held_drawer):
    world, loop, obj, part, X_WG = held_drawer
    assert loop.gripper.grasp(obj, part.handle_link).held
    X_TH0 = loop.model.forward_kinematics(world.arm_state()[0]).actInv(world.link_pose(obj, part.handle_link))
    approach = X_WG.rotation[:, 2]

    def pull() -> None:
        world.apply_force(obj, part.handle_link, 20.0 * approach, world.link_pose(obj, part.handle_link).translation)

    for _ in range(40):  # 2 s
        _hold(loop, X_WG, disturb=pull)
    X_TH1 = loop.model.forward_kinematics(world.arm_state()[0]).actInv(world.link_pose(obj, part.handle_link))
    assert loop.gripper.grasp(obj, part.handle_link).held
    assert np.linalg.norm(X_TH1.translation - X_TH0.translation) < 0.005


def _judge(world: World, term: Termination, part: Part, obj: str, pushing: bool) -> Verdict:
    """B's verdict on the world as it is now."""
    q, _ = world.arm_state()
    ev = StepEvidence(q, opening(part, world.object_joint_state(part.name)[0]), bool(world.contacts(obj)), pushing)
    return term.update(ev)


def test_failure_reports_each_reason_in_a_scene_built_to_trigger_it(held_drawer):
    world, loop, obj, part, X_WG = held_drawer
    beta = SuccessConfig("drawer1", open_fraction("drawer") * abs(part.open - part.closed))  # 0.2 m
    f = FailureConfig(contact_lost_steps=5, stuck_steps=10, timeout_steps=8)

    def run(term: Termination, action_pose: pin.SE3, gripper: float, pushing: bool, steps: int) -> Verdict:
        for _ in range(steps):
            _hold(loop, action_pose, gripper)
            v = _judge(world, term, part, obj, pushing)
            if v.done:
                return v
        return v

    # time-out: holding the handle still, in contact, not pushing
    v = run(Termination(SPEC, beta, f), X_WG, 1.0, False, 20)
    assert v.reason is Reason.TIMEOUT and v.step == 8
    # success: pulling the held drawer out past β (0.2 m)
    X_out = pin.SE3(X_WG.rotation, X_WG.translation - 0.2 * X_WG.rotation[:, 2])
    v = run(Termination(SPEC, beta, FailureConfig()), X_out, 1.0, True, 60)
    assert v.reason is Reason.SUCCESS, v
    # contact lost: the drawer back at 0.1 m (below β), the gripper opened, the hand backing away
    world.set_object_joint("drawer1", 0.10)
    X_away = pin.SE3(X_WG.rotation, world.link_pose(obj, part.handle_link).translation - 0.15 * X_WG.rotation[:, 2])
    v = run(Termination(SPEC, beta, f), X_away, -1.0, False, 20)
    assert v.reason is Reason.CONTACT_LOST
    # stuck: the open hand around the handle of the shut drawer, pushing it further shut
    world.set_object_joint("drawer1", 0.0)
    X_shut = world.link_pose(obj, part.handle_link) * pin.SE3(R_HT, np.zeros(3))
    world.set_arm_positions(_grasp_q(loop, X_shut), 0.08)
    loop.reset()
    X_push = pin.SE3(X_shut.rotation, X_shut.translation + 0.03 * X_shut.rotation[:, 2])
    v = run(Termination(SPEC, beta, FailureConfig(stuck_steps=10)), X_push, -1.0, True, 40)
    assert v.reason is Reason.STUCK and "moved" in v.detail, v
    # joint limit: an arm driven to joint 1's limit
    q = np.array(SPEC.home)
    q[0] = UPPER[0] - 0.05
    world.set_arm_positions(q)
    loop.reset()
    v = _judge(world, Termination(SPEC, beta, f), part, obj, False)
    assert v.reason is Reason.JOINT_LIMIT and "panda_joint1" in v.detail
