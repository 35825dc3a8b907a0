"""Composable Interaction Primitives: the CIP interface, success tests and the skill file format."""

from cip_tamp.cip.interface import CIP, InitiationSet, Policy
from cip_tamp.cip.skill_file import Skill, SkillFileError, load_skill, read_spec, save_skill, spec_from_dict
from cip_tamp.cip.spec import FileEntry, PddlAction, SkillFiles, SkillSpec, Space, SuccessTest
from cip_tamp.scene.conditions import JointFraction, travel_fraction

__all__ = [
    "CIP", "FileEntry", "InitiationSet", "JointFraction", "PddlAction", "Policy", "Skill", "SkillFileError",
    "SkillFiles", "SkillSpec", "Space", "SuccessTest", "load_skill", "read_spec",
    "save_skill", "spec_from_dict", "travel_fraction",
]
