"""Control on plain state: the 13-D action mapping, the OSC and σ against the model, β/B logic, configs."""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin
import pytest

from cip_tamp.control import (
    ActionConfig,
    ActionError,
    ArmDynamicsModel,
    ControlConfig,
    FailureConfig,
    Reason,
    SafetyConfig,
    SafetyEnvelope,
    StepEvidence,
    SuccessConfig,
    Termination,
    decode_action,
    encode_action,
    grip_mirrored,
    load_control_config,
    osc_torque,
)
from cip_tamp.errors import ConfigError
from cip_tamp.schema import from_dict


@pytest.fixture(scope="module")
def arm(panda) -> ArmDynamicsModel:
    return ArmDynamicsModel(panda)


def test_action_scales_and_round_trip():
    X = pin.SE3(pin.exp3(np.array([0.1, -0.2, 0.3])), np.array([0.4, 0.1, 0.3]))
    a = np.array([1, -1, 0.5, 0, 0, -1, -1, 0, 1, 1, 1, 1, 0.3])
    t = decode_action(a, X)
    assert np.allclose(t.X_WD.translation - X.translation, [0.025, -0.025, 0.0125])
    assert np.isclose(np.linalg.norm(pin.log3(t.X_WD.rotation @ X.rotation.T)), 0.25)
    assert np.allclose(t.stiffness, [0, 150, 300, 300, 300, 300]) and t.gripper == 0.3
    assert np.allclose(encode_action(X, t.X_WD, t.kp, t.kr, t.gripper), a)
    far = pin.SE3(X.rotation, X.translation + np.array([0.1, 0.05, 0.0]))
    step = encode_action(X, far, t.kp, t.kr, 1.0)[:3]
    assert np.allclose(step, [1.0, 0.5, 0.0])  # shortened along its direction, not clipped per axis
    assert np.allclose(decode_action(np.full(13, 5.0), X).stiffness, 300.0)  # clipped to [-1, 1]
    with pytest.raises(ActionError, match="shape"):
        decode_action(np.zeros(12), X)
    with pytest.raises(ActionError, match="non-finite"):
        decode_action(np.full(13, np.nan), X)


def test_a_tcp_frame_action_moves_and_stiffens_along_the_hands_axes():
    """The same action in the hand's axes: Δp and Δθ rotate with the hand, encode inverts decode, and
    the stiffness diagonal lies along the hand's axes (an isotropic one is the same in both frames)."""
    X = pin.SE3(pin.exp3(np.array([0.3, -1.2, 0.8])), np.array([0.4, 0.1, 0.3]))
    a = np.array([1, -0.4, 0.5, 0.2, -0.6, 0.3, -1, 0, 1, 1, -1, 0, 0.3])
    tcp = ActionConfig(frame="tcp")
    t = decode_action(a, X, tcp)
    R = X.rotation
    assert np.allclose(t.X_WD.translation - X.translation, R @ (0.025 * a[:3]))
    assert np.allclose(pin.log3(X.rotation.T @ t.X_WD.rotation), 0.25 * a[3:6])  # about the hand's axes
    assert np.allclose(t.axes, R) and decode_action(a, X).axes is None
    assert np.allclose(encode_action(X, t.X_WD, t.kp, t.kr, t.gripper, tcp), a)
    iso = np.r_[0.4, -0.2, 0.1, 0, 0, 0, np.full(6, 0.5), 1.0]
    assert np.allclose(encode_action(X, decode_action(iso, X).X_WD, np.full(3, 225.0), np.full(3, 225.0), 1.0,
                                     tcp)[:3], R.T @ iso[:3])


def test_a_grip_frame_action_reads_alike_from_both_wrist_rolls_of_a_grasp():
    """Mirrored, the grip frame reads an action as the hand's axes would after half a turn about the
    approach axis: the hand of the other wrist roll moves to the same place; unmirrored it is the tcp
    frame; encode inverts decode either way."""
    X = pin.SE3(pin.exp3(np.array([0.3, -1.2, 0.8])), np.array([0.4, 0.1, 0.3]))
    turned = X * pin.SE3(np.diag([-1.0, -1.0, 1.0]), np.zeros(3))  # the other roll, same place
    a = np.array([1, -0.4, 0.5, 0.2, -0.6, 0.3, -1, 0, 1, 1, -1, 0, 0.3])
    grip, tcp = ActionConfig(frame="grip"), ActionConfig(frame="tcp")
    mirrored, other = decode_action(a, turned, grip, mirrored=True), decode_action(a, X, tcp)
    assert np.allclose(mirrored.X_WD.translation, other.X_WD.translation)
    assert np.allclose(mirrored.X_WD.rotation, other.X_WD.rotation @ np.diag([-1.0, -1.0, 1.0]))
    assert np.allclose(mirrored.stiffness, other.stiffness) and mirrored.gripper == other.gripper
    assert np.allclose(encode_action(turned, mirrored.X_WD, mirrored.kp, mirrored.kr, 0.3, grip, mirrored=True), a)
    assert np.allclose(decode_action(a, X, grip).X_WD.homogeneous, other.X_WD.homogeneous)
    assert np.allclose(decode_action(a, X, tcp, mirrored=True).X_WD.homogeneous, other.X_WD.homogeneous)
    x_up_the_bar = pin.exp3(np.array([0.0, -np.pi / 2, 0.0]))  # hand x along the bar (handle z = world z)
    assert not grip_mirrored(x_up_the_bar, np.eye(3))
    assert grip_mirrored(x_up_the_bar @ np.diag([-1.0, -1.0, 1.0]), np.eye(3))


def test_the_stiffness_floor_is_where_the_action_range_starts():
    """Action −1 is ``min_stiffness``, +1 ``max_stiffness``; encode inverts it and clips below the floor."""
    X = pin.SE3(np.eye(3), np.array([0.4, 0.1, 0.3]))
    floor = ActionConfig(min_stiffness=10.0)
    t = decode_action(np.r_[np.zeros(6), -1, 0, 1, -1, 0, 1, 0], X, floor)
    assert np.allclose(t.stiffness, [10, 155, 300, 10, 155, 300])
    assert np.allclose(encode_action(X, X, t.kp, t.kr, 0.0, floor)[6:12], [-1, 0, 1, -1, 0, 1])
    assert np.allclose(encode_action(X, X, np.zeros(3), np.zeros(3), 0.0, floor)[6:12], -1.0)
    for bad, field in (({"min_stiffness": 300.0}, "min_stiffness"), ({"frame": "hand"}, "frame")):
        with pytest.raises(ConfigError) as err:
            from_dict(ActionConfig, bad)
        assert err.value.field == field


def test_osc_with_tcp_frame_stiffness_pulls_along_the_hand_only(arm):
    """Stiff along the hand's z, limp across it: at rest, an error along the hand's x and z
    accelerates the TCP along the hand's z alone (K = R diag(k) Rᵀ)."""
    q = np.array([0.3, -0.5, 0.2, -2.0, 0.1, 1.8, 0.5])
    dyn = arm.at(q, np.zeros(7))
    a = np.r_[1.0, 0.0, -1.0, np.zeros(3), -1.0, -1.0, 1.0, -np.ones(3), 0.0]
    target = decode_action(a, dyn.X_WT, ActionConfig(frame="tcp"))
    acc = (dyn.J @ dyn.Minv @ osc_torque(dyn, target).task)[:3]
    z = dyn.X_WT.rotation[:, 2]
    assert np.allclose(acc, 300.0 * -0.025 * z, atol=1e-6)


def test_dynamics_match_the_robot_model(panda, arm):
    rng = np.random.default_rng(0)
    for _ in range(10):
        q, dq = panda.random_configuration(rng), rng.normal(size=7)
        dyn = arm.at(q, dq)
        assert np.allclose(dyn.M, panda.mass_matrix(q)) and np.allclose(dyn.M @ dyn.Minv, np.eye(7))
        assert np.allclose(dyn.J, panda.jacobian(q)) and np.allclose(dyn.bias, panda.nonlinear_effects(q, dq))
        assert np.allclose(dyn.X_WT.homogeneous, panda.forward_kinematics(q).homogeneous)


def test_osc_accelerates_the_tcp_as_commanded_and_nullspace_leaves_it(arm):
    """At rest, the TCP acceleration J M⁻¹ τ_task equals K·error per axis (decoupled Λ, diagonal K)."""
    q = np.array([0.3, -0.5, 0.2, -2.0, 0.1, 1.8, 0.5])
    dyn = arm.at(q, np.zeros(7))
    target = decode_action(np.array([0.4, -0.2, 0.6, 0.0, 0.0, 0.0, 0.2, -0.5, 1.0, -1, -1, -1, 0]), dyn.X_WT)
    cmd = osc_torque(dyn, target)
    acc = dyn.J @ dyn.Minv @ cmd.task
    assert np.allclose(acc[:3], target.kp * (target.X_WD.translation - dyn.X_WT.translation), atol=1e-6)
    for wish in np.random.default_rng(1).normal(size=(5, 7)):
        acc = cmd.nullspace_acceleration(wish)
        assert np.allclose(dyn.J @ acc, 0.0, atol=1e-9) and wish @ acc >= 0.0
    assert np.allclose(cmd.bias, arm.at(q, np.zeros(7)).bias)


def test_safety_scales_the_task_into_the_limits_and_pushes_off_limits(panda, arm):
    spec = panda.spec
    limit = np.array(spec.limits.torque)
    sigma = SafetyEnvelope(spec, SafetyConfig(), dt=1 / 240)
    dyn = arm.at(np.array(spec.home), np.zeros(7))
    sigma.reset(dyn.bias)
    cmd = osc_torque(dyn, decode_action(np.r_[np.zeros(6), np.ones(6), 0], dyn.X_WT))
    big = cmd._replace(task=np.linspace(-500.0, 400.0, 7))
    tau = sigma.filter(dyn, big)
    assert np.all(np.abs(tau - dyn.bias) <= 1000.0 / 240 + 1e-9)  # rate limit, from gravity at rest
    scale = (tau - dyn.bias) / big.task
    assert np.allclose(scale, scale[0]) and 0 < scale[0] < 1  # the task is shortened, not bent
    assert sigma.counters.task_scaled == 1
    for _ in range(200):
        tau = sigma.filter(dyn, big)
    assert np.all(np.abs(tau) <= limit + 1e-9)

    q = np.array(spec.home)
    q[0] = spec.limits.upper[0] - 0.15  # past σ2: the restoring torque pulls joint 1 back, task or not
    dyn = arm.at(q, np.zeros(7))
    sigma.reset(dyn.bias)
    tau = sigma.filter(dyn, cmd._replace(task=np.full(7, 80.0)))
    assert np.linalg.solve(dyn.M, tau - dyn.bias)[0] < 0 and np.all(np.abs(tau) <= limit + 1e-9)
    assert sigma.counters.restoring == 1
    off = SafetyEnvelope(spec, SafetyConfig(enabled=False), dt=1 / 240)
    assert np.allclose(off.filter(dyn, big), big.total) and off.counters.total == 0


def test_safety_keeps_a_held_handle_held_unless_it_is_off(panda, arm):
    dyn = arm.at(np.array(panda.spec.home), np.zeros(7))
    release = decode_action(np.r_[np.zeros(12), -1.0], dyn.X_WT)
    for config, holding, kept in ((SafetyConfig(), True, True), (SafetyConfig(), False, False),
                                  (SafetyConfig(hold_grasp=False), True, False),
                                  (SafetyConfig(enabled=False), True, False)):
        sigma = SafetyEnvelope(panda.spec, config, dt=1 / 240)
        target = sigma.keep_grasp(release, holding)
        assert (target.gripper > 0) is kept and sigma.counters.release_refused == int(kept)
        assert target.X_WD == release.X_WD  # only the gripper entry changes


def _sigma_with_a_fast_joint(panda, arm, joint: int, distance: float, speed: float):
    """σ's first step with ``joint`` ``distance`` rad below its upper limit, closing at ``speed``, no task
    torque; returns (σ, dynamics, the joint's resulting acceleration)."""
    spec = panda.spec
    q, dq = np.array(spec.home), np.zeros(7)
    q[joint], dq[joint] = spec.limits.upper[joint] - distance, speed
    dyn = arm.at(q, dq)
    sigma = SafetyEnvelope(spec, SafetyConfig(), dt=1 / 240)
    sigma.reset(dyn.bias)
    still = osc_torque(dyn, decode_action(np.r_[np.zeros(6), -np.ones(6), 0], dyn.X_WT))
    tau = sigma.filter(dyn, still._replace(task=np.zeros(7)))
    return sigma, dyn, np.linalg.solve(dyn.M, tau - dyn.bias)[joint]


def test_safety_brakes_a_fast_joint_it_judges_near_while_it_is_still_far(panda, arm):
    """Measured on the slide: joint 5 at 1.25 rad from its limit, closing at 4 rad/s, is judged inside
    σ2 by its braking distance; σ must brake it there, not spring it towards σ1 (i.e. at the limit)."""
    sigma, _, acceleration = _sigma_with_a_fast_joint(panda, arm, 4, 1.25, 4.0)
    assert sigma.counters.restoring == 1  # latched although 1.25 rad > σ1 away
    assert acceleration < 0.0  # decelerates the joint


def test_safety_judges_an_elbow_by_the_wrist_torque_braking_it_needs(panda, arm):
    """Measured on the slide: the elbow at 4 rad/s decelerated at ~15 rad/s², not the 87 Nm / M_jj it
    alone allows -- braking it loads the 12 Nm wrist joints -- and ran into B's margin. σ must take
    it as near while it can still stop: 1 rad away at 4.1 rad/s."""
    sigma, dyn, acceleration = _sigma_with_a_fast_joint(panda, arm, 3, 1.0, 4.1)
    own = 1.0 - 4.1**2 * dyn.M[3, 3] / panda.spec.limits.torque[3]
    assert own > SafetyConfig().sigma1  # judged by its own torque alone it would be far
    assert sigma.counters.restoring == 1 and acceleration < 0.0


def test_termination_reasons_on_plain_evidence(panda):
    spec = panda.spec
    home = np.array(spec.home)
    f = FailureConfig(contact_lost_steps=3, stuck_steps=4, timeout_steps=50)
    term = Termination(spec, SuccessConfig("door1", 1.2), f)
    assert term.update(StepEvidence(home, 1.3, True, True)).reason is Reason.SUCCESS
    near = home.copy()
    near[3] = spec.limits.lower[3] + math.radians(4.0)
    v = term.update(StepEvidence(near, 0.1, True, True))
    assert v.reason is Reason.JOINT_LIMIT and "panda_joint4" in v.detail and v.done and not v.success
    term.reset()
    reasons = [term.update(StepEvidence(home, 0.1, False, False)).reason for _ in range(3)]
    assert reasons == [Reason.RUNNING, Reason.RUNNING, Reason.CONTACT_LOST]
    term.reset()
    reasons = [term.update(StepEvidence(home, 0.1 + 1e-4 * i, True, True)).reason for i in range(4)]
    assert reasons[-1] is Reason.STUCK and reasons[:3] == [Reason.RUNNING] * 3
    term.reset()
    moving = [term.update(StepEvidence(home, 0.01 * i, True, True)).reason for i in range(49)]
    assert set(moving) == {Reason.RUNNING}
    assert term.update(StepEvidence(home, 0.5, True, True)).reason is Reason.TIMEOUT


def test_control_config_loads_and_rejects_bad_values():
    cfg = load_control_config("panda")
    assert cfg.safety.sigma1 == 0.3 and cfg.safety.sigma2 == 0.2 and cfg.action == ActionConfig(min_stiffness=10.0)
    assert load_control_config("no-such-robot") == ControlConfig()
    with pytest.raises(ConfigError, match="safety.sigma1.*sigma1 > sigma2"):
        from_dict(ControlConfig, {"safety": {"sigma1": 0.1}}, "x.yaml")
    with pytest.raises(ConfigError, match="action.max_translatoin.*unknown key"):
        from_dict(ControlConfig, {"action": {"max_translatoin": 0.1}}, "x.yaml")


def test_the_action_layout_has_one_home_and_close_action_closes_the_gripper():
    """Names, size, gripper index and the closing action are defined once (action_config), so a
    skill file, the env's action space and the executor's closing step cannot disagree."""
    from cip_tamp.action_config import ACTION_DIM, ACTION_NAMES, GRIPPER, close_action
    from cip_tamp.learning import ACTION_NAMES as learning_names

    assert learning_names is ACTION_NAMES and len(ACTION_NAMES) == ACTION_DIM and ACTION_NAMES[GRIPPER] == "gripper"
    a = close_action()
    assert a.shape == (ACTION_DIM,) and a[GRIPPER] == 1.0 and np.count_nonzero(a) == 1
    target = decode_action(a, pin.SE3.Identity())
    assert target.gripper == 1.0 and np.allclose(target.X_WD.homogeneous, np.eye(4))
