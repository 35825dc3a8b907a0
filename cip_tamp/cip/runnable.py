"""A CIP made ready to run: what a loaded skill keeps as saved data becomes its π and its I.

Why at execution, not at load: planning loads every skill but runs none, and binding π needs torch
(about 1.5 s) and rebuilding I refits its classifier -- both only for the skills a plan executes.
"""

from __future__ import annotations

import dataclasses

from cip_tamp.cip.initiation import GraspInitiationSet
from cip_tamp.cip.interface import CIP
from cip_tamp.cip.skill_file import Skill
from cip_tamp.errors import CipTampError


def runnable(skill: CIP) -> CIP:
    """``skill`` with a π and, if it saved one, its initiation set; a user's own CIP is returned as it is.

    A loaded :class:`~cip_tamp.cip.skill_file.Skill` without a policy gets the MLP its
    ``components.policy`` describes, loaded with its weights; its ``initiation_data`` (the JSON of
    :meth:`GraspInitiationSet.to_dict`) becomes its ``initiation``. Raises :class:`CipTampError` if there
    is no π to run."""
    if isinstance(skill, Skill):
        if skill.policy is None:
            from cip_tamp.cip.mlp_policy import bind_policy  # torch is only needed to execute learned skills

            skill = bind_policy(skill)
        if skill.initiation is None and skill.initiation_data:
            skill = dataclasses.replace(skill, initiation=GraspInitiationSet.from_dict(skill.initiation_data))
    if skill.policy is None:
        raise CipTampError(f"skill '{skill.spec.name}' has no policy to run")
    return skill
