"""Planning: domains, grounding from the world, Fast Downward / pyperplan plans, every bad-input error."""

from __future__ import annotations

import math
from pathlib import Path

import pytest
from skill_fixtures import open_door, open_drawer, spec, write_kitchen_skills

from cip_tamp.cip import Skill
from cip_tamp.errors import CipTampError, ConfigError, UnknownNameError
from cip_tamp.scene.domain import load_domain
from cip_tamp.scene.planning_domain import PlanningDomainError, available_planning_domains
from cip_tamp.tamp import (
    ArticulatedObject,
    GoalError,
    MissingSkillError,
    SkillLibrary,
    TaskPlannerProfile,
    UnreachableGoalError,
    WorldSnapshot,
    ground,
    load_planning_domain,
    load_task_profile,
    parse_goal,
    plan_task,
    read_problem_file,
)
from cip_tamp.tamp.checks import TypeMismatchError
from cip_tamp.tamp.grounding import GroundingError, holds
from cip_tamp.tamp.pddl_task import write_task
from cip_tamp.tamp.scene_view import SceneView

DOOR_OPEN = math.radians(105)


@pytest.fixture(scope="module")
def library(tmp_path_factory):
    return SkillLibrary.load(write_kitchen_skills(tmp_path_factory.mktemp("skills")))


def world(door: float = 0.0, drawer: float = 0.0) -> WorldSnapshot:
    """The kitchen at door angle ``door`` (rad) and drawer extension ``drawer`` (m)."""
    return WorldSnapshot({"door1": ArticulatedObject("door", door, 0.0, DOOR_OPEN),
                          "drawer1": ArticulatedObject("drawer", drawer, 0.0, 0.25)},
                         (("blocks", "door1", "drawer1"),))


def steps(plan) -> list[str]:
    return [str(s) for s in plan.steps]


def test_every_domain_loads():
    families = ["kitchen_mirrored", "kitchen_resized", "kitchen_side_by_side", "kitchen_stacked", "kitchen_three",
                "kitchen_two_right", "kitchen_wide"]  # the composition families (tests/test_families.py)
    training = ["kitchen_left", "kitchen_train", "kitchen_train_wide"]  # the part frame's (docs/learning.md)
    closing = ["kitchen_open", "kitchen_open_varied"]  # start open (docs/skills.md, "Measured")
    assert available_planning_domains() == sorted(["door", "drawer", "kitchen", *closing, "lever", "slide",
                                                   *families, *training])
    for name in available_planning_domains():
        domain = load_planning_domain(name)
        assert set(domain.tests) == set(domain.predicates) and domain.types["articulated"] == "object"


def test_grounding_uses_the_declared_tests(kitchen_domain):
    assert ground(kitchen_domain, world()).facts == {("closed", "door1"), ("closed", "drawer1"), ("blocks", "door1", "drawer1")}
    ajar = ground(kitchen_domain, world(door=0.5 * DOOR_OPEN)).facts
    assert ("open", "door1") not in ajar and ("closed", "door1") not in ajar
    assert ground(kitchen_domain, world(door=0.9 * DOOR_OPEN)).holds("open", "door1")


def test_grounding_from_the_scene_and_the_pybullet_world(kitchen_domain):
    from cip_tamp.world.world import World

    domain = load_domain("kitchen")
    view = SceneView(domain, domain.sample_scene(0))
    assert ground(kitchen_domain, view).facts == ground(kitchen_domain, world()).facts
    with World.from_domain("kitchen", seed=0) as sim:
        sim.object("cabinet1").set_joint(sim.scene.part("door1")[1].joint, 0.9 * DOOR_OPEN)
        assert ground(kitchen_domain, SceneView.from_world(sim)).holds("open", "door1")


@pytest.mark.parametrize("engine", ["fast-downward", "pyperplan"])
def test_kitchen_plan_door_then_drawer(kitchen_domain, library, engine):
    plan = plan_task(kitchen_domain, library, world(), parse_goal("(open drawer1)"),
                     TaskPlannerProfile((engine,)))
    assert plan.engine == engine and steps(plan) == ["open_door door1", "open_drawer drawer1"]
    assert plan.steps[1].binding == {"o": "drawer1"}


def test_kitchen_plan_with_the_door_already_open(kitchen_domain, library):
    plan = plan_task(kitchen_domain, library, world(door=DOOR_OPEN), parse_goal("(open drawer1)"))
    assert steps(plan) == ["open_drawer drawer1"]


def test_goal_that_already_holds_gives_an_empty_plan(kitchen_domain, library):
    assert steps(plan_task(kitchen_domain, library, world(drawer=0.25),
                           parse_goal("(and (open drawer1))"))) == []


def test_quantified_goal_over_a_generated_scene(kitchen_domain, library):
    objects = {f"door{i}": ArticulatedObject("door", 0.0, 0.0, DOOR_OPEN) for i in range(2)}
    objects |= {f"drawer{i}": ArticulatedObject("drawer", 0.0, 0.0, 0.25) for i in range(4)}
    relations = tuple(("blocks", f"door{i // 2}", f"drawer{i}") for i in range(4))
    plan = plan_task(kitchen_domain, library, WorldSnapshot(objects, relations),
                     parse_goal("(and (open drawer3) (forall (?d - drawer) (imply (blocks door0 ?d) (open ?d))))"))
    done = steps(plan)
    assert sorted(done) == ["open_door door0", "open_door door1", "open_drawer drawer0", "open_drawer drawer1",
                            "open_drawer drawer3"]
    assert done.index("open_door door1") < done.index("open_drawer drawer3")


@pytest.mark.parametrize("variable", ["?x - articulated", "?x - object", "?x"])
def test_quantifiers_range_over_the_objects_of_every_subtype(kitchen_domain, variable):
    """``articulated`` covers doors and drawers (and ``object`` everything), as the planner reads it:
    the executor's final goal check must not call a goal reached that is not."""
    some_open = parse_goal(f"(exists ({variable}) (open ?x))")
    all_open = parse_goal(f"(forall ({variable}) (open ?x))")
    nothing_open, door_open = ground(kitchen_domain, world()), ground(kitchen_domain, world(door=DOOR_OPEN))
    assert not holds(some_open, nothing_open) and holds(some_open, door_open)
    assert not holds(all_open, nothing_open) and not holds(all_open, door_open)
    assert holds(all_open, ground(kitchen_domain, world(door=DOOR_OPEN, drawer=0.25)))
    assert holds(parse_goal(f"(exists ({variable}) (and (open ?x) (not (open drawer1))))"), door_open)


def test_build_problem_is_inspectable(kitchen_domain, library):
    """The task the engines solve is plain PDDL text, which unified-planning (or a person) reads back."""
    from unified_planning.io import PDDLReader

    task = write_task(kitchen_domain, library, ground(kitchen_domain, world()), parse_goal("(open drawer1)"))
    problem = PDDLReader().parse_problem_string(task.domain, task.problem)
    assert sorted(a.name for a in problem.actions) == ["open_door", "open_drawer"]
    assert {str(o) for o in problem.all_objects} == {"door1", "drawer1"}


# --- bad input: one line each ----------------------------------------------------------------------


@pytest.mark.parametrize(("goal", "where"), [
    ("(open drawer1", "column 1 .* never closed"),
    ("(open drawer1))", "column 15 .* unexpected '\\)'"),
    ("open drawer1", "column 1 .*expected '\\('"),
    ("(not (open drawer1) (open door1))", "'not' takes one argument"),
    ("", "empty"),
])
def test_malformed_goal_says_where(goal, where):
    with pytest.raises(GoalError, match=where) as err:
        parse_goal(goal)
    assert "\n" not in str(err.value)


@pytest.mark.parametrize("text", ["(and (open drawer1) (not (open door1)))",
                                  "(forall (?b - door) (imply (blocks ?b drawer1) (open ?b)))",
                                  "(or (open door1) (exists (?d - drawer) (open ?d)))"])
def test_a_goal_prints_back_as_the_pddl_it_was_read_from(text):
    assert str(parse_goal(text)) == text


def test_unknown_predicate_and_object_list_the_known_ones(kitchen_domain, library):
    with pytest.raises(UnknownNameError, match=r"unknown predicate 'opened'; known: ajar, blocks, closed, obstructs, open\. "
                                               r"Did you mean 'open'"):
        plan_task(kitchen_domain, library, world(), parse_goal("(opened drawer1)"))
    with pytest.raises(UnknownNameError, match=r"unknown object in goal 'drawer2'; known: door1, drawer1"):
        plan_task(kitchen_domain, library, world(), parse_goal("(and (open door1) (open drawer2))"))
    with pytest.raises(TypeMismatchError, match="'drawer1' is a drawer, but \\?d of 'blocks' must be a door"):
        plan_task(kitchen_domain, library, world(), parse_goal("(blocks drawer1 door1)"))


def test_unreachable_goal_names_the_facts(kitchen_domain):
    stuck_door = spec("open_door", "door", ("(open ?o)",))  # needs its own effect: never applies
    drawer_only = SkillLibrary([Skill(open_drawer()), Skill(stuck_door)])
    with pytest.raises(UnreachableGoalError, match=r"unreachable goal fact\(s\) \(open drawer1\) ") as err:
        plan_task(kitchen_domain, drawer_only, world(), parse_goal("(and (open drawer1) (closed door1))"))
    assert err.value.facts == ["(open drawer1)"]
    with pytest.raises(UnreachableGoalError, match=r"\(not \(blocks door1 drawer1\)\)"):
        plan_task(kitchen_domain, drawer_only, world(), parse_goal("(not (blocks door1 drawer1))"))


def test_a_self_contradicting_goal_is_named_not_handed_to_the_engines(kitchen_domain, library):
    with pytest.raises(UnreachableGoalError, match=r"the goal \(and \(open drawer1\) \(not \(open drawer1\)\)\) contradicts itself .*drop one of") as err:
        plan_task(kitchen_domain, library, world(), parse_goal("(and (open drawer1) (not (open drawer1)))"))
    assert "\n" not in str(err.value)


def test_missing_skill(kitchen_domain):
    with pytest.raises(MissingSkillError, match="none of the skills for domain 'kitchen' \\(open_door\\) adds "
                                                "\\(open drawer1\\)"):
        plan_task(kitchen_domain, SkillLibrary([Skill(open_door())]),
                  world(), parse_goal("(open drawer1)"))
    with pytest.raises(MissingSkillError, match="\\(none registered\\) adds \\(open door1\\)"):
        plan_task(kitchen_domain, SkillLibrary(), world(), parse_goal("(open door1)"))


def test_a_skill_with_an_unknown_predicate_is_refused(kitchen_domain, library):
    bad = Skill(spec("open_door", "door", ("(not (opn ?o))",)))
    with pytest.raises(UnknownNameError, match="unknown predicate 'opn'"):
        plan_task(kitchen_domain, SkillLibrary([bad]), world(), parse_goal("(open door1)"))


def test_world_that_does_not_fit_the_domain(kitchen_domain, library):
    odd = WorldSnapshot({"tap1": ArticulatedObject("tap", 0.0, 0.0, 1.0)})
    with pytest.raises(GroundingError, match="type 'tap', which domain 'kitchen' does not declare"):
        plan_task(kitchen_domain, library, odd, parse_goal("(open tap1)"))


def test_problem_file(tmp_path):
    good = tmp_path / "p.pddl"
    good.write_text("(define (problem p) (:domain kitchen)\n  (:goal (and (open drawer1))))")
    domain, goal = read_problem_file(good)
    assert domain == "kitchen" and str(goal.args[0]) == "(open drawer1)"
    bad = tmp_path / "bad.pddl"
    bad.write_text("(define (problem p) (:domain kitchen)\n (:init (open door1)) (:goal (open drawer1)))")
    with pytest.raises(GoalError, match="line 2, column 2 .*remove :init"):
        read_problem_file(bad)


@pytest.mark.parametrize(("pddl", "tests", "message"), [
    ("(define (domain d) (:types a - articulated) (:predicates (open ?o - a)))", "{}", "open.*missing; declare how"),
    ("(define (domain d) (:types a - articulated) (:predicates (near ?x ?y - a)))",
     "near: {joint: {at_least: 0.5}}", "near.*joint test needs a one-argument predicate"),
    ("(define (domain d) (:types a) (:predicates (open ?o - b)))", "open: {static: true}", "unknown type 'b"),
    ("(define (domain d) (:types a) (:action x))", "{}", "actions are compiled from the registered skills"),
    ("(define (domain d) (:types a) (:predicates (open ?o - a))", "{}", "never closed"),
])
def test_a_wrong_domain_folder_is_named(tmp_path, pddl, tests, message):
    (tmp_path / "domain.pddl").write_text(pddl)
    (tmp_path / "predicates.yaml").write_text(tests)
    with pytest.raises(CipTampError, match=message) as err:
        load_planning_domain(tmp_path)
    assert "\n" not in str(err.value)
    with pytest.raises(UnknownNameError, match="unknown domain 'kitchn'.*Did you mean 'kitchen'"):
        load_planning_domain("kitchn")


@pytest.mark.parametrize(("line", "cut", "where", "quoted"), [
    (8, "articulated)", "line 8, column 5", "(open ?o - articulated"),
    (12, "door))", "line 7, column 3", "(:predicates"),  # the ')' left closes (obstructs ...) only
    (6, "articulated)", "line 6, column 3", "(:types door drawer - articulated"),
])
def test_an_unclosed_form_in_a_domain_file_is_named_by_its_own_line(tmp_path, line, cut, where, quoted):
    """Not the '(define' on line 4 whatever ')' is missing, and not line 1 (a comment) quoted."""
    kitchen_folder = Path(__file__).parents[1] / "domains" / "kitchen"
    lines = (kitchen_folder / "domain.pddl").read_text().splitlines()
    lines[line - 1] = lines[line - 1].replace(cut, cut[:-1], 1)
    (tmp_path / "domain.pddl").write_text("\n".join(lines) + "\n")
    (tmp_path / "predicates.yaml").write_text((kitchen_folder / "predicates.yaml").read_text())
    with pytest.raises(PlanningDomainError) as err:
        load_planning_domain(tmp_path)
    message = str(err.value)
    assert f"malformed PDDL at {where} of '{quoted}" in message and message.endswith("this '(' is never closed")
    assert "Kitchen" not in message  # line 1, a comment
    assert "\n" not in message


def test_task_profile(tmp_path):
    assert load_task_profile().engines == ("fast-downward", "pyperplan")
    (tmp_path / "task.yaml").write_text("engines: [fast-downwards]\n")
    with pytest.raises(ConfigError, match=r"field 'engines\[0\]': expected one of"):
        load_task_profile(tmp_path / "task.yaml")


def test_falls_back_to_pyperplan_when_fast_downward_is_missing(kitchen_domain, library, monkeypatch):
    from cip_tamp.tamp import fast_downward

    def driver():
        raise fast_downward.FastDownwardMissing("the up_fast_downward package is not installed")

    monkeypatch.setattr(fast_downward, "driver", driver)
    plan = plan_task(kitchen_domain, library, world(), parse_goal("(open drawer1)"))
    assert plan.engine == "pyperplan" and steps(plan) == ["open_door door1", "open_drawer drawer1"]
