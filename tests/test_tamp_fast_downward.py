"""Fast Downward run as a program (``cip_tamp/tamp/fast_downward.py``): the answers unified-planning's
engines gave -- plans, proofs that the goal is unreachable, timeouts, unsupported problems -- with the
same messages, names mapped back however PDDL spells them, and no files left behind."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest
from skill_fixtures import write_kitchen_skills

from cip_tamp.tamp import (
    ArticulatedObject,
    PlanningError,
    SkillLibrary,
    TaskPlannerProfile,
    UnreachableGoalError,
    WorldSnapshot,
    ground,
    load_planning_domain,
    parse_goal,
    plan_task,
)
from cip_tamp.tamp.checks import contradicts_itself

ROOT = Path(__file__).resolve().parents[1]
ENGINES = ("fast-downward", "fast-downward-opt")


@pytest.fixture(scope="module")
def skills(tmp_path_factory):
    return write_kitchen_skills(tmp_path_factory.mktemp("lib"))


@pytest.fixture(scope="module")
def kitchen():
    return load_planning_domain("kitchen")


def _kitchen(door: str = "door1", drawer: str = "drawer1", **more: str) -> WorldSnapshot:
    objects = {door: ArticulatedObject("door", 0.0, 0.0, 1.5), drawer: ArticulatedObject("drawer", 0.0, 0.0, 0.25),
               **{name: ArticulatedObject(kind, 0.0, 0.0, 1.0) for name, kind in more.items()}}
    return WorldSnapshot(objects, (("blocks", door, drawer),))


def _plan(kitchen, skills, goal: str, engine: str, world: WorldSnapshot | None = None):
    return plan_task(kitchen, SkillLibrary.load(skills), world or _kitchen(), parse_goal(goal),
                     TaskPlannerProfile((engine,)))


@pytest.mark.parametrize(("engine", "goal", "steps"), [
    ("fast-downward", "(open drawer1)", ["open_door door1", "open_drawer drawer1"]),
    ("fast-downward-opt", "(open door1)", ["open_door door1"]),  # without the goal action it adds
])
def test_each_engine_plans(kitchen, skills, engine, goal, steps):
    plan = _plan(kitchen, skills, goal, engine)
    assert plan.engine == engine and [str(s) for s in plan.steps] == steps


@pytest.mark.parametrize("engine", ENGINES)
def test_a_proof_of_unreachability_is_reported_as_before(kitchen, skills, engine):
    with pytest.raises(UnreachableGoalError) as err:
        _plan(kitchen, skills, "(and (open door1) (closed door1))", engine)
    assert str(err.value) == ("no skill sequence reaches the goal: every goal fact is reachable on its own, but the "
                              f"planner proved they cannot all hold together ({engine}: UNSOLVABLE_PROVEN)")


@pytest.mark.parametrize("goal", ["(forall (?d - drawer) (open ?d))", "(open drawer1)"])
def test_the_optimal_engine_still_refuses_what_needs_axioms(kitchen, skills, goal):
    """LM-cut has no axioms; a quantified goal or precondition (open_drawer's "every blocking door is
    open") needs them: Fast Downward's exit code 34, as up_fast_downward's engine reported it."""
    with pytest.raises(PlanningError, match=r"^no plan found; fast-downward-opt: UNSUPPORTED_PROBLEM$"):
        _plan(kitchen, skills, goal, "fast-downward-opt")


def test_names_that_are_not_pddl_names_are_mapped_back(kitchen, skills):
    """'Door.1' is written door_1, 'door_1' then door_1_, and 'and' (a keyword) and_."""
    world = _kitchen(door="Door.1", drawer="and", door_1="door")
    plan = _plan(kitchen, skills, "(open and)", "fast-downward", world)
    assert [str(s) for s in plan.steps] == ["open_door Door.1", "open_drawer and"]
    assert plan.steps[1].binding == {"o": "and"}


@pytest.mark.parametrize(("engines", "stderr"), [
    ("[fast-downward]", "cip-tamp plan: error: no plan found; fast-downward: TIMEOUT\n"),
    ("[fast-downward, pyperplan]", "# 2 step(s); pyperplan"),
])
def test_a_timeout_is_named_or_hands_over_and_leaves_no_files(tmp_path, skills, engines, stderr):
    (tmp_path / "task.yaml").write_text(f"engines: {engines}\ntimeout_s: 0.001\n")
    temp = tmp_path / "tmp"
    temp.mkdir()
    env = {**os.environ, "TMPDIR": str(temp), "PYTHONPATH": os.pathsep.join([str(ROOT), os.environ.get("PYTHONPATH", "")])}
    done = subprocess.run([sys.executable, "-m", "cip_tamp.cli.main", "plan", "--domain", "kitchen", "--goal",
                           "(open drawer1)", "--no-default-skills", "--skills", str(skills),
                           "--profile", str(tmp_path / "task.yaml")],
                          check=False, capture_output=True, text=True, env=env, cwd=tmp_path, timeout=120)
    assert done.stderr.startswith(stderr), done.stderr
    assert done.returncode == (2 if "error" in stderr else 0)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["task.yaml", "tmp"] and list(temp.iterdir()) == []


@pytest.mark.parametrize(("goal", "false"), [
    ("(and (open drawer1) (not (open drawer1)))", True),
    ("(and (open drawer1) (and (closed door1) (not (open drawer1))))", True),
    ("(and (not (not (not (open drawer1)))) (open drawer1))", True),
    ("(and (forall (?d - drawer) (open ?d)) (not (forall (?d - drawer) (open ?d))))", True),
    ("(not (or (open door1) (not (open door1))))", True),
    ("(and (or) (open door1))", True),
    ("(imply (and) (or))", True),
    ("(forall (?d - drawer) (or))", True),
    ("(and (open drawer1) (open door1))", False),
    ("(and (open drawer1) (or (open door1) (not (open drawer1))))", False),
    ("(imply (open door1) (open door1))", False),
])
def test_the_contradiction_check_agrees_with_unified_plannings_simplifier(kitchen, goal, false):
    """What the planner refused before any engine ran (UP's simplifier) is what it refuses now."""
    from unified_planning.io import PDDLReader
    from unified_planning.shortcuts import And

    from cip_tamp.tamp.pddl_task import write_task

    task = write_task(kitchen, [], ground(kitchen, _kitchen()), parse_goal(goal))
    problem = PDDLReader().parse_problem_string(task.domain, task.problem)
    assert problem.environment.simplifier.simplify(And(problem.goals)).is_false() is false
    assert contradicts_itself(parse_goal(goal)) is false
