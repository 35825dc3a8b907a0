"""Learnable skills as data: ``domains/<d>/skills.yaml`` (or a file the user names), checked against the
domain's scene and planning domain (``docs/skills.md`` describes the format).

Why in ``scene``: a definition is read by learning (what the env resets to, which part the expert drives,
β, the reward's direction) and by the planner (the skill file's PDDL, written from it), so it sits
below both, next to the planning domain whose predicates it names. β is a predicate of that domain, and
its joint test is the skill's success test, so a skill that succeeds makes its PDDL effect true by
construction; an effect that contradicts β is refused here, before anything trains.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from functools import cache
from pathlib import Path
from typing import Literal

from cip_tamp.errors import CipTampError, ConfigError
from cip_tamp.paths import is_domain_path
from cip_tamp.pddl import Atom, Formula, FormulaFold, Quantified, free_variables, parse_atom, parse_formula
from cip_tamp.scene.conditions import JointFraction
from cip_tamp.scene.domain import available_domains, domain_dir, domains_dir, load_domain
from cip_tamp.scene.params import Value, check_value, hi
from cip_tamp.scene.planning_domain import PlanningDomain, load_planning_domain
from cip_tamp.schema import InvalidField, from_dict, read_yaml, require
from cip_tamp.sexpr import PddlSyntaxError

Direction = Literal["open", "close", "band"]
DEFINITIONS_FILE = "skills.yaml"


@dataclass(frozen=True)
class SkillEntry:
    """One entry of a definitions file, as written (``docs/skills.md``)."""

    object_type: str  # the PDDL type of the object the skill acts on
    part: str  # the scene part whose joint the skill drives during training
    success: str  # β: a joint-tested predicate of the domain, true of ``object`` when the skill succeeded
    add: tuple[str, ...] = ()
    delete: tuple[str, ...] = ()
    precondition: tuple[str, ...] = ()
    parameters: dict[str, str] = field(default_factory=dict)  # default {o: object_type}
    object: str = "o"  # the parameter the skill acts on (β's object)
    direction: Direction | None = None  # where the joint is driven; follows from β's band when omitted
    task: str = ""  # the env/task name (``--task``); default "<domain>.<skill>"
    horizon: int = 100  # control steps (20 Hz) of one episode from a grasp
    grasp_pitches: tuple[float, ...] = (0.0,)  # rad along the bar, see learning.grasps.candidate_params
    demos: int = 10  # expert demonstrations for the ablations that use them
    # part -> at every reset: a joint-tested predicate (its band's middle), a fraction of travel, or a
    # [low, high] range of fractions drawn anew (a skill then trains over the start states it meets)
    setup: dict[str, str | Value] = field(default_factory=dict)

    def __post_init__(self) -> None:
        require(self.horizon >= 10, "horizon", "expected at least 10 control steps")
        require(self.demos >= 0, "demos", "expected a non-negative number of demonstrations")
        require(len(self.grasp_pitches) >= 1, "grasp_pitches", "expected at least one pitch")


@dataclass(frozen=True)
class SkillDefinition:
    """A checked definition: the entry's fields with β's joint test and the setup's fractions resolved."""

    name: str  # the skill's name in the library (its PDDL action)
    domain: str
    task: str
    object_type: str
    part: str
    direction: Direction
    success: str
    success_test: JointFraction
    parameters: dict[str, str]
    object: str
    precondition: tuple[str, ...]
    add: tuple[str, ...]
    delete: tuple[str, ...]
    horizon: int
    grasp_pitches: tuple[float, ...]
    demos: int
    setup: tuple[tuple[str, Value], ...]  # (part, fraction of travel or a range drawn per reset) set at reset
    source: str = ""

    @property
    def target(self) -> float:
        """The fraction of travel the skill drives towards: an end, or the middle of β's band."""
        return {"open": 1.0, "close": 0.0}.get(self.direction, band_middle(self.success_test))


def band_middle(test: JointFraction) -> float:
    """The middle of a joint test's band (0 and 1 stand in for a missing bound)."""
    low = 0.0 if test.at_least is None else test.at_least
    return (low + (1.0 if test.at_most is None else test.at_most)) / 2


def direction_of(test: JointFraction) -> Direction:
    if test.at_most is None:
        return "open"
    return "close" if test.at_least is None else "band"


class _Atoms(FormulaFold[list[Atom], None]):
    """Every atom of a formula, to check its predicates."""

    def atom(self, atom: Atom, env: None) -> list[Atom]:
        return [atom]

    def negate(self, value: list[Atom]) -> list[Atom]:
        return value

    def conjoin(self, values: list[list[Atom]]) -> list[Atom]:
        return [a for v in values for a in v]

    disjoin = conjoin

    def quantify(self, formula: Quantified, env: None, body: Callable[[None], list[Atom]]) -> list[Atom]:
        return body(None)


def joint_test(planning: PlanningDomain, predicate: str, where: str, field_name: str) -> JointFraction:
    """The joint test of ``predicate``, or a ConfigError naming ``field_name`` of ``where``."""
    if predicate not in planning.predicates:
        raise ConfigError(where, field_name, f"unknown predicate '{predicate}'; known: {sorted(planning.predicates)}")
    test = planning.tests[predicate].joint
    if test is None:
        raise ConfigError(where, field_name, f"'{predicate}' is not a joint-tested predicate, so it cannot be "
                                             "tested on the part's joint")
    return test


def _check_formulas(entry: SkillEntry, planning: PlanningDomain, params: dict[str, str], where: str) -> None:
    for group, parser in (("precondition", parse_formula), ("add", parse_atom), ("delete", parse_atom)):
        for i, text in enumerate(getattr(entry, group)):
            field_name = f"{group}[{i}]"
            try:
                formula: Formula = parser(text)
                for atom in _Atoms()(formula, None):
                    planning.check_predicate(atom.predicate, len(atom.args))
            except (PddlSyntaxError, CipTampError) as err:
                raise ConfigError(where, field_name, str(err)) from None
            unknown = free_variables(formula) - set(params)
            if unknown:
                raise ConfigError(where, field_name, f"unknown variable ?{min(unknown)}; parameters are "
                                                     f"{sorted(params)}")


def _check_effects(entry: SkillEntry, planning: PlanningDomain, beta: JointFraction, where: str) -> None:
    """β must not contradict the effects on its object: deleting β, or adding a band disjoint from β's."""
    own = f"(?{entry.object})"
    for i, text in enumerate(entry.delete):
        atom = parse_atom(text)
        if atom.predicate == entry.success and atom.args == (f"?{entry.object}",):
            raise ConfigError(where, f"delete[{i}]", f"deletes {text}, but success '{entry.success}' makes it true")
    for i, text in enumerate(entry.add):
        atom = parse_atom(text)
        test = planning.tests[atom.predicate].joint
        if test is not None and f"({' '.join(atom.args)})" == own and _disjoint(test, beta):
            raise ConfigError(where, f"add[{i}]", f"adds {text}, but success '{entry.success}' ({beta}) "
                                                  f"excludes it ({test})")


def _disjoint(a: JointFraction, b: JointFraction) -> bool:
    low = max(x for x in (a.at_least, b.at_least, 0.0) if x is not None)
    high = min(x for x in (a.at_most, b.at_most, 1.0) if x is not None)
    return low > high


def _setup_value(planning: PlanningDomain, part: str, value: str | Value, parts: list[str], at: str) -> Value:
    """A setup entry as a fraction of travel or a range of them: a predicate stands for its band's middle."""
    where = f"setup.{part}"
    if part not in parts:
        raise ConfigError(at, where, f"unknown part '{part}'; known: {sorted(parts)}")
    if isinstance(value, str):
        return band_middle(joint_test(planning, value, at, where))
    try:
        check_value(value, where, minimum=0.0, strict=False)
        require(hi(value) <= 1.0, where, f"expected fractions of travel in [0, 1] (0 closed, 1 open), got {value}")
    except InvalidField as err:
        raise ConfigError(at, where, err.problem) from None
    return value


def check_entry(name: str, entry: SkillEntry, domain: str, where: str) -> SkillDefinition:
    """The entry against its domain: types, part, predicates, β and effects; ConfigError naming the field."""
    planning = load_planning_domain(domain)
    at = f"{where} ({name})"
    if entry.object_type not in planning.types:
        raise ConfigError(at, "object_type", f"unknown type '{entry.object_type}'; known: {sorted(planning.types)}")
    params = dict(entry.parameters) or {entry.object: entry.object_type}
    for var, type_name in params.items():
        if type_name not in planning.types:
            raise ConfigError(at, f"parameters.{var}", f"unknown type '{type_name}'; known: {sorted(planning.types)}")
    if params.get(entry.object) != entry.object_type:
        raise ConfigError(at, "object", f"expected a parameter '{entry.object}' of type '{entry.object_type}'")
    parts = [n for o in load_domain(domain).objects for n in getattr(o, o.kind).part_names()]
    if entry.part not in parts:
        raise ConfigError(at, "part", f"unknown part '{entry.part}' of domain '{domain}'; known: {sorted(parts)}")
    beta = joint_test(planning, entry.success, at, "success")
    direction = direction_of(beta)
    if entry.direction is not None and entry.direction != direction:
        raise ConfigError(at, "direction", f"'{entry.direction}' disagrees with success '{entry.success}' ({beta}), "
                                           f"which drives the joint '{direction}'")
    if not (entry.add or entry.delete):
        raise ConfigError(at, "add", "a skill needs at least one add or delete effect")
    _check_formulas(entry, planning, params, at)
    _check_effects(entry, planning, beta, at)
    setup = tuple((part, _setup_value(planning, part, value, parts, at)) for part, value in entry.setup.items())
    task = entry.task or f"{Path(domain).name}.{name}"  # a folder's name, not its path
    return SkillDefinition(name, domain, task, entry.object_type, entry.part, direction, entry.success, beta,
                           params, entry.object, entry.precondition, entry.add, entry.delete, entry.horizon,
                           entry.grasp_pitches, entry.demos, setup, where)


def load_definitions(domain: str, path: str | Path | None = None) -> dict[str, SkillDefinition]:
    """The definitions of ``domain``: its ``skills.yaml``, or the file at ``path``; name → definition."""
    folder = domain_dir(domain)  # a user's folder is kept as an absolute path: training may run elsewhere
    domain = str(folder) if is_domain_path(domain) else domain
    file = Path(path) if path else folder / DEFINITIONS_FILE
    if not file.exists():
        raise ConfigError(str(file), "<file>", "no such file of skill definitions")
    raw = read_yaml(file) or {}
    if not isinstance(raw, dict):
        raise ConfigError(str(file), "<top>", "expected a mapping: skill name -> definition")
    return {name: check_entry(name, from_dict(SkillEntry, entry, f"{file} ({name})"), domain, str(file))
            for name, entry in raw.items()}


@cache
def shipped_definitions() -> tuple[SkillDefinition, ...]:
    """Every domain's own ``skills.yaml``, in domain order."""
    return tuple(d for name in available_domains() if (domains_dir() / name / DEFINITIONS_FILE).exists()
                 for d in load_definitions(name).values())
