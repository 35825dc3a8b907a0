"""σ's stages one at a time, on plain numbers: the target filters, the joint-limit guard (on a unit-inertia
arm with a fixed 6×7 Jacobian, so every expected torque is written out), the torque budget, and the
envelope that composes them and keeps the counters."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from cip_tamp.control import ArmDynamics, ControlTorque, OSCTarget
from cip_tamp.control.safety import (
    GraspHold,
    JointLimitGuard,
    SafetyConfig,
    SafetyCounters,
    SafetyEnvelope,
    StiffnessCap,
    TorqueBudget,
    largest_scale,
)
from cip_tamp.robot import load_robot_spec

SPEC = load_robot_spec("panda")
LOWER, UPPER = np.array(SPEC.limits.lower), np.array(SPEC.limits.upper)
J = np.random.default_rng(0).normal(size=(6, 7))
CFG = SafetyConfig()


def _target(stiffness, gripper: float) -> OSCTarget:
    return OSCTarget(pin.SE3.Identity(), np.array(stiffness, dtype=float), gripper)


def _dyn(q: np.ndarray, dq: np.ndarray | None = None) -> ArmDynamics:
    """A unit-inertia arm (M = M⁻¹ = I, so accelerations are torques) with the fixed Jacobian ``J``."""
    dq = np.zeros(7) if dq is None else dq
    return ArmDynamics(q, dq, pin.SE3.Identity(), J, np.eye(7), np.eye(7), np.zeros(7), np.dot(J, dq))


def _near_upper(joint: int, distance: float) -> np.ndarray:
    q = (LOWER + UPPER) / 2  # every Panda joint is more than 1.4 rad from its limits here
    q[joint] = UPPER[joint] - distance
    return q


def test_stiffness_cap_caps_only_the_entries_above_it():
    cap = StiffnessCap((300.0, 100.0))
    out = cap.apply(_target([50, 400, 300, 150, 20, 100], 0.5))
    assert out.acted and np.array_equal(out.target.stiffness, [50, 300, 300, 100, 20, 100])
    assert out.target.gripper == 0.5
    below = _target([300, 300, 300, 100, 100, 100], -1.0)
    assert cap.apply(below) == (below, False)


def test_grasp_hold_reads_a_release_as_close_only_while_holding():
    hold = GraspHold()
    release, close = _target(np.ones(6), 0.0), _target(np.ones(6), 0.2)
    out = hold.apply(release, holding=True)
    assert out.acted and out.target.gripper == 1.0 and out.target.stiffness is release.stiffness
    assert hold.apply(release, holding=False) == (release, False)
    assert hold.apply(close, holding=True) == (close, False)


def test_largest_scale_meets_the_nearest_bound_and_never_goes_negative():
    limit = [10.0, 10.0]
    assert largest_scale([0.0, 0.0], [4.0, -8.0], [0.0, 0.0], limit, 1.0) == 0.125  # rate: 1 Nm from 0
    assert largest_scale([0.0, 0.0], [40.0, -8.0], [0.0, 0.0], limit, np.inf) == 0.25  # torque limit alone
    assert largest_scale([0.0, 0.0], [4.0, -8.0], [0.0, 0.0], limit, 100.0) == 1.0  # fits whole
    assert largest_scale([12.0, 0.0], [1.0, 0.0], [12.0, 0.0], limit, 100.0) == 0.0  # base outside: nothing more


def test_torque_budget_shortens_the_task_along_its_direction_and_clips_compensation_last():
    budget = TorqueBudget((10.0, 10.0, 5.0), rate_limit=240.0, dt=1 / 240)  # 1 Nm per step
    budget.reset(np.zeros(3))
    out = budget.fit(np.zeros(3), np.array([4.0, -2.0, 0.0]))
    assert out.task_scaled and not out.safety_scaled and np.array_equal(out.torque, [1.0, -0.5, 0.0])
    out = budget.fit(np.zeros(3), np.array([0.5, 0.0, 0.0]))  # from the last torque: fits
    assert not out.task_scaled and np.array_equal(out.torque, [0.5, 0.0, 0.0])
    budget.reset(np.array([0.0, 0.0, 5.0]))
    out = budget.fit(np.array([0.0, 0.0, 7.0]), np.array([1.0, 0.0, 0.0]))  # compensation beyond 5 Nm
    assert np.array_equal(out.torque, [1.0, 0.0, 5.0]) and not out.task_scaled  # clipped, the task whole


def test_torque_budget_lets_an_urgent_safety_torque_break_the_rate_limit_not_the_torque_limit():
    budget = TorqueBudget((10.0, 10.0), rate_limit=240.0, dt=1 / 240)
    for urgent, expected in ((False, [1.0, 0.5]), (True, [10.0, 5.0])):
        budget.reset(np.zeros(2))
        out = budget.fit(np.zeros(2), np.zeros(2), safe=np.array([20.0, 10.0]), urgent=urgent)
        assert out.safety_scaled and np.array_equal(out.torque, expected)


def test_guard_leaves_a_step_with_every_joint_far_to_the_budget():
    guard = JointLimitGuard(SPEC, CFG)
    assert guard.guard(_dyn(_near_upper(0, 1.0)), ControlTorque(np.ones(7), np.zeros(7), J)) is None


def test_guard_reroutes_a_push_towards_the_limit_through_the_null_space_and_pushes_back():
    guard = JointLimitGuard(SPEC, CFG)
    task = np.full(7, 5.0)  # joint 0 at 0.25 rad (inside σ1, outside σ2), pushed towards its upper limit
    out = guard.guard(_dyn(_near_upper(0, 0.25)), ControlTorque(task, np.zeros(7), J))
    assert (out.rerouted, out.blocked, out.restoring) == (1, 0, False)
    assert out.task[0] == pytest.approx(0.0, abs=1e-12)
    assert np.allclose(J @ out.task, J @ task)  # the TCP acceleration is the task's
    assert np.allclose(J @ out.safe, 0.0) and out.safe[0] < 0.0  # null space, away from the limit
    away = guard.guard(_dyn(_near_upper(0, 0.25)), ControlTorque(-task, np.zeros(7), J))
    assert (away.rerouted, away.blocked) == (0, 0) and np.array_equal(away.task, -task)


def test_guard_blocks_the_push_where_the_null_space_does_not_reach_the_joint():
    guard = JointLimitGuard(SPEC, CFG)
    task = np.full(7, 5.0)  # joint 2: (I − J⁺J)₂₂ ≈ 3e-6 for this J, below nullspace_reach
    out = guard.guard(_dyn(_near_upper(2, 0.25)), ControlTorque(task, np.zeros(7), J))
    assert (out.rerouted, out.blocked) == (0, 1) and out.task[2] == 0.0
    assert np.array_equal(np.delete(out.task, 2), np.full(6, 5.0))  # the rest of the task as it was


def test_guard_restores_inside_sigma2_until_back_past_sigma1():
    guard = JointLimitGuard(SPEC, CFG)
    still = ControlTorque(np.zeros(7), np.zeros(7), J)
    out = guard.guard(_dyn(_near_upper(2, 0.15)), still)
    k = CFG.restoring_stiffness
    assert out.restoring and out.safe[2] == pytest.approx(-k * (CFG.sigma1 - 0.15))  # a PD spring, away
    assert guard.guard(_dyn(_near_upper(2, 0.25)), still).restoring  # latched between σ2 and σ1
    assert guard.guard(_dyn(_near_upper(2, 0.35)), still) is None  # past σ1: released
    assert not guard.guard(_dyn(_near_upper(2, 0.25)), still).restoring
    guard.guard(_dyn(_near_upper(2, 0.15)), still)
    guard.reset()
    assert not guard.guard(_dyn(_near_upper(2, 0.25)), still).restoring


def test_guard_turns_the_task_into_braking_while_a_latched_joint_closes_in_fast():
    guard = JointLimitGuard(SPEC, CFG)
    dq = np.full(7, 0.1)
    dq[2] = CFG.yield_speed  # closing on its upper limit at yield_speed: the task keeps nothing
    out = guard.guard(_dyn(_near_upper(2, 0.15), dq), ControlTorque(np.full(7, -5.0), np.zeros(7), J))
    braking = -2.0 * np.sqrt(CFG.restoring_stiffness) * dq
    assert out.restoring and out.task[2] == 0.0
    assert np.allclose(np.delete(out.task, 2), np.delete(braking, 2))


def test_guard_brakes_a_fast_joint_judged_near_without_springing_it_at_the_limit():
    guard = JointLimitGuard(SPEC, CFG)
    dq = np.zeros(7)
    dq[2] = 40.0  # 1 rad away, but braking at the allowed torque (M = I) takes more than that
    out = guard.guard(_dyn(_near_upper(2, 1.0), dq), ControlTorque(np.zeros(7), np.zeros(7), J))
    assert out.restoring and out.safe[2] == -2.0 * np.sqrt(CFG.restoring_stiffness) * 40.0  # damping only


def test_envelope_counts_what_its_stages_report_into_the_counters_it_holds_now():
    sigma = SafetyEnvelope(SPEC, CFG, dt=1 / 240)
    sigma.reset(np.zeros(7))
    dyn = _dyn(_near_upper(0, 0.25))
    sigma.filter(dyn, ControlTorque(np.full(7, 5.0), np.zeros(7), J))
    fresh = sigma.counters = SafetyCounters()  # as the environments do after the grasp
    sigma.filter(dyn, ControlTorque(np.full(7, 5.0), np.zeros(7), J))
    sigma.keep_grasp(sigma.cap_target(_target(np.full(6, 500.0), -1.0)), holding=True)
    assert (fresh.task_rerouted, fresh.nullspace, fresh.restoring) == (1, 1, 0)
    assert (fresh.stiffness_capped, fresh.release_refused) == (1, 1) and sigma.counters is fresh
    off = SafetyEnvelope(SPEC, SafetyConfig(enabled=False), dt=1 / 240)
    big = ControlTorque(np.full(7, 500.0), np.zeros(7), J)
    assert np.array_equal(off.filter(dyn, big), big.total) and off.counters.total == 0
