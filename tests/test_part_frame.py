"""The part frame: the mirror maps, a part's frame and handedness, the 13-D action read in it, and the
observation of a left-hinged door as the mirror image of a right-hinged one's (docs/learning.md,
"The part frame")."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest

from cip_tamp.action_config import ActionConfig
from cip_tamp.cip.observation import (
    BASE_READING,
    JOINT_NAMES,
    OBSERVATION_NAMES,
    ObservationReading,
    observation_names,
    observed_part_frame,
    policy_observation,
)
from cip_tamp.control import decode_action, encode_action
from cip_tamp.errors import CipTampError
from cip_tamp.robot import RobotModel
from cip_tamp.robot.ik import solve_ik
from cip_tamp.scene.domain import load_domain
from cip_tamp.scene.part_frame import (
    MIRROR,
    PartFrame,
    mirror_axial,
    mirror_point,
    mirror_rotation,
    part_frame,
)
from cip_tamp.world import World

PART = ActionConfig(frame="part")
RNG = np.random.default_rng(0)


def test_the_mirror_maps_are_involutions_and_agree_with_each_other():
    for _ in range(20):
        p, w = RNG.normal(size=3), RNG.normal(size=3)
        R = pin.exp3(w)
        assert np.allclose(mirror_point(mirror_point(p)), p) and np.allclose(mirror_axial(mirror_axial(w)), w)
        assert np.allclose(mirror_rotation(mirror_rotation(R)), R)
        # a rotation about ω seen in the mirror is the rotation about the mirrored axial vector
        assert np.allclose(mirror_rotation(R), pin.exp3(mirror_axial(w)))
        assert np.isclose(np.linalg.det(mirror_rotation(R)), 1.0)
    assert np.allclose(mirror_point(np.array([1.0, 2.0, 3.0])), [1.0, -2.0, 3.0])


def _scene_pair(seed: int = 3):
    return load_domain("kitchen").sample_scene(seed), load_domain("kitchen_left").sample_scene(seed)


def test_a_left_hinged_door_has_handedness_minus_one_and_the_same_axes():
    right, left = _scene_pair()
    fr, fl = (part_frame(*s.part("door1")) for s in (right, left))
    assert (fr.handedness, fl.handedness) == (1, -1)
    assert part_frame(*right.part("drawer1")).handedness == 1
    assert np.allclose(fr.X_WP.rotation, fl.X_WP.rotation)
    obj, _ = right.part("door1")
    # x out of the door towards the robot (against the object's x, into the cabinet), z up, right-handed
    assert np.allclose(fr.X_WP.rotation[:, 0], -obj.X_WO.rotation[:, 0]) and np.isclose(fr.X_WP.rotation[2, 2], 1.0)
    assert np.isclose(np.linalg.det(fr.X_WP.rotation), 1.0) and np.isclose(np.linalg.det(fl.axes), -1.0)


def test_the_handle_of_a_left_door_swings_through_the_right_doors_path_in_the_part_frame():
    right, left = _scene_pair()
    frames = [part_frame(*s.part("door1")) for s in (right, left)]
    for angle in np.radians([0.0, 30.0, 80.0]):
        seen = []
        for scene, frame in zip((right, left), frames):
            obj, part = scene.part("door1")
            seen.append(frame.point(obj.link_poses({part.joint: angle})[part.handle_link].translation))
        assert np.allclose(seen[0], seen[1], atol=1e-9), angle


@pytest.mark.parametrize("handedness", [1, -1])
def test_an_action_in_the_part_frame_round_trips_and_moves_along_the_mirrored_axes(handedness):
    frame = PartFrame(pin.SE3(pin.exp3(np.array([0.1, -0.2, 2.5])), np.array([0.6, -0.1, 0.5])), handedness)
    X_WT = pin.SE3(pin.exp3(np.array([2.0, 0.3, -0.4])), np.array([0.4, 0.0, 0.6]))
    a = np.concatenate([RNG.uniform(-0.9, 0.9, 6), RNG.uniform(-1, 1, 6), [1.0]])
    target = decode_action(a, X_WT, PART, part_axes=frame.axes)
    dp = target.X_WD.translation - X_WT.translation
    assert np.allclose(frame.vector(dp), PART.max_translation * a[:3])
    w = pin.log3(target.X_WD.rotation @ X_WT.rotation.T)  # in the world; in the mirrored part frame:
    assert np.allclose(handedness * (frame.axes.T @ w), PART.max_rotation * a[3:6])
    kp, kr = target.kp, target.kr
    back = encode_action(X_WT, target.X_WD, kp, kr, 1.0, PART, part_axes=frame.axes)
    assert np.allclose(back, a)
    with pytest.raises(CipTampError, match="part's axes"):
        decode_action(a, X_WT, PART)


def test_the_same_action_on_a_left_and_a_right_door_moves_the_hand_in_mirror_image():
    right, left = _scene_pair()
    fr, fl = (part_frame(*s.part("door1")) for s in (right, left))
    obj, _ = right.part("door1")
    S = obj.X_WO.rotation @ MIRROR @ obj.X_WO.rotation.T  # the world mirror across the cabinet's mid-plane
    X_R = pin.SE3(pin.exp3(np.array([0.5, 1.2, 0.3])), fr.X_WP.translation + np.array([-0.05, 0.02, 0.0]))
    X_L = pin.SE3(S @ X_R.rotation @ S, fl.X_WP.translation + S @ (X_R.translation - fr.X_WP.translation))
    a = np.concatenate([RNG.uniform(-1, 1, 12), [1.0]])
    t_R, t_L = decode_action(a, X_R, PART, part_axes=fr.axes), decode_action(a, X_L, PART, part_axes=fl.axes)
    assert np.allclose(t_L.X_WD.translation - X_L.translation, S @ (t_R.X_WD.translation - X_R.translation))
    assert np.allclose(t_L.X_WD.rotation, S @ t_R.X_WD.rotation @ S)


def _mirrored_hand_observations(seed: int = 3) -> tuple[np.ndarray, np.ndarray]:
    """The part-frame observation of door1 in a kitchen with the hand near the open door's handle, and
    in the left-hinged kitchen of the same seed with the door as far open and the hand at the mirror pose."""
    observations = []
    X_R = None
    for domain in ("kitchen", "kitchen_left"):
        with World.from_domain(domain, seed=seed) as world:
            obj, part = world.scene.part("door1")
            world.set_object_joint("door1", np.radians(40.0))
            frame = observed_part_frame(world, "door1")
            handle = world.link_pose(obj.name, part.handle_link)
            if X_R is None:
                X_R = pin.SE3(handle.rotation @ pin.exp3(np.array([0.0, np.pi / 2, 0.0])),
                              handle.translation + handle.rotation @ np.array([-0.08, 0.0, 0.0]))
                X_W, frame_R = X_R, frame
            else:
                S = obj.X_WO.rotation @ MIRROR @ obj.X_WO.rotation.T
                X_W = pin.SE3(S @ X_R.rotation @ S, frame.X_WP.translation + S @ (X_R.translation - frame_R.X_WP.translation))
            q = solve_ik(RobotModel(world.robot.spec), X_W)[0].q
            world.set_arm_positions(q)
            observations.append(policy_observation(world, "door1", ObservationReading("part")))
    return observations[0], observations[1]


def test_the_mirrored_world_of_a_right_hinged_scene_gives_the_same_part_frame_observation():
    right, left = _mirrored_hand_observations()
    seen = [i for i, n in enumerate(OBSERVATION_NAMES) if n not in JOINT_NAMES]
    assert np.allclose(right[seen], left[seen], atol=2e-4), (right[seen] - left[seen]).round(4)
    assert not np.allclose(right[:7], left[:7], atol=1e-2)  # the arm's joints do not mirror


def test_an_observation_without_joints_keeps_the_other_entries_in_order():
    names = observation_names(joints=False)
    assert len(names) == len(OBSERVATION_NAMES) - 14 and not set(names) & set(JOINT_NAMES)
    full = np.arange(len(OBSERVATION_NAMES), dtype=float)
    assert np.array_equal(ObservationReading("part", names).select(full), full[14:])
    assert BASE_READING.select(full) is full
    with pytest.raises(CipTampError, match="order"):
        ObservationReading("part", tuple(reversed(names)))
    with pytest.raises(CipTampError, match="observation frame"):
        ObservationReading("hand")  # type: ignore[arg-type]


def test_a_saved_skill_records_its_frames_and_an_older_file_keeps_the_base_reading(tmp_path):
    from cip_tamp.cip import load_skill, read_spec
    from cip_tamp.cip.mlp_policy import Actor
    from cip_tamp.cip.observation import reading_of
    from cip_tamp.learning.skill_io import save_trained_skill
    from cip_tamp.learning.tasks import task

    reading = ObservationReading("part", observation_names(joints=False))
    actor = Actor(reading.dim, 13, (8,))
    save_trained_skill(tmp_path / "door", task("open_door"), "cip_bc", actor, (8,), {}, {}, PART, reading)
    spec = load_skill(tmp_path / "door").spec
    assert (spec.observation.frame, spec.observation.dim, spec.action.config.frame) == ("part", 21, "part")
    assert reading_of(spec.observation) == reading
    shipped = Path(__file__).resolve().parents[1] / "skills"
    for name in ("open_door", "open_drawer", "close_door", "close_drawer"):  # the kitchen's: part frame, no joints
        seen = read_spec(shipped / name).observation
        assert reading_of(seen) == ObservationReading("part", observation_names(joints=False)) and seen.dim == 21
    older = read_spec(shipped / "paper" / "open_drawer")
    assert older.observation.frame == "base" and reading_of(older.observation) is BASE_READING


def test_a_run_from_before_observation_frames_resumes_and_a_part_frame_run_does_not_pass_for_it():
    """Its ``run.json`` has no --observation-frame/--observation-joints: π saw all 35 entries in the base frame."""
    from cip_tamp.learning.run_record import option_differences
    from cip_tamp.learning.train_args import TrainArgs
    from cip_tamp.schema import to_dict

    new = ("observation_frame", "observation_joints")
    old = {k: v for k, v in to_dict(TrainArgs()).items() if k not in new}
    assert option_differences(old, to_dict(TrainArgs())) == []
    assert option_differences(old, to_dict(TrainArgs(observation_frame="part", observation_joints=False))) == [
        "--observation-frame base (given part)", "--observation-joints True (given False)"]
