"""The planning domain: types and predicates from ``domains/<name>/domain.pddl``, and how each
predicate is grounded from the world, from ``domains/<name>/predicates.yaml``.

Why two files: ``domain.pddl`` is plain PDDL any planner user can read (it has no actions -- those are
compiled from the registered skills), and the grounding tests are data next to it, so a new domain
needs no code. Every predicate must declare a test: a joint band (one-argument predicates), a static
relation the scene lists, or a sweep -- a two-part relation read off the state (docs/predicates.md).

Why in ``scene``: training (a skill's β is the domain's ``open`` test) and planning both read the domain,
so it sits below both; it needs only the joint test (:mod:`cip_tamp.scene.conditions`), PDDL parsing and
the schema -- no planner, so a training env never loads unified-planning.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from cip_tamp.errors import CipTampError, ConfigError, UnknownNameError
from cip_tamp.paths import data_dir, domain_folder, is_domain_path
from cip_tamp.pddl import ROOT_TYPE, supertypes, typed_list
from cip_tamp.scene.conditions import JointFraction
from cip_tamp.scene.domain import SCENE_FILE, domain_dir, extended_folder
from cip_tamp.schema import from_dict, read_text, read_yaml, require
from cip_tamp.sexpr import PddlSyntaxError, SExpr, SList, Sym, read_sexpr


@dataclass(frozen=True)
class SweepTest:
    """A relation of two parts read off the state: the ``moving`` argument (a parameter name of the
    predicate, without ``?``), moved from the far end of its travel towards the band ``short_of`` (a joint
    predicate holding at one end: ``closed`` or ``open``), is stopped by the other argument where that one
    is now, before the band holds (:mod:`cip_tamp.scene.sweep`)."""

    moving: str
    short_of: str


@dataclass(frozen=True)
class PredicateTest:
    """How a predicate is grounded: a ``joint`` test on its one object, ``static`` (a relation the scene
    lists, e.g. ``(blocks door1 drawer1)``) or a ``sweep`` of two parts (``(obstructs drawer1 door1)``)."""

    joint: JointFraction | None = None
    static: bool = False
    sweep: SweepTest | None = None

    def __post_init__(self) -> None:
        given = [self.joint is not None, self.static, self.sweep is not None]
        require(sum(given) == 1, "joint",
                "give exactly one of 'joint: {...}', 'static: true' or 'sweep: {...}'")


@dataclass(frozen=True)
class PlanningDomain:
    """Types (name → parent), predicates (name → typed parameters) and their grounding tests."""

    name: str
    types: dict[str, str]
    predicates: dict[str, tuple[tuple[str, str], ...]]
    tests: dict[str, PredicateTest]
    source: str = ""

    def is_a(self, type_name: str, parent: str) -> bool:
        return parent in supertypes(self.types, type_name)

    def check_type(self, type_name: str) -> None:
        if type_name != ROOT_TYPE and type_name not in self.types:
            raise UnknownNameError("type", type_name, [ROOT_TYPE, *self.types])

    def check_predicate(self, name: str, arity: int) -> None:
        if name not in self.predicates:
            raise UnknownNameError("predicate", name, list(self.predicates))
        expected = len(self.predicates[name])
        if arity != expected:
            raise PlanningDomainError(self.name, f"predicate '{name}' takes {expected} argument(s), got {arity}")

    @property
    def static_predicates(self) -> set[str]:
        return {p for p, t in self.tests.items() if t.static}

    def sweep(self, pred: str) -> tuple[int, JointFraction, bool]:
        """A sweep predicate's moving argument (its position), the band it is stopped short of, and
        whether the part moves towards open (the band holds at the open end) or towards closed."""
        sweep = self.tests[pred].sweep
        band = self.tests[sweep.short_of].joint if sweep else None
        assert sweep is not None and band is not None, pred  # checked when the domain was loaded
        return [var for var, _ in self.predicates[pred]].index(sweep.moving), band, band(1.0)


class PlanningDomainError(CipTampError):
    """``domain.pddl`` is wrong, or something (a skill, a goal) does not fit the domain."""

    def __init__(self, source: str, problem: str) -> None:
        self.source, self.problem = source, problem
        super().__init__(f"{source}: {problem}")


def _section(node: SExpr, keyword: str) -> SList | None:
    if isinstance(node, SList) and node.items and isinstance(node.items[0], Sym) and node.items[0].text == keyword:
        return node
    return None


def parse_domain_pddl(text: str) -> tuple[str, dict[str, str], dict[str, tuple[tuple[str, str], ...]]]:
    """``(define (domain NAME) (:requirements ...) (:types ...) (:predicates ...))`` → name, types, predicates."""
    root = read_sexpr(text)
    if not (isinstance(root, SList) and _section(root, "define") and len(root.items) >= 2):
        raise PddlSyntaxError(text, root.pos, "expected (define (domain NAME) ...)")
    head = _section(root.items[1], "domain")
    if head is None or len(head.items) != 2 or not isinstance(head.items[1], Sym):
        raise PddlSyntaxError(text, root.items[1].pos, "expected (domain NAME)")
    types: dict[str, str] = {}
    predicates: dict[str, tuple[tuple[str, str], ...]] = {}
    for node in root.items[2:]:
        if _section(node, ":requirements"):
            continue
        if section := _section(node, ":types"):
            types.update(typed_list(text, section.items[1:], variables=False))
        elif section := _section(node, ":predicates"):
            for pred in section.items[1:]:
                if not isinstance(pred, SList) or not pred.items or not isinstance(pred.items[0], Sym):
                    raise PddlSyntaxError(text, pred.pos, "expected a predicate like (open ?o - articulated)")
                predicates[pred.items[0].text] = typed_list(text, pred.items[1:])
        else:
            raise PddlSyntaxError(text, node.pos, "only :requirements, :types and :predicates belong here; "
                                                  "actions are compiled from the registered skills")
    return head.items[1].text, types, predicates


def _with_implicit_parents(types: dict[str, str]) -> dict[str, str]:
    """PDDL: a type used only as a parent is implicitly an object type."""
    return {**types, **{p: ROOT_TYPE for p in set(types.values()) - set(types) - {ROOT_TYPE}}}


def _check_types(source: str, types: dict[str, str], predicates: dict[str, tuple[tuple[str, str], ...]]) -> None:
    known = {ROOT_TYPE, *types}
    for child, parent in types.items():
        seen = {child}
        while parent != ROOT_TYPE:
            if parent in seen:
                raise PlanningDomainError(source, f"type '{child}' is its own ancestor")
            seen.add(parent)
            parent = types[parent]
    for pred, params in predicates.items():
        for var, type_name in params:
            if type_name not in known:
                raise UnknownNameError("type", f"{type_name} (predicate {pred} ?{var})", sorted(known))


def _check_sweep(source: str, pred: str, params: tuple[tuple[str, str], ...], sweep: SweepTest,
                 tests: dict[str, PredicateTest]) -> None:
    names, field = [var for var, _ in params], f"{pred}.sweep"
    if len(params) != 2:
        raise ConfigError(source, field, "a sweep relates two parts; the predicate needs two arguments")
    if sweep.moving not in names:
        raise ConfigError(source, f"{field}.moving", f"'{sweep.moving}' is not a parameter of {pred} {names}")
    band, short_of = tests.get(sweep.short_of), sweep.short_of
    if band is None or band.joint is None:
        joints = sorted(p for p, t in tests.items() if t.joint is not None)
        raise ConfigError(source, f"{field}.short_of", f"'{short_of}' is not a joint predicate ({joints})")
    if band.joint(0.0) == band.joint(1.0):
        raise ConfigError(source, f"{field}.short_of", f"'{short_of}' ({band.joint}) must hold at exactly "
                                                       "one end of travel, like closed or open")


def available_planning_domains() -> list[str]:
    return sorted(p.parent.name for p in data_dir("domains").glob("*/domain.pddl"))


def _folder(name_or_folder: str | Path) -> Path:
    folder = domain_folder(name_or_folder)
    if (folder / "domain.pddl").exists() or (folder / SCENE_FILE).is_file():
        return folder
    if is_domain_path(name_or_folder):
        return domain_dir(name_or_folder)  # the one line saying what the folder lacks
    raise UnknownNameError("domain", str(name_or_folder), available_planning_domains())


def load_planning_domain(name_or_folder: str | Path) -> PlanningDomain:
    """A domain by name (``kitchen``) or by folder holding ``domain.pddl`` and ``predicates.yaml``. A folder
    whose ``scene.yaml`` extends another domain extends that one's planning domain too: its own files (both
    optional then) only add types, predicates and grounding tests -- so a user's lever beside the kitchen
    declares ``(:types lever - articulated)`` and nothing of the kitchen's."""
    return _load(_folder(name_or_folder), ())


def _load(folder: Path, seen: tuple[Path, ...]) -> PlanningDomain:
    base_folder = extended_folder(folder)
    if base_folder is not None and base_folder in seen:
        raise ConfigError(str(folder / SCENE_FILE), "extends", f"{base_folder} extends this domain again "
                                                               "(a cycle)")
    base = _load(base_folder, (*seen, folder.resolve())) if base_folder is not None else None
    pddl_path, tests_path = folder / "domain.pddl", folder / "predicates.yaml"
    if base is None or pddl_path.exists():
        try:
            name, types, predicates = parse_domain_pddl(read_text(pddl_path))
        except PddlSyntaxError as err:
            raise PlanningDomainError(str(pddl_path), str(err)) from None
    else:
        name, types, predicates = base.name, {}, {}
    if base is not None:
        types, predicates = _extended(str(pddl_path), base, types, predicates)
    types = _with_implicit_parents(types)
    _check_types(str(pddl_path), types, predicates)
    if base is None and not tests_path.exists():
        raise PlanningDomainError(str(tests_path), "missing; every predicate needs a grounding test")
    tests = {**(base.tests if base else {}), **(_read_tests(tests_path) if tests_path.exists() else {})}
    _check_tests(str(tests_path), predicates, tests)
    return PlanningDomain(name, types, predicates, tests, str(folder))


def _extended(where: str, base: PlanningDomain, types: dict[str, str],
              predicates: dict[str, tuple[tuple[str, str], ...]]) -> tuple[dict, dict]:
    """The base's types and predicates with this file's added; redeclaring one differently is an error."""
    for kind, own, theirs in (("type", types, base.types), ("predicate", predicates, base.predicates)):
        for key, value in own.items():
            if key in theirs and theirs[key] != value:
                raise PlanningDomainError(where, f"{kind} '{key}' differs from the one in the domain this "
                                                 f"extends ({base.source}/domain.pddl); leave it out, it is "
                                                 "inherited")
    return {**base.types, **types}, {**base.predicates, **predicates}


def _read_tests(tests_path: Path) -> dict[str, PredicateTest]:
    raw = read_yaml(tests_path) or {}
    if not isinstance(raw, dict):
        raise ConfigError(str(tests_path), "<top>", "expected a mapping: predicate name -> test")
    return {p: from_dict(PredicateTest, t, f"{tests_path} ({p})") for p, t in raw.items()}


def _check_tests(where: str, predicates: dict[str, tuple[tuple[str, str], ...]],
                 tests: dict[str, PredicateTest]) -> None:
    for pred in tests:
        if pred not in predicates:
            raise ConfigError(where, pred, f"not a predicate of domain.pddl ({sorted(predicates)})")
    for pred, params in predicates.items():
        if pred not in tests:
            raise ConfigError(where, pred, "missing; declare how this predicate is grounded")
        if tests[pred].joint is not None and len(params) != 1:
            raise ConfigError(where, pred, "a joint test needs a one-argument predicate")
        if (sweep := tests[pred].sweep) is not None:
            _check_sweep(where, pred, params, sweep, tests)
