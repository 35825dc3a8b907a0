"""What a run reports as an unexpected contact: an arm contact outside an approach or a skill's own contact
(issue #28's definition; cip_tamp/tamp/contacts.py)."""

from __future__ import annotations

from cip_tamp.control import ExecutionReport
from cip_tamp.scene import load_planning_domain
from cip_tamp.tamp.contacts import unexpected_touches
from cip_tamp.tamp.executor import Executor
from cip_tamp.tamp.goals import parse_goal
from cip_tamp.tamp.library import SkillLibrary
from cip_tamp.world import World

RELEASED = frozenset({"cabinet1/drawer1", "cabinet1/drawer1_handle"})  # the drawer skill just let go


def _report(phase: str, *touches: tuple[str, str, str]) -> ExecutionReport:
    return ExecutionReport(phase, 1.0, 0.0, 0.0, frozenset(touches))


def test_a_transit_reports_every_touch():
    reports = [_report("transit", ("panda_leftfinger", "cabinet1", "drawer1_handle"))]
    assert unexpected_touches(reports, RELEASED) == [
        "transit: panda_leftfinger touched cabinet1/drawer1_handle"]


def test_an_approach_and_the_release_are_the_skills_own_contact():
    reports = [_report("approach", ("panda_leftfinger", "cabinet1", "drawer1_handle")),
               _report("open", ("panda_hand", "cabinet1", "drawer1"), ("panda_link6", "cabinet1", "door1"))]
    assert unexpected_touches(reports, RELEASED) == []


def test_leaving_the_released_part_is_expected_touching_another_is_not():
    """Kitchen scene 0: after the drawer the arm, freed from where π left it, brushed the opened door; only
    transits counted, so the run reported nothing."""
    reports = [_report("retreat", ("panda_rightfinger", "cabinet1", "drawer1_handle")),
               _report("recover", ("panda_rightfinger", "cabinet1", "drawer1"),
                       ("panda_link7", "cabinet1", "door1"))]
    assert unexpected_touches(reports, RELEASED) == ["recover: panda_link7 touched cabinet1/door1"]
    assert unexpected_touches(reports, frozenset()) == [
        "retreat: panda_rightfinger touched cabinet1/drawer1_handle",
        "recover: panda_link7 touched cabinet1/door1", "recover: panda_rightfinger touched cabinet1/drawer1"]


def test_a_run_reports_a_recovery_that_touches_the_cabinet():
    """The executor's own record: a recovery (the arm freed where no retreat was planned) touching the door
    before any part was held is reported in the run (only transits were)."""
    touch = _report("recover", ("panda_link7", "cabinet1", "door1"))
    with World.from_domain("kitchen", seed=0) as world:
        executor = Executor(world, SkillLibrary(), load_planning_domain("kitchen"))
        go_home = executor._go_home

        def touching_go_home(seed: int = 0) -> bool:
            executor._record([touch, _report("approach", ("panda_hand", "cabinet1", "door1_handle"))])
            return go_home(seed)

        executor._go_home = touching_go_home
        report = executor.run("(closed door1)", parse_goal("(closed door1)"))
    assert report.success and report.unexpected_contacts == ["recover: panda_link7 touched cabinet1/door1"]
