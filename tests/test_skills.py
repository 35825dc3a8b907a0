"""Skill files: round trip, atomic writes, and every refusal (hash, shapes, pickles, schema)."""

from __future__ import annotations

import dataclasses
import hashlib
import pickle
from pathlib import Path

import numpy as np
import pytest
import torch
import yaml
from safetensors.torch import save_file
from skill_fixtures import open_door, open_drawer, spec, write_kitchen_skills, write_skill

from cip_tamp.action_config import ActionConfig
from cip_tamp.cip import CIP, Skill, SkillFileError, SkillSpec, load_skill, save_skill
from cip_tamp.errors import ConfigError, UnknownNameError
from cip_tamp.tamp import DuplicateSkillError, SkillLibrary


def _rewrite_yaml(folder: Path, edit) -> None:
    data = yaml.safe_load((folder / "skill.yaml").read_text())
    edit(data)
    (folder / "skill.yaml").write_text(yaml.safe_dump(data, sort_keys=False))


def _set_policy_file(folder: Path, data: bytes) -> None:
    """Replace the weights *and* fix the hash in skill.yaml, as a deliberate attacker would."""
    (folder / "policy.safetensors").write_bytes(data)
    _rewrite_yaml(folder, lambda d: d["files"]["policy"].update(sha256=hashlib.sha256(data).hexdigest()))


def test_round_trip(tmp_path):
    path = write_skill(tmp_path, open_drawer(), seed=3)
    skill = load_skill(path)
    assert isinstance(skill, CIP) and skill.policy is None and skill.root == path
    assert skill.spec == dataclasses.replace(open_drawer(), files=skill.spec.files)
    assert skill.spec.files.policy.tensors["0.weight"] == (8, 4)
    from skill_fixtures import mlp

    net = mlp(3)
    net.load_state_dict(skill.weights)  # the saved state dict binds to the same architecture
    assert all(torch.equal(v, skill.weights[k]) for k, v in mlp(3).state_dict().items())
    assert skill.initiation_data == {"attempts": [1], "grasps": [[0.1, 0.2, 0.3]], "successes": [1]}
    assert skill.success(0.9) and not skill.success(0.5)


def test_the_action_reading_is_kept_and_older_skills_read_as_they_were_trained(tmp_path):
    """A skill trained in the hand's axes with a stiffness floor must run that way; one written before
    the reading was recorded was trained in world axes without a floor."""
    old = write_skill(tmp_path / "old", open_drawer())
    _rewrite_yaml(old, lambda d: d["action"].pop("config"))
    assert load_skill(old).spec.action.config == ActionConfig(frame="world", min_stiffness=0.0)
    reading = ActionConfig(frame="tcp", min_stiffness=10.0)
    new = dataclasses.replace(open_drawer(), action=dataclasses.replace(open_drawer().action, config=reading))
    assert load_skill(write_skill(tmp_path / "new", new)).spec.action.config == reading


SHIPPED = sorted((Path(__file__).parents[1] / "skills").glob("**/skill.yaml"))


@pytest.mark.parametrize("path", SHIPPED, ids=lambda p: p.parent.name if p.parent.parent.name == "skills"
                         else f"{p.parent.parent.name}/{p.parent.name}")
def test_a_shipped_skill_says_how_its_actions_are_read(path):
    """The kitchen skills, opening and closing, are read in the part frame (one skill for both hinge sides)
    with the floor of 10; the paper's older skills in world axes, no floor. Each file says so itself rather
    than by the absence of a reading, and loads with its hashes intact."""
    assert "config" in yaml.safe_load(path.read_text())["action"], "reading left to the default"
    config = load_skill(path.parent).spec.action.config
    kitchen = path.parent.parent.name == "skills"
    if kitchen:
        assert (config.frame, config.min_stiffness) == ("part", 10.0)
    else:
        assert config == ActionConfig(frame="world", min_stiffness=0.0)


def test_skill_without_weights(tmp_path):
    save_skill(tmp_path / "open_door", open_door())
    skill = load_skill(tmp_path / "open_door")
    assert skill.weights is None and skill.initiation_data is None
    assert sorted(p.name for p in (tmp_path / "open_door").iterdir()) == ["skill.yaml"]


def test_save_is_atomic_and_does_not_clobber(tmp_path):
    path = write_skill(tmp_path, open_door())
    with pytest.raises(FileExistsError):
        write_skill(tmp_path, open_door())
    save_skill(path, dataclasses.replace(open_door(), version=2), overwrite=True)
    assert load_skill(path).spec.version == 2
    assert sorted(p.name for p in tmp_path.iterdir()) == ["open_door"]  # no temp folders left behind


def test_tampered_weights_are_refused(tmp_path):
    path = write_skill(tmp_path, open_door())
    data = bytearray((path / "policy.safetensors").read_bytes())
    data[-1] ^= 0xFF
    (path / "policy.safetensors").write_bytes(bytes(data))
    with pytest.raises(SkillFileError, match="SHA-256 .* does not match"):
        load_skill(path)


def test_wrong_tensor_shape_is_refused(tmp_path):
    path = write_skill(tmp_path, open_door())
    tensors = {k: torch.zeros(v.shape) for k, v in load_skill(path).weights.items()}
    tensors["0.weight"] = torch.zeros(8, 5)
    save_file(tensors, str(tmp_path / "other.safetensors"))
    _set_policy_file(path, (tmp_path / "other.safetensors").read_bytes())
    with pytest.raises(SkillFileError, match=r"tensor '0.weight' has shape \[8, 5\], skill.yaml says \[8, 4\]"):
        load_skill(path)


def test_missing_tensor_is_refused(tmp_path):
    path = write_skill(tmp_path, open_door())
    _rewrite_yaml(path, lambda d: d["files"]["policy"]["tensors"].update({"extra.weight": [2]}))
    with pytest.raises(SkillFileError, match=r"missing \['extra.weight'\]"):
        load_skill(path)


class _Exploit:
    """Unpickling this would create ``marker`` -- the test asserts it never happens."""

    def __init__(self, marker: Path) -> None:
        self.marker = marker

    def __reduce__(self):
        return (Path.touch, (self.marker,))


@pytest.mark.parametrize("kind", ["pickle", "torch.save"])
def test_pickle_weights_are_refused_never_executed(tmp_path, kind):
    path = write_skill(tmp_path, open_door())
    marker = tmp_path / "pwned"
    if kind == "pickle":
        data = pickle.dumps(_Exploit(marker))
    else:
        torch.save({"0.weight": torch.zeros(8, 4), "x": _Exploit(marker)}, tmp_path / "w.pt")
        data = (tmp_path / "w.pt").read_bytes()
    assert not marker.exists()
    _set_policy_file(path, data)
    with pytest.raises(SkillFileError, match="pickle / torch.save archive.*refused"):
        load_skill(path)
    assert not marker.exists()


def test_not_safetensors_is_refused(tmp_path):
    path = write_skill(tmp_path, open_door())
    _set_policy_file(path, b"just some bytes that are no tensor file")
    with pytest.raises(SkillFileError, match="not a safetensors file"):
        load_skill(path)


@pytest.mark.parametrize(("edit", "field"), [
    (lambda d: d.update(colour="red"), "colour"),
    (lambda d: d["pddl"].update(effect=["(open ?o)"]), "pddl.effect"),
    (lambda d: d.update(version="one"), "version"),
    (lambda d: d["observation"].update(dim=5), "observation.names"),
    (lambda d: d["action"].update(config={"frame": "hand"}), "action.config.frame"),
    (lambda d: d["observation"].update(frame="hand"), "observation.frame"),
    (lambda d: d["pddl"].update(add=["(open ?x)"]), "pddl.add[0]"),
    (lambda d: d["pddl"].update(precondition=["(not (open ?o)"]), "pddl.precondition[0]"),
    (lambda d: d.update(object_type="drawer"), "object_type"),
    (lambda d: d["success"]["joint"].update(at_least=1.5), "success.joint.at_least"),
    (lambda d: d["files"]["policy"].update(path="../policy.safetensors"), "files.policy.path"),
    (lambda d: d.pop("success"), "success"),
])
def test_every_wrong_field_is_named_in_one_line(tmp_path, edit, field):
    path = write_skill(tmp_path, open_door())
    _rewrite_yaml(path, edit)
    with pytest.raises(ConfigError) as err:
        load_skill(path)
    assert err.value.field == field and "\n" not in str(err.value)


def test_malformed_precondition_says_where(tmp_path):
    with pytest.raises(ConfigError, match=r"pddl.precondition\[0\].*column 1 .*never closed"):
        spec("open_door", "door", ("(not (open ?o)",))


def test_missing_files_are_refused(tmp_path):
    path = write_skill(tmp_path, open_door())
    (path / "initiation.json").unlink()
    with pytest.raises(SkillFileError, match="initiation.json: file listed in skill.yaml is missing"):
        load_skill(path)
    with pytest.raises(SkillFileError, match="not a skill folder"):
        load_skill(tmp_path / "nothing")
    with pytest.raises(SkillFileError, match="not a skill folder: no skill.yaml in it"):
        load_skill(tmp_path)  # a folder, but not a skill's


# --- the library -----------------------------------------------------------------------------------


@dataclasses.dataclass(frozen=True)
class ScriptedPush:
    """A user-written CIP: π is a script, no learned weights, no initiation classifier."""

    spec: SkillSpec
    initiation: None = None

    def policy(self, observation: np.ndarray) -> np.ndarray:
        return np.array([0.0, 0.0, -0.01])

    def success(self, fraction: float) -> bool:
        return fraction >= 0.5


def test_library_load_register_list_remove(tmp_path):
    library = SkillLibrary.load(write_kitchen_skills(tmp_path / "skills"))
    assert library.names() == ["open_door", "open_drawer"] and len(library) == 2
    assert isinstance(library.get("open_door"), Skill)
    push = ScriptedPush(spec("push_drawer", "drawer"))
    assert library.register(push) is push and "push_drawer" in library
    with pytest.raises(DuplicateSkillError, match="already registered"):
        library.register(push)
    assert library.remove("push_drawer") is push and "push_drawer" not in library
    with pytest.raises(UnknownNameError, match="unknown skill 'open_drawr'.*Did you mean 'open_drawer'"):
        library.get("open_drawr")
    with pytest.raises(TypeError, match="is not a CIP"):
        library.register(object())


def test_library_register_and_install_from_path(tmp_path):
    source = write_skill(tmp_path / "elsewhere", open_door())
    library = SkillLibrary.load(tmp_path / "skills")
    assert library.names() == []
    library.register(source)
    assert library.get("open_door").root == source
    library.remove("open_door")
    installed = library.install(source)
    assert installed.root == tmp_path / "skills" / "open_door"
    assert SkillLibrary.load(tmp_path / "skills").names() == ["open_door"]


def test_library_refuses_a_bad_skill_folder(tmp_path):
    folder = write_kitchen_skills(tmp_path / "skills")
    _rewrite_yaml(folder / "open_door", lambda d: d.update(colour="red"))
    with pytest.raises(ConfigError, match="colour"):
        SkillLibrary.load(folder)
