"""docs/your-first-skill.md in Python: train the lever skill of the domain folder the tutorial's step 1
made, add it to the shipped skills, then plan and run a goal that needs it and them.

    python examples/first_skill.py my_kitchen [--episodes 50] [--seed 0] [--out out/first_skill]
    python examples/first_skill.py my_kitchen --skill runs/pull_lever/skill   # a trained one

The skill is added to the library in memory only: nothing is written into your skill library. Public API:
``cip_tamp.learning.TrainArgs`` and ``Trainer`` (train a skill a domain folder's skills.yaml defines),
``cip_tamp.tamp.SkillLibrary`` (``load()``: the skills plan and run use; ``register``),
``cip_tamp.tamp.parse_goal``, and ``cip_tamp.tamp.session.RunRequest`` with ``execute_goal`` (what
``cip-tamp run`` does).
"""

from __future__ import annotations

import argparse
from pathlib import Path

from cip_tamp.tamp import SkillLibrary, parse_goal
from cip_tamp.tamp.report import RunReport
from cip_tamp.tamp.session import RunRequest, execute_goal

GOAL = "(and (open drawer1) (open lever1))"


def train_skill(domain: Path, episodes: int, seed: int, out: Path) -> Path:
    """``cip-tamp train --domain DOMAIN --skill pull_lever --ablation cip_bc``: its last policy (``skill/``)."""
    from cip_tamp.learning import TrainArgs, Trainer  # torch: only when training

    trainer = Trainer(TrainArgs(domain=str(domain.resolve()), skill="pull_lever", ablation="cip_bc",
                                episodes=episodes, seed=seed, out=str(out)))
    state = trainer.train()
    print(f"trained pull_lever: eval success {state.metrics[-1]['success_rate']}, {state.episode} episodes")
    return out / "skill"


def main(domain: Path, skill: Path | None, episodes: int, seed: int, out: Path) -> RunReport:
    skill = skill or train_skill(domain, episodes, seed, out / "run")
    library = SkillLibrary.load()
    library.register(skill, replace=True)  # beside the shipped open_door and open_drawer
    request = RunRequest(str(domain.resolve()), GOAL, parse_goal(GOAL), seed, out=out)
    report = execute_goal(request, library=library)
    print("plan:", report.plan, "success:", report.success, f"report: {out / 'report.json'}")
    return report


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("domain", type=Path, help="the domain folder of the tutorial's step 1 (my_kitchen)")
    parser.add_argument("--skill", type=Path, help="a trained pull_lever skill folder (default: train one)")
    parser.add_argument("--episodes", type=int, default=50)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--out", type=Path, default=Path("out/first_skill"))
    args = parser.parse_args()
    raise SystemExit(0 if main(args.domain, args.skill, args.episodes, args.seed, args.out).success else 1)
