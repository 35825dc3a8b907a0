"""Tasks (what to open) and ablations (how much of the CIP machinery helps), as frozen specs.

Why data, not subclasses: the paper's seven ablations differ only in a handful of switches (start at
home or at a grasp, naive or manipulability-ranked IK, σ on or off, UCB over grasps, demonstrations),
so one environment class reads them from :class:`Ablation` and every (task, ablation) pair is an env id.
The success threshold is the domain's own ``open`` predicate (``domains/<d>/predicates.yaml``), so a
skill that succeeds also makes the planner's effect ``(open ?o)`` true.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cache
from typing import Literal

from cip_tamp.errors import UnknownNameError
from cip_tamp.scene.planning_domain import load_planning_domain
from cip_tamp.schema import require

BLOCKERS_OPEN = "(forall (?b - door) (imply (blocks ?b ?o) (open ?b)))"


@dataclass(frozen=True)
class Task:
    """One contact skill to learn: open ``part`` of ``domain``; ``horizon`` in 20 Hz control steps."""

    name: str
    domain: str
    part: str
    skill: str  # skill name in the library (PDDL action name)
    object_type: str
    precondition: tuple[str, ...] = ("(not (open ?o))",)
    horizon: int = 100
    preset_open: tuple[str, ...] = ()  # parts set open at reset (the skill's precondition, e.g. the door)
    grasp_pitches: tuple[float, ...] = (0.0,)  # rad along the bar, see learning.grasps.candidate_params

    def __post_init__(self) -> None:
        require(self.horizon >= 10, "horizon", "expected at least 10 control steps")

    @property
    def success_fraction(self) -> float:
        """β: the fraction of joint travel at which the domain grounds ``(open ?o)``."""
        return open_fraction(self.domain)


@cache
def open_fraction(domain: str) -> float:
    """The fraction of travel at which ``domain`` grounds ``(open ?o)``, read by the planner's own loader."""
    planning = load_planning_domain(domain)
    test = planning.tests.get("open")
    where = f"{planning.source}/predicates.yaml"
    require(test is not None and test.joint is not None and test.joint.at_least is not None, "open",
            f"{where}: a learned skill's β needs 'open: {{joint: {{at_least: ...}}}}'")
    return float(test.joint.at_least)


Start = Literal["home", "grasp"]


@dataclass(frozen=True)
class Ablation:
    """The paper's ablation switches (Fig. 3): each adds one component to the previous."""

    name: str
    start: Start  # home: learn reaching and grasping too; grasp: the head brings the hand to a grasp
    ranked_ik: bool = False  # manipulability × joint-limit ranking of IK solutions (MV)
    safety: bool = False  # the safety envelope σ
    ucb: bool = False  # UCB over grasp candidates (initiation set) instead of uniform choice
    demos: int = 0  # scripted-expert demonstrations for BC + Q-filter

    def __post_init__(self) -> None:
        require(self.demos >= 0, "demos", "expected a non-negative number of demonstrations")
        require(self.start == "grasp" or not (self.ranked_ik or self.ucb), "start",
                "IK ranking and UCB need a grasp start")


# Door and drawer handles are met from 0.3 rad above as well as level: for the Panda's wrist a hand
# pointing forward and down is far from its joint limits where a level one is near them (the expert
# opens the paper door from the best pitched grasp in 10 of 10 scenes, the raised drawer in 8 of 8).
TASKS: dict[str, Task] = {t.name: t for t in (
    Task("door", "door", "door1", "open_door", "door", grasp_pitches=(0.0, 0.3)),
    Task("drawer", "drawer", "drawer1", "open_drawer", "drawer", grasp_pitches=(0.0, 0.3)),
    Task("slide", "slide", "slide1", "push_slide", "slide"),
    Task("lever", "lever", "lever1", "pull_lever", "lever"),
    Task("open_door", "kitchen", "door1", "open_door", "door", grasp_pitches=(0.0, 0.3)),
    Task("open_drawer", "kitchen", "drawer1", "open_drawer", "drawer", ("(not (open ?o))", BLOCKERS_OPEN),
         preset_open=("door1",), grasp_pitches=(0.0, 0.3)),
)}

ABLATIONS: dict[str, Ablation] = {a.name: a for a in (
    Ablation("e2e", "home"),
    Ablation("head", "grasp"),
    Ablation("safety", "grasp", safety=True),
    Ablation("mv", "grasp", ranked_ik=True, safety=True),
    Ablation("cip", "grasp", ranked_ik=True, safety=True, ucb=True),
    Ablation("cip_bc", "grasp", ranked_ik=True, safety=True, ucb=True, demos=10),
    Ablation("e2e_bc", "home", demos=10),
)}


def task(name: str) -> Task:
    if name not in TASKS:
        raise UnknownNameError("task", name, list(TASKS))
    return TASKS[name]


def ablation(name: str) -> Ablation:
    if name not in ABLATIONS:
        raise UnknownNameError("ablation", name, list(ABLATIONS))
    return ABLATIONS[name]
