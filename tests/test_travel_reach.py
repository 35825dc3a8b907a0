"""The reach check before execution: a part the arm can grasp but not follow as far as β needs is
reported in one line, before any motion, instead of after every grasp's head, π and a replan."""

from __future__ import annotations

import json

import pytest
import yaml
from cli_fixtures import own_data_folder, run_cli

from cip_tamp.scene.conditions import JointFraction
from cip_tamp.tamp.travel_reach import target_fraction

# The kitchen's cabinet out on the robot's right, turned towards it (kitchen_two_right's outer one as it was):
# the closed door's handle is in reach, the door opened past 0.6 of its travel no longer is.
FAR_RIGHT = {"x": 0.60, "y": -0.60, "z": 0.32, "yaw_deg": -20.0}


def _far_right_kitchen(root) -> None:
    kitchen = root / "domains" / "kitchen"
    scene = yaml.safe_load((kitchen / "scene.yaml").read_text())
    scene["name"] = "kitchen_far_right"
    scene["objects"][0]["pose"] = dict(FAR_RIGHT)
    folder = root / "domains" / "kitchen_far_right"
    folder.mkdir()
    (folder / "scene.yaml").write_text(yaml.safe_dump(scene))
    for name in ("domain.pddl", "predicates.yaml"):
        (folder / name).symlink_to(kitchen / name)


@pytest.mark.slow
def test_a_door_the_arm_cannot_follow_open_fails_in_one_line_before_any_motion(tmp_path, monkeypatch, capsys):
    _far_right_kitchen(own_data_folder(tmp_path, monkeypatch))
    code, out, err = run_cli(capsys, "run", "--domain", "kitchen_far_right", "--goal", "(open drawer1)",
                           "--out", str(tmp_path / "run"))
    assert code == 1, err
    steps = [line for line in err.splitlines() if line.startswith("  open_")]
    assert steps == [steps[0]] and "open_door door1" in steps[0], err  # one step, untried
    assert "FAILED at initiation: part_unreachable  (0 grasps" in steps[0], err
    (verdict,) = [line for line in out.splitlines() if line.startswith("goal NOT reached")]
    assert verdict.endswith("open_door door1 failed at initiation: part_unreachable: the arm cannot follow "
                            "door1's handle to 0.80 of its travel with any of the skill's 12 grasps "
                            "(the furthest: 0.60)"), verdict
    saved = json.loads((tmp_path / "run" / "report.json").read_text())
    (step,) = saved["steps"]
    assert step["attempts"] == [] and step["planning_s"] < 3.0, step  # was 20 s and more of heads, π, a replan
    assert saved["sim_time_s"] < 0.1  # nothing moved


def test_the_nearest_fraction_beta_accepts():
    assert target_fraction(0.0, JointFraction(at_least=0.8)) == 0.8
    assert target_fraction(0.9, JointFraction(at_least=0.8)) == 0.9  # already open: no travel to check
    assert target_fraction(0.9, JointFraction(at_most=0.05)) == 0.05
    assert target_fraction(0.5, JointFraction(0.2, 0.3)) == 0.3


def _with_grasps(name: str):
    import dataclasses

    from cip_tamp.cip.initiation import GraspInitiationSet
    from cip_tamp.tamp import SkillLibrary

    skill = SkillLibrary.load().get(name)
    return dataclasses.replace(skill, initiation=GraspInitiationSet.from_dict(skill.initiation_data))


@pytest.mark.slow
@pytest.mark.parametrize("family", ["kitchen_two_right", "kitchen_stacked"])
def test_a_familys_parts_are_followed_as_far_as_beta_needs_by_the_shipped_skills(panda, family):
    """A family is a kitchen the arm can work: kitchen_two_right's outer door, turned 17-23 deg, was
    followed to 0.6 of its travel only by open_door's 12 grasps (each turned <= 0.4 rad about the bar)."""
    from cip_tamp.motion import PlanningScene, load_profile
    from cip_tamp.scene import load_domain
    from cip_tamp.tamp.travel_reach import first_gap

    door, drawer = _with_grasps("open_door"), _with_grasps("open_drawer")
    steps = [(door, "door1"), (drawer, "drawer1"), (door, "door2"), (drawer, "drawer2")]
    collision = load_profile("default").collision
    for seed in (0, 1, 2):
        scene = PlanningScene(panda, load_domain(family).sample_scene(seed), collision)
        assert first_gap(scene, steps) is None, (family, seed)
