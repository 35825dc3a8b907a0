"""The grasp initiation set: real grasps that hold in PyBullet, UCB, the classifier, and its JSON state."""

from __future__ import annotations

import json

import numpy as np
import pinocchio as pin
import pytest
from skill_fixtures import open_door

from cip_tamp.cip import load_skill, save_skill
from cip_tamp.cip.bandit import UCB
from cip_tamp.cip.classifier import GraspClassifier
from cip_tamp.cip.grasp_search import find_grasps
from cip_tamp.cip.grasp_trial import try_grasp
from cip_tamp.cip.grasps import FEATURES, ObjectGrasp
from cip_tamp.cip.initiation import GraspInitiationSet, InitiationDataError
from cip_tamp.cip.reachability import ReachConfig, reachable_grasps
from cip_tamp.control import ControlLoop, Reason, Verdict
from cip_tamp.learning.grasps import object_grasps, start_grasp
from cip_tamp.motion import PlannerProfile, PlanningScene
from cip_tamp.scene import load_domain
from cip_tamp.world import World

PARTS = {"door": "door1", "drawer": "drawer1", "slide": "slide1", "lever": "lever1"}


@pytest.mark.parametrize("domain", sorted(PARTS))
def test_perceived_grasps_pass_every_filter_and_hold(domain, panda):
    """The 10 best-ranked grasps of each of three scenes hold in PyBullet, 80 % of them at least (one scene
    is too few: the door's scene 0 holds 7 of 10, its scenes 1 and 2 hold 10 and 9)."""
    trials = []
    for seed in range(3):
        with World.from_domain(domain, seed=seed) as world:
            scene = PlanningScene(panda, world.scene)
            search = find_grasps(world, scene, PARTS[domain])
            assert len(search.reachable) >= 20, search.rejected
            for r in search.reachable:  # within limits and free in the planning scene, X_WG = X_WO · X_OG
                assert panda.within_limits(r.ik.q) and scene.is_free(r.ik.q)
                assert panda.forward_kinematics(r.ik.q).isApprox(r.X_WG, 1e-4)
                assert search.grasps[r.index].in_world(search.X_WO).isApprox(r.X_WG, 1e-9)
            scores = [r.score for r in search.reachable]
            assert scores == sorted(scores, reverse=True)
            loop = ControlLoop(world)
            trials += [try_grasp(loop, PARTS[domain], r.ik.q) for r in search.reachable[:10]]
    assert sum(t.held for t in trials) >= 24, [(t.reason, round(t.slip, 4)) for t in trials]


def test_grasps_follow_the_object_and_naive_ik_is_no_better(panda):
    """Grasps found on one placement are reached on another placement of the same door (object frame)."""
    with World.from_domain("door", seed=0) as world:
        search = find_grasps(world, PlanningScene(panda, world.scene), "door1")
        grasps = [search.grasps[r.index] for r in search.reachable[:8]]
    with World.from_domain("door", seed=3) as moved:
        scene = PlanningScene(panda, moved.scene)
        X_WO = moved.link_pose("cabinet1", "door1_handle")
        assert not X_WO.isApprox(search.X_WO, 1e-3)
        ranked = reachable_grasps(scene, grasps, X_WO).reachable
        naive = reachable_grasps(scene, grasps, X_WO, ReachConfig(rank=False)).reachable
    assert len(ranked) >= 4
    for r in ranked:
        assert panda.forward_kinematics(r.ik.q).isApprox(X_WO * grasps[r.index].X_OG, 1e-4)
    best_naive = {r.index: r.score for r in naive}
    assert all(r.score >= best_naive[r.index] - 1e-12 for r in ranked if r.index in best_naive)


def test_the_grasps_a_skill_trains_from_are_reachable_where_the_executor_ranks_them(panda):
    """Training starts (learning.grasps.start_grasp) and the head let the hand touch the handle it grasps;
    the executor's ranking of a skill's own grasps must too, or a grasp the skill trained from is refused
    as colliding: close_door's grasps from above (pitch 1.5), the door at its stop, the only ones left."""
    scene = load_domain("kitchen").sample_scene(6)
    cabinet, door = scene.part("door1")
    q = {door.joint: door.open}
    ps = PlanningScene(panda, scene, joint_positions={"cabinet1": q})
    X_WH = cabinet.link_poses(q)[door.handle_link]
    pitches = (0.0, 0.3, 1.5)
    grasps = object_grasps(cabinet.articulation.link(door.handle_link), pitches)
    allowed = frozenset({f"cabinet1/{door.handle_link}"})
    starts = {i for i in range(len(grasps)) if start_grasp(ps, PlannerProfile(), X_WH, allowed, True, i, pitches)}
    ranked = {r.index for r in reachable_grasps(ps, grasps, X_WH, allowed=allowed).reachable}
    assert starts and starts <= ranked, (starts, ranked)
    assert not starts & {r.index for r in reachable_grasps(ps, grasps, X_WH).reachable}  # the handle touched


@pytest.mark.slow
@pytest.mark.parametrize("seed", [9, 14])
def test_close_doors_candidates_reach_a_door_swung_wide_away_from_the_arm(panda, seed):
    """kitchen_open seeds 9 and 14 (door at 99-100 deg, the cabinet far right): every level, pitched and
    from-above grasp fails (grasp IK, the hand in the door, a pre-grasp out of reach), so close_door's
    definition meets the bar from below too (pitch -0.9); one of its candidates is a training start there
    and has a head from home on the start's IK branch, as the executor plans it."""
    from cip_tamp.learning.tasks import resolve_task
    from cip_tamp.motion.approach import plan_head

    scene = load_domain("kitchen_open").sample_scene(seed)
    cabinet, door = scene.part("door1")
    q = {door.joint: scene.initial_positions()["door1"], "drawer1_slide": 0.0}  # after close_drawer
    ps = PlanningScene(panda, scene, joint_positions={"cabinet1": q})
    X_WH = cabinet.link_poses(q)[door.handle_link]
    pitches, profile = resolve_task("", "kitchen", "close_door").grasp_pitches, PlannerProfile()
    allowed = frozenset({f"cabinet1/{door.handle_link}"})
    arms = len(object_grasps(cabinet.articulation.link(door.handle_link), pitches))
    starts = [s for s in (start_grasp(ps, profile, X_WH, allowed, False, i, pitches) for i in range(arms)) if s]
    assert starts, f"no training start among close_door's {arms} candidates (pitches {pitches})"
    start = starts[0]
    head = plan_head(ps, np.asarray(panda.spec.home, dtype=float), start.X_WG, profile, allowed, q_grasp=start.q)
    assert head.X_WG.isApprox(start.X_WG, 1e-9)


def test_ucb_finds_the_best_arm_of_a_synthetic_bandit():
    rng = np.random.default_rng(0)
    p = np.array([0.2, 0.45, 0.8, 0.55, 0.3])
    bandit = UCB(len(p))
    assert bandit.select() == 0 and np.isinf(bandit.scores()).all()
    for _ in range(2000):
        arm = bandit.select()
        bandit.update(arm, bool(rng.random() < p[arm]))
    assert bandit.best() == 2 and np.argmax(bandit.tries) == 2
    assert bandit.tries[2] > 0.6 * bandit.tries.sum()


def _synthetic_grasps(rng: np.random.Generator, n: int) -> tuple[np.ndarray, np.ndarray]:
    """Features like the handles' (O: bar along z, surface at +x); success needs a centred depth and an
    approach within 30° of +x -- a step and a bump, neither of them in the classifier's model family."""
    tilt = rng.uniform(0.0, np.radians(50.0), n)
    turn = rng.uniform(0.0, 2 * np.pi, n)
    approach = np.column_stack([np.cos(tilt), np.sin(tilt) * np.cos(turn), np.sin(tilt) * np.sin(turn)])
    closing = np.column_stack([np.zeros(n), np.ones(n), np.zeros(n)]) + rng.normal(0, 0.1, (n, 3))
    position = rng.uniform([-0.02, -0.005, -0.05], [0.02, 0.005, 0.05], (n, 3))
    width = rng.uniform(0.018, 0.04, (n, 1))
    X = np.column_stack([position, approach, closing, width])
    p = 0.95 * np.exp(-(position[:, 0] / 0.008) ** 2) * (tilt < np.radians(30.0)) + 0.02
    return X, p


def _auc(score: np.ndarray, label: np.ndarray) -> float:
    ranks = np.argsort(np.argsort(score)) + 1
    pos = label.astype(bool)
    return float((ranks[pos].sum() - pos.sum() * (pos.sum() + 1) / 2) / (pos.sum() * (~pos).sum()))


def test_classifier_ranks_and_is_calibrated_on_held_out_grasps():
    rng = np.random.default_rng(1)
    X, p = _synthetic_grasps(rng, 400)
    y = rng.random(len(p)) < p
    Xt, pt = _synthetic_grasps(rng, 4000)
    yt = rng.random(len(pt)) < pt
    clf = GraspClassifier().fit(X, y)
    q = clf.probabilities(Xt)
    assert _auc(q, yt) > 0.8
    bins = np.minimum((q * 10).astype(int), 9)
    ece = sum(abs(q[bins == b].mean() - yt[bins == b].mean()) * (bins == b).mean() for b in range(10) if (bins == b).any())
    assert ece < 0.1
    assert GraspClassifier().probabilities(Xt[:3]).tolist() == [0.5] * 3  # untrained: the prior
    assert GraspClassifier.from_dict(clf.to_dict()).probabilities(Xt[:50]) == pytest.approx(q[:50])


def _grasp(x: float) -> ObjectGrasp:
    return ObjectGrasp(pin.SE3(pin.utils.rpyToMatrix(0.0, np.pi / 2, 0.0), np.array([x, 0.0, 0.01])), 0.02)


def test_initiation_set_learns_saves_in_the_skill_and_ignores_evaluation(tmp_path):
    iset = GraspInitiationSet([_grasp(x) for x in np.linspace(-0.02, 0.02, 5)])
    ok, bad = Verdict(Reason.SUCCESS, 40, "open"), Verdict(Reason.CONTACT_LOST, 12, "no contact for 10 steps")
    for _ in range(6):
        for i in range(5):
            iset.record(i, ok if i == 2 else bad)
    before = iset.to_dict()
    iset.record(0, ok, evaluation=True)
    assert iset.to_dict() == before  # evaluation runs do not update I
    assert iset.select(range(5), evaluation=True) == 2 and iset.ranked([0, 2, 4])[0] == 2
    assert iset.outcomes[0].reason == "contact_lost" and iset.outcomes[0].detail.startswith("no contact")
    path = tmp_path / "open_door"
    save_skill(path, open_door(), None, iset.to_dict())
    loaded = GraspInitiationSet.from_dict(load_skill(path).initiation_data)
    assert loaded.to_dict() == json.loads(json.dumps(before))
    assert loaded.grasp_probabilities() == pytest.approx(iset.grasp_probabilities())
    assert loaded.bandit.tries.tolist() == iset.bandit.tries.tolist()


@pytest.mark.parametrize("change, field", [
    ({"format": 2}, "format"),
    ({"features": ["x"]}, "features"),
    ({"grasps": []}, "grasps"),
    ({"outcomes": [{"grasp": 7, "success": True, "reason": "success"}]}, "outcomes[0].grasp"),
    ({"outcomes": [{"grasp": 0}]}, "outcomes[0]"),
    ({"c": -1}, "c"),
])
def test_bad_initiation_data_is_refused_in_one_line(change, field):
    data = {**GraspInitiationSet([_grasp(0.0)]).to_dict(), **change}
    with pytest.raises(InitiationDataError) as err:
        GraspInitiationSet.from_dict(data)
    assert f"'{field}'" in str(err.value) and "\n" not in str(err.value)
    assert FEATURES[0] == "x"


def test_grasps_command_writes_a_picture(tmp_path, capsys):
    from cip_tamp.cli.main import main

    out = tmp_path / "lever.png"
    assert main(["grasps", "--domain", "lever", "--trials", "4", "--out", str(out)]) == 0
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert "reachable grasps of" in capsys.readouterr().out
