"""``skill.yaml`` as typed, validated dataclasses: what a skill *is*, independent of its weights.

Why: the planner needs only this part of a skill (its PDDL action), the executor needs the rest
(success test, observation and action spaces, component settings), and a loader must be able to
name the wrong field in one line. Formulas are PDDL strings checked here for syntax and variables;
predicate and type names are checked against a domain when the planner compiles the skill.
"""

from __future__ import annotations

import re
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any, Literal, get_args

from cip_tamp.action_config import WORLD_READING, ActionConfig
from cip_tamp.pddl import Atom, Formula, PddlSyntaxError, free_variables, parse_atom, parse_formula
from cip_tamp.scene.conditions import JointFraction
from cip_tamp.schema import InvalidField, require

FORMAT = 1
_NAME = re.compile(r"^[a-z][a-z0-9_]*$")
_SHA256 = re.compile(r"^[0-9a-f]{64}$")


def _check_name(value: str, field_name: str) -> None:
    require(bool(_NAME.match(value)), field_name,
            f"expected a lower-case name (letters, digits, '_'), got {value!r}")


def _parse(text: str, field_name: str, parser: Callable[[str], Formula]) -> Formula:
    try:
        return parser(text)
    except PddlSyntaxError as err:
        raise InvalidField(field_name, str(err)) from None


@dataclass(frozen=True)
class PddlAction:
    """The skill as a planning operator: typed parameters, a precondition, add and delete atoms.

    ``parameters`` maps names (no ``?``) to types, in order; formulas refer to them as ``?name``.
    The precondition is the conjunction of ``precondition`` (full PDDL formulas: not/and/or/imply/
    forall/exists); effects are plain atoms.
    """

    parameters: dict[str, str]
    precondition: tuple[str, ...] = ()
    add: tuple[str, ...] = ()
    delete: tuple[str, ...] = ()

    def __post_init__(self) -> None:
        require(len(self.parameters) >= 1, "parameters", "expected at least one parameter, e.g. {d: drawer}")
        for name, type_name in self.parameters.items():
            _check_name(name, f"parameters.{name}")
            _check_name(type_name, f"parameters.{name}")
        require(bool(self.add or self.delete), "add", "an action needs at least one add or delete effect")
        for group, parser in (("precondition", parse_formula), ("add", parse_atom), ("delete", parse_atom)):
            for i, text in enumerate(getattr(self, group)):
                unknown = free_variables(_parse(text, f"{group}[{i}]", parser)) - set(self.parameters)
                require(not unknown, f"{group}[{i}]",
                        f"unknown variable ?{min(unknown, default='')}; parameters are {sorted(self.parameters)}")

    def to_pddl(self, name: str) -> str:
        """The action as PDDL text (what ``cip-tamp skills show`` prints)."""
        params = " ".join(f"?{p} - {t}" for p, t in self.parameters.items())
        pre = self.precondition[0] if len(self.precondition) == 1 else f"(and {' '.join(self.precondition)})"
        effects = [*self.add, *(f"(not {d})" for d in self.delete)]
        effect = effects[0] if len(effects) == 1 else f"(and {' '.join(effects)})"
        return (f"(:action {name}\n  :parameters ({params})\n  :precondition {pre if self.precondition else '()'}"
                f"\n  :effect {effect})")

    @property
    def preconditions(self) -> tuple[Formula, ...]:
        return tuple(parse_formula(t) for t in self.precondition)

    @property
    def add_atoms(self) -> tuple[Atom, ...]:
        return tuple(parse_atom(t) for t in self.add)

    @property
    def delete_atoms(self) -> tuple[Atom, ...]:
        return tuple(parse_atom(t) for t in self.delete)


@dataclass(frozen=True)
class SuccessTest:
    """β as data: the skill succeeded when parameter ``object``'s joint passes ``joint``."""

    object: str
    joint: JointFraction


@dataclass(frozen=True)
class Space:
    """An observation or action vector: its size and one name per entry (the executor's contract)."""

    dim: int
    names: tuple[str, ...]

    def __post_init__(self) -> None:
        require(self.dim >= 1, "dim", f"expected a positive size, got {self.dim}")
        require(len(self.names) == self.dim, "names", f"expected {self.dim} names (dim), got {len(self.names)}")
        require(len(set(self.names)) == self.dim, "names", "names must be distinct")


# the robot base's axes (every skill before frames); the part's own, mirrored for its handedness
ObservationFrame = Literal["base", "part"]
OBSERVATION_FRAMES: tuple[str, ...] = get_args(ObservationFrame)


@dataclass(frozen=True)
class ObservationSpace(Space):
    """The observation vector and the frame it is read in (:mod:`cip_tamp.cip.observation`): the
    executor builds it as π was trained to see it. Absent, the base frame (every skill before frames)."""

    frame: ObservationFrame = "base"

    def __post_init__(self) -> None:
        super().__post_init__()
        require(self.frame in OBSERVATION_FRAMES, "frame",
                f"unknown observation frame {self.frame!r}; expected one of {', '.join(OBSERVATION_FRAMES)}")


@dataclass(frozen=True)
class ActionSpace(Space):
    """The action vector and how it is read (scales, stiffness floor, frame): the executor reads π's
    actions as π was trained to write them. Absent, the reading every skill had before it was
    recorded (world axes, no floor)."""

    config: ActionConfig = WORLD_READING


@dataclass(frozen=True)
class FileEntry:
    """A file inside the skill folder, its SHA-256 and (for weights) every tensor's shape."""

    path: str
    sha256: str
    tensors: dict[str, tuple[int, ...]] = field(default_factory=dict)

    def __post_init__(self) -> None:
        require("/" not in self.path and "\\" not in self.path and self.path not in ("", ".", ".."),
                "path", f"expected a plain file name inside the skill folder, got {self.path!r}")
        require(bool(_SHA256.match(self.sha256)), "sha256", "expected 64 lower-case hex digits")
        for name, shape in self.tensors.items():
            require(all(n >= 0 for n in shape), f"tensors.{name}", f"negative size in shape {list(shape)}")


@dataclass(frozen=True)
class SkillFiles:
    """Policy weights (safetensors) and initiation-set data (JSON); either may be absent."""

    policy: FileEntry | None = None
    initiation: FileEntry | None = None

    def __post_init__(self) -> None:
        if self.policy is not None:
            require(self.policy.path.endswith(".safetensors"), "policy.path",
                    f"policy weights must be a .safetensors file, got {self.policy.path!r}")
            require(bool(self.policy.tensors), "policy.tensors", "list every tensor's shape")
        if self.initiation is not None:
            require(self.initiation.path.endswith(".json"), "initiation.path",
                    f"initiation data must be a .json file, got {self.initiation.path!r}")
            require(not self.initiation.tensors, "initiation.tensors", "only weight files list tensors")


@dataclass(frozen=True)
class SkillSpec:
    """Everything in ``skill.yaml``. ``components`` holds per-component settings (policy network,
    initiation classifier, grasp, safety, ...) that the component implementations validate."""

    name: str
    version: int
    object_type: str
    pddl: PddlAction
    success: SuccessTest
    observation: ObservationSpace
    action: ActionSpace
    description: str = ""
    components: dict[str, dict[str, Any]] = field(default_factory=dict)
    files: SkillFiles = field(default_factory=SkillFiles)
    format: int = FORMAT

    def __post_init__(self) -> None:
        require(self.format == FORMAT, "format", f"this cip-tamp reads skill format {FORMAT}, got {self.format}")
        _check_name(self.name, "name")
        require(self.version >= 1, "version", f"expected a version >= 1, got {self.version}")
        types = set(self.pddl.parameters.values())
        require(self.object_type in types, "object_type",
                f"{self.object_type!r} is not the type of any PDDL parameter ({sorted(types)})")
        require(self.success.object in self.pddl.parameters, "success.object",
                f"unknown parameter {self.success.object!r}; parameters are {sorted(self.pddl.parameters)}")
