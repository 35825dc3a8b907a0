"""RobotSpec, RobotModel and IK against PyBullet, finite differences and random reachable poses."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pinocchio as pin
import pybullet as p
import pytest
import yaml

from cip_tamp.errors import ConfigError, UnknownNameError
from cip_tamp.robot import IKConfig, NoIKSolution, RobotModel, load_robot_spec, solve_ik


@pytest.fixture(scope="module")
def bullet_panda(panda):
    """A raw PyBullet Panda with joint indices looked up by name (the explicit mapping under test)."""
    cid = p.connect(p.DIRECT)
    p.setGravity(0, 0, -9.81, physicsClientId=cid)
    body = p.loadURDF(str(panda.spec.urdf_path), useFixedBase=True, flags=p.URDF_USE_INERTIA_FROM_FILE,
                      physicsClientId=cid)
    by_name = {p.getJointInfo(body, j, physicsClientId=cid)[1].decode(): j
               for j in range(p.getNumJoints(body, physicsClientId=cid))}
    links = {p.getJointInfo(body, j, physicsClientId=cid)[12].decode(): j
             for j in range(p.getNumJoints(body, physicsClientId=cid))}
    yield cid, body, by_name, links
    p.disconnect(cid)


def _bullet_state(panda, bullet, q):
    cid, body, by_name, _ = bullet
    for name, v in zip(panda.spec.arm_joints, q):
        p.resetJointState(body, by_name[name], v, physicsClientId=cid)
    for name in panda.spec.finger_joints:
        p.resetJointState(body, by_name[name], panda.finger_position, physicsClientId=cid)
    movable = [j for j in range(p.getNumJoints(body, physicsClientId=cid))
               if p.getJointInfo(body, j, physicsClientId=cid)[2] != p.JOINT_FIXED]
    return movable


def test_kinematics_and_dynamics_match_pybullet(panda, bullet_panda):
    cid, body, by_name, links = bullet_panda
    tcp = links[panda.spec.tcp_frame]
    rng = np.random.default_rng(1)
    for _ in range(100):
        q = panda.random_configuration(rng)
        movable = _bullet_state(panda, bullet_panda, q)
        state = p.getLinkState(body, tcp, computeForwardKinematics=True, physicsClientId=cid)
        X = panda.forward_kinematics(q)
        assert np.linalg.norm(X.translation - np.array(state[4])) < 1e-6
        R_bullet = np.array(p.getMatrixFromQuaternion(state[5])).reshape(3, 3)
        assert np.linalg.norm(pin.log3(X.rotation.T @ R_bullet)) < 1e-6
        q_all = [p.getJointState(body, j, physicsClientId=cid)[0] for j in movable]
        zeros = [0.0] * len(movable)
        lin, ang = p.calculateJacobian(body, tcp, [0, 0, 0], q_all, zeros, zeros, physicsClientId=cid)
        arm_cols = [movable.index(by_name[n]) for n in panda.spec.arm_joints]
        J_bullet = np.vstack([np.array(lin)[:, arm_cols], np.array(ang)[:, arm_cols]])
        assert np.abs(panda.jacobian(q) - J_bullet).max() < 1e-6
        M_bullet = np.array(p.calculateMassMatrix(body, q_all, physicsClientId=cid))
        assert np.abs(panda.mass_matrix(q) - M_bullet[np.ix_(arm_cols, arm_cols)]).max() < 1e-6
        g_bullet = p.calculateInverseDynamics(body, q_all, zeros, zeros, physicsClientId=cid)
        assert np.abs(panda.gravity(q) - np.array(g_bullet)[arm_cols]).max() < 1e-6


def test_jacobian_matches_finite_differences(panda):
    rng = np.random.default_rng(2)
    eps = 1e-6
    for _ in range(20):
        q = panda.random_configuration(rng, margin=1e-3)
        X0, J = panda.forward_kinematics(q), panda.jacobian(q)
        J_fd = np.zeros_like(J)
        for i in range(panda.spec.dof):
            dq = np.zeros(panda.spec.dof)
            dq[i] = eps
            X1 = panda.forward_kinematics(q + dq)
            J_fd[:3, i] = (X1.translation - X0.translation) / eps
            J_fd[3:, i] = pin.log3(X1.rotation @ X0.rotation.T) / eps
        assert np.abs(J - J_fd).max() < 1e-5


def test_ik_reaches_random_reachable_poses_within_limits(panda):
    rng = np.random.default_rng(3)
    reached = 0
    for i in range(200):
        X_WT = panda.forward_kinematics(panda.random_configuration(rng))
        try:
            sols = solve_ik(panda, X_WT, config=IKConfig(solutions=1, seed=i))
        except NoIKSolution:
            continue
        for s in sols:
            assert panda.within_limits(s.q)
        err = pin.log6(panda.forward_kinematics(sols[0].q).actInv(X_WT)).vector
        reached += np.linalg.norm(err[:3]) < 1e-3 and np.linalg.norm(err[3:]) < 0.01
    assert reached >= 198


def test_ik_returns_distinct_solutions_best_first(panda):
    X_WT = pin.SE3(pin.utils.rpyToMatrix(np.pi, 0, 0), np.array([0.5, 0.1, 0.3]))
    sols = solve_ik(panda, X_WT, config=IKConfig(solutions=4, restarts=30))
    assert len(sols) >= 2
    scores = [s.score for s in sols]
    assert scores == sorted(scores, reverse=True)
    for a in range(len(sols)):
        for b in range(a):
            assert np.abs(sols[a].q - sols[b].q).max() >= 0.2


def test_unreachable_pose_raises_with_evidence(panda):
    with pytest.raises(NoIKSolution, match="out of reach"):
        solve_ik(panda, pin.SE3(np.eye(3), np.array([2.0, 0, 0.3])), config=IKConfig(restarts=3))


def test_manipulability_and_limit_penalty(panda):
    home = np.array(panda.spec.home)
    assert panda.manipulability(home) > 0.01
    assert 0.0 < panda.joint_limit_penalty(home) <= 1.0
    at_limit = home.copy()
    at_limit[3] = panda.upper[3]
    assert panda.joint_limit_penalty(at_limit) == 0.0
    Lam = panda.task_inertia(home)
    assert np.allclose(Lam, Lam.T, atol=1e-8) and np.all(np.linalg.eigvalsh(Lam) > 0)


def test_second_robot_is_only_yaml():
    iiwa = RobotModel(load_robot_spec("iiwa"))
    q = np.array(iiwa.spec.home)
    X = iiwa.forward_kinematics(q)
    sol = solve_ik(iiwa, X, q_start=np.zeros(7), config=IKConfig(solutions=1))[0]
    assert np.linalg.norm(iiwa.forward_kinematics(sol.q).translation - X.translation) < 1e-4


@pytest.mark.parametrize(
    "edit, field",
    [
        ({"colour": "red"}, "colour"),
        ({"home": None}, "home"),
        ({"limits": {"lower": [1.0] * 7, "upper": [0.0] * 7, "velocity": [1.0] * 7, "torque": [1.0] * 7}},
         "limits.upper[0]"),
        ({"gripper": {"finger_joints": ["a"], "max_width": -0.1, "force": 10.0}}, "gripper.max_width"),
    ],
)
def test_malformed_robot_yaml_names_file_and_field(tmp_path, edit, field):
    spec = yaml.safe_load(Path(load_robot_spec("panda").source).read_text())
    spec.update(edit)
    spec = {k: v for k, v in spec.items() if v is not None}
    path = tmp_path / "bad.yaml"
    path.write_text(yaml.safe_dump(spec))
    with pytest.raises(ConfigError) as err:
        load_robot_spec(path)
    assert str(path) in str(err.value) and f"'{field}'" in str(err.value)
    assert "\n" not in str(err.value)


def test_unknown_robot_lists_known():
    with pytest.raises(UnknownNameError, match="panda"):
        load_robot_spec("pandaa")
